"""Shared set-up of the make_*_reference.py scripts: the peers' loader and libigl, the test
mesh of tests/data named on the command line, the smooth test field, and where the outputs
go. Run the scripts with ~/.cache/peers-venv/bin/python (../shared/peers/setup.sh)."""
import os
import sys
from importlib.metadata import version

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
sys.path.insert(0, os.path.join(os.path.dirname(ROOT), "shared", "peers"))
import igl  # noqa: E402,F401  (re-exported for the scripts)
import peerlib  # noqa: E402
from test_meshes import mesh_path  # noqa: E402


def load(mesh):
    """V, F of the test mesh MESH with the peers' loading convention (vertices in file order)."""
    V, F, _ = peerlib.load_mesh(mesh_path(mesh))
    return V, F


def test_field(V):
    """u = sin(3x/d) + (y/d)^2 (z/d), d the bounding-box diagonal: smooth and scale-free."""
    d = np.linalg.norm(V.max(axis=0) - V.min(axis=0))
    x, y, z = (V / d).T
    return np.sin(3 * x) + y * y * z


def output(name):
    """The path of tests/data/reference/geom/NAME."""
    return os.path.join(ROOT, "tests", "data", "reference", "geom", name)


def versions():
    return f"libigl {version('libigl')}, scipy {version('scipy')}"
