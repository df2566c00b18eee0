"""Writes tests/data/reference/geom/<mesh>.json (a subfolder: the diagnosis test reads every
JSON file of tests/data/reference itself): libigl's per-vertex values on a sample of
vertices plus the oracle's matrix and per-vertex summaries, for the egregium-geom tests.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_reference.py MESH [STEP]

MESH is a file of tests/data (e.g. spot.obj); every STEP-th vertex is kept (default: about
150 rows). The per-vertex arrays come from ../shared/peers/oracle.py --dump, so they follow
the peers' loading convention (vertex order of the file).
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from test_meshes import mesh_path

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
mesh = sys.argv[1]
path = mesh_path(mesh)
oracle = os.path.join(os.path.dirname(root), "shared", "peers", "oracle.py")
with tempfile.TemporaryDirectory() as d:
    subprocess.run([sys.executable, oracle, path, "--dump", d, "--eigs", "0", "--no-principal",
                    "--exact-geodesic-max-verts", "0", "--max-subdiv-faces", "0", "-o",
                    os.path.join(d, "o.json")], check=True, stdout=subprocess.DEVNULL)
    doc = json.load(open(os.path.join(d, "o.json")))
    names = ["vertex_normals_area", "vertex_normals_angle", "vertex_area_voronoi",
             "gaussian_curvature_angle_defect", "gaussian_curvature_pointwise",
             "mean_curvature_cotan", "mean_curvature_normal_cotan"]
    arrs = {n: np.load(os.path.join(d, n + ".npy")) for n in names}
n = len(arrs[names[0]])
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, n // 150)
rows = list(range(0, n, step))
q = doc["quantities"]
out = {
    "mesh": mesh,
    "sha256": doc["mesh"]["sha256"],
    "made_by": "crates/egregium-geom/tests/make_reference.py (libigl " + doc["peers"].get("libigl", "?") + ")",
    "n_vertices": n,
    "surface_area": q["surface_area"]["value"],
    "total_angle_defect": q["total_angle_defect"]["value"],
    "matrices": {k: q[k]["value"] for k in ["cotan_laplacian", "mass_matrix_voronoi", "mass_matrix_barycentric"]},
    "summaries": {k: q[k]["summary"] for k in names},
    "rows": rows,
    "per_vertex": {k: [[None if not np.isfinite(x) else float(x) for x in np.atleast_1d(arrs[k][i])] for i in rows]
                   for k in names},
}
dst = os.path.join(root, "tests", "data", "reference", "geom", os.path.splitext(mesh)[0] + ".json")
with open(dst, "w") as fh:
    json.dump(out, fh, indent=None, separators=(",", ":"))
    fh.write("\n")
print(dst, len(rows), "rows")
