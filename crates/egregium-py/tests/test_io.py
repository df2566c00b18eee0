"""Reading, writing and building meshes: shapes, dtypes, order, round trips."""

import warnings

import numpy as np
import pytest

import egregium
from conftest import DATA, SPOT


def test_read_spot_shapes_dtypes_and_order(spot):
    v, f = spot.vertices, spot.faces
    assert v.shape == (2930, 3) and v.dtype == np.float64 and v.flags.c_contiguous
    assert f.shape == (5856, 3) and f.dtype == np.int64 and f.flags.c_contiguous
    assert spot.n_vertices == 2930 and spot.n_faces == 5856
    assert spot.is_triangle_mesh and spot.format == "obj"
    # File order: the first `v` and `f` lines of spot.obj.
    lines = SPOT.read_text().splitlines()
    first_v = next(line for line in lines if line.startswith("v "))
    first_f = next(line for line in lines if line.startswith("f "))
    assert v[0].tolist() == [float(x) for x in first_v.split()[1:4]]
    assert f[0].tolist() == [int(c.split("/")[0]) - 1 for c in first_f.split()[1:4]]
    assert spot.face_offsets.tolist() == list(range(0, 3 * 5856 + 1, 3))
    assert np.array_equal(spot.triangles, f)


def test_arrays_are_cached_and_read_only(spot):
    assert spot.vertices is spot.vertices
    with pytest.raises(ValueError):
        spot.vertices[0, 0] = 1.0
    with pytest.raises(ValueError):
        spot.faces[0, 0] = 1


def test_polygon_mesh_has_flat_faces_and_offsets():
    m = egregium.read(DATA / "spot_quad.obj")
    assert not m.is_triangle_mesh
    off = m.face_offsets
    assert off[0] == 0 and off[-1] == m.faces.size and len(off) == m.n_faces + 1
    sides = np.diff(off)
    if (sides == sides[0]).all():  # all quads: (m, 4)
        assert m.faces.shape == (m.n_faces, sides[0])
    else:
        assert m.faces.ndim == 1
    tris = m.triangles
    assert tris.shape == (int((sides - 2).sum()), 3)
    # fan from the first corner: (c0, c1, c2), (c0, c2, c3)
    first = m.faces.reshape(-1)[off[0] : off[1]]
    assert tris[0].tolist() == [first[0], first[1], first[2]]


@pytest.mark.parametrize("ext", ["obj", "ply", "stl", "off"])
def test_round_trip_every_format(spot, tmp_path, ext):
    path = tmp_path / f"spot.{ext}"
    egregium.write(spot, path)
    back = egregium.read(path)
    assert back.format == ext
    if ext == "stl":
        # STL stores f32 and is welded by first appearance: same triangles, same points.
        got = back.vertices[back.faces]
        want = spot.vertices[spot.faces].astype(np.float32).astype(np.float64)
        assert np.array_equal(got, want)
    else:
        assert np.array_equal(back.vertices, spot.vertices)
        assert np.array_equal(back.faces, spot.faces)


def test_ascii_and_binary_encodings(spot, tmp_path):
    for enc in ("ascii", "binary", "binary-big-endian"):
        p = tmp_path / f"spot_{enc}.ply"
        egregium.write(spot, p, encoding=enc)
        assert np.array_equal(egregium.read(p).vertices, spot.vertices)


def test_format_overrides_extension(spot, tmp_path):
    p = tmp_path / "scan.txt"
    egregium.write(spot, p, format="obj")
    m = egregium.read(p, format="obj")
    assert np.array_equal(m.faces, spot.faces)


def test_mesh_from_arrays_and_tuples(spot):
    m = egregium.Mesh(spot.vertices, spot.faces)
    assert np.array_equal(m.vertices, spot.vertices)
    assert egregium.info(m) == egregium.info(spot)
    # any array-like, any integer dtype; a (vertices, faces) tuple works everywhere
    tri = ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.array([[0, 1, 2]], dtype=np.uint16))
    assert egregium.info(tri)["n_faces"] == 1
    assert egregium.info(egregium.Mesh(*tri))["surface_area"] == 0.5


def test_mixed_polygons_from_offsets(tmp_path):
    v = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0]]
    m = egregium.Mesh(v, [0, 1, 2, 3, 1, 4, 2], face_offsets=[0, 4, 7])
    assert m.n_faces == 2 and not m.is_triangle_mesh
    assert m.faces.tolist() == [0, 1, 2, 3, 1, 4, 2]
    assert m.triangles.tolist() == [[0, 1, 2], [0, 2, 3], [1, 4, 2]]
    egregium.write(m, tmp_path / "mixed.obj")
    back = egregium.read(tmp_path / "mixed.obj")
    assert back.faces.tolist() == m.faces.tolist()
    assert back.face_offsets.tolist() == [0, 4, 7]


def test_unreferenced_vertices_are_kept_and_nan():
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]]
    m = egregium.Mesh(v, [[0, 1, 2]])
    assert m.n_vertices == 4
    assert egregium.info(m)["n_unreferenced_vertices"] == 1
    c = egregium.curvature(m)
    assert np.isnan(c["mean"][3]) and np.isnan(c["area"][3])
    assert np.isnan(egregium.graph_geodesic(m, 0)[3])


def test_reader_warnings_are_kept_and_issued():
    path = DATA / "realworld" / "vn_past_end.obj"
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        m = egregium.read(path)
    issued = [str(w.message) for w in caught if w.category is UserWarning]
    # the CLI's lines: `FILE: message (line N)`, kept on the mesh too
    assert issued == m.warnings and len(issued) == 2
    assert any("normal" in w and w.endswith("(line 14)") for w in issued)
    assert all(w.startswith(f"{path}: ") for w in issued)
    with pytest.raises(egregium.InputError, match="line 16"):
        egregium.read(path, strict=True)


def test_stl_weld_is_a_note_not_a_warning(spot, tmp_path):
    egregium.write(spot, tmp_path / "spot.stl")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        m = egregium.read(tmp_path / "spot.stl")
    assert len(m.warnings) == 1 and "welded" in m.warnings[0]


def test_attributes_as_arrays(tmp_path):
    ply = tmp_path / "attrs.ply"
    ply.write_text(
        "ply\nformat ascii 1.0\nelement vertex 3\n"
        "property float x\nproperty float y\nproperty float z\n"
        "property float nx\nproperty float ny\nproperty float nz\n"
        "property float quality\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0 0 0 1 0.5\n1 0 0 0 0 1 1.5\n0 1 0 0 0 1 2.5\n3 0 1 2\n"
    )
    a = egregium.read(ply).attributes
    assert a["vertex_normals"].shape == (3, 3)
    assert a["vertex_normals"][:, 2].tolist() == [1.0, 1.0, 1.0]
    assert a["vertex.quality"].tolist() == [0.5, 1.5, 2.5]
