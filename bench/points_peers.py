#!/usr/bin/env python3
"""Time egregium-points' PCA normals against Open3D's, interleaved, in one run.

    cargo build --release -p egregium-points --example normals_timing
    ~/.cache/peers-venv/bin/python bench/points_peers.py [--mesh ../shared/meshes/igea_loop1.ply] [--rounds 5]

Operation: normals of every vertex with the 30 nearest neighbours (Open3D
`estimate_normals(KDTreeSearchParamKNN(30))` on a fresh cloud each time; egregium
`estimate_normals` with `Neighbourhood::Knn(30)`, kd-tree build included in both). Each
round runs, in this order: egregium with 1 thread pinned to one CPU (`taskset -c 0`),
Open3D with `OMP_NUM_THREADS=1` pinned the same way, egregium with 2 threads, Open3D with
its default threads. Then, 3 rounds on the bunny: consistent orientation with k = 10
(`orient_mst` against `orient_normals_consistent_tangent_plane(10)`), CPU time. Times are of the operation alone (loading excluded), measured inside
each process: for the single-threaded pair the CPU time (egregium: the thread's, from
/proc/thread-self/schedstat; Open3D: time.process_time), which the load of other
processes inflates far less than wall time; for the multi-threaded pair the wall time. The
ratio is taken within a round and the range of the rounds' ratios printed, so that the
load of the 2 shared vCPUs hits both alike.
"""
import argparse, os, re, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
O3D_MST = r"""
import sys, time, open3d as o3d
m = o3d.io.read_triangle_mesh(sys.argv[1])
P = o3d.geometry.PointCloud(m.vertices)
P.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(30))
c = time.process_time(); P.orient_normals_consistent_tangent_plane(10)
print("mst_cpu_seconds=%.4f" % (time.process_time() - c))
"""
O3D = r"""
import sys, time, open3d as o3d
m = o3d.io.read_triangle_mesh(sys.argv[1])
P = o3d.geometry.PointCloud(m.vertices)
c = time.process_time(); t = time.perf_counter()
P.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(30))
print("seconds=%.4f cpu_seconds=%.4f" % (time.perf_counter() - t, time.process_time() - c))
"""


def run(cmd, env=None, key="seconds"):
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True).stdout
    return float(re.findall(r"(?<![a-z_])%s=([0-9.]+)" % key, out)[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mesh", default=os.path.join(ROOT, "..", "shared", "meshes", "igea_loop1.ply"))
    ap.add_argument("--rounds", type=int, default=5)
    a = ap.parse_args()
    ours = os.path.join(ROOT, "target", "release", "examples", "normals_timing")
    env1 = dict(os.environ, OMP_NUM_THREADS="1")
    rows = {"ours_1_cpu": [], "o3d_1_cpu": [], "ours_2": [], "o3d_default": []}
    for r in range(a.rounds):
        rows["ours_1_cpu"].append(run(["taskset", "-c", "0", ours, a.mesh, "1", "1"], key="cpu_seconds"))
        rows["o3d_1_cpu"].append(run(["taskset", "-c", "0", sys.executable, "-c", O3D, a.mesh], env1, "cpu_seconds"))
        rows["ours_2"].append(run([ours, a.mesh, "2", "1"]))
        rows["o3d_default"].append(run([sys.executable, "-c", O3D, a.mesh]))
        print("round %d: " % r + ", ".join("%s %.3f s" % (k, v[-1]) for k, v in rows.items()), flush=True)
    bunny = os.path.join(ROOT, "..", "shared", "meshes", "bunny_ascii.ply")
    mst = {"ours_mst_cpu": [], "o3d_mst_cpu": []}
    for r in range(3):
        mst["ours_mst_cpu"].append(run(["taskset", "-c", "0", ours, bunny, "1", "1", "mst"], key="mst_cpu_seconds"))
        mst["o3d_mst_cpu"].append(run(["taskset", "-c", "0", sys.executable, "-c", O3D_MST, bunny], env1, "mst_cpu_seconds"))
        print("bunny MST round %d: ours %.3f s, Open3D %.3f s" % (r, mst["ours_mst_cpu"][-1], mst["o3d_mst_cpu"][-1]), flush=True)
    rows.update(mst)
    rng = lambda v: "%.3f–%.3f s (median %.3f)" % (min(v), max(v), sorted(v)[len(v) // 2])
    for k, v in rows.items():
        print("%-12s %s" % (k, rng(v)))
    for o, t in (("ours_1_cpu", "o3d_1_cpu"), ("ours_2", "o3d_default"), ("ours_mst_cpu", "o3d_mst_cpu")):
        q = [b / x for x, b in zip(rows[o], rows[t])]
        print("speed-up %s vs %s: %.2f–%.2f× (median %.2f×)" % (o, t, min(q), max(q), sorted(q)[len(q) // 2]))


if __name__ == "__main__":
    main()
