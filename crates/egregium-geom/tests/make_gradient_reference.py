"""Writes tests/data/reference/geom/gradient_<mesh>.csv: libigl's per-face gradient
(`igl.grad(V, F) @ u`) of the test field u = sin(3x/d) + (y/d)^2 (z/d) (d the bounding
box diagonal, so the field is scale-free), on every STEP-th face, for
crates/egregium-geom/tests/it/gradient.rs.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_gradient_reference.py MESH [STEP]

MESH is a file of tests/data loaded with the peers' convention (../shared/peers/peerlib.py:
vertices in file order, polygons fan-triangulated), so face f is the f-th fan triangle.
"""
import sys

from libigl_reference import igl, load, output, test_field, versions

mesh = sys.argv[1]
V, F = load(mesh)
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, len(F) // 500)
u = test_field(V)
G = igl.grad(V, F)
g = (G @ u).reshape(3, len(F)).T
stem = mesh.rsplit(".", 1)[0]
out = output(f"gradient_{stem}.csv")
with open(out, "w") as f:
    f.write("face,gx,gy,gz\n")
    for r in range(0, len(F), step):
        f.write(f"{r},{g[r, 0]:.17g},{g[r, 1]:.17g},{g[r, 2]:.17g}\n")
print(f"{out}: {len(range(0, len(F), step))} faces of {len(F)}, {versions()}")
