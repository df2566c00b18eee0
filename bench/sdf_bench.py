#!/usr/bin/env python3
"""Time egregium's mesh signed distance against libigl's in one run, interleaved.

    ~/.cache/peers-venv/bin/python bench/sdf_bench.py [--rounds 3]

100 k queries about bunny_ascii.ply (35 947 vertices, 69 451 triangles): the queries of
../shared/peers/timings_wave2.py (numpy default_rng(0), uniform in the box enlarged by 10 %
per side). Peers: libigl `signed_distance` with `SIGNED_DISTANCE_TYPE_FAST_WINDING_NUMBER`
(its AABB and its fast winding number tree are built inside the call), the same with
`SIGNED_DISTANCE_TYPE_PSEUDONORMAL`, and `fast_winding_number`. Ours: the example
`sdf_timing` (crates/egregium-implicit/examples), `MeshSdf` build + batch query; we time
build + query together, as libigl's calls include theirs.

Two settings per round, each tool in a fresh process, in a fixed order so that the
machine's load (2 shared vCPUs) hits all alike:
- one CPU: every process pinned to CPU 0 (`taskset -c 0`), ours with 1 thread, times the
  process's CPU seconds (all threads: libigl's `parallel_for` still starts its threads);
- default threads: unpinned, ours with all threads (2), libigl with its own, wall seconds.
Ratios are taken within a round; the range over rounds is printed. Results are checked:
|distance| equal to libigl's to 1e-9 of the box diagonal, and the signs (agreement where
libigl's and our fast winding numbers are both clear of ½).
"""
import argparse, json, os, subprocess, sys, tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUNNY = os.path.join(os.path.dirname(ROOT), "shared", "meshes", "bunny_ascii.ply")
EXE = os.path.join(ROOT, "target", "release", "examples", "sdf_timing")

PEER = """
import json, sys, time, numpy as np, igl
mode, q, out = sys.argv[1], sys.argv[2], sys.argv[3]
V, F = igl.read_triangle_mesh({bunny!r}); Q = np.fromfile(q).reshape(-1, 3)
t = np.array([time.perf_counter(), time.process_time()])
if mode == "fwn":
    r = igl.fast_winding_number(V, F, Q)
else:
    st = igl.SIGNED_DISTANCE_TYPE_FAST_WINDING_NUMBER if mode == "sdf" else igl.SIGNED_DISTANCE_TYPE_PSEUDONORMAL
    r = igl.signed_distance(Q, V, F, sign_type=st)[0]
t = np.array([time.perf_counter(), time.process_time()]) - t
np.asarray(r, float).tofile(out)
print(json.dumps({{"total": list(t)}}))
"""


def run(cmd, pin):
    pre = ["taskset", "-c", "0"] if pin else []
    out = subprocess.run(pre + cmd, check=True, text=True, capture_output=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "egregium-implicit", "--example",
                    "sdf_timing"], cwd=ROOT, check=True)
    import igl
    tmp = tempfile.mkdtemp(prefix="egregium_sdf_")
    f = lambda n: os.path.join(tmp, n)
    V, F = igl.read_triangle_mesh(BUNNY)
    lo, hi = V.min(0), V.max(0)
    Q = lo + (hi - lo) * np.random.default_rng(0).random((100_000, 3)) * 1.2 - (hi - lo) * 0.1
    Q.tofile(f("q.f64"))
    peer_py = f("peer.py")
    with open(peer_py, "w") as fh:
        fh.write(PEER.format(bunny=BUNNY))
    ops = [  # (name, our mode, peer mode)
        ("signed distance, fast winding sign", "sdf", "sdf"),
        ("signed distance, pseudonormal sign", "pseudonormal", "pn"),
        ("fast winding number", "fwn", "fwn"),
        ("our full rows (distance, w, closest, face) vs libigl signed_distance FWN", "query", "sdf"),
    ]
    res = {(n, s): [] for n, *_ in ops for s in ("1cpu", "default")}
    print(f"load average before: {os.getloadavg()}", flush=True)
    for rd in range(a.rounds):
        for name, om, pm in ops:
            for setting, pin, threads, k in (("1cpu", True, 1, 1), ("default", False, 0, 0)):
                u = run([EXE, BUNNY, f("q.f64"), str(threads), om, f(f"ours_{om}.f64")], pin)
                p = run([sys.executable, peer_py, pm, f("q.f64"), f(f"igl_{pm}.f64")], pin)
                ours = u["build"][1 - k] + u["query"][1 - k] if k == 0 else u["build"][1] + u["query"][1]
                theirs = p["total"][1] if setting == "1cpu" else p["total"][0]
                if setting == "default":
                    ours = u["build"][0] + u["query"][0]
                res[(name, setting)].append((ours, theirs))
                print(f"round {rd} {setting}: {name}: ours {ours:.3f} s, libigl {theirs:.3f} s, "
                      f"ratio {theirs / ours:.2f}x; load {os.getloadavg()[0]:.2f}", flush=True)
    print(f"load average after: {os.getloadavg()}")
    diag = float(np.linalg.norm(hi - lo))
    ours_d = np.fromfile(f("ours_sdf.f64")); igl_d = np.fromfile(f("igl_sdf.f64"))
    ours_w = np.fromfile(f("ours_fwn.f64")); igl_w = np.fromfile(f("igl_fwn.f64"))
    pn_i0 = np.fromfile(f("igl_pn.f64"))
    # libigl's winding-number modes return distances that are not its exact ones (its
    # pseudonormal mode and AABB.squared_distance): compare with both
    print(f"|distance| vs libigl's exact (pseudonormal-mode) distances: max error "
          f"{np.abs(np.abs(ours_d) - np.abs(pn_i0)).max() / diag:.2e} of the diagonal; vs its FWN-mode "
          f"distances {np.abs(np.abs(ours_d) - np.abs(igl_d)).max() / diag:.2e} (libigl's FWN mode vs its "
          f"own exact: {np.abs(np.abs(igl_d) - np.abs(pn_i0)).max() / diag:.2e})")
    clear = (np.abs(np.abs(ours_w) - 0.5) > 0.01) & (np.abs(np.abs(igl_w) - 0.5) > 0.01)
    print(f"signs agree with libigl's (FWN) on {(np.sign(ours_d) == np.sign(igl_d))[clear].mean() * 100:.3f} % "
          f"of the {clear.sum()} queries clear of |w| = 1/2; on all: {(np.sign(ours_d) == np.sign(igl_d)).mean() * 100:.3f} %")
    print(f"fast winding numbers: max |ours - libigl's| = {np.abs(ours_w - igl_w).max():.2e}")
    pn_o = np.fromfile(f("ours_pseudonormal.f64")); pn_i = np.fromfile(f("igl_pn.f64"))
    print(f"pseudonormal: |distance| max error {np.abs(np.abs(pn_o) - np.abs(pn_i)).max() / diag:.2e}, "
          f"signs agree on {(np.sign(pn_o) == np.sign(pn_i)).mean() * 100:.3f} %")
    print("\n| operation | setting | egregium (s) | libigl (s) | libigl / egregium |")
    print("|---|---|---|---|---:|")
    for name, *_ in ops:
        for setting in ("1cpu", "default"):
            r = res[(name, setting)]
            o = [x for x, _ in r]; t = [y for _, y in r]; q = [y / x for x, y in r]
            lab = "one CPU (CPU s)" if setting == "1cpu" else "default threads (wall s)"
            print(f"| {name} | {lab} | {min(o):.3f}–{max(o):.3f} | {min(t):.3f}–{max(t):.3f} | "
                  f"{min(q):.2f}–{max(q):.2f}× |")


if __name__ == "__main__":
    main()
