"""skimage.measure.marching_cubes on the grids of crates/egregium-implicit/benches/marching_cubes.rs.

The quartic torus (|p|^2 + R^2 - r^2)^2 - 4 R^2 (x^2 + y^2), R = 1, r = 0.4, sampled on n^3
points over [-1.5, 1.5]^3 (the same values as egregium's Grid::sample); the grid is
precomputed, only marching_cubes(vol, level=0) is timed (best and median of 10 runs), and the
vertex/face counts printed beside egregium's for the same grid.

Run with the peers venv: ~/.cache/peers-venv/bin/python bench/implicit_peers.py [SIZES...], interleaved
with `cargo bench -p egregium-implicit --bench marching_cubes` (BENCHMARKS.md).
"""
import sys
import time

import numpy as np
from skimage.measure import marching_cubes

R, r = 1.0, 0.4


def grid(n):
    s = np.linspace(-1.5, 1.5, n)
    z, y, x = np.meshgrid(s, s, s, indexing="ij")  # x fastest in memory, like egregium
    xy = x * x + y * y
    q = xy + z * z + R * R - r * r
    return q * q - 4.0 * R * R * xy


SIZES = [int(a) for a in sys.argv[1:]] or [64, 128, 256]

for n in SIZES:
    vol = grid(n)
    times = []
    for _ in range(10):
        t0 = time.perf_counter()
        v, f, _, _ = marching_cubes(vol, level=0.0)
        times.append(time.perf_counter() - t0)
    times.sort()
    print(f"n={n}: skimage marching_cubes best {times[0]*1e3:.1f} ms, median {times[5]*1e3:.1f} ms, "
          f"{len(v)} vertices, {len(f)} faces")
    sys.stdout.flush()
