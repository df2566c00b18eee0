"""signed_distance and winding_number: the CLI's CSV on the same points, libigl's reference
values (tests/data/reference/sdf, written by bench/sdf_peers.py), a unit cube in closed
form, and the errors."""

import csv
import subprocess

import numpy as np
import pytest

import egregium
from conftest import DATA, REFERENCE, cli

SDF = REFERENCE / "sdf"

CUBE_V = np.array(
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]],
    float,
)
CUBE_F = np.array(
    [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [3, 7, 6, 2], [0, 4, 7, 3], [1, 2, 6, 5]]
)


def reference(name):
    with open(SDF / f"{name}.csv") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_a_cube_in_closed_form():
    cube = egregium.Mesh(CUBE_V, CUBE_F)
    q = [[0.5, 0.5, 0.25], [2.0, 0.5, 0.5], [1.5, 1.5, 1.5]]
    for kw in ({}, {"exact": True}, {"sign": "pseudonormal"}, {"beta": 5.0, "threads": 1}):
        r = egregium.signed_distance(cube, q, **kw)
        assert set(r) == {"distance", "winding_number", "closest", "face"}
        assert r["distance"].dtype == np.float64 and r["face"].dtype == np.int64
        assert r["distance"].tolist() == [-0.25, 1.0, np.sqrt(0.75)], kw
        assert r["closest"].tolist() == [[0.5, 0.5, 0.0], [1.0, 0.5, 0.5], [1.0, 1.0, 1.0]]
        assert r["face"][:2].tolist() == [0, 5]  # polygons of the quads, not triangles
        assert abs(r["winding_number"][0] - 1) < 1e-3 and abs(r["winding_number"][1]) < 1e-3
    w = egregium.winding_number((CUBE_V, CUBE_F), q, exact=True)
    assert abs(w[0] - 1) < 1e-14 and abs(w[1]) < 1e-14


@pytest.mark.parametrize("name", ["fertility", "suzanne"])
def test_against_libigl(name):
    path = DATA / ("fertility.off" if name == "fertility" else f"{name}.obj")
    mesh = egregium.read(path)
    ref = reference(name)
    q = np.column_stack([ref["x"], ref["y"], ref["z"]])
    r = egregium.signed_distance(mesh, q)
    v = mesh.vertices[np.unique(mesh.triangles)]
    diag = np.linalg.norm(v.max(0) - v.min(0))
    # the tolerances: libigl's distance magnitudes to 1e-9 of the diagonal, the
    # exact winding number to 1e-9, the fast one no worse than libigl's own (at beta 2),
    # to 1e-3 at beta 3
    assert np.abs(np.abs(r["distance"]) - ref["distance"]).max() < 1e-9 * diag
    closest = np.column_stack([ref["closest_x"], ref["closest_y"], ref["closest_z"]])
    assert np.abs(r["closest"] - closest).max() < 1e-9 * diag
    exact = egregium.winding_number(mesh, q, exact=True)
    assert np.abs(exact - ref["winding_exact"]).max() < 1e-9
    igl_err = np.abs(ref["winding_fast"] - ref["winding_exact"]).max()
    assert np.abs(r["winding_number"] - ref["winding_exact"]).max() <= igl_err
    w3 = egregium.winding_number(mesh, q, beta=3.0)
    assert np.abs(w3 - ref["winding_exact"]).max() < 1e-3
    # the sign follows the exact winding number away from |w| = 1/2
    clear = np.abs(np.abs(ref["winding_exact"]) - 0.5) > 0.01
    assert ((r["distance"] < 0) == (np.abs(ref["winding_exact"]) > 0.5))[clear].all()
    if name == "fertility":  # closed: the pseudonormal sign is libigl's
        p = egregium.signed_distance(mesh, q, sign="pseudonormal")
        on = np.abs(p["distance"]) < 1e-12
        assert (np.sign(p["distance"])[~on] == ref["pseudonormal_sign"][~on]).all()


def test_the_cli_writes_the_same_values(tmp_path):
    exe = cli()
    if exe is None:
        pytest.skip("no egregium binary (cargo build --release -p egregium-cli, or $EGREGIUM)")
    ref = reference("suzanne")
    q = np.column_stack([ref["x"], ref["y"], ref["z"]])[:200]
    pts = tmp_path / "q.csv"
    pts.write_text("x,y,z\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in q.tolist()))
    out = tmp_path / "o.csv"
    subprocess.run(
        [exe, "sdf", DATA / "suzanne.obj", "--query", pts, "-o", out],
        check=True,
        capture_output=True,
    )
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == [
        "x", "y", "z", "distance", "winding_number", "closest_x", "closest_y", "closest_z",
        "face",
    ]
    r = egregium.signed_distance(egregium.read(DATA / "suzanne.obj"), q)
    assert [float(x["distance"]) for x in rows] == r["distance"].tolist()
    assert [float(x["winding_number"]) for x in rows] == r["winding_number"].tolist()
    assert [int(x["face"]) for x in rows] == r["face"].tolist()


def test_bad_input_is_an_input_error():
    cube = (CUBE_V, CUBE_F)
    with pytest.raises(egregium.InputError, match=r"shape \(n, 3\)"):
        egregium.signed_distance(cube, [[0.0, 1.0]])
    with pytest.raises(egregium.InputError, match="point 1: coordinate NaN is not finite"):
        egregium.signed_distance(cube, [[0, 0, 0], [0, np.nan, 0]])
    with pytest.raises(egregium.InputError, match="beta"):
        egregium.winding_number(cube, [[0, 0, 0]], beta=0.5)
    with pytest.raises(egregium.InputError, match="sign"):
        egregium.signed_distance(cube, [[0, 0, 0]], sign="parity")
    with pytest.raises(egregium.InputError, match="triangle"):
        egregium.signed_distance((CUBE_V, np.zeros((0, 3), int)), [[0, 0, 0]])
    assert egregium.signed_distance(cube, np.zeros((0, 3)))["distance"].shape == (0,)
