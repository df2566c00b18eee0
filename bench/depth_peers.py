#!/usr/bin/env python3
"""Reference values for egregium's depth maps from Open3D (issue 17).

Writes into crates/egregium-points/tests/data/:
- depth_64x48.png: a 16-bit depth image (a tilted plane with a bump and a step, holes of
  zero depth), made here from a formula;
- depth_64x48_open3d_points.npy: Open3D's `PointCloud.create_from_depth_image` of it
  (intrinsics 60, 55, 31.5, 23.5; depth_scale 1000; depth_trunc 1e9), float64 (n, 3), in
  Open3D's order (row by row, pixels without depth left out).

The Rust test `it/depth.rs` checks egregium's back-projection against these to 1e-6.
Run with the peers venv: ~/.cache/peers-venv/bin/python bench/depth_peers.py
"""

import os

import numpy as np
import open3d as o3d

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "egregium-points", "tests", "data")
W, H = 64, 48
FX, FY, CX, CY = 60.0, 55.0, 31.5, 23.5


def depth_image():
    u, v = np.meshgrid(np.arange(W), np.arange(H))
    z = 1.2 + 0.004 * u + 0.006 * v + 0.15 * np.exp(-((u - 20) ** 2 + (v - 30) ** 2) / 40.0)
    z[:, 45:] += 0.6  # a step
    z[10:14, 5:9] = 0.0  # a hole
    return np.round(z * 1000.0).astype(np.uint16)


def main():
    z = depth_image()
    png = os.path.join(OUT, "depth_64x48.png")
    o3d.io.write_image(png, o3d.geometry.Image(z))
    back = np.asarray(o3d.io.read_image(png))
    assert back.dtype == np.uint16 and np.array_equal(back, z)
    intr = o3d.camera.PinholeCameraIntrinsic(W, H, FX, FY, CX, CY)
    pcd = o3d.geometry.PointCloud.create_from_depth_image(
        o3d.io.read_image(png), intr, depth_scale=1000.0, depth_trunc=1e9
    )
    pts = np.asarray(pcd.points, dtype=np.float64)
    np.save(os.path.join(OUT, "depth_64x48_open3d_points.npy"), pts)
    print(f"{png}: {int((z > 0).sum())} pixels with depth, Open3D {len(pts)} points")


if __name__ == "__main__":
    main()
