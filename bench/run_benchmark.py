#!/usr/bin/python3
"""Benchmark of flotsam's step: wall time per simulated second, microseconds per water-particle-step,
peak resident memory per particle and the share of each stage of the step, medians of several runs
with a fixed thread count and OMP_WAIT_POLICY=passive.

Default: the 3D dam break at about 100 000 particles (scenes/dam_break_3d.yaml, spacing 0.0075 m,
0.1 s), with 1 and 2 threads. --suite: the 3D dam break at 0.01, 0.0075 and 0.005 m over 0.1 s and
the 3D flood (scenes/flood_3d.yaml) over its first 0.2 s, one table (issue 35's benchmark).

usage: bench/run_benchmark.py [--flotsam build/src/flotsam] [--repeat 3] [--end 0.1] [--threads 1,2]
                              [--spacing 0.0075] [--suite] [--set KEY=VALUE]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SUITE = [("dam_break_3d.yaml", 0.01, 0.1), ("dam_break_3d.yaml", 0.0075, 0.1), ("dam_break_3d.yaml", 0.005, 0.1),
         ("flood_3d.yaml", None, 0.2)]


def run_once(flotsam, scene, threads, end, spacing, out, sets=()):
    """One run; its summary's figures and its peak resident memory (the child's own, from wait4)."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")
    cmd = [flotsam, "run", os.path.join(ROOT, "scenes", scene), "-o", out, "--overwrite", "--threads", str(threads),
           "--set", f"time.end={end}", "--set", "output.every=1"]
    if spacing is not None:
        cmd += ["--set", f"fluid.spacing={spacing}"]
    for kv in sets:
        cmd += ["--set", kv]
    with tempfile.TemporaryFile("w+") as log:
        child = subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, text=True)
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
        log.seek(0)
        text = log.read()
    if child.returncode not in (0, 4):  # 4: the scene's validation window lies beyond a benchmark's short run
        raise SystemExit(f"{' '.join(cmd)}: exit status {child.returncode}\n{text[-2000:]}")
    summary = re.search(r"summary: (\d+) steps to t = ([0-9.e+-]+) s in ([0-9.]+) s wall .*; ([0-9.e+]+) particle-steps/s", text)
    parts = re.search(r"particles: (\d+) water, (\d+) wall, (\d+) body .*\((\d+) in all\)", text)
    stages = {m.group(1): float(m.group(3)) for m in re.finditer(r"^  (\w+)\s+([0-9.]+) s\s+([0-9.]+) %", text, re.M)}
    steps, simulated, wall = int(summary.group(1)), float(summary.group(2)), float(summary.group(3))
    water, total = int(parts.group(1)), int(parts.group(4))
    return {"steps": steps, "wall": wall, "rate": float(summary.group(4)), "water": water, "walls": int(parts.group(2)),
            "particles": total, "wall_per_s": wall / simulated, "us_per_water_step": 1e6 * wall / (steps * water),
            "rss_per_particle": 1024.0 * usage.ru_maxrss / total, "stages": stages}


def median_of(runs, key):
    return statistics.median(r[key] for r in runs)


def repeat(a, scene, threads, end, spacing, tmp):
    return [run_once(a.flotsam, scene, threads, end, spacing, os.path.join(tmp, "b.h5"), a.set) for _ in range(a.repeat)]


def print_stages(runs):
    for s in runs[0]["stages"]:
        print(f"    {s:<28} {statistics.median(r['stages'].get(s, 0.0) for r in runs):5.1f} %")


def suite(a, tmp):
    threads = int(a.threads.split(",")[-1])
    print(f"{threads} threads, medians of {a.repeat}")
    print("| case | particles (water) | steps | wall per simulated s | µs per water-particle-step | peak RSS per particle |")
    print("|---|---|---|---|---|---|")
    shares = []
    for scene, spacing, end in SUITE:
        runs = repeat(a, scene, threads, end, spacing, tmp)
        name = f"{scene} {spacing} m, {end} s" if spacing else f"{scene}, first {end} s"
        r0 = runs[0]
        print(f"| {name} | {r0['particles']} ({r0['water']}) | {r0['steps']} | {median_of(runs, 'wall_per_s'):.1f} s | "
              f"{median_of(runs, 'us_per_water_step'):.2f} | {median_of(runs, 'rss_per_particle'):.0f} B |", flush=True)
        shares.append((name, runs))
    for name, runs in shares:
        print(f"stages of {name}:")
        print_stages(runs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--flotsam", default=os.path.join(ROOT, "build", "src", "flotsam"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--end", type=float, default=0.1, help="simulated time per run, s")
    ap.add_argument("--spacing", type=float, default=0.0075)
    ap.add_argument("--threads", default="1,2", help="thread counts; --suite takes the last")
    ap.add_argument("--suite", action="store_true", help="the dam break at three spacings and the 3D flood, one table")
    ap.add_argument("--set", action="append", default=[], help="extra scene override, KEY=VALUE")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        if a.suite:
            suite(a, tmp)
            return 0
        rates = {}
        for threads in [int(t) for t in a.threads.split(",")]:
            runs = repeat(a, "dam_break_3d.yaml", threads, a.end, a.spacing, tmp)
            r0 = runs[0]
            rates[threads] = median_of(runs, "rate")
            print(f"threads {threads}: {r0['water']} water + {r0['walls']} wall particles, {r0['steps']} steps, "
                  f"median {rates[threads]:.3g} particle-steps/s, median wall {median_of(runs, 'wall'):.2f} s, "
                  f"{median_of(runs, 'us_per_water_step'):.2f} µs per water-particle-step, "
                  f"peak RSS {median_of(runs, 'rss_per_particle'):.0f} B per particle "
                  f"(runs: {', '.join('%.3g' % r['rate'] for r in runs)})")
            print_stages(runs)
        if 1 in rates and 2 in rates:
            print(f"speed-up 2 threads / 1 thread: {rates[2] / rates[1]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
