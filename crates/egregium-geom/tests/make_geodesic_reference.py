"""Writes tests/data/reference/geom/geodesic_<mesh>.csv from an oracle dump.

Usage: PEERS/bin/python make_geodesic_reference.py DUMP_DIR OUT.csv
where DUMP_DIR comes from `../shared/peers/oracle.py MESH --dump DUMP_DIR`.
Columns per input vertex (loading order): `exact` (libigl MMP from vertex 0) and `heat_pp3d`
(potpourri3d, t_coef=1, use_robust=True); 9 significant digits, `nan` outside the source's
component and on unreferenced vertices.
"""
import sys

import numpy as np

dump, out = sys.argv[1], sys.argv[2]
e = np.load(f"{dump}/geodesic_exact_from_source.npy")
h = np.load(f"{dump}/geodesic_heat_from_source.npy")
np.savetxt(out, np.column_stack([e, h]), fmt="%.9g", delimiter=",", header="exact,heat_pp3d", comments="")
