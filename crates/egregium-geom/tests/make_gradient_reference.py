"""Writes tests/data/reference/geom/gradient_<mesh>.csv: libigl's per-face gradient
(`igl.grad(V, F) @ u`) of the test field u = sin(3x/d) + (y/d)^2 (z/d) (d the bounding
box diagonal, so the field is scale-free), on every STEP-th face, for
crates/egregium-geom/tests/it/gradient.rs.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_gradient_reference.py MESH [STEP]

MESH is a file of tests/data loaded with the peers' convention (../shared/peers/peerlib.py:
vertices in file order, polygons fan-triangulated), so face f is the f-th fan triangle.
"""
import os
import sys

import numpy as np

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(os.path.dirname(root), "shared", "peers"))
import igl  # noqa: E402
import peerlib  # noqa: E402

mesh = sys.argv[1]
V, F, _ = peerlib.load_mesh(os.path.join(root, "tests", "data", mesh))
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, len(F) // 500)
d = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
x, y, z = (V / d).T
u = np.sin(3 * x) + y * y * z
G = igl.grad(V, F)
g = (G @ u).reshape(3, len(F)).T
stem = mesh.rsplit(".", 1)[0]
out = os.path.join(root, "tests", "data", "reference", "geom", f"gradient_{stem}.csv")
with open(out, "w") as f:
    f.write("face,gx,gy,gz\n")
    for r in range(0, len(F), step):
        f.write(f"{r},{g[r, 0]:.17g},{g[r, 1]:.17g},{g[r, 2]:.17g}\n")
from importlib.metadata import version  # noqa: E402

print(f"{out}: {len(range(0, len(F), step))} faces of {len(F)}, libigl {version('libigl')}")
