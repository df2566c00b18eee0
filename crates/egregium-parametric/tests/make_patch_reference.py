#!/usr/bin/env python3
"""Reference values for the tensor-product B-spline and NURBS surfaces of egregium-parametric,
computed by geomdl (NURBS-Python) 5.x, written to tests/data/reference/patches_geomdl.json.

    ~/.cache/peers-venv/bin/python crates/egregium-parametric/tests/make_patch_reference.py

Random control nets (fixed seeds), clamped and unclamped knot vectors (with a double interior
knot), random weights for the rational cases; at each sample (u, v) every partial derivative
S_{k,l} with k + l <= 2 (geomdl's `derivatives(u, v, order=2)`; rational ones by its
quotient rule). The samples are random points of the domain, its corners and points on
knot lines. CI has no Python: the JSON is committed and the Rust test reads it."""
import json, os, random
from geomdl import BSpline, NURBS

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "data", "reference", "patches_geomdl.json")


def clamped(p, n, rng, double=False):
    inner = sorted(rng.uniform(0.05, 0.95) for _ in range(n - p - 1))
    if double and len(inner) >= 2:
        inner[1] = inner[0]
    return [0.0] * (p + 1) + inner + [1.0] * (p + 1)


def case(name, pu, pv, nu, nv, seed, rational=False, unclamped=False, double=False):
    rng = random.Random(seed)
    if unclamped:
        # Uniform knots i/(m−1) (geomdl wants them in [0, 1]); the domain is [k_p, k_n].
        ku = [i / (nu + pu) for i in range(nu + pu + 1)]
        kv = [i / (nv + pv) for i in range(nv + pv + 1)]
    else:
        ku, kv = clamped(pu, nu, rng, double), clamped(pv, nv, rng)
    ctrl = [[rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)] for _ in range(nu * nv)]
    w = [rng.uniform(0.5, 2.0) for _ in range(nu * nv)] if rational else [1.0] * (nu * nv)
    s = NURBS.Surface() if rational else BSpline.Surface()
    s.degree_u, s.degree_v = pu, pv
    s.ctrlpts_size_u, s.ctrlpts_size_v = nu, nv
    if rational:
        s.ctrlptsw = [[c[0] * wi, c[1] * wi, c[2] * wi, wi] for c, wi in zip(ctrl, w)]
    else:
        s.ctrlpts = ctrl
    s.knotvector_u, s.knotvector_v = ku, kv
    (u0, u1), (v0, v1) = (ku[pu], ku[nu]), (kv[pv], kv[nv])
    uv = [(rng.uniform(u0, u1), rng.uniform(v0, v1)) for _ in range(24)]
    uv += [(u0, v0), (u1, v0), (u0, v1), (u1, v1)]
    uv += [(ku[pu + 1], rng.uniform(v0, v1)), (rng.uniform(u0, u1), kv[pv + 1])]
    samples = []
    for (u, v) in uv:
        d = s.derivatives(u, v, order=2)
        samples.append({"u": u, "v": v,
                        "skl": {f"{k}{l}": d[k][l] for k in range(3) for l in range(3) if k + l <= 2}})
    return {"name": name, "degree": [pu, pv], "n": [nu, nv], "knots_u": ku, "knots_v": kv,
            "control": ctrl, "weights": w if rational else None, "samples": samples}


def main():
    import geomdl
    cases = [
        case("bspline_3x3_clamped", 3, 3, 8, 8, 1),
        case("bspline_2x4_double_knot", 2, 4, 6, 7, 2, double=True),
        case("bspline_3x3_unclamped", 3, 3, 6, 5, 3, unclamped=True),
        case("bspline_1x5", 1, 5, 3, 6, 4),
        case("nurbs_3x2", 3, 2, 6, 4, 5, rational=True),
        case("nurbs_2x2_double_knot", 2, 2, 5, 5, 6, rational=True, double=True),
    ]
    with open(OUT, "w") as f:
        json.dump({"generator": "geomdl " + geomdl.__version__, "cases": cases}, f, indent=0)
        f.write("\n")
    print("wrote", OUT, sum(len(c["samples"]) for c in cases), "samples")


if __name__ == "__main__":
    main()
