"""Writes tests/data/reference/geom/principal_<mesh>.json: libigl's quadric-fit principal
curvatures (`principal_curvature_max/min`, `principal_direction_max`) on every STEP-th vertex
(default: about 300 rows), for crates/egregium-geom/tests/it/principal.rs.

    ~/.cache/peers-venv/bin/python crates/egregium-geom/tests/make_principal_reference.py MESH [STEP]

MESH is a file of tests/data (e.g. spot.obj); the values come from ../shared/peers/oracle.py
--dump, in the peers' loading convention (vertex order of the file).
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
names = ["principal_curvature_max", "principal_curvature_min", "principal_direction_max"]
with tempfile.TemporaryDirectory() as d:
    subprocess.run([sys.executable, oracle, path, "--dump", d, "--eigs", "0",
                    "--exact-geodesic-max-verts", "0", "--max-subdiv-faces", "0", "-o",
                    os.path.join(d, "o.json")], check=True, stdout=subprocess.DEVNULL)
    doc = json.load(open(os.path.join(d, "o.json")))
    arrs = {n: np.load(os.path.join(d, n + ".npy")) for n in names}
n = len(arrs[names[0]])
step = int(sys.argv[2]) if len(sys.argv) > 2 else max(1, n // 300)
rows = list(range(0, n, step))
out = {
    "mesh": mesh,
    "sha256": doc["mesh"]["sha256"],
    "made_by": "crates/egregium-geom/tests/make_principal_reference.py (libigl "
               + doc["peers"].get("libigl", "?") + ", igl.principal_curvature defaults)",
    "n_vertices": n,
    "rows": rows,
    "k_max": [float(arrs[names[0]][i]) for i in rows],
    "k_min": [float(arrs[names[1]][i]) for i in rows],
    "d_max": [[float(x) for x in arrs[names[2]][i]] for i in rows],
}
dst = os.path.join(root, "tests", "data", "reference", "geom", "principal_" + os.path.splitext(mesh)[0] + ".json")
with open(dst, "w") as fh:
    json.dump(out, fh, indent=None, separators=(",", ":"))
    fh.write("\n")
print(dst, len(rows), "rows")
