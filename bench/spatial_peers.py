#!/usr/bin/env python3
"""Time egregium-spatial against its peers on the same data, interleaved, in one run.

    ~/.cache/peers-venv/bin/python bench/spatial_peers.py [--rounds 5] [--cpu 0]

- k nearest: scipy `cKDTree` (workers=1) against `KdTree::k_nearest_batch`, k = 10,
  1 M uniform random points in the unit cube, 100 k uniform queries (numpy seed 0).
- closest point: libigl `AABB.init` + `AABB.squared_distance` against `TriangleBvh`, on
  bunny_ascii.ply, 100 k queries in its box enlarged by 10 % per side (the queries of
  ../shared/peers/timings_wave2.py's signed distance).
- first ray hit: Embree 4 (embreex, float32, `run(..., output=1)`) and libigl
  `AABB.intersect_ray_first` (on 10 k rays only: it is slow) against `TriangleBvh::first_hit`,
  igea_loop1.ply (1.07 M triangles), 1 M rays from a sphere around the mesh towards its
  centre with a little jitter (timings_wave2.py's rays, 300 k of them here).

Times are the CPU time of the pinned thread (Rust: /proc/thread-self/schedstat; Python:
time.process_time, all its threads), which a loaded machine inflates far less than wall time; wall times are
printed too. Each round runs every tool once, in a fixed order, so that the machine's load (2 shared
cores) hits all of them alike; the ratio is taken within a round and the range of the
rounds' ratios is reported. Every process is pinned to one CPU (`taskset -c CPU`), so
Embree's and scipy's threads cannot help them. Results are checked: the k nearest
distances equal scipy's to 1e-12 and the indices where there is no tie, the closest
distances equal libigl's to 1e-12 of the box diagonal, the hits' t Embree's to 1e-4
(Embree works in float32).
"""
import argparse, json, os, subprocess, sys, tempfile, time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(os.path.dirname(ROOT), "shared", "meshes")
EXE = os.path.join(ROOT, "target", "release", "examples", "spatial_timing")


def ours(args, cpu):
    out = subprocess.run(["taskset", "-c", str(cpu), EXE] + args, check=True, text=True,
                         capture_output=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def peer(code, cpu, tmp):
    """Runs a peer snippet in a fresh pinned process; it prints one JSON line."""
    path = os.path.join(tmp, "peer.py")
    with open(path, "w") as f:
        f.write(code)
    out = subprocess.run(["taskset", "-c", str(cpu), sys.executable, path], check=True,
                         text=True, capture_output=True,
                         env=dict(os.environ, OMP_NUM_THREADS="1")).stdout
    return json.loads(out.strip().splitlines()[-1])


PRELUDE = """
import json, time, numpy as np
def now(): return np.array([time.perf_counter(), time.process_time()])
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--cpu", type=int, default=0)
    ap.add_argument("--rays", type=int, default=300_000)
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "egregium-spatial", "--example",
                    "spatial_timing"], cwd=ROOT, check=True)
    import igl
    tmp = tempfile.mkdtemp(prefix="egregium_spatial_")
    f = lambda n: os.path.join(tmp, n)
    rng = np.random.default_rng(0)
    rng.random((1_000_000, 3)).tofile(f("points.f64"))
    rng.random((100_000, 3)).tofile(f("queries.f64"))
    bunny = os.path.join(MESHES, "bunny_ascii.ply")
    igea = os.path.join(MESHES, "igea_loop1.ply")
    bV, bF = igl.read_triangle_mesh(bunny)
    lo, hi = bV.min(0), bV.max(0)
    Q = lo + (hi - lo) * np.random.default_rng(0).random((100_000, 3)) * 1.2 - (hi - lo) * 0.1
    Q.tofile(f("closest.f64"))
    V, F = igl.read_triangle_mesh(igea)
    r1 = np.random.default_rng(1)
    n = a.rays
    c = V.mean(0); r = float(np.linalg.norm(V.max(0) - V.min(0)))
    d = r1.normal(size=(n, 3)); d /= np.linalg.norm(d, axis=1)[:, None]
    o = c + d * r; dirs = -d + 0.05 * r1.normal(size=(n, 3))
    # float32 for Embree; the same (rounded) rays for everyone
    o = o.astype(np.float32).astype(np.float64); dirs = dirs.astype(np.float32).astype(np.float64)
    np.hstack([o, dirs]).tofile(f("rays.f64"))

    knn_peer = PRELUDE + f"""
from scipy.spatial import cKDTree
P = np.fromfile({f('points.f64')!r}).reshape(-1, 3); Q = np.fromfile({f('queries.f64')!r}).reshape(-1, 3)
t = now(); tree = cKDTree(P); b = now() - t
t = now(); d, i = tree.query(Q, k=10, workers=1); q = now() - t
np.save({f('scipy_i.npy')!r}, i); np.save({f('scipy_d.npy')!r}, d)
print(json.dumps({{"build": list(b), "query": list(q)}}))
"""
    closest_peer = PRELUDE + f"""
import igl
V, F = igl.read_triangle_mesh({bunny!r}); Q = np.fromfile({f('closest.f64')!r}).reshape(-1, 3)
t = now(); tree = igl.AABB(); tree.init(V, F); b = now() - t
t = now(); d2, i, c = tree.squared_distance(V, F, Q); q = now() - t
np.save({f('igl_d2.npy')!r}, d2)
print(json.dumps({{"build": list(b), "query": list(q)}}))
"""
    embree_peer = PRELUDE + f"""
import igl
from embreex import rtcore_scene as rtcs
from embreex.mesh_construction import TriangleMesh as ETM
V, F = igl.read_triangle_mesh({igea!r}); R = np.fromfile({f('rays.f64')!r}).reshape(-1, 6)
o = R[:, :3].astype(np.float32); d = R[:, 3:].astype(np.float32)
T = V[F].astype(np.float32)
t = now(); s = rtcs.EmbreeScene(); ETM(s, T); s.run(o[:1], d[:1]); b = now() - t
t = now(); res = s.run(o, d, output=1); q = now() - t
np.save({f('embree_t.npy')!r}, np.where(res['geomID'] >= 0, res['tfar'], np.inf))
print(json.dumps({{"build": list(b), "query": list(q)}}))
"""
    igl_ray_peer = PRELUDE + f"""
import igl
V, F = igl.read_triangle_mesh({igea!r}); R = np.fromfile({f('rays.f64')!r}).reshape(-1, 6)[:10000]
t = now(); tree = igl.AABB(); tree.init(V, F); b = now() - t
t = now(); tree.intersect_ray_first(V, F, R[:, :3].copy(), R[:, 3:].copy()); q = now() - t
print(json.dumps({{"build": list(b), "query": list(q)}}))
"""
    ops = [
        ("knn10 1M pts, 100k q", "scipy cKDTree", lambda: ours(
            ["knn", f("points.f64"), f("queries.f64"), "10", "1", f("ours_i.u32")], a.cpu),
         lambda: peer(knn_peer, a.cpu, tmp)),
        ("closest point bunny, 100k q", "libigl AABB", lambda: ours(
            ["closest", bunny, f("closest.f64"), "1", f("ours_d2.f64")], a.cpu),
         lambda: peer(closest_peer, a.cpu, tmp)),
        (f"first hit igea_loop1, {n // 1000}k rays", "Embree 4 (f32)", lambda: ours(
            ["rays", igea, f("rays.f64"), "1", f("ours_t.f64")], a.cpu),
         lambda: peer(embree_peer, a.cpu, tmp)),
    ]
    rounds = {name: [] for name, *_ in ops}
    print(f"load average before: {os.getloadavg()}", flush=True)
    for rd in range(a.rounds):
        for name, pname, us, them in ops:
            u = us(); p = them()
            rounds[name].append((u, p))
            print(f"round {rd}: {name}: ours build {u['build'][0][1]:.3f} s query {u['query'][0][1]:.3f} s"
                  f" (wall {u['build'][0][0]:.3f} + {u['query'][0][0]:.3f}) | {pname} build "
                  f"{p['build'][1]:.3f} s query {p['query'][1]:.3f} s (wall {p['build'][0]:.3f} + "
                  f"{p['query'][0]:.3f}); load {os.getloadavg()[0]:.2f}", flush=True)
    igl_ray = peer(igl_ray_peer, a.cpu, tmp)
    print(f"libigl AABB.intersect_ray_first, 10k rays: build {igl_ray['build'][1]:.3f} s "
          f"query {igl_ray['query'][1]:.3f} s CPU (per ray {igl_ray['query'][1] / 1e4 * 1e6:.1f} µs)")
    print(f"load average after: {os.getloadavg()}")

    # checks
    oi = np.fromfile(f("ours_i.u32"), dtype=np.uint32).reshape(-1, 10)
    si = np.load(f("scipy_i.npy")); sd = np.load(f("scipy_d.npy"))
    P = np.fromfile(f("points.f64")).reshape(-1, 3); Qk = np.fromfile(f("queries.f64")).reshape(-1, 3)
    od = np.sqrt(((P[oi] - Qk[:, None, :]) ** 2).sum(-1))
    print(f"knn: max |our distance − scipy's| = {np.abs(od - sd).max():.2e}; "
          f"rows with the same indices: {(oi == si).all(1).mean() * 100:.3f} %")
    d2 = np.fromfile(f("ours_d2.f64")); id2 = np.load(f("igl_d2.npy"))
    diag = float(np.linalg.norm(hi - lo))
    print(f"closest: max |our distance − libigl's| / diagonal = "
          f"{np.abs(np.sqrt(d2) - np.sqrt(id2)).max() / diag:.2e}")
    ot = np.fromfile(f("ours_t.f64")); et = np.load(f("embree_t.npy"))
    both = np.isfinite(ot) & np.isfinite(et)
    agree = (np.isfinite(ot) == np.isfinite(et)).mean()
    print(f"rays: hit/miss agree on {agree * 100:.3f} %, hits {np.isfinite(ot).mean() * 100:.1f} %; "
          f"|t − t_embree| ≤ 1e-4·diag on {(np.abs(ot[both] - et[both]) <= 1e-4 * r).mean() * 100:.3f} % of common hits")

    print("\nCPU seconds of the pinned thread (wall time waits for the other engineers' jobs):")
    print("\n| operation | peer | ours build + query (s), range | peer build + query (s), range | peer / ours (query), range | peer / ours (build + query), range |")
    print("|---|---|---|---|---|---|")
    for name, pname, *_ in ops:
        rs = rounds[name]
        ob = [u['build'][0][1] for u, _ in rs]; oq = [u['query'][0][1] for u, _ in rs]
        pb = [p['build'][1] for _, p in rs]; pq = [p['query'][1] for _, p in rs]
        rq = [p / o for p, o in zip(pq, oq)]
        rt = [(b1 + q1) / (b0 + q0) for b0, q0, b1, q1 in zip(ob, oq, pb, pq)]
        rng_ = lambda v: f"{min(v):.3f}–{max(v):.3f}"
        print(f"| {name} | {pname} | {rng_(ob)} + {rng_(oq)} | {rng_(pb)} + {rng_(pq)} | "
              f"{min(rq):.2f}–{max(rq):.2f}× | {min(rt):.2f}–{max(rt):.2f}× |")


if __name__ == "__main__":
    main()
