#!/usr/bin/env python3
"""Interleaved A/B of `egregium patches` binaries on the teapot, as fresh processes.

Runs `BINARY patches teapot.bpt --steps STEPS -o out.EXT` for each binary in turn, RUNS
rounds (after one warm-up run each), so that every binary sees the same minutes of a shared,
loaded machine; prints per binary the median and minimum wall time, the median user, system
and CPU time (from the child's rusage, which leaves out the waits for a CPU that load adds
to the wall time), the minimum CPU time and the median minor page faults, with the load
average before and after. With --fresh the output is deleted before each run (outside the
child's time), so that the child writes a new file instead of replacing one.

The host's CPUs alternate between a fast and a slow level (~1.7× apart, switching within
seconds), so every round starts with a probe: a fixed pure-Python loop (~3.5 ms at the fast
level) timed by this process's CPU clock. A round whose probe is over 1.3× the fastest probe
is counted as slow; the medians are printed for all rounds, then for the fast and the slow
rounds apart.

    python3 bench/ab_patches.py OLD/egregium NEW/egregium [--runs 31] [--ext ply] [--fresh]
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TEAPOT = os.path.join(ROOT, "crates/egregium-parametric/tests/data/teapot.bpt")


def run_once(binary, steps, out, fresh):
    """Wall, user, system time and minor faults of one run."""
    if fresh and os.path.exists(out):
        os.remove(out)
    cmd = [binary, "patches", TEAPOT, "--steps", str(steps), "-o", out]
    t = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{cmd} failed with status {status}")
    return wall, usage.ru_utime, usage.ru_stime, usage.ru_minflt


def probe():
    """CPU time of a fixed pure-Python loop: the host's speed level of the moment."""
    t = time.process_time()
    sum(i * i for i in range(60_000))
    return time.process_time() - t


def report(label, r):
    """One line per binary: wall, user, system, CPU and faults of the rounds `r`."""
    def med(i):
        return statistics.median(x[i] for x in r) * 1e3
    cpu = [(x[1] + x[2]) * 1e3 for x in r]
    print(f"{label}: wall median {med(0):6.1f} ms, min {min(x[0] for x in r) * 1e3:6.1f} ms, "
          f"max {max(x[0] for x in r) * 1e3:6.1f} ms; user {med(1):5.1f} ms, system "
          f"{med(2):5.1f} ms, CPU median {statistics.median(cpu):5.1f} ms, min "
          f"{min(cpu):5.1f} ms; {statistics.median(x[3] for x in r):.0f} page faults")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("binaries", nargs="+")
    ap.add_argument("--runs", type=int, default=31)
    ap.add_argument("--steps", type=int, default=64)
    ap.add_argument("--ext", default="obj")
    ap.add_argument("--fresh", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, f"t.{args.ext}")
        print(f"load average before: {os.getloadavg()[0]:.2f}")
        results = {b: [] for b in args.binaries}
        for b in args.binaries:
            run_once(b, args.steps, out, args.fresh)
        probes = []
        for _ in range(args.runs):
            probes.append(probe())
            for b in args.binaries:
                results[b].append(run_once(b, args.steps, out, args.fresh))
        fast = min(probes)
        slow = [p > 1.3 * fast for p in probes]
        print(f"probe: fastest {fast * 1e3:.1f} ms, median {statistics.median(probes) * 1e3:.1f} "
              f"ms; {sum(slow)} of {len(probes)} rounds slow (probe > 1.3× the fastest)")
        for b, r in results.items():
            report(f"{b} all", r)
            for name, want in [("fast", False), ("slow", True)]:
                part = [x for x, s in zip(r, slow) if s == want]
                if part:
                    report(f"{b} {name} ({len(part)})", part)
        print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
