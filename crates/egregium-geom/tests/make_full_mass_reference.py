"""Writes tests/data/reference/geom/full_mass_<mesh>.csv: the entries (row, col, value) of
libigl's full finite-element mass matrix (`igl.massmatrix(V, F, MASSMATRIX_TYPE_FULL)`) in
every STEP-th row, for crates/egregium-geom/tests/it/identities.rs; and
full_mass_eigs_<mesh>.csv: the 10 smallest eigenvalues of L φ = λ M φ with libigl's
cotangent L (negated: PSD) and that M, by scipy's `eigsh(sigma=-1e-8)`, for
crates/egregium-geom/tests/it/spectral.rs.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_full_mass_reference.py MESH [STEP]

MESH is a triangle mesh of tests/data loaded with the peers' convention
(../shared/peers/peerlib.py: vertices in file order).
"""
import sys

import numpy as np
import scipy.sparse.linalg as sla

from libigl_reference import igl, load, output, versions

mesh = sys.argv[1]
V, F = load(mesh)
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, len(V) // 150)
M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_FULL).tocsr()
stem = mesh.rsplit(".", 1)[0]
out = output(f"full_mass_{stem}.csv")
n = 0
with open(out, "w") as f:
    f.write("row,col,value\n")
    for r in range(0, len(V), step):
        for k in range(M.indptr[r], M.indptr[r + 1]):
            f.write(f"{r},{M.indices[k]},{M.data[k]:.17g}\n")
            n += 1
print(f"{out}: {n} entries of rows 0, {step}, ... of {len(V)}, {versions()}")

L = -igl.cotmatrix(V, F)
w = np.sort(sla.eigsh(L.tocsc(), k=10, M=M.tocsc(), sigma=-1e-8, which="LM")[0])
eigs = output(f"full_mass_eigs_{stem}.csv")
with open(eigs, "w") as f:
    f.write("eigenvalue\n")
    for x in w:
        f.write(f"{x:.17g}\n")
print(f"{eigs}: {len(w)} eigenvalues, {versions()}")
