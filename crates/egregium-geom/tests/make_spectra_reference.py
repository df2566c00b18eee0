"""Reference spectra of robust-laplacian on the meshes the oracle has no values for.

Usage: ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_spectra_reference.py \
           MESH [MESH ...] > tests/data/reference/geom/robust_spectra.json

For each mesh (loaded with ../shared/peers/peerlib.py's convention, unreferenced vertices
dropped as the oracle does): robust_laplacian.mesh_laplacian (mollify_factor 1e-5) and the
10 + (number of components) smallest eigenvalues of L x = lambda M x (scipy eigsh, sigma=-1e-8; dense eigh for tiny
meshes), plus sums of L and M.
"""
import json
import os
import sys

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.csgraph  # noqa: F401
import scipy.sparse.linalg as sla

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "../../../../shared/peers"))
import peerlib  # noqa: E402
import robust_laplacian  # noqa: E402

out = {}
for path in sys.argv[1:]:
    V, F, _ = peerlib.load_mesh(path)
    used = np.unique(F)
    remap = -np.ones(len(V), dtype=np.int64)
    remap[used] = np.arange(len(used))
    Vc, Fc = V[used], remap[F]
    L, M = robust_laplacian.mesh_laplacian(Vc, Fc)
    L, M = sp.csc_matrix(L), sp.csc_matrix(M)
    n = L.shape[0]
    # Ten beyond the zero eigenvalues (one per component), so some are not zero.
    n_comp = sp.csgraph.connected_components(abs(L) + M, directed=False)[0]
    k = min(10 + n_comp, n)
    if n <= 200:
        vals = scipy.linalg.eigh(L.toarray(), M.toarray(), eigvals_only=True)[:k]
    else:
        vals = np.sort(sla.eigsh(L, k=k, M=M, sigma=-1e-8, which="LM", return_eigenvectors=False))
    out[os.path.basename(path)] = {
        "n_vertices": int(len(V)),
        "n_referenced_vertices": int(n),
        "n_components": int(n_comp),
        "robust_laplace_eigenvalues": [float(x) for x in vals],
        "robust_mass_sum": float(M.sum()),
        "robust_laplacian_abs_sum": float(abs(L).sum()),
        "robust_laplacian_trace": float(L.diagonal().sum()),
    }
json.dump(out, sys.stdout, indent=1)
print()
