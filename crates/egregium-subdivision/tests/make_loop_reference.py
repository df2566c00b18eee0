"""Writes libigl's Loop subdivision of small triangle meshes, for tests/it/libigl.rs.

    ~/.cache/peers-venv/bin/python crates/egregium-subdivision/tests/make_loop_reference.py

Inputs, in tests/data/loop/:
- toroidal_tet.obj, xord_boundary.obj: OpenSubdiv's regression shapes loop_toroidal_tet
  (closed, genus 1, valences 4-8) and loop_xord_boundary (open, extraordinary boundary
  vertices), copied from ../shared/data/subdivision/opensubdiv/ (Modified Apache 2.0,
  LICENSE-OPENSUBDIV.txt here) without their tags;
- bumpy_cap.obj: written here, an icosahedron with two adjacent faces removed (one
  boundary loop of four edges), its vertices pushed in and out by a fixed pattern so that
  no symmetry makes two edge points coincide.

Outputs: NAME_igl_LEVELS.obj with igl.loop(V, F, LEVELS) for LEVELS 1 and 2, coordinates
as %.17g (exact round trip). libigl's vertex order is not ours (its edge points follow its
own edge numbering), so the test matches vertices by position and compares faces up to that
renumbering. libigl's smooth vertex weight is Warren's beta = 3/(8n) (3/16 for n = 3), the
test's LoopWeights::Warren.
"""
import os
import shutil

import importlib.metadata

import igl
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data", "loop")
SHARED = os.path.join(HERE, "..", "..", "..", "..", "shared", "data", "subdivision", "opensubdiv")


def read_obj(path):
    V, F = [], []
    for line in open(path):
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            V.append([float(x) for x in w[1:4]])
        elif w[0] == "f":
            F.append([int(x.split("/")[0]) - 1 for x in w[1:]])
    return np.array(V, float), np.array(F, np.int64)


def write_obj(path, V, F, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\n")
        for v in V:
            f.write("v %.17g %.17g %.17g\n" % tuple(v))
        for t in F:
            f.write("f %d %d %d\n" % tuple(int(i) + 1 for i in t))


def bumpy_cap():
    t = (1 + 5 ** 0.5) / 2
    V = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                  [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], float)
    F = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    F = F[:10] + F[12:]  # (3,9,4) and (3,4,2) removed: one boundary loop 3-9-4-2 of four edges
    scale = 1 + 0.1 * np.sin(np.arange(len(V)) * 1.7)
    return V * scale[:, None], np.array(F, np.int64)


def main():
    os.makedirs(DATA, exist_ok=True)
    meshes = {}
    for name, src in [("toroidal_tet", "loop_toroidal_tet.obj"), ("xord_boundary", "loop_xord_boundary.obj")]:
        V, F = read_obj(os.path.join(SHARED, src))
        write_obj(os.path.join(DATA, name + ".obj"), V, F, f"OpenSubdiv regression shape {src} (Modified Apache 2.0), tags left out")
        meshes[name] = (V, F)
    if os.path.exists(os.path.join(DATA, "LICENSE-OPENSUBDIV.txt")):
        os.remove(os.path.join(DATA, "LICENSE-OPENSUBDIV.txt"))
    shutil.copy(os.path.join(SHARED, "LICENSE.txt"), os.path.join(DATA, "LICENSE-OPENSUBDIV.txt"))
    V, F = bumpy_cap()
    write_obj(os.path.join(DATA, "bumpy_cap.obj"), V, F, "icosahedron less two faces, bumped (make_loop_reference.py)")
    meshes["bumpy_cap"] = (V, F)
    for name, (V, F) in meshes.items():
        for levels in (1, 2):
            V2, F2 = igl.loop(V, F, levels)
            write_obj(os.path.join(DATA, f"{name}_igl_{levels}.obj"), V2, F2,
                      f"igl.loop({name}.obj, {levels}), libigl {importlib.metadata.version('libigl')}")


if __name__ == "__main__":
    main()
