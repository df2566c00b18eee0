#!/usr/bin/env python3
"""The peers' side of the patch benchmark, on the surface of benches/patch_eval.rs (the 8 x 8
net (i, j, sin i cos j), clamped knots 0 0 0 0 .2 .4 .6 .8 1 1 1 1): splipy's vectorised
evaluation on a 1000 x 1000 grid (points; points + first derivatives: three calls) and
geomdl's on 200 x 200 (points; points + first derivatives through `derivatives(order=1)` at
each point, 100 x 100), single thread, median of runs, in seconds per point as well.

    OMP_NUM_THREADS=1 ~/.cache/peers-venv/bin/python crates/egregium-parametric/benches/time_patch_peers.py

Run right after `cargo bench -p egregium-parametric --bench patch_eval` so that the
numbers come from one run on one machine state."""
import json, time
import numpy as np


def med(f, runs):
    t = []
    for _ in range(runs):
        s = time.perf_counter(); f(); t.append(time.perf_counter() - s)
    return sorted(t)[len(t) // 2]


def main():
    ctrl = [[float(i), float(j), float(np.sin(i) * np.cos(j))] for i in range(8) for j in range(8)]
    import splipy
    b = splipy.BSplineBasis(4, [0, 0, 0, 0, .2, .4, .6, .8, 1, 1, 1, 1])
    sp = splipy.Surface(b, b, np.array(ctrl))
    u = np.linspace(0, 1, 1000)
    res = {}
    res["splipy_points_1000x1000"] = med(lambda: sp(u, u), 7)
    res["splipy_points_du_dv_1000x1000"] = med(lambda: (sp(u, u), sp.derivative(u, u, d=(1, 0)), sp.derivative(u, u, d=(0, 1))), 7)
    from geomdl import BSpline, utilities
    srf = BSpline.Surface(); srf.degree_u = 3; srf.degree_v = 3
    srf.set_ctrlpts(ctrl, 8, 8)
    srf.knotvector_u = [0, 0, 0, 0, .2, .4, .6, .8, 1, 1, 1, 1]; srf.knotvector_v = srf.knotvector_u
    srf.sample_size = 200
    # evalpts is cached: reset it so that every run evaluates.
    res["geomdl_points_200x200"] = med(lambda: (srf.reset(evalpts=True), srf.evalpts), 3)
    g = np.linspace(0, 1, 100)
    res["geomdl_points_du_dv_100x100"] = med(lambda: [srf.derivatives(a, c, order=1) for a in g for c in g], 3)
    per = {"splipy_points_1000x1000": 1e6, "splipy_points_du_dv_1000x1000": 1e6,
           "geomdl_points_200x200": 4e4, "geomdl_points_du_dv_100x100": 1e4}
    for k, v in res.items():
        print("%-32s %10.4f s  %8.1f ns/point" % (k, v, v / per[k] * 1e9))
    print(json.dumps(res))


if __name__ == "__main__":
    main()
