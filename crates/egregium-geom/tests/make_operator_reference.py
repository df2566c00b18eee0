"""Writes libigl's operators on the file's vertices, for crates/egregium-geom/tests/it/operators.rs:
the entries (matrix, row, col, libigl, exact) of `-igl.cotmatrix` (our PSD sign),
`igl.massmatrix(VORONOI)` and `igl.massmatrix(FULL)` in the chosen rows. `exact` is the same
entry evaluated in 60-digit decimal arithmetic from the float coordinates (cot = u·v/|u×v|,
areas from the cross product, Meyer et al.'s mixed Voronoi split): on needle triangles
libigl's length-based formulas lose up to ~1e-10 of an entry, and the test then checks
ours against `exact`.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_operator_reference.py MESH [STEP]
    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_operator_reference.py --full PATH OUT.csv [STEP]

The first form reads tests/data/MESH and writes tests/data/reference/geom/operators_<mesh>.csv
with every STEP-th row plus every row of a vertex that is not vertex-manifold or touches an
edge of more than two faces, and their neighbours' (the rows where splitting would differ);
and operators_<mesh>_eigs.csv: the 10 + (number of components) smallest eigenvalues of
L φ = λ M φ with those L and M (VORONOI), by scipy's eigsh(sigma=-1e-8).
The second writes every (or every STEP-th) row of any mesh file (the shared meshes, for a run by hand:
EGREGIUM_OPERATOR_REFERENCE=DIR). Loading: the peers' convention (../shared/peers/peerlib.py).
"""
import os
import sys

from decimal import Decimal, getcontext

import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph  # noqa: F401
import scipy.sparse.linalg as sla

from libigl_reference import igl, load, output, versions

getcontext().prec = 60

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "..", "shared", "peers"))
import peerlib  # noqa: E402


def special_rows(V, F):
    """Vertices that are not vertex-manifold or touch a non-manifold edge, and their neighbours."""
    bad = set(np.nonzero(~igl.is_vertex_manifold(F))[0].tolist())
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(edges, axis=0, return_counts=True)
    for a, b in uniq[count > 2]:
        bad.update((int(a), int(b)))
    referenced = np.zeros(len(V), bool)
    referenced[F.ravel()] = True
    bad = {v for v in bad if referenced[v]}
    ring = set(bad)
    for f in F:
        if bad.intersection(f.tolist()):
            ring.update(f.tolist())
    return ring


class Exact:
    """Entries of the three matrices in 60-digit arithmetic, per face, cached."""

    def __init__(self, V, F):
        self.V, self.F = V, F
        self.faces_of = [[] for _ in range(len(V))]
        for f, t in enumerate(F):
            for v in t:
                self.faces_of[v].append(f)
        self.cache = {}

    def face(self, f):
        """(cot at each corner, area, mixed Voronoi area of each corner) of face f."""
        if f not in self.cache:
            p = [[Decimal(float(x)) for x in self.V[v]] for v in self.F[f]]
            cots, cross_len = [], None
            for k in range(3):
                o, a, b = p[k], p[(k + 1) % 3], p[(k + 2) % 3]
                u = [a[i] - o[i] for i in range(3)]
                w = [b[i] - o[i] for i in range(3)]
                c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]
                cross_len = sum(x * x for x in c).sqrt()
                cots.append(sum(u[i] * w[i] for i in range(3)) / cross_len if cross_len else None)
            area = cross_len / 2
            if area == 0:
                mixed = [area / 3] * 3
            elif any(c < 0 for c in cots):
                mixed = [area / 2 if c < 0 else area / 4 for c in cots]
            else:
                sq = [sum((p[(k + 1) % 3][i] - p[(k + 2) % 3][i]) ** 2 for i in range(3)) for k in range(3)]
                # corner k: (|k,k+1|² cot(k+2) + |k,k+2|² cot(k+1)) / 8
                mixed = [(sq[(k + 2) % 3] * cots[(k + 2) % 3] + sq[(k + 1) % 3] * cots[(k + 1) % 3]) / 8
                         for k in range(3)]
            self.cache[f] = (cots, area, mixed)
        return self.cache[f]

    def entry(self, name, r, c):
        """The exact entry, or None where a face at it has no cotangent (zero area)."""
        total = Decimal(0)
        for f in self.faces_of[r]:
            t = list(self.F[f])
            cots, area, mixed = self.face(f)
            if name == "Mv":
                if r == c:
                    total += mixed[t.index(r)]
            elif name == "Mf":
                if r == c:
                    total += area / 6
                elif c in t:
                    total += area / 12
            else:  # L = -cotmatrix: -½ Σ cot opposite the edge, the diagonal minus their sum
                k = t.index(r)
                for m in (1, 2):
                    w = t[(k + m) % 3]
                    if r != c and w != c:
                        continue
                    opp = cots[(k + 3 - m) % 3]
                    if opp is None:
                        return None
                    total += (opp / 2) if r == c else -(opp / 2)
        return total


def write(path, V, F, rows):
    exact = Exact(V, F)
    mats = {
        "L": (-igl.cotmatrix(V, F)).tocsr(),
        "Mv": igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI).tocsr(),
        "Mf": igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_FULL).tocsr(),
    }
    n = 0
    with open(path, "w") as f:
        f.write("matrix,row,col,libigl,exact\n")
        for name, M in mats.items():
            M.sum_duplicates()
            M.sort_indices()
            for r in rows:
                if r >= M.shape[0]:
                    continue  # libigl's matrices end at the last referenced vertex
                for k in range(M.indptr[r], M.indptr[r + 1]):
                    e = exact.entry(name, r, int(M.indices[k]))
                    e = "nan" if e is None else f"{float(e):.17g}"
                    f.write(f"{name},{r},{M.indices[k]},{M.data[k]:.17g},{e}\n")
                    n += 1
    print(f"{path}: {n} entries in {len(rows)} of {len(V)} rows, {versions()}")


if sys.argv[1] == "--full":
    V, F, _ = peerlib.load_mesh(sys.argv[2])
    step = int(sys.argv[4]) if len(sys.argv) > 4 else 1
    write(sys.argv[3], V, F, range(0, len(V), step))
else:
    mesh = sys.argv[1]
    V, F = load(mesh)
    step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, len(V) // 100)
    rows = set(range(0, len(V), step)) | special_rows(V, F)
    # And the rows where libigl's cotangents lose more than 1e-13 of the largest entry
    # (needle triangles), so the exact comparison is exercised.
    L = (-igl.cotmatrix(V, F)).tocsr()
    scale = abs(L.data).max()
    exact = Exact(V, F)
    for r in range(len(V)):
        for k in range(L.indptr[r], L.indptr[r + 1]):
            e = exact.entry("L", r, int(L.indices[k]))
            if e is not None and abs(float(e) - L.data[k]) > 1e-13 * scale:
                rows.add(r)
                break
    rows = sorted(rows)
    stem = mesh.rsplit('.', 1)[0]
    write(output(f"operators_{stem}.csv"), V, F, rows)
    used = np.unique(F)  # the eigenproblem of the referenced vertices (others have no row)
    L = (-igl.cotmatrix(V, F)).tocsc()[used][:, used]
    M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI).tocsc()[used][:, used]
    n_comp = sp.csgraph.connected_components(abs(L) + M, directed=False)[0]
    k = min(10 + n_comp, len(used) - 1)
    w = np.sort(sla.eigsh(L, k=k, M=M, sigma=-1e-8, which="LM")[0])
    with open(output(f"operators_{stem}_eigs.csv"), "w") as f:
        f.write("eigenvalue\n")
        for x in w:
            f.write(f"{x:.17g}\n")
    print(f"operators_{stem}_eigs.csv: {k} eigenvalues ({n_comp} components)")
