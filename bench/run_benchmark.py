#!/usr/bin/python3
"""Benchmark: the 3D dam break at about 100 000 particles (scenes/dam_break_3d.yaml, spacing 0.0075 m),
with 1 and 2 threads, OMP_WAIT_POLICY=passive, several repetitions; prints the median particle-steps per
second and the median share of each stage of the step.

usage: bench/run_benchmark.py [--flotsam build/src/flotsam] [--repeat 3] [--end 0.1] [--threads 1,2] [--set KEY=VALUE]
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_once(flotsam, threads, end, spacing, out, sets=()):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY="passive")
    cmd = [flotsam, "run", os.path.join(ROOT, "scenes", "dam_break_3d.yaml"), "-o", out, "--overwrite", "--threads", str(threads),
           "--set", f"fluid.spacing={spacing}", "--set", f"time.end={end}", "--set", "output.every=1"]
    for kv in sets:
        cmd += ["--set", kv]
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if r.returncode not in (0, 4):  # 4: the scene's validation window lies beyond a benchmark's short run
        raise SystemExit(f"{' '.join(cmd)}: exit status {r.returncode}\n{r.stderr}")
    text = r.stdout
    summary = re.search(r"summary: (\d+) steps .* in ([0-9.]+) s wall .*; ([0-9.e+]+) particle-steps/s", text)
    parts = re.search(r"particles: (\d+) water, (\d+) wall", text)
    stages = {m.group(1): float(m.group(3)) for m in re.finditer(r"^  (\w+)\s+([0-9.]+) s\s+([0-9.]+) %", text, re.M)}
    return {"steps": int(summary.group(1)), "wall": float(summary.group(2)), "rate": float(summary.group(3)),
            "water": int(parts.group(1)), "walls": int(parts.group(2)), "stages": stages}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--flotsam", default=os.path.join(ROOT, "build", "src", "flotsam"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--end", type=float, default=0.1, help="simulated time per run, s")
    ap.add_argument("--spacing", type=float, default=0.0075)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--set", action="append", default=[], help="extra scene override, KEY=VALUE")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rates = {}
        for threads in [int(t) for t in a.threads.split(",")]:
            runs = [run_once(a.flotsam, threads, a.end, a.spacing, os.path.join(tmp, "b.h5"), a.set) for _ in range(a.repeat)]
            r0 = runs[0]
            rate = statistics.median(r["rate"] for r in runs)
            rates[threads] = rate
            print(f"threads {threads}: {r0['water']} water + {r0['walls']} wall particles, {r0['steps']} steps, "
                  f"median {rate:.3g} particle-steps/s, median wall {statistics.median(r['wall'] for r in runs):.2f} s "
                  f"(runs: {', '.join('%.3g' % r['rate'] for r in runs)})")
            for s in r0["stages"]:
                print(f"    {s:<28} {statistics.median(r['stages'][s] for r in runs):5.1f} %")
        if 1 in rates and 2 in rates:
            print(f"speed-up 2 threads / 1 thread: {rates[2] / rates[1]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
