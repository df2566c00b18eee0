"""egregium's Python package against libigl and potpourri3d on one mesh, in one process,
the calls interleaved round by round (issue 19's speed targets), plus the same Rust calls
(`time_ops`) between rounds for the binding overhead.

Run with the peers venv's Python (libigl, potpourri3d; Python 3.11, NumPy 2.4.6) and the
egregium wheel installed beside it without touching that venv:

    pip install --no-deps --target /tmp/egregium-bench dist/egregium-*.whl
    PYTHONPATH=/tmp/egregium-bench ~/.cache/peers-venv/bin/python bench/python_peers.py \\
        ../shared/meshes/igea_loop1.ply --rounds 5 [--time-ops target/release/examples/time_ops]

Prints one JSON object: per operation the median and minimum seconds over the rounds, the
ratios peer / egregium, the load average before and after every round.
"""

import argparse
import json
import os
import statistics
import subprocess
import time

import numpy as np

import egregium
import igl
import potpourri3d as pp3d


def timed(f):
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--curvature-rounds", type=int, default=2)
    ap.add_argument("--time-ops", default=None, help="the time_ops example, for the Rust side")
    ap.add_argument("--time-ops-runs", type=int, default=3, help="runs per round (min taken)")
    args = ap.parse_args()

    times = {}
    loads = []

    def add(name, seconds):
        times.setdefault(name, []).append(seconds)

    for r in range(args.rounds):
        loads.append(("before", r, os.getloadavg()[0]))
        # reading: the file to arrays
        t, mesh = timed(lambda: egregium.read(args.mesh))
        add("read/egregium", t)
        t, (V, F) = timed(lambda: igl.read_triangle_mesh(args.mesh))
        add("read/igl.read_triangle_mesh", t)
        t, _ = timed(lambda: (mesh.vertices, mesh.faces))
        add("read/egregium .vertices+.faces (first access)", t)
        V = np.ascontiguousarray(V, dtype=np.float64)
        F = np.ascontiguousarray(F, dtype=np.int64)

        # cotangent Laplacian + mass matrix from the arrays (the half-edge build included)
        def ours():
            m = egregium.Mesh(V, F)
            return egregium.cotan_laplacian(m), egregium.mass_matrix(m)

        t, (L, M) = timed(ours)
        add("L+M/egregium (Mesh from arrays)", t)
        t, (Li, Mi) = timed(
            lambda: (igl.cotmatrix(V, F), igl.massmatrix(V, F, igl.MASSMATRIX_TYPE_VORONOI))
        )
        add("L+M/igl.cotmatrix+massmatrix", t)
        if r == 0:
            # the same matrices up to libigl's sign and rounding
            err = abs(L + Li).max() / abs(Li).max()
            merr = abs(M.diagonal() - Mi.diagonal()).max() / Mi.diagonal().max()
            times["check/L rel err vs igl"] = [float(err)]
            times["check/M rel err vs igl"] = [float(merr)]

        # heat method: set-up, then one query from vertex 0
        t, solver = timed(lambda: egregium.HeatGeodesics(egregium.Mesh(V, F)))
        add("heat setup/egregium", t)
        t, pp = timed(lambda: pp3d.MeshHeatMethodDistanceSolver(V, F))
        add("heat setup/pp3d.MeshHeatMethodDistanceSolver", t)
        t, _ = timed(lambda: solver.distance(0))
        add("heat query/egregium", t)
        t, _ = timed(lambda: pp.compute_distance(0))
        add("heat query/pp3d", t)

        if r < args.curvature_rounds:
            t, _ = timed(lambda: egregium.curvature(mesh))
            add("curvature/egregium", t)
            t, _ = timed(lambda: igl.principal_curvature(V, F))
            add("curvature/igl.principal_curvature", t)

        if args.time_ops:
            out = subprocess.run(
                [args.time_ops, "--runs", str(args.time_ops_runs), args.mesh], capture_output=True, text=True, check=True
            ).stdout
            ops = json.loads(out)["ops"]
            add("rust/read", ops["read"]["min_s"])
            add("rust/curvatures_all", ops["curvatures_all"]["min_s"])
            add("rust/geodesic_heat_precompute", ops["geodesic_heat_precompute"]["min_s"])
        loads.append(("after", r, os.getloadavg()[0]))

    summary = {
        k: {"median_s": statistics.median(v), "min_s": min(v), "n": len(v)} for k, v in times.items()
    }
    ratio = {}
    for op, peer in [
        ("read", "igl.read_triangle_mesh"),
        ("L+M", "igl.cotmatrix+massmatrix"),
        ("heat setup", "pp3d.MeshHeatMethodDistanceSolver"),
        ("heat query", "pp3d"),
        ("curvature", "igl.principal_curvature"),
    ]:
        ours = next((v for k, v in summary.items() if k.startswith(op + "/egregium")), None)
        theirs = summary.get(f"{op}/{peer}")
        if ours and theirs:
            ratio[f"{op}: {peer} / egregium"] = {
                "median": theirs["median_s"] / ours["median_s"],
                "min": theirs["min_s"] / ours["min_s"],
            }
    for op, rust in [("read", "read"), ("curvature", "curvatures_all")]:
        ours = summary.get(f"{op}/egregium")
        r = summary.get(f"rust/{rust}")
        if ours and r:
            ratio[f"{op}: python / rust (binding overhead)"] = {"min": ours["min_s"] / r["min_s"]}
    print(
        json.dumps(
            {
                "mesh": args.mesh,
                "egregium": egregium.__version__,
                "igl": getattr(igl, "__version__", "?"),
                "rounds": args.rounds,
                "summary": summary,
                "ratios": ratio,
                "load_average_1min": loads,
            },
            indent=1,
        )
    )


if __name__ == "__main__":
    main()
