"""Same surface as skimage: the vertices of `egregium implicit tests/data/implicit/torus.json
--bounds=-1.5,-1.5,-1.5,1.5,1.5,1.5 --resolution 64 -o /tmp/t64.obj` against skimage's
marching_cubes on the same grid (nearest-vertex distance both ways, in cells)."""
import sys

import numpy as np

from skimage.measure import marching_cubes
from scipy.spatial import cKDTree
n = 64
s = np.linspace(-1.5, 1.5, n)
z, y, x = np.meshgrid(s, s, s, indexing="ij")
xy = x*x + y*y; q = xy + z*z + 1 - 0.16; vol = q*q - 4*xy
v, f, _, _ = marching_cubes(vol, level=0.0)
sk = v[:, ::-1] * (3.0/(n-1)) - 1.5
ours = np.array([[float(t) for t in l.split()[1:4]] for l in open("/tmp/t64.obj") if l.startswith("v ")])
d1, _ = cKDTree(sk).query(ours); d2, _ = cKDTree(ours).query(sk)
h = 3.0/(n-1)
print(len(ours), len(sk), "max vertex distance / h:", max(d1.max(), d2.max())/h)
