#!/usr/bin/env python3
"""Time egregium and the peers on the same mesh files in one run; print the ratios.

    python3 bench/peers.py [--runs 5] [--write] [MESH ...]

Defaults to ../shared/meshes/igea_loop1.ply and an OBJ copy of it written by
`egregium convert` (so the ASCII OBJ reader is timed on the same geometry). The peers
(libigl, Open3D, trimesh) run through ../shared/peers/timings.py in the peers venv
(`bash ../shared/peers/setup.sh`; $PEERS_VENV, default ~/.cache/peers-venv). With --write,
the table replaces the section between the markers in BENCHMARKS.md.
"""
import argparse, json, os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared")
VENV = os.environ.get("PEERS_VENV", os.path.expanduser("~/.cache/peers-venv"))
PEER_OPS = "load_libigl,load_open3d,load_trimesh"
BEGIN, END = "<!-- peers:begin -->", "<!-- peers:end -->"


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, capture_output=True, **kw).stdout


def ours(files, runs):
    run(["cargo", "build", "--release", "-q", "-p", "egregium", "--example", "time_ops",
         "-p", "egregium-cli"], cwd=ROOT)
    exe = os.path.join(ROOT, "target", "release", "examples", "time_ops")
    out = run([exe, "--runs", str(runs)] + files)
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def info_process(path, runs):
    """Median wall time of whole `egregium info --json FILE` processes (start, read, diagnose,
    JSON, exit), each a fresh process, as a user runs it."""
    exe = os.path.join(ROOT, "target", "release", "egregium")
    t = []
    for _ in range(runs):
        s = time.perf_counter()
        subprocess.run([exe, "info", "--json", path], check=True, stdout=subprocess.DEVNULL)
        t.append(time.perf_counter() - s)
    t.sort()
    return t[len(t) // 2]


def peers(path, runs):
    py = os.path.join(VENV, "bin", "python")
    out = run([py, os.path.join(SHARED, "peers", "timings.py"), path, "--runs", str(runs),
               "--only", PEER_OPS])
    return json.loads(out)["results"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("meshes", nargs="*")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--write", action="store_true")
    a = ap.parse_args()
    files = a.meshes
    tmp = tempfile.mkdtemp(prefix="egregium-bench-")
    if not files:
        ply = os.path.join(SHARED, "meshes", "igea_loop1.ply")
        obj = os.path.join(tmp, "igea_loop1.obj")
        run(["cargo", "run", "--release", "-q", "-p", "egregium-cli", "--", "convert", ply, obj], cwd=ROOT)
        files = [ply, obj]
    rows = []
    for rec in ours(files, a.runs):
        p = peers(rec["file"], a.runs)
        read = rec["ops"]["read"]["median_s"]
        name = os.path.basename(rec["file"])
        mbs = rec["bytes"] / read / 1e6
        rows.append(f"| {name} | {rec['n_triangles']} | read | {read*1e3:.1f} ms ({mbs:.0f} MB/s) | "
                    + " | ".join(f"{p[k]['median_s']*1e3:.1f} ms ({p[k]['median_s']/read:.1f}×)"
                                 if "median_s" in p.get(k, {}) else "n/a"
                                 for k in ("load_libigl", "load_open3d", "load_trimesh")) + " |")
        # The whole `info --json` process against the peers' bare load (which computes
        # nothing, and runs inside an already started Python).
        info = info_process(rec["file"], a.runs)
        rows.append(f"| {name} | {rec['n_triangles']} | `info --json`, whole process | {info*1e3:.1f} ms | "
                    + " | ".join(f"{p[k]['median_s']*1e3:.1f} ms ({p[k]['median_s']/info:.2f}×)"
                                 if "median_s" in p.get(k, {}) else "n/a"
                                 for k in ("load_libigl", "load_open3d")) + " | |")
        for op in ("halfedge_build", "diagnose"):
            if op in rec["ops"]:
                t = rec["ops"][op]["median_s"]
                extra = ""
                if op == "halfedge_build":
                    extra = f" — {rec['halfedge_connectivity_bytes']/rec['n_triangles']:.1f} B/triangle"
                rows.append(f"| {name} | {rec['n_triangles']} | {op} | {t*1e3:.1f} ms{extra} | | | |")
    table = "\n".join([
        f"Median of {a.runs} runs, single thread, page cache warm; ratio = peer time / egregium time.",
        "",
        "| file | triangles | operation | egregium | libigl `read_triangle_mesh` | Open3D `read_triangle_mesh` | trimesh `load` |",
        "|---|---:|---|---:|---:|---:|---:|",
        *rows,
    ])
    print(table, flush=True)
    if a.write:
        path = os.path.join(ROOT, "BENCHMARKS.md")
        text = open(path).read()
        if BEGIN in text and END in text:
            head, rest = text.split(BEGIN, 1)
            _, tail = rest.split(END, 1)
            text = head + BEGIN + "\n" + table + "\n" + END + tail
        else:
            text += f"\n{BEGIN}\n{table}\n{END}\n"
        open(path, "w").write(text)


if __name__ == "__main__":
    sys.exit(main())
