"""Writes tests/data/reference/geom/corner_normals_<mesh>.csv: libigl's per-corner normals
(`igl.per_corner_normals(V, F, degrees)`) at the crease angles 20° (its default) and 60°, on
every STEP-th corner (corner 3f + k is corner k of face f), for
crates/egregium-geom/tests/it/corner_normals.rs.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_corner_normals_reference.py MESH [STEP]

MESH is a triangle mesh of tests/data loaded with the peers' convention
(../shared/peers/peerlib.py: vertices in file order).
"""
import sys

import numpy as np

from libigl_reference import igl, load, output, versions

mesh = sys.argv[1]
V, F = load(mesh)
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, 3 * len(F) // 600)
cn = {deg: igl.per_corner_normals(V, F, float(deg)) for deg in (20, 60)}
stem = mesh.rsplit(".", 1)[0]
out = output(f"corner_normals_{stem}.csv")
rows = range(0, 3 * len(F), step)
with open(out, "w") as f:
    f.write("corner,x20,y20,z20,x60,y60,z60\n")
    for c in rows:
        v = [f"{x:.17g}" for deg in (20, 60) for x in cn[deg][c]]
        f.write(f"{c}," + ",".join(v) + "\n")
n_sharp = int((np.abs(cn[20] - cn[60]).max(axis=1) > 1e-6).sum())
print(f"{out}: {len(rows)} corners of {3 * len(F)} ({n_sharp} differ between 20 and 60 degrees), {versions()}")
