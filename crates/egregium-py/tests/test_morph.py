"""egregium.morph_*: building from files, numpy.load of the model, fits, samples,
quality curves, and the CLI's JSON on the same input."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import egregium
from conftest import REPO, cli

SIMPOP = REPO.parent / "shared" / "data" / "morph" / "simpop_faces"


def grid_obj(a, b, c):
    lines = []
    for j in range(4):
        for i in range(4):
            lines.append(f"v {i} {j} {float(a * i * j + b * i * i + c * np.sin(j))!r}")
    v = lambda i, j: j * 4 + i + 1  # noqa: E731
    for j in range(3):
        for i in range(3):
            lines.append(f"f {v(i, j)} {v(i + 1, j)} {v(i + 1, j + 1)}")
            lines.append(f"f {v(i, j)} {v(i + 1, j + 1)} {v(i, j + 1)}")
    return "\n".join(lines) + "\n"


@pytest.fixture
def train(tmp_path):
    d = tmp_path / "train"
    d.mkdir()
    for k, (a, b, c) in enumerate(
        [(0.1, 0.0, 0.3), (-0.2, 0.1, 0.0), (0.05, -0.1, 0.2), (0.3, 0.2, -0.1), (0.0, 0.05, 0.5), (-0.1, -0.2, 0.1)]
    ):
        (d / f"g{k}.obj").write_text(grid_obj(a, b, c))
    return d


def test_build_writes_a_numpy_readable_model(train, tmp_path):
    out = tmp_path / "m.npz"
    # unaligned, the three bending modes; aligned, rotations and scalings add small ones
    r = egregium.morph_build(train, out)
    assert r["n_samples"] == 6 and r["n_vertices"] == 16 and r["n_components"] == 3
    assert r["alignment"]["method"] == "none"
    rs = egregium.morph_build(train, tmp_path / "s.npz", align="similarity", components=3)
    assert rs["alignment"]["method"] == "similarity" and rs["alignment"]["iterations"] >= 1
    assert str(np.load(tmp_path / "s.npz")["alignment"]) == "similarity"
    m = np.load(out)
    assert m["basis"].shape == (48, 3)
    np.testing.assert_array_equal(m["sigma"], r["sigma"])
    # orthonormal modes, and a shape is mean + basis @ (b * sigma)
    np.testing.assert_allclose(m["basis"].T @ m["basis"], np.eye(3), atol=1e-12)
    s = egregium.morph_sample(out, [1.0, -0.5])
    np.testing.assert_allclose(
        s.ravel(), m["mean"] + m["basis"][:, :2] @ (np.array([1.0, -0.5]) * m["sigma"][:2]), rtol=0, atol=1e-14
    )
    assert m["faces"].shape == (18, 3)


def test_fit_reproduces_a_training_mesh(train, tmp_path):
    out = tmp_path / "m.npz"
    egregium.morph_build(train, out, align="rigid")
    mesh = egregium.read(train / "g2.obj")
    f = egregium.morph_fit(out, mesh)
    assert set(f) == {"b", "rms_error", "mahalanobis", "fitted"}
    assert f["rms_error"] < 1e-9
    np.testing.assert_allclose(f["fitted"], mesh.vertices, rtol=0, atol=1e-9)
    assert f["mahalanobis"] == pytest.approx(np.linalg.norm(f["b"]), rel=1e-12)
    # a prior shrinks the coefficients
    fp = egregium.morph_fit(out, mesh.vertices, components=2, prior=1.0)
    assert fp["b"].shape == (2,) and np.all(np.abs(fp["b"]) < np.abs(f["b"][:2]))


def test_weights(train, tmp_path):
    w = np.ones(16)
    w[:4] = 0.0
    r = egregium.morph_build(train, tmp_path / "w.npz", weights=w)
    np.testing.assert_array_equal(np.load(tmp_path / "w.npz")["weights"], w)
    # the σ's of the 12 weighted vertices alone, through a model of files holding only them
    sub = tmp_path / "sub"
    sub.mkdir()
    for f in sorted(train.glob("*.obj")):
        v = egregium.read(f).vertices[4:]
        (sub / f.name).write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v.tolist()))
    s = egregium.morph_build(sub, tmp_path / "s.npz")
    np.testing.assert_allclose(r["sigma"], s["sigma"], rtol=1e-12)
    with pytest.raises(egregium.InputError, match="3 weights for 16 vertices"):
        egregium.morph_build(train, tmp_path / "x.npz", weights=[1, 1, 1])


def test_random_samples_are_seeded(train, tmp_path):
    out = tmp_path / "m.npz"
    egregium.morph_build(train, out)
    s, b = egregium.morph_sample(out, count=5, seed=3)
    assert s.shape == (5, 16, 3) and b.shape == (5, 3)
    s2, b2 = egregium.morph_sample(out, count=5, seed=3)
    np.testing.assert_array_equal(s, s2)
    np.testing.assert_array_equal(b, b2)
    np.testing.assert_array_equal(s[1], egregium.morph_sample(out, b[1]))


def test_evaluate(train):
    q = egregium.morph_evaluate(train, samples=10)
    assert set(q) == {"compactness", "generalization", "specificity"}
    assert q["compactness"].shape == (3,)
    assert q["generalization"][-1] < 1e-9
    assert np.all(np.diff(q["compactness"]) >= 0)


def test_errors(train, tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text(grid_obj(0, 0, 0).replace("f 1 6 5", "f 1 5 6", 1))
    with pytest.raises(egregium.InputError, match=r"bad.obj: connectivity differs .* face 1 \(0-based\)"):
        egregium.morph_build([train / "g0.obj", bad], tmp_path / "m.npz")
    with pytest.raises(egregium.InputError, match="align must be"):
        egregium.morph_build(train, tmp_path / "m.npz", align="affine")
    with pytest.raises(egregium.FileError):
        egregium.morph_fit(tmp_path / "missing.npz", np.zeros((16, 3)))
    liar = tmp_path / "liar.npz"
    np.savez(liar, mean=np.zeros(48))
    with pytest.raises(egregium.InputError, match="no array 'format'"):
        egregium.morph_fit(liar, np.zeros((16, 3)))
    egregium.morph_build(train, tmp_path / "m.npz")
    with pytest.raises(egregium.InputError, match="vertices"):
        egregium.morph_fit(tmp_path / "m.npz", np.zeros((15, 3)))
    with pytest.raises(egregium.InputError, match="one of them"):
        egregium.morph_sample(tmp_path / "m.npz")


def test_a_model_rewritten_by_numpy_reads_back(train, tmp_path):
    out = tmp_path / "m.npz"
    egregium.morph_build(train, out)
    m = dict(np.load(out))
    for name, save in (("plain.npz", np.savez), ("compressed.npz", np.savez_compressed)):
        save(tmp_path / name, **m)
        np.testing.assert_array_equal(
            egregium.morph_sample(tmp_path / name, [0.5]), egregium.morph_sample(out, [0.5])
        )


@pytest.mark.skipif(not SIMPOP.is_dir(), reason="../shared/data/morph/simpop_faces is absent")
def test_simpop_agrees_with_the_cli(tmp_path):
    exe = cli()
    if exe is None:
        pytest.skip("no egregium binary")
    r = egregium.morph_build(SIMPOP, tmp_path / "py.npz", align="similarity", components=10)
    c = subprocess.run(
        [exe, "morph", "build", str(SIMPOP), "-o", str(tmp_path / "cli.npz"), "--align", "similarity",
         "--components", "10", "--json"],
        capture_output=True, text=True, check=True,
    )
    j = json.loads(c.stdout)
    np.testing.assert_array_equal(r["sigma"], j["sigma"])
    assert (tmp_path / "py.npz").read_bytes() == (tmp_path / "cli.npz").read_bytes()
