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
import os
import sys
from importlib.metadata import version

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(os.path.dirname(root), "shared", "peers"))
import igl  # noqa: E402
import numpy as np  # noqa: E402
import peerlib  # noqa: E402
import scipy.sparse.linalg as sla  # noqa: E402

mesh = sys.argv[1]
V, F, _ = peerlib.load_mesh(os.path.join(root, "tests", "data", mesh))
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, len(V) // 150)
M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_FULL).tocsr()
stem = mesh.rsplit(".", 1)[0]
out = os.path.join(root, "tests", "data", "reference", "geom", f"full_mass_{stem}.csv")
n = 0
with open(out, "w") as f:
    f.write("row,col,value\n")
    for r in range(0, len(V), step):
        for k in range(M.indptr[r], M.indptr[r + 1]):
            f.write(f"{r},{M.indices[k]},{M.data[k]:.17g}\n")
            n += 1
print(f"{out}: {n} entries of rows 0, {step}, ... of {len(V)}, libigl {version('libigl')}")

L = -igl.cotmatrix(V, F)
w = np.sort(sla.eigsh(L.tocsc(), k=10, M=M.tocsc(), sigma=-1e-8, which="LM")[0])
eigs = os.path.join(root, "tests", "data", "reference", "geom", f"full_mass_eigs_{stem}.csv")
with open(eigs, "w") as f:
    f.write("eigenvalue\n")
    for x in w:
        f.write(f"{x:.17g}\n")
print(f"{eigs}: {len(w)} eigenvalues, scipy {version('scipy')}")
