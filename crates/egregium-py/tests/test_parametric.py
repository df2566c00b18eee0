"""Parametric curves, surfaces and patch networks: the CLI's JSON and CSV bit for bit, the
analytic helix, and the CLI's errors."""

import csv
import json
import math

import numpy as np
import pytest

import egregium
from conftest import REPO, run_cli

TEAPOT = REPO / "crates" / "egregium-parametric" / "tests" / "data" / "teapot.bpt"


def plain(d):
    """The dict with arrays as nested lists (as the JSON holds them)."""
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in d.items()}


def cli_params(params):
    return ",".join(f"{k}={v!r}" for k, v in params.items())


@pytest.mark.parametrize("t", [0.0, 0.7, 1.3, 5.9])
def test_curve_is_the_cli_json(t):
    want = json.loads(run_cli("curve", "helix", "--param", "a=1,b=0.5", "--t", repr(t), "--json"))
    got = egregium.curve("helix", t, a=1, b=0.5)
    assert list(got) == list(want)  # the same keys, in the same order
    assert plain(got) == want  # bit for bit
    for k in ("point", "tangent", "normal", "binormal"):
        assert isinstance(got[k], np.ndarray) and got[k].dtype == np.float64 and got[k].shape == (3,)


def test_curve_nulls_as_none():
    want = json.loads(run_cli("curve", "line", "--t", "0.5", "--json"))
    got = egregium.curve("line", 0.5)
    assert want["normal"] is None and got["normal"] is None
    assert got["binormal"] is None and got["torsion"] is None
    assert plain(got) == want


def test_helix_analytic():
    a, b = 1.0, 0.5
    for t in (0.1, 1.0, 2.5, 6.0):
        got = egregium.curve("helix", t, a=a, b=b)
        assert got["curvature"] == pytest.approx(a / (a * a + b * b), rel=1e-12)
        assert got["torsion"] == pytest.approx(b / (a * a + b * b), rel=1e-12)
        assert got["arc_length"] == pytest.approx(t * math.sqrt(a * a + b * b), rel=1e-12)
    s = egregium.curve_samples("helix", 50, a=a, b=b)
    assert np.allclose(s["curvature"], a / (a * a + b * b), rtol=1e-12, atol=0)


def test_curve_samples_are_the_cli_csv():
    text = run_cli("curve", "helix", "--param", "a=1,b=0.5", "--samples", 37)
    rows = list(csv.DictReader(text.splitlines()))
    got = egregium.curve_samples("helix", 37, a=1, b=0.5)
    assert list(got) == ["t", "s", "x", "y", "z", "curvature", "torsion"]
    assert list(got) == list(rows[0])
    for k in got:
        want = np.array([float(r[k]) for r in rows])
        assert got[k].shape == (37,)
        assert np.array_equal(got[k], want), k


@pytest.mark.parametrize("uv", [(0.3, 1.1), (0.0, 0.0), (4.0, 3.1)])
def test_surface_is_the_cli_json(uv):
    u, v = uv
    want = json.loads(
        run_cli("surface", "torus", "--param", "R=2,r=0.5", "--uv", f"{u!r},{v!r}", "--json")
    )
    got = egregium.surface("torus", u, v, R=2, r=0.5)
    assert list(got) == list(want)
    assert plain(got) == want
    assert got["first_fundamental_form"].shape == (2, 2)
    # K = cos v / (r (R + r cos v))
    assert got["gaussian"] == pytest.approx(math.cos(v) / (0.5 * (2 + 0.5 * math.cos(v))), rel=1e-12)


def test_surface_singular_point_as_the_cli():
    want = json.loads(run_cli("surface", "sphere", "--uv", "0,0", "--json"))
    got = egregium.surface("sphere", 0, 0)
    assert plain(got) == want
    assert got["shape_operator"] is None


def test_surface_mesh_is_the_cli_grid(tmp_path):
    out = tmp_path / "torus.ply"
    run_cli("surface", "torus", "--param", "R=2,r=0.5", "--grid", "24,12", "-o", out)
    want = egregium.read(out)
    got = egregium.surface_mesh("torus", 24, 12, R=2, r=0.5)
    assert np.array_equal(got.vertices, want.vertices)
    assert np.array_equal(got.faces, want.faces)
    ga, wa = got.attributes, want.attributes
    for k in ("vertex.k1", "vertex.k2", "vertex.mean", "vertex.gaussian", "vertex_normals"):
        assert np.array_equal(ga[k], wa[k]), k
    d = egregium.info(got)
    assert d["is_watertight"] and d["genus"] == 1


@pytest.mark.parametrize("flip", [False, True])
def test_patches_is_the_cli_json(flip, tmp_path):
    flag = ["--flip"] if flip else []
    want = json.loads(run_cli("patches", TEAPOT, "--steps", 8, "--json", *flag))
    mesh, report = egregium.patches(TEAPOT, steps=8, flip=flip)
    assert list(report) == list(want)
    assert report == want
    assert mesh.n_vertices == report["n_vertices"]
    assert mesh.faces.shape == (report["n_triangles"], 3)
    assert "vertex.mean" in mesh.attributes
    # the mesh is the CLI's tessellation
    out = tmp_path / "teapot.ply"
    run_cli("patches", TEAPOT, "--steps", 8, *flag, "-o", out)
    cli_mesh = egregium.read(out)
    assert np.array_equal(mesh.vertices, cli_mesh.vertices)
    assert np.array_equal(mesh.faces, cli_mesh.faces)
    assert np.array_equal(mesh.attributes["vertex.mean"], cli_mesh.attributes["vertex.mean"])


def test_patches_bspline_basis_is_the_cli_json():
    want = json.loads(run_cli("patches", TEAPOT, "--basis", "bspline", "--steps", 4, "--json"))
    _, report = egregium.patches(TEAPOT, basis="bspline", steps=4)
    assert report == want


@pytest.mark.parametrize("flip", [False, True])
def test_patch_samples_are_the_cli_csv(flip, tmp_path):
    flag = ["--flip"] if flip else []
    out = tmp_path / "samples.csv"
    run_cli("patches", TEAPOT, "--samples", 6, *flag, "-o", out)
    with open(out, newline="") as f:
        rows = list(csv.DictReader(f))
    got = egregium.patch_samples(TEAPOT, 6, flip=flip)
    assert list(got) == list(rows[0])
    assert got["patch"].dtype == np.int64
    assert np.array_equal(got["patch"], np.repeat(np.arange(32), 36))
    for k in got:
        want = np.array([float(r[k]) for r in rows])
        assert got[k].shape == (32 * 36,)
        assert np.array_equal(got[k], want), k
    # the first n rows are patch 0's edge u = 0, v running from 0 to 1
    assert np.array_equal(got["u"][:6], np.zeros(6))
    assert got["v"][5] == 1.0


def test_bad_names_and_parameters_raise_as_the_cli():
    with pytest.raises(egregium.InputError, match=r"unknown curve `spiral`; valid names: line, circle, ellipse, helix"):
        egregium.curve("spiral", 0.0)
    with pytest.raises(egregium.InputError, match=r"helix has no parameter `q`; valid parameters: a, b"):
        egregium.curve("helix", 0.0, q=1)
    with pytest.raises(egregium.InputError, match=r"unknown surface `tours`; valid names: plane, sphere"):
        egregium.surface("tours", 0, 0)
    with pytest.raises(egregium.InputError, match=r"torus has no parameter `q`; valid parameters: R, r"):
        egregium.surface_mesh("torus", 8, 8, q=1)
    with pytest.raises(egregium.InputError, match=r"must exceed r = 0.4"):
        egregium.surface("torus", 0, 0, R=0.3)
    with pytest.raises(
        egregium.InputError,
        match=r"^u = 9 is outside the domain \[0, 6.283185307179586\] of torus \(R = 1, r = 0.4\)$",
    ):
        egregium.surface("torus", 9, 1)
    with pytest.raises(egregium.InputError, match=r"^helix \(a = 1, b = 0.2\): samples = 1 is invalid"):
        egregium.curve_samples("helix", 1)
    with pytest.raises(egregium.InputError, match=r"grid steps in u = 2 is invalid"):
        egregium.surface_mesh("torus", 2, 2)
    with pytest.raises(egregium.InputError, match=r'basis "nurbs" is not one of bezier, bspline'):
        egregium.patches(TEAPOT, basis="nurbs")
    with pytest.raises(egregium.FileError):
        egregium.patches("/nonexistent/teapot.bpt")
    with pytest.raises(egregium.InputError, match=r"teapot.bpt: patch samples: parameter `n` = 1 is invalid"):
        egregium.patch_samples(TEAPOT, 1)


def test_bad_bpt_names_the_line(tmp_path):
    p = tmp_path / "bad.bpt"
    p.write_text("1\n3 3\n0 0 0\n")
    with pytest.raises(egregium.InputError, match=r"bad.bpt: bpt line"):
        egregium.patches(p)
