#!/usr/bin/env python3
"""Whole-process timing of `egregium patches` on the teapot (issue 14's speed target:
tessellate at 64 steps per patch edge and write it in under 50 ms as a whole process).

Runs each command RUNS times as a fresh process (after one warm-up run that puts the
binary and the input in the page cache) and prints the median and the minimum wall time
and the median CPU time (user + system, from the child's rusage), with the load average
before and after. The machine is shared: under load a process waits for a CPU for much of
its wall time, which its CPU time does not count, so say the load with the numbers.

    cargo build --release -p egregium-cli
    python3 bench/time_patches.py [--runs 21] [--binary target/release/egregium]
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TEAPOT = os.path.join(ROOT, "crates/egregium-parametric/tests/data/teapot.bpt")


def run_once(cmd):
    """Wall time and CPU time (user + system) of one run."""
    t = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        raise SystemExit(f"{cmd} failed with status {p.returncode}")
    return wall, usage.ru_utime + usage.ru_stime


def time_command(cmd, runs):
    run_once(cmd)
    walls, cpus = zip(*(run_once(cmd) for _ in range(runs)))
    return statistics.median(walls), min(walls), statistics.median(cpus)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=21)
    ap.add_argument("--binary", default=os.path.join(ROOT, "target/release/egregium"))
    ap.add_argument("--steps", type=int, nargs="*", default=[16, 32, 64])
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        print(f"load average before: {os.getloadavg()[0]:.2f}")
        for steps in args.steps:
            for ext in ["obj", "ply"]:
                out = os.path.join(tmp, f"t.{ext}")
                cmd = [args.binary, "patches", TEAPOT, "--steps", str(steps), "-o", out]
                med, lo, cpu = time_command(cmd, args.runs)
                size = os.path.getsize(out) / 1e6
                print(f"--steps {steps:3d} -o t.{ext}: wall median {med * 1e3:6.1f} ms, "
                      f"min {lo * 1e3:6.1f} ms; CPU median {cpu * 1e3:6.1f} ms "
                      f"({size:.1f} MB)", flush=True)
        cmd = [args.binary, "patches", TEAPOT, "--steps", "64", "--json"]
        med, lo, cpu = time_command(cmd, args.runs)
        print(f"--steps  64 --json (no file): wall median {med * 1e3:6.1f} ms, "
              f"min {lo * 1e3:6.1f} ms; CPU median {cpu * 1e3:6.1f} ms")
        cmd = [args.binary, "--version"]
        med, lo, cpu = time_command(cmd, args.runs)
        print(f"egregium --version (process start): wall median {med * 1e3:6.1f} ms, "
              f"min {lo * 1e3:6.1f} ms; CPU median {cpu * 1e3:6.1f} ms")
        print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
