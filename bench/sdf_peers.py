#!/usr/bin/env python3
"""Reference values for egregium's signed distance and winding numbers, from libigl.

Run from the repository root with the peers' venv (../shared/peers/README.md):

    ~/.cache/peers-venv/bin/python bench/sdf_peers.py

For each mesh it writes tests/data/reference/sdf/NAME.csv, one row per query point:
`x,y,z,distance,closest_x,closest_y,closest_z,face,winding_exact,winding_fast,pseudonormal_sign`
where distance is |igl.signed_distance| (unsigned), closest/face its closest point and
triangle, winding_exact igl.winding_number (the sum of solid angles), winding_fast
igl.fast_winding_number (beta 2, order 2), pseudonormal_sign the sign of
igl.signed_distance with SIGNED_DISTANCE_TYPE_PSEUDONORMAL (+1 outside, -1 inside).

Queries (fixed seed 16): 600 uniform in the mesh's bounding box grown by 10 % on each side,
and 400 near the surface (random triangle points offset along the face normal by up to
±1 % of the bounding-box diagonal). Coordinates are written with repr() (round-trip
exact), so the Rust tests read back the very points libigl saw.

Loading: igl.read_triangle_mesh (vertices in file order; these meshes are triangles).
"""
import os
import sys

import igl
import numpy as np

MESHES = {
    "fertility": "tests/data/fertility.off",  # closed, genus 4
    "suzanne": "tests/data/suzanne.obj",  # holes, 3 components (fan-triangulated quads)
    "bunny": "../shared/meshes/bunny_ascii.ply",  # 5 holes; optional in the tests
}


def load(path):
    if path.endswith(".obj"):
        # egregium's convention: polygons fan-triangulated from their first corner
        v, faces = [], []
        for line in open(path):
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                v.append([float(x) for x in p[1:4]])
            elif p[0] == "f":
                c = [int(x.split("/")[0]) - 1 for x in p[1:]]
                for k in range(1, len(c) - 1):
                    faces.append([c[0], c[k], c[k + 1]])
        return np.array(v, float), np.array(faces, np.int64)
    v, f = igl.read_triangle_mesh(path)
    return v.astype(float), f.astype(np.int64)


def queries(v, f, rng):
    used = v[np.unique(f)]
    lo, hi = used.min(0), used.max(0)
    diag = float(np.linalg.norm(hi - lo))
    a = lo + (hi - lo) * (rng.random((600, 3)) * 1.2 - 0.1)
    t = rng.integers(0, len(f), 400)
    r = rng.random((400, 2))
    flip = r.sum(1) > 1
    r[flip] = 1 - r[flip]
    p0, p1, p2 = v[f[t, 0]], v[f[t, 1]], v[f[t, 2]]
    pts = p0 + r[:, :1] * (p1 - p0) + r[:, 1:] * (p2 - p0)
    n = np.cross(p1 - p0, p2 - p0)
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    b = pts + n * (rng.random((400, 1)) * 2 - 1) * 0.01 * diag
    return np.vstack([a, b])


def main():
    out_dir = "tests/data/reference/sdf"
    os.makedirs(out_dir, exist_ok=True)
    for name, path in MESHES.items():
        if not os.path.exists(path):
            print(f"skip {name}: {path} missing", file=sys.stderr)
            continue
        v, f = load(path)
        rng = np.random.default_rng(16)
        q = queries(v, f, rng)
        s, i, c = igl.signed_distance(q, v, f, sign_type=igl.SIGNED_DISTANCE_TYPE_PSEUDONORMAL)[:3]
        we = igl.winding_number(v, f, q)
        wf = igl.fast_winding_number(v, f, q)
        rows = ["x,y,z,distance,closest_x,closest_y,closest_z,face,winding_exact,winding_fast,pseudonormal_sign"]
        for k in range(len(q)):
            vals = [*q[k], abs(s[k]), *c[k]]
            rows.append(
                ",".join(repr(float(x)) for x in vals)
                + f",{int(i[k])},{float(we[k])!r},{float(wf[k])!r},{1 if s[k] >= 0 else -1}"
            )
        with open(f"{out_dir}/{name}.csv", "w") as fh:
            fh.write("\n".join(rows) + "\n")
        print(f"{name}: {len(q)} queries, {len(f)} triangles; libigl fast-vs-exact winding max error "
              f"{np.abs(we - wf).max():.3g}")


if __name__ == "__main__":
    main()
