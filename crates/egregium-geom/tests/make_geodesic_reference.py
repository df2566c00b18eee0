"""Writes tests/data/reference/geom/geodesic_<mesh>.csv: exact (MMP) and potpourri3d heat
geodesic distances from several sources.

Usage: PEERS/bin/python make_geodesic_reference.py MESH OUT.csv [SOURCES [ROWS]]
with PEERS the venv of ../shared/peers (libigl, potpourri3d). The mesh is loaded as the
peers load it (../shared/peers/peerlib.py: loading order kept, STL welded exactly); the
solvers run on the referenced vertices.

Sources: SOURCES (default 8) referenced vertices evenly spread over the loading order,
the first one vertex 0 (or the first referenced vertex). Rows: every s-th input vertex,
s = ceil(n / ROWS) (default 2000 rows at most), so that the file stays small; the accuracy
tests compare every solver on exactly these rows. Columns: `vertex`, then for each source
S `exact_S` (libigl.exact_geodesic) and `pp3d_S` (potpourri3d
MeshHeatMethodDistanceSolver, t_coef=1, use_robust=True); 9 significant digits; `nan`
outside the source's component (vertex-connected) and on unreferenced vertices.
"""
import math
import sys

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

sys.path.insert(0, "../shared/peers")
import peerlib  # noqa: E402
import igl  # noqa: E402
import potpourri3d as pp3d  # noqa: E402

path, out = sys.argv[1], sys.argv[2]
n_sources = int(sys.argv[3]) if len(sys.argv) > 3 else 8
max_rows = int(sys.argv[4]) if len(sys.argv) > 4 else 2000

V, F, _ = peerlib.load_mesh(path)
n_all = len(V)
referenced = np.zeros(n_all, bool)
referenced[F.reshape(-1)] = True
kept = np.flatnonzero(referenced)
remap = -np.ones(n_all, np.int64)
remap[kept] = np.arange(len(kept))
Vc, Fc = V[kept], remap[F]
n = len(Vc)
edges = sp.coo_matrix((np.ones(3 * len(Fc)), (Fc.ravel(), Fc[:, [1, 2, 0]].ravel())), shape=(n, n))
_, component = connected_components(edges, directed=False)

sources = [int(kept[round(j * (len(kept) - 1) / n_sources)]) for j in range(n_sources)]
rows = np.arange(0, n_all, math.ceil(n_all / max_rows))
solver = pp3d.MeshHeatMethodDistanceSolver(Vc, Fc, t_coef=1.0, use_robust=True)
columns, names = [rows.astype(float)], ["vertex"]
everyone = np.arange(n, dtype=np.int64)
none = np.array([], dtype=np.int64)
for s in sources:
    c = remap[s]
    exact = igl.exact_geodesic(Vc, Fc, np.array([c], dtype=np.int64), none, everyone, none)
    heat = solver.compute_distance(c)
    same = component == component[c]
    for d in (exact, heat):
        full = np.full(n_all, np.nan)
        full[kept] = np.where(same, d, np.nan)
        columns.append(full[rows])
    names += [f"exact_{s}", f"pp3d_{s}"]
np.savetxt(out, np.column_stack(columns), fmt="%.9g", delimiter=",", header=",".join(names), comments="")
