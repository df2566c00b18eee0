#!/usr/bin/env python3
"""One Loop level of a triangle mesh (default ../shared/meshes/igea_loop1.ply, 1.07 M
triangles) with this crate and with libigl's `igl.loop`, interleaved in one run: each round
times this crate (the example `loop_timing`, libigl's Warren weights, median of 3 in one
process, reading excluded) and then libigl (one call, reading excluded), with the load
average before each. Prints one JSON document with every round, the medians and the ratio.

    cargo build --release -p egregium-subdivision --example loop_timing
    OMP_NUM_THREADS=1 ~/.cache/peers-venv/bin/python crates/egregium-subdivision/benches/time_loop_peers.py [MESH] [--rounds 5]
"""
import json
import os
import statistics
import subprocess
import sys
import time

import igl

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..", "..")
EXAMPLE = os.path.join(ROOT, "target", "release", "examples", "loop_timing")


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    rounds = 5
    if "--rounds" in sys.argv:
        rounds = int(sys.argv[sys.argv.index("--rounds") + 1])
        args = [a for a in args if a != str(rounds)]
    mesh = args[0] if args else os.path.join(ROOT, "..", "shared", "meshes", "igea_loop1.ply")
    V, F = igl.read_triangle_mesh(mesh)
    out = {"mesh": os.path.basename(mesh), "n_faces": int(F.shape[0]), "rounds": []}
    for r in range(rounds):
        load_ours = os.getloadavg()[0]
        line = subprocess.run([EXAMPLE, mesh, "3"], check=True, capture_output=True, text=True).stdout.split()
        ours = float(line[1])
        load_igl = os.getloadavg()[0]
        t = time.perf_counter()
        V2, F2 = igl.loop(V, F)
        theirs = time.perf_counter() - t
        assert F2.shape[0] == 4 * F.shape[0]
        out["rounds"].append({"egregium_s": ours, "libigl_s": theirs, "load_before_egregium": load_ours,
                              "load_before_libigl": load_igl, "ratio": theirs / ours})
        print(f"round {r}: egregium {ours:.3f} s (load {load_ours:.1f}), libigl {theirs:.3f} s (load {load_igl:.1f}), {theirs / ours:.1f}x", file=sys.stderr)
    e = statistics.median(x["egregium_s"] for x in out["rounds"])
    l = statistics.median(x["libigl_s"] for x in out["rounds"])
    out["median_egregium_s"], out["median_libigl_s"] = e, l
    out["median_ratio"] = statistics.median(x["ratio"] for x in out["rounds"])
    out["ratio_of_medians"] = l / e
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
