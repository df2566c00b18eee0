"""Depth maps: the CLI's images and clouds bit for bit, Open3D's back-projection, and a
mesh seen, back-projected and found on the mesh."""


import numpy as np
import pytest

import egregium
from conftest import REPO, SPOT, run_cli

DATA = REPO / "crates" / "egregium-points" / "tests" / "data"
CAM = (500.0, 500.0, 319.5, 239.5)
POSE = np.array([[1, 0, 0, 0], [0, -1, 0, 0.3], [0, 0, -1, 2.5], [0, 0, 0, 1.0]])


def test_depth_from_mesh_is_the_cli_image(tmp_path):
    out = tmp_path / "d.npy"
    pose = ",".join(repr(float(x)) for x in POSE.ravel())
    run_cli("depth", "from-mesh", SPOT, "--intrinsics", "500,500,319.5,239.5", "--size", "640,480", "--pose", pose, "-o", out)
    got = egregium.depth_from_mesh(egregium.read(SPOT), CAM, (640, 480), pose=POSE)
    assert got.shape == (480, 640)
    want = np.load(out)
    assert want.dtype == np.float32
    assert np.array_equal(got.astype(np.float32), want)
    assert (got > 0).sum() > 40000


def test_mesh_depth_points_land_on_the_mesh():
    # a tessellated unit sphere 4 units in front of the camera: every back-projected point
    # lies between the sphere's inscribed polyhedron and the sphere itself
    sphere = egregium.surface_mesh("sphere", 128, 64, r=1.0)
    pose = np.eye(4)
    pose[2, 3] = 4.0
    depth = egregium.depth_from_mesh(sphere, CAM, (320, 240), pose=pose)
    assert (depth > 0).sum() > 5000
    pts = egregium.depth_to_points(depth, CAM)["points"]
    r = np.linalg.norm(pts - [0, 0, 4.0], axis=1)
    sagitta = 1 - np.cos(np.pi / 64)
    assert r.max() <= 1 + 1e-12
    assert r.min() >= 1 - 2 * sagitta


def test_back_projection_is_open3d_and_the_cli(tmp_path):
    png = DATA / "depth_64x48.png"
    got = egregium.depth_to_points(png, (60, 55, 31.5, 23.5))
    o3d = np.load(DATA / "depth_64x48_open3d_points.npy")
    assert got["points"].shape == o3d.shape
    assert np.abs(got["points"] - o3d).max() < 1e-6
    out = tmp_path / "p.ply"
    run_cli("depth", "to-points", png, "--intrinsics", "60,55,31.5,23.5", "--normals", "-o", out)
    cloud = egregium.read_points(out)
    assert np.array_equal(cloud["points"], got["points"])
    with_normals = egregium.depth_to_points(png, (60, 55, 31.5, 23.5), normals=True)
    assert np.array_equal(cloud["normals"], with_normals["normals"])
    assert np.array_equal(cloud["u"], with_normals["u"].astype(float))
    mesh = egregium.depth_to_points(png, (60, 55, 31.5, 23.5), mesh=True)
    out_mesh = tmp_path / "m.ply"
    run_cli("depth", "to-points", png, "--intrinsics", "60,55,31.5,23.5", "--mesh", "-o", out_mesh)
    cli_mesh = egregium.read(out_mesh)
    assert np.array_equal(mesh.vertices, cli_mesh.vertices)
    assert np.array_equal(mesh.faces, cli_mesh.faces)


def test_depth_files_round_trip(tmp_path):
    z = np.array([[0.0, 1.25, 2.0], [3.5, 0.001, 65.535]])
    egregium.write_depth(tmp_path / "z.png", z)
    assert np.array_equal(egregium.read_depth(tmp_path / "z.png"), z)
    egregium.write_depth(tmp_path / "z.npy", z)
    assert np.array_equal(egregium.read_depth(tmp_path / "z.npy"), z.astype(np.float32))
    np.save(tmp_path / "numpy.npy", z)  # float64, written by NumPy
    assert np.array_equal(egregium.read_depth(tmp_path / "numpy.npy"), z)
    np.save(tmp_path / "fortran.npy", np.asfortranarray(z))
    assert np.array_equal(egregium.read_depth(tmp_path / "fortran.npy"), z)


def test_depth_errors(tmp_path):
    with pytest.raises(egregium.InputError, match=r"focal length fx = 0"):
        egregium.depth_to_points(np.ones((2, 2)), (0, 1, 0, 0))
    with pytest.raises(egregium.InputError, match=r"shape \(height, width\)"):
        egregium.depth_to_points(np.ones(4), (1, 1, 0, 0))
    with pytest.raises(egregium.InputError, match=r"65.535 a 16-bit PNG holds"):
        egregium.write_depth(tmp_path / "far.png", np.full((2, 2), 70.0))
    np.save(tmp_path / "rgb.npy", np.zeros((2, 2, 3)))
    with pytest.raises(egregium.InputError, match=r"must be 2D"):
        egregium.read_depth(tmp_path / "rgb.npy")
    with pytest.raises(egregium.FileError):
        egregium.read_depth(tmp_path / "missing.png")
    with pytest.raises(egregium.InputError, match=r'convention "vulkan" is not one of opencv, opengl'):
        egregium.depth_from_mesh(egregium.read(SPOT), (1, 1, 0, 0), (4, 4), convention="vulkan")
    with pytest.raises(egregium.InputError, match=r"last row 0 0 0 1"):
        egregium.depth_from_mesh(egregium.read(SPOT), (1, 1, 0, 0), (4, 4), pose=np.ones((4, 4)))
