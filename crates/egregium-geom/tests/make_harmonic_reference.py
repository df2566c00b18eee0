"""Writes tests/data/reference/geom/harmonic_<mesh>.csv: libigl's k-harmonic interpolation
(`igl.harmonic(V, F, b, bc, k)`, k = 1, 2, 3) of u = sin(3x/d) + (y/d)^2 (z/d) (d the
bounding-box diagonal) fixed at the vertices b, with u itself, on every vertex (above 1000 vertices: the
fixed ones and every 5th), for crates/egregium-geom/tests/it/harmonic.rs. b is every boundary vertex when
the mesh has a boundary, else every 97th vertex. libigl fails on unreferenced vertices
("Failed to compute harmonic map"), so it runs on the referenced ones
(`remove_unreferenced`) and those rows are nan.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_harmonic_reference.py MESH

MESH is a triangle mesh of tests/data loaded with the peers' convention
(../shared/peers/peerlib.py: vertices in file order).
"""
import sys

import numpy as np

from libigl_reference import igl, load, output, test_field, versions

mesh = sys.argv[1]
V0, F0 = load(mesh)
V, F, I, J = igl.remove_unreferenced(V0, F0)
J = np.asarray(J).ravel()  # new vertex -> old vertex
u = test_field(V)
E = igl.boundary_facets(F)
E = E[0] if isinstance(E, tuple) else E
b = np.unique(np.asarray(E).ravel()) if len(E) else np.arange(0, len(V), 97)
b = b.astype(np.int64)
cols = []
for k in (1, 2, 3):
    c = np.full(len(V0), np.nan)
    c[J] = np.asarray(igl.harmonic(V, F, b, u[b][:, None], k)).ravel()
    cols.append(c)
fixed = np.zeros(len(V0), dtype=bool)
fixed[J[b]] = True
u0 = np.full(len(V0), np.nan)
u0[J] = u
stem = mesh.rsplit(".", 1)[0]
out = output(f"harmonic_{stem}.csv")
step = 5 if len(V0) > 1000 else 1
with open(out, "w") as f:
    f.write("vertex,fixed,u,k1,k2,k3\n")
    for v in range(len(V0)):
        if fixed[v] or v % step == 0:
            f.write(f"{v},{int(fixed[v])},{u0[v]:.17g}," + ",".join(f"{c[v]:.17g}" for c in cols) + "\n")
print(f"{out}: {len(V0)} vertices ({len(V)} referenced), {len(b)} fixed, {versions()}")
