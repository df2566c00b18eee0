#!/usr/bin/env python3
"""Throughput of `egregium batch` (issue 20): meshes per second on N small meshes with
`--analysis info`, at --jobs 1 and --jobs 2, against

- the single-process rate: one `egregium batch-worker --analysis info` (the worker the
  batch runs, without the batch around it) given every path on stdin at once, i.e. the
  in-process loop of read + diagnose + JSON, with nothing isolated, no hashing, no round
  trips (the sum of the records' `seconds`, the work alone, is printed too);
- a fresh `egregium info --json FILE` process per mesh (what a shell loop does);
- a trimesh loop in one Python process doing the same diagnosis (counts, edges, components,
  boundary edges, Euler characteristic, watertight, winding, area, volume, centroid,
  bounding box, degenerate and duplicate faces).

The per-mesh isolation overhead is (batch --jobs 1 wall time - single-process wall time) / N.
Each configuration runs ROUNDS times, interleaved; the medians are reported, with the load
average before and after (the machine is shared).

Usage, from the repository root, after `cargo build --release -p egregium-cli`:
    python3 bench/batch_bench.py [--n 1000] [--rounds 3] [--trimesh-python PY]
"""

import argparse
import json
import math
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXE = os.path.join(ROOT, "target", "release", "egregium")

TRIMESH_LOOP = r"""
import sys, time, json
import numpy as np
import trimesh
paths = [l.rstrip("\n") for l in open(sys.argv[1])]
t = time.perf_counter()
out = []
for p in paths:
    try:
        m = trimesh.load(p, process=False, force="mesh")
        f = m.faces
        e = m.edges_sorted
        uniq, counts = np.unique(e, axis=0, return_counts=True)
        d = {
            "n_vertices": len(m.vertices), "n_faces": len(f), "n_edges": len(uniq),
            "n_boundary_edges": int((counts == 1).sum()),
            "n_nonmanifold_edges": int((counts > 2).sum()),
            "n_components": len(trimesh.graph.connected_components(m.face_adjacency, nodes=np.arange(len(f)))),
            "euler_characteristic": int(m.euler_number),
            "is_watertight": bool(m.is_watertight),
            "is_winding_consistent": bool(m.is_winding_consistent),
            "surface_area": float(m.area), "volume": float(m.volume),
            "centroid": m.center_mass.tolist() if m.is_watertight else m.centroid.tolist(),
            "bbox": m.bounds.tolist(),
            "n_faces_zero_area": int((m.area_faces == 0).sum()),
            "n_duplicate_faces": int(len(f) - len(np.unique(np.sort(f, axis=1), axis=0))),
        }
        out.append(d)
    except Exception as ex:
        out.append({"error": str(ex)})
print(json.dumps({"seconds": time.perf_counter() - t, "n": len(out)}))
"""


def sphere_obj(path, rng):
    """A UV sphere of random resolution (200 to 3 200 triangles), scaled and moved."""
    nu, nv = rng.randint(10, 40), rng.randint(10, 40)
    s, dx = 10 ** rng.uniform(-3, 3), rng.uniform(-100, 100)
    lines = []
    for i in range(1, nv):
        th = math.pi * i / nv
        for j in range(nu):
            ph = 2 * math.pi * j / nu
            lines.append("v %.9g %.9g %.9g" % (s * math.sin(th) * math.cos(ph) + dx,
                                              s * math.sin(th) * math.sin(ph), s * math.cos(th)))
    n = len(lines)
    lines.append("v 0 0 %.9g" % s)
    lines.append("v 0 0 %.9g" % -s)
    # (the poles are not moved by dx: a few meshes are then slightly odd, as real ones are)
    top, bot = n + 1, n + 2
    idx = lambda i, j: (i - 1) * nu + (j % nu) + 1
    for j in range(nu):
        lines.append("f %d %d %d" % (top, idx(1, j), idx(1, j + 1)))
        lines.append("f %d %d %d" % (bot, idx(nv - 1, j + 1), idx(nv - 1, j)))
    for i in range(1, nv - 1):
        for j in range(nu):
            a, b, c, d = idx(i, j), idx(i, j + 1), idx(i + 1, j + 1), idx(i + 1, j)
            lines.append("f %d %d %d" % (a, d, c))
            lines.append("f %d %d %d" % (a, c, b))
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def load():
    return " ".join(open("/proc/loadavg").read().split()[:3])


def cpu():
    """CPU seconds (user + system) of the waited-for children so far."""
    import resource
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


CPU = {}


def timed(cmd, key=None, **kw):
    c, t = cpu(), time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, **kw)
    if key:
        CPU.setdefault(key, []).append(cpu() - c)
    return time.perf_counter() - t


def single_process(paths):
    """One worker, every path written to its stdin at once (no round trips), the answers
    read back: the in-process loop of read + diagnose + JSON, nothing isolated."""
    import threading
    c, t = cpu(), time.perf_counter()
    p = subprocess.Popen([EXE, "batch-worker", "--analysis", "info"], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, text=True)

    def feed():
        p.stdin.write("".join(json.dumps(path) + "\n" for path in paths))
        p.stdin.close()

    th = threading.Thread(target=feed)
    th.start()
    work = sum(json.loads(line)["seconds"] for line in p.stdout)
    th.join()
    p.wait()
    CPU.setdefault("single", []).append(cpu() - c)
    return time.perf_counter() - t, work


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--trimesh-python", default=os.path.expanduser("~/.cache/peers-venv/bin/python"))
    ap.add_argument("--per-process-sample", type=int, default=200,
                    help="meshes timed for the process-per-mesh loop (scaled to N)")
    a = ap.parse_args()
    if not os.path.exists(EXE):
        sys.exit("build first: cargo build --release -p egregium-cli")
    tmp = tempfile.mkdtemp(prefix="egregium-batch-bench-")
    try:
        rng = random.Random(20)
        mesh_dir = os.path.join(tmp, "meshes")
        os.makedirs(mesh_dir)
        paths = []
        for i in range(a.n):
            p = os.path.join(mesh_dir, "m%04d.obj" % i)
            sphere_obj(p, rng)
            paths.append(p)
        listing = os.path.join(tmp, "list.txt")
        with open(listing, "w") as fh:
            fh.write("\n".join(paths) + "\n")
        tri = sum(1 for p in paths for l in open(p) if l.startswith("f "))
        mb = sum(os.path.getsize(p) for p in paths) / 1e6
        print("# %d meshes, %d triangles in all (%.0f mean), %.1f MB of OBJ; %d CPUs"
              % (a.n, tri, tri / a.n, mb, os.cpu_count()))
        res = {k: [] for k in ["single", "work", "jobs1", "jobs2", "process", "trimesh"]}
        load_before = load()
        for r in range(a.rounds):
            w, work = single_process(paths)
            res["single"].append(w)
            res["work"].append(work)
            for j in (1, 2):
                out = os.path.join(tmp, "out-%d-%d" % (r, j))
                res["jobs%d" % j].append(timed([EXE, "batch", listing, "-o", out, "--jobs", str(j)],
                                                 key="jobs%d" % j))
                recs = sum(1 for f in os.listdir(out) if f.startswith("part-")
                           for _ in open(os.path.join(out, f)))
                assert recs == a.n, (recs, a.n)
                shutil.rmtree(out)
            sample = paths[: a.per_process_sample]
            t = time.perf_counter()
            for p in sample:
                subprocess.run([EXE, "info", "--json", p], check=True, stdout=subprocess.DEVNULL)
            res["process"].append((time.perf_counter() - t) * a.n / len(sample))
            if os.path.exists(a.trimesh_python):
                loop = os.path.join(tmp, "loop.py")
                open(loop, "w").write(TRIMESH_LOOP)
                o = subprocess.run([a.trimesh_python, loop, listing], check=True,
                                   capture_output=True, text=True)
                res["trimesh"].append(json.loads(o.stdout.strip().splitlines()[-1])["seconds"])
        load_after = load()
        med = {k: statistics.median(v) for k, v in res.items() if v}
        rate = {k: a.n / v for k, v in med.items()}
        print("# load average before %s, after %s; medians of %d interleaved rounds"
              % (load_before, load_after, a.rounds))
        print()
        print("| configuration | wall time | meshes/s | vs single process |")
        print("|---|---:|---:|---:|")
        rows = [
            ("single process (one worker, every path on its stdin at once, no isolation)", "single"),
            ("`batch --jobs 1`", "jobs1"),
            ("`batch --jobs 2`", "jobs2"),
            ("`egregium info --json` process per mesh (%d timed, scaled)" % a.per_process_sample, "process"),
            ("trimesh 5 loop, one Python process", "trimesh"),
        ]
        for label, k in rows:
            if k in med:
                print("| %s | %.2f s | %.0f | %.2f× |" % (label, med[k], rate[k], rate[k] / rate["single"]))
        print()
        over = (med["jobs1"] - med["single"]) / a.n * 1e3
        print("- work inside the worker (sum of the records' `seconds`): %.2f s, %.3f ms a mesh"
              % (med["work"], med["work"] / a.n * 1e3))
        print("- isolation overhead, (`--jobs 1` - single process) / N: %.3f ms a mesh" % over)
        # Ratios within each round (its runs saw about the same load), then their median
        # and range: the load moves more between rounds than within one.
        def per_round(f):
            v = sorted(f(r) for r in range(a.rounds))
            return "%.2f (rounds: %s)" % (statistics.median(v), ", ".join("%.2f" % x for x in v))
        sr = lambda r: res["single"][r]
        print("- `--jobs 1` / single-process rate: %s (target ≥ 0.8)"
              % per_round(lambda r: sr(r) / res["jobs1"][r]))
        print("- `--jobs 2` / (2 × single-process rate): %s (target ≥ 0.8)"
              % per_round(lambda r: sr(r) / res["jobs2"][r] / 2))
        print("- `--jobs 2` / `--jobs 1`: %s" % per_round(lambda r: res["jobs1"][r] / res["jobs2"][r]))
        cpu_med = {k: statistics.median(v) for k, v in CPU.items()}
        print("- CPU time (user + system, every process), ms a mesh: single process %.3f, "
              "`--jobs 1` %.3f, `--jobs 2` %.3f; the isolation's CPU cost: %.3f ms a mesh"
              % (cpu_med["single"] / a.n * 1e3, cpu_med["jobs1"] / a.n * 1e3,
                 cpu_med["jobs2"] / a.n * 1e3, (cpu_med["jobs1"] - cpu_med["single"]) / a.n * 1e3))
        print("- isolation overhead per round, ms a mesh: %s"
              % per_round(lambda r: (res["jobs1"][r] - sr(r)) / a.n * 1e3))
        if "trimesh" in med:
            print("- `--jobs 1` / trimesh loop: %s; `--jobs 2` / trimesh loop: %s (target ≥ 5)"
                  % (per_round(lambda r: res["trimesh"][r] / res["jobs1"][r]),
                     per_round(lambda r: res["trimesh"][r] / res["jobs2"][r])))
        print(json.dumps({"medians_s": med, "rounds": res, "cpu_s": CPU, "load_before": load_before,
                          "load_after": load_after}))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
