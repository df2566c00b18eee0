"""Procrustes and deformation energies: the CLI's JSON and per-face CSV bit for bit, and
an analytic check."""

import csv
import json

import numpy as np
import pytest

import egregium
from conftest import REPO, SPOT, run_cli


def rotation(axis, degrees):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    t = np.radians(degrees)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(t) * k + (1 - np.cos(t)) * k @ k


@pytest.fixture
def moved(tmp_path, spot):
    """spot rotated, scaled by 1.7, translated and a little noisy, written as OBJ."""
    rng = np.random.default_rng(5)
    v = 1.7 * spot.vertices @ rotation([1, 2, 3], 40).T + [0.3, -2, 5]
    v = v + rng.normal(scale=1e-3, size=v.shape)
    mesh = egregium.Mesh(v, spot.faces)
    path = tmp_path / "moved.obj"
    egregium.write(mesh, path)
    return egregium.read(path), path


@pytest.mark.parametrize("flags", [(), ("--scale",), ("--scale", "--allow-reflection")])
def test_procrustes_is_the_cli_json(moved, flags):
    mesh, path = moved
    want = json.loads(run_cli("align", SPOT, path, *flags, "--json"))
    got = egregium.procrustes(
        egregium.read(SPOT), mesh, scaling="--scale" in flags, reflection="--allow-reflection" in flags
    )
    aligned = got.pop("aligned")
    for k in ("source", "target", "output"):
        want.pop(k)
    assert list(got) == list(want)
    assert got == want
    assert aligned.shape == (mesh.n_vertices, 3)


def test_procrustes_recovers_a_similarity(spot):
    r = rotation([0, 1, 1], 70)
    target = 2.5 * spot.vertices @ r.T + [1, 2, 3]
    got = egregium.procrustes(spot.vertices, target, scaling=True)
    assert got["scale"] == pytest.approx(2.5, rel=1e-12)
    assert np.allclose(got["rotation"], r, atol=1e-12)
    assert got["rms"] < 1e-12
    assert np.allclose(got["aligned"], target, atol=1e-12)
    with pytest.raises(egregium.InputError):
        egregium.procrustes(spot.vertices, target[:-1])


def test_energies_are_the_cli_json_and_csv(tmp_path, spot):
    v = spot.vertices.copy()
    v[:, 2] *= 1.3
    v[:, 0] += 0.1 * np.sin(4 * v[:, 1])
    path = tmp_path / "bent.obj"
    egregium.write(egregium.Mesh(v, spot.faces), path)
    per_face = tmp_path / "faces.csv"
    want = json.loads(
        run_cli("energy", SPOT, path, "--mu", 0.5, "--lambda", 2, "-o", per_face, "--json")
    )
    got = egregium.energies(egregium.read(SPOT), egregium.read(path), mu=0.5, lambda_=2)
    faces = got.pop("faces")
    for k in ("reference", "deformed"):
        want.pop(k)
    assert list(got) == list(want)
    assert got == want
    with open(per_face, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == spot.n_faces
    for k, col in faces.items():
        assert col.shape == (spot.n_faces,)
        cli_col = np.array([float(r[k]) for r in rows])
        assert np.array_equal(col, cli_col, equal_nan=True), k


def test_energies_of_a_rigid_motion_vanish(spot):
    v = spot.vertices @ rotation([1, 0, 0], 30).T + 4.0
    got = egregium.energies(spot, egregium.Mesh(v, spot.faces))
    t = got["totals"]
    for k in ("bending_shell", "bending_mean", "membrane", "area", "shape", "metric"):
        assert abs(t[k]) < 1e-9, (k, t[k])
    with pytest.raises(egregium.InputError):
        egregium.energies(spot, egregium.Mesh(v[:, :], spot.faces[:-1]))
