"""Makes the Open3D reference normals of tests/data (run from the repository root):

    OMP_NUM_THREADS=1 ~/.cache/peers-venv/bin/python \
        crates/egregium-points/tests/make_open3d_reference.py ../shared/meshes/bunny_ascii.ply

Writes, as little-endian float32 with no header:
- tests/data/bunny_open3d_normals_k30.f32: Open3D's estimate_normals(KNN(30)) on every
  vertex of bunny_ascii.ply, in file order (35 947 × 3 values);
- tests/data/bunny4_points_normals_k30.f32: every 4th vertex of the bunny (x y z, exact in
  float32 since the file declares `float`) followed by Open3D's normals of that smaller
  cloud with KNN(30) (n × 6 values), so that a test can run without ../shared.

Open3D's normals are not oriented (no orientation call): compare up to sign.
"""

import sys
from pathlib import Path

import numpy as np
import open3d as o3d


def ply_vertices(path):
    with open(path, "rb") as f:
        n = None
        while True:
            line = f.readline().decode().strip()
            if line.startswith("element vertex"):
                n = int(line.split()[2])
            if line == "end_header":
                break
        rows = [f.readline().split()[:3] for _ in range(n)]
    return np.array(rows, dtype=np.float32).astype(np.float64)


def normals(points):
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    pc.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(30))
    return np.asarray(pc.normals)


def main():
    out = Path(__file__).parent / "data"
    p = ply_vertices(sys.argv[1])
    normals(p).astype("<f4").tofile(out / "bunny_open3d_normals_k30.f32")
    q = p[::4]
    np.hstack([q, normals(q)]).astype("<f4").tofile(out / "bunny4_points_normals_k30.f32")
    print(len(p), len(q), o3d.__version__)


if __name__ == "__main__":
    main()
