"""Bad input raises clean exceptions with the CLI's message; nothing crashes."""

import threading

import numpy as np
import pytest

import egregium
from conftest import DATA

BAD = sorted((DATA / "bad").rglob("*.*"))


def test_exception_classes():
    assert issubclass(egregium.FileError, egregium.Error) and issubclass(egregium.FileError, OSError)
    assert issubclass(egregium.InputError, egregium.Error) and issubclass(egregium.InputError, ValueError)


def test_missing_file_is_an_os_error(tmp_path):
    path = tmp_path / "missing.obj"
    with pytest.raises(FileNotFoundError.__mro__[1]) as e:  # OSError
        egregium.read(path)
    assert isinstance(e.value, egregium.FileError)
    assert str(e.value).startswith(f"{path}: ")


def test_unknown_extension_and_format(tmp_path):
    (tmp_path / "mesh.xyz").write_text("v 0 0 0\n")
    with pytest.raises(egregium.InputError, match="mesh.xyz"):
        egregium.read(tmp_path / "mesh.xyz")
    with pytest.raises(egregium.InputError, match="obj, ply, stl, off"):
        egregium.read(tmp_path / "mesh.xyz", format="gltf")


def test_parse_error_names_file_and_line():
    path = DATA / "bad" / "obj" / "row01_index_past_end.obj"
    with pytest.raises(egregium.InputError) as e:
        egregium.read(path)
    msg = str(e.value)
    assert str(path) in msg and "line" in msg and "\n" not in msg


@pytest.mark.filterwarnings("ignore::UserWarning")  # the readers' repairs, expected here
@pytest.mark.parametrize("path", BAD, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_bad_corpus_reads_or_raises_cleanly(path):
    try:
        m = egregium.read(path)
    except egregium.Error as e:
        assert str(e) and "\n" not in str(e)
        return
    # what reads must also survive the whole pipeline without crashing
    egregium.info(m)
    for f in (egregium.curvature, egregium.vertex_normals, egregium.cotan_laplacian):
        try:
            f(m)
        except egregium.Error:
            pass


@pytest.mark.parametrize(
    "vertices, faces, match",
    [
        (np.zeros((3, 2)), [[0, 1, 2]], r"shape \(n, 3\)"),
        (np.zeros((3, 3)), [[0, 1, 3]], "vertex index 3 is out of range"),
        (np.zeros((3, 3)), [[0, -1, 2]], "vertex index -1"),
        ([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], "vertex 0: coordinate NaN is not finite"),
        (np.zeros((3, 3)), [0, 1, 2], r"shape \(m, k\)"),
    ],
)
def test_bad_arrays(vertices, faces, match):
    with pytest.raises(egregium.InputError, match=match):
        egregium.Mesh(vertices, faces)


def test_bad_offsets():
    v = np.zeros((4, 3))
    with pytest.raises(egregium.InputError, match="start at 0"):
        egregium.Mesh(v, [0, 1, 2], face_offsets=[1, 3])
    with pytest.raises(egregium.InputError, match="decrease"):
        egregium.Mesh(v, [0, 1, 2, 3], face_offsets=[0, 3, 1, 4])


def test_bad_arguments(spot):
    with pytest.raises(egregium.InputError, match="weighting"):
        egregium.vertex_normals(spot, weighting="cotan")
    with pytest.raises(egregium.InputError, match="out of range"):
        egregium.HeatGeodesics(spot).distance([2930])
    with pytest.raises(egregium.InputError, match="out of range"):
        egregium.graph_geodesic(spot, -1)
    with pytest.raises(egregium.InputError, match="eigenpairs"):
        egregium.spectrum(spot, k=5000)
    with pytest.raises(egregium.InputError, match="values must have shape"):
        egregium.harmonic(spot, [0, 1], [1.0])
    with pytest.raises(TypeError):
        egregium.info("spot.obj")


def test_degenerate_meshes_raise_or_answer():
    v = np.zeros((3, 3))  # all corners at one point: zero area everywhere
    c = egregium.curvature((v, [[0, 1, 2]]))
    assert np.isnan(c["gaussian"]).all()
    with pytest.raises(egregium.Error):
        egregium.normalize((v, [[0, 1, 2]]))
    empty = egregium.Mesh(np.zeros((0, 3)), np.zeros((0, 3), dtype=int))
    assert egregium.info(empty)["n_vertices"] == 0


def test_write_errors(spot, tmp_path):
    with pytest.raises(egregium.FileError):
        egregium.write(spot, tmp_path / "no" / "such" / "dir.obj")
    with pytest.raises(egregium.InputError):
        egregium.write(spot, tmp_path / "mesh.unknown")


def test_two_threads_at_once(spot):
    want = egregium.curvature(spot)["mean"]
    results, errors = [], []

    def work():
        try:
            for _ in range(3):
                results.append(egregium.curvature(spot)["mean"])
                egregium.HeatGeodesics(spot).distance(0)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 6
    assert all(np.array_equal(r, want) for r in results)


def test_gil_is_released_during_work(spot):
    # A Python thread keeps running while egregium computes on another: the longest gap
    # between its loop iterations stays far below the length of the call. With the GIL
    # held, the gap would be the whole call.
    import time

    gaps = [0.0]
    stop = threading.Event()
    started = threading.Event()

    def tick():
        last = time.perf_counter()
        started.set()
        while not stop.is_set():
            now = time.perf_counter()
            gaps[0] = max(gaps[0], now - last)
            last = now

    t = threading.Thread(target=tick)
    t.start()
    started.wait()
    try:
        t0 = time.perf_counter()
        egregium.spectrum(spot, k=40)
        took = time.perf_counter() - t0
    finally:
        stop.set()
        t.join()
    assert took > 0.05, took  # long enough to tell
    assert gaps[0] < 0.5 * took, (gaps[0], took)


def test_geometry_errors_name_the_vertex_and_repeat():
    # beyond ±1e75 areas would overflow: refused, naming the vertex (as the CLI does)
    m = egregium.Mesh([[0, 0, 0], [1e80, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    for _ in range(2):  # the second call reuses the cached half-edge build's result
        with pytest.raises(egregium.InputError, match="vertex 1") as e:
            egregium.vertex_normals(m)
        assert "\n" not in str(e.value)
    with pytest.raises(egregium.InputError, match="vertex 1"):
        egregium.cotan_laplacian(m)
