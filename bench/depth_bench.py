#!/usr/bin/env python3
"""egregium's depth maps against Open3D in one process, interleaved (issue 17):

- back-projection of a 640 × 480 16-bit PNG (the depth of the Stanford bunny made by
  egregium) with `egregium.depth_to_points` against Open3D's
  `PointCloud.create_from_depth_image` (reading the file included in both);
- the depth map of the bunny (640 × 480) with `egregium.depth_from_mesh` against Open3D's
  `RaycastingScene.cast_rays` (Embree, all the threads it takes; set OMP/TBB as you wish)
  with the rays made by `create_rays_pinhole`, and the largest depth difference (Open3D's
  rays pass through u + 0.5: compared with the principal point shifted by half a pixel).

    pip install --no-deps --target /tmp/egregium-bench egregium-*.whl
    PYTHONPATH=/tmp/egregium-bench ~/.cache/peers-venv/bin/python bench/depth_bench.py \\
        ../shared/meshes/bunny_ascii.ply [--rounds 7]
"""

import argparse
import os
import statistics
import tempfile
import time

import numpy as np
import open3d as o3d

import egregium

W, H = 640, 480
CAM = (525.0, 525.0, 319.5, 239.5)


def median_time(f, rounds):
    ts = []
    for _ in range(rounds):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return statistics.median(ts), min(ts)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--rounds", type=int, default=7)
    a = ap.parse_args()
    mesh = egregium.read(a.mesh)
    v = mesh.vertices
    c = (v.min(0) + v.max(0)) / 2
    size = np.linalg.norm(v.max(0) - v.min(0))
    pose = np.eye(4)
    pose[1, 1] = pose[2, 2] = -1  # look along −z of the mesh, y up
    pose[:3, 3] = -pose[:3, :3] @ c + [0, 0, 1.2 * size]
    tmp = tempfile.mkdtemp()
    png = os.path.join(tmp, "depth.png")
    scale = 65535 / (2.0 * size)
    depth = egregium.depth_from_mesh(mesh, CAM, (W, H), pose=pose)
    egregium.write_depth(png, depth, scale=scale)
    intr = o3d.camera.PinholeCameraIntrinsic(W, H, *CAM)

    def ours_bp():
        return egregium.depth_to_points(png, CAM, scale=scale)["points"]

    def o3d_bp():
        img = o3d.io.read_image(png)
        return o3d.geometry.PointCloud.create_from_depth_image(img, intr, depth_scale=scale, depth_trunc=1e9)

    p_ours, p_o3d = ours_bp(), np.asarray(o3d_bp().points)
    assert p_ours.shape == p_o3d.shape
    bp_diff = float(np.abs(p_ours - p_o3d).max())

    tmesh = o3d.t.geometry.TriangleMesh.from_legacy(
        o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(v.copy()), o3d.utility.Vector3iVector(mesh.faces.astype(np.int32)))
    )
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(tmesh)
    extr = o3d.core.Tensor(pose)
    k = o3d.core.Tensor(intr.intrinsic_matrix)

    def o3d_depth():
        rays = scene.create_rays_pinhole(k, extr, W, H)
        t = scene.cast_rays(rays)["t_hit"].numpy()
        # t along the unnormalised pixel ray whose camera-z component is 1: t is z
        return np.where(np.isfinite(t), t, 0.0)

    def ours_depth():
        return egregium.depth_from_mesh(mesh, CAM, (W, H), pose=pose)

    # create_rays_pinhole casts pixel u through u + 0.5 (pixel corners at integers), while
    # egregium and create_from_depth_image put the centre at integer u: compare the same
    # rays by shifting the principal point half a pixel
    shifted = (CAM[0], CAM[1], CAM[2] - 0.5, CAM[3] - 0.5)
    d_ours = egregium.depth_from_mesh(mesh, shifted, (W, H), pose=pose)
    d_o3d = o3d_depth()
    both = (d_ours > 0) & (d_o3d > 0)
    depth_diff = float(np.abs(d_ours[both] - d_o3d[both]).max())
    only = int(((d_ours > 0) != (d_o3d > 0)).sum())
    results = {}
    for name, ours, peer in [("back-projection", ours_bp, o3d_bp), ("depth of mesh", ours_depth, o3d_depth)]:
        m_ours, m_peer = [], []
        for _ in range(a.rounds):
            m_ours.append(median_time(ours, 1)[0])
            m_peer.append(median_time(peer, 1)[0])
        results[name] = (statistics.median(m_ours), statistics.median(m_peer))
    print(f"mesh {a.mesh}: {mesh.n_faces} faces, {int((d_ours > 0).sum())} pixels with depth, load {os.getloadavg()[0]:.2f}")
    print(f"back-projection: largest difference to Open3D {bp_diff:.2e}")
    print(f"depth of mesh: largest difference to Open3D's raycast {depth_diff:.2e}, pixels hit by one only: {only}")
    for name, (o, p) in results.items():
        print(f"{name}: egregium {o * 1e3:.2f} ms, Open3D {p * 1e3:.2f} ms, ratio {p / o:.2f}")


if __name__ == "__main__":
    main()
