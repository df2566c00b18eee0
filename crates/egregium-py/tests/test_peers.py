"""Live comparisons with libigl and potpourri3d from the peers venv
(``~/.cache/peers-venv``, or ``$PEERS_VENV``; see ../shared/peers/README.md). They run the
peers in that venv's Python (a subprocess: its packages are not ours to import) and skip
cleanly when it is absent; the stored references of test_values.py always run."""

import subprocess

import numpy as np
import pytest

import egregium
from conftest import DATA, SPOT, peers_python

PEERS = peers_python()
pytestmark = pytest.mark.skipif(PEERS is None, reason="no peers venv (bash ../shared/peers/setup.sh)")

SCRIPT = r"""
import sys, numpy as np, igl, potpourri3d as pp3d
mesh, out = sys.argv[1], sys.argv[2]
V, F = igl.read_triangle_mesh(mesh)
L = igl.cotmatrix(V, F).tocsr()
M = igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI)
K = igl.gaussian_curvature(V, F)
N = igl.per_vertex_normals(V, F, igl.PER_VERTEX_NORMALS_WEIGHTING_TYPE_AREA)
D = pp3d.MeshHeatMethodDistanceSolver(V, F).compute_distance(0)
np.savez(out, V=V, F=F, L_data=L.data, L_indices=L.indices, L_indptr=L.indptr,
         M=M.diagonal(), K=K, N=N, D=D)
"""


@pytest.fixture(scope="module", params=[SPOT, DATA / "fertility.off"], ids=lambda p: p.name)
def peer(request, tmp_path_factory):
    out = tmp_path_factory.mktemp("peers") / "peer.npz"
    subprocess.run([PEERS, "-c", SCRIPT, str(request.param), str(out)], check=True, timeout=300)
    return request.param, np.load(out)


def test_same_vertices_and_faces_as_libigl(peer):
    path, p = peer
    m = egregium.read(path)
    assert np.array_equal(m.vertices, p["V"])
    assert np.array_equal(m.faces, p["F"])


def test_cotan_laplacian_is_minus_cotmatrix(peer):
    sp = pytest.importorskip("scipy.sparse")
    path, p = peer
    m = egregium.read(path)
    L = egregium.cotan_laplacian(m)
    Li = sp.csr_matrix((p["L_data"], p["L_indices"], p["L_indptr"]), shape=L.shape)
    assert abs(L + Li).max() <= 1e-12 * abs(Li).max()
    M = egregium.mass_matrix(m)
    assert np.allclose(M.diagonal(), p["M"], rtol=1e-12, atol=0)


def test_normals_and_gaussian_match_libigl(peer):
    path, p = peer
    m = egregium.read(path)
    assert np.abs(egregium.vertex_normals(m) - p["N"]).max() < 1e-12
    # libigl's angle defect is 2π − Σθ everywhere, ours π − Σθ on the boundary: compare
    # the angle defects: equal on interior vertices
    c = egregium.curvature(m)
    # elsewhere; on boundary vertices the two differ by exactly π
    interior = np.abs(c["angle_defect"] - p["K"]) < 1.0
    assert interior.mean() > 0.9
    assert np.allclose(c["angle_defect"][interior], p["K"][interior], atol=1e-12)
    assert np.allclose(p["K"][~interior] - c["angle_defect"][~interior], np.pi, atol=1e-12)
    n_boundary_loops = egregium.info(m)["n_boundary_loops"]
    assert (n_boundary_loops == 0) == interior.all()


def test_heat_distance_matches_potpourri3d(peer):
    path, p = peer
    d = egregium.HeatGeodesics(egregium.read(path), boundary="neumann", poisson_shift=1e-6).distance(0)
    assert np.abs(d - p["D"]).max() <= 1e-7 * p["D"].max()
