"""robust-laplacian's mesh_laplacian and scipy's eigsh (k=10, sigma=-1e-8) on one mesh,
median of RUNS (default 3), single thread, for BENCHMARKS.md:
OMP_NUM_THREADS=1 ~/.cache/peers-venv/bin/python crates/egregium-geom/benches/time_spectral_peers.py MESH [RUNS]
"""
import json
import os
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "../../../../shared/peers"))
import peerlib  # noqa: E402
import robust_laplacian  # noqa: E402

path = sys.argv[1]
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
V, F, _ = peerlib.load_mesh(path)
used = np.unique(F)
remap = -np.ones(len(V), dtype=np.int64)
remap[used] = np.arange(len(used))
V, F = V[used], remap[F]
tl, ts = [], []
for _ in range(runs):
    t0 = time.perf_counter()
    L, M = robust_laplacian.mesh_laplacian(V, F)
    tl.append(time.perf_counter() - t0)
    t1 = time.perf_counter()
    vals = sla.eigsh(sp.csc_matrix(L), k=10, M=sp.csc_matrix(M), sigma=-1e-8, which="LM",
                     return_eigenvectors=True)[0]
    ts.append(time.perf_counter() - t1)
print(json.dumps({"mesh": path, "runs": runs, "robust_laplacian_s": float(np.median(tl)),
                  "eigsh_k10_s": float(np.median(ts)), "eigenvalues": sorted(map(float, vals))}))
