#!/usr/bin/env python3
"""Reference values and timings of egregium's RBF interpolation against SciPy's
`RBFInterpolator` (issue 16).

Without arguments, writes into crates/egregium-implicit/tests/data/: rbf_centres.npy (300
random centres in the unit cube), rbf_values.npy (f = sin 3x + y² − z/2 there),
rbf_queries.npy (200 points) and rbf_scipy_<kernel>.npy, SciPy's interpolant at the
queries for linear, cubic, thin_plate_spline, gaussian (ε = 2) and multiquadric (ε = 1.5),
each with the degree-1 polynomial. With --time N, times SciPy's fit of N centres (cubic,
degree 1) and the evaluation at 10 000 points, median of 3 interleaved rounds, and
egregium's when the wheel is on the path:

    pip install --no-deps --target /tmp/egregium-bench egregium-*.whl
    PYTHONPATH=/tmp/egregium-bench ~/.cache/peers-venv/bin/python bench/rbf_peers.py --time 4000
"""

import argparse
import os
import statistics
import time

import numpy as np
from scipy.interpolate import RBFInterpolator

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "crates", "egregium-implicit", "tests", "data")
KERNELS = {
    "linear": {},
    "cubic": {},
    "thin_plate_spline": {},
    "gaussian": {"epsilon": 2.0},
    "multiquadric": {"epsilon": 1.5},
}


def f(p):
    return np.sin(3 * p[:, 0]) + p[:, 1] ** 2 - 0.5 * p[:, 2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--time", type=int)
    a = ap.parse_args()
    rng = np.random.default_rng(16)
    if a.time:
        c = rng.uniform(size=(a.time, 3))
        q = rng.uniform(size=(10000, 3))
        try:
            import egregium
        except ImportError:
            egregium = None
        times = {"scipy": ([], []), "egregium": ([], [])}
        for _ in range(3):  # interleaved rounds
            t = time.perf_counter()
            r = RBFInterpolator(c, f(c), kernel="cubic", degree=1)
            times["scipy"][0].append(time.perf_counter() - t)
            t = time.perf_counter()
            want = r(q)
            times["scipy"][1].append(time.perf_counter() - t)
            if egregium is None:
                continue
            t = time.perf_counter()
            e = egregium.rbf_fit(c, f(c), kernel="cubic")
            times["egregium"][0].append(time.perf_counter() - t)
            t = time.perf_counter()
            got = e(q)
            times["egregium"][1].append(time.perf_counter() - t)
            diff = float(np.abs(got - want).max())
        for name, (fits, evals) in times.items():
            if fits:
                print(f"{name} {a.time} centres cubic: fit {statistics.median(fits):.3f} s, "
                      f"10000 evaluations {statistics.median(evals):.3f} s")
        if egregium is not None:
            print(f"largest difference at the 10000 points: {diff:.2e}; load {os.getloadavg()[0]:.2f}")
        return
    c = rng.uniform(size=(300, 3))
    v = f(c)
    q = rng.uniform(size=(200, 3))
    np.save(os.path.join(OUT, "rbf_centres.npy"), c)
    np.save(os.path.join(OUT, "rbf_values.npy"), v)
    np.save(os.path.join(OUT, "rbf_queries.npy"), q)
    for name, kw in KERNELS.items():
        r = RBFInterpolator(c, v, kernel=name, degree=1, **kw)
        np.save(os.path.join(OUT, f"rbf_scipy_{name}.npy"), r(q))
    print("written", OUT)


if __name__ == "__main__":
    main()
