"""Shared fixtures of the egregium Python tests.

They run from the source tree (``pytest crates/egregium-py/tests``) against the installed
``egregium`` package, with the meshes and reference values of the repository's
``tests/data`` and the CLI's embedded ``spot.obj``.
"""

import os
import pathlib
import shutil
import subprocess

import pytest

import egregium

REPO = pathlib.Path(__file__).resolve().parents[3]
DATA = REPO / "tests" / "data"
REFERENCE = DATA / "reference"
SPOT = REPO / "crates" / "egregium-cli" / "src" / "spot.obj"


@pytest.fixture(scope="session")
def spot():
    return egregium.read(SPOT)


def cli():
    """The `egregium` binary to compare with: $EGREGIUM, target/release, or PATH."""
    for candidate in (
        os.environ.get("EGREGIUM"),
        str(REPO / "target" / "release" / "egregium"),
        shutil.which("egregium"),
    ):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    return None


def peers_python():
    """The peers venv's Python (libigl, potpourri3d), or None (tests then skip)."""
    venv = os.environ.get("PEERS_VENV", os.path.expanduser("~/.cache/peers-venv"))
    py = os.path.join(venv, "bin", "python")
    return py if os.access(py, os.X_OK) else None


def run_cli(*args):
    """The CLI's stdout for `args` run from the repository root (the test is skipped
    without a binary)."""
    exe = cli()
    if exe is None:
        pytest.skip("no egregium binary (cargo build --release -p egregium-cli, or $EGREGIUM)")
    return subprocess.run(
        [exe, *map(str, args)], check=True, capture_output=True, text=True, cwd=REPO
    ).stdout
