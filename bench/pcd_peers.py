#!/usr/bin/env python3
"""PCD files written by Open3D, for egregium's PCD reader (issue 17), and Open3D reading
egregium's.

Writes into crates/egregium-points/tests/data/: open3d_{ascii,binary,compressed}.pcd (the
first 500 vertices of the bunny with Open3D's normals (k = 30) and colours from the
position) and open3d_pcd_reference.npy, float64 (500, 9): x y z nx ny nz r g b as Open3D
holds them. With --check DIR, reads egregium's egregium_{ascii,binary,compressed}.pcd from
DIR with Open3D and prints the largest differences to the same reference.

    ~/.cache/peers-venv/bin/python bench/pcd_peers.py [--check DIR]
"""

import argparse
import os

import numpy as np
import open3d as o3d

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "egregium-points", "tests", "data")
BUNNY = os.path.join(ROOT, "..", "shared", "meshes", "bunny_ascii.ply")


def cloud():
    mesh = o3d.io.read_triangle_mesh(BUNNY)
    pts = np.asarray(mesh.vertices)[:500].astype(np.float32).astype(np.float64)
    pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    pcd.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(30))
    lo, hi = pts.min(0), pts.max(0)
    rgb = np.round((pts - lo) / (hi - lo) * 255) / 255
    pcd.colors = o3d.utility.Vector3dVector(rgb)
    return pcd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check")
    a = ap.parse_args()
    pcd = cloud()
    ref = np.hstack([np.asarray(pcd.points), np.asarray(pcd.normals), np.asarray(pcd.colors)])
    if a.check:
        for kind in ("ascii", "binary", "compressed"):
            p = o3d.io.read_point_cloud(os.path.join(a.check, f"egregium_{kind}.pcd"))
            got = np.hstack([np.asarray(p.points), np.asarray(p.normals), np.asarray(p.colors)])
            print(kind, got.shape, "largest difference", float(np.abs(got - ref).max()))
        return
    for kind, ascii_, comp in (("ascii", True, False), ("binary", False, False), ("compressed", False, True)):
        path = os.path.join(OUT, f"open3d_{kind}.pcd")
        assert o3d.io.write_point_cloud(path, pcd, write_ascii=ascii_, compressed=comp)
        back = o3d.io.read_point_cloud(path)
        assert len(back.points) == 500
    np.save(os.path.join(OUT, "open3d_pcd_reference.npy"), ref)
    print("written", OUT)


if __name__ == "__main__":
    main()
