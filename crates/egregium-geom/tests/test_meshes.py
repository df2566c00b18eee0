"""Where a test mesh named as in egregium_testkit::data is: tests/data/MESH, except spot.obj,
which lives once, in the CLI crate (it is the CLI's embedded default mesh)."""
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def mesh_path(mesh):
    """The path of the test mesh MESH."""
    if mesh == "spot.obj":
        return os.path.join(ROOT, "crates", "egregium-cli", "src", "spot.obj")
    return os.path.join(ROOT, "tests", "data", mesh)
