#!/usr/bin/python3
"""A run's per-step statistics (/stats) summed up per window of simulated time, as a markdown table:
steps, wall seconds per step, strong-coupling sub-iterations and CG iterations per step, the mean time
step and the fastest water. The run's file may still be being written (HDF5_USE_FILE_LOCKING=FALSE).
With --solves, also the median wall time of a step by its number of sub-iterations (a pressure solve each).

usage: stats_table.py RUN.h5 [--window 0.2] [--solves]
"""
import argparse
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--window", type=float, default=0.2, help="simulated seconds per row (default 0.2)")
    ap.add_argument("--solves", action="store_true", help="median step time by the number of sub-iterations")
    a = ap.parse_args()
    if a.window <= 0:
        sys.exit(f"stats_table.py: --window must be positive, got {a.window}")
    with h5py.File(a.run, "r", swmr=True) as f:
        if "stats" not in f:
            sys.exit(f"{a.run}: no /stats group (not a flotsam run?)")
        s = f["stats"]
        t, dt, wall = s["time"][:], s["dt"][:], s["wall_time"][:]
        fastest = s["max_velocity"][:]
        sub = s["coupling_iterations"][:] if "coupling_iterations" in s else None
        cg = s["coupling_ppe_iterations"][:] if "coupling_ppe_iterations" in s else s["ppe_iterations"][:]
    if len(t) == 0:
        sys.exit(f"{a.run}: no steps recorded yet")
    step_wall = np.diff(np.concatenate([[0.0], wall]))  # each step from the running total
    print(f"{a.run}: {len(t)} steps to t = {t[-1]:.4g} s in {wall[-1]:.1f} s wall")
    print()
    head = "| t (s) | steps | s/step |" + (" sub-iterations |" if sub is not None else "") + \
        " CG iterations a step | mean time step | fastest water |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    windows = max(1, int(np.ceil(t[-1] / a.window - 1e-3)))  # a last step just past an edge stays in its window
    edges = a.window * np.arange(windows + 1)
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (t > lo + 1e-12) & ((t <= hi + 1e-12) | (hi == edges[-1]))
        if not m.any():
            continue
        row = f"| {lo:.3g}–{min(hi, t[-1]):.3g} | {m.sum()} | {step_wall[m].mean():.3f} |"
        if sub is not None:
            row += f" {sub[m].mean():.2f} |"
        row += f" {cg[m].mean():.1f} | {dt[m].mean():.2e} s | {fastest[m].max():.1f} m/s |"
        print(row)
    if a.solves and sub is not None:
        print()
        print("| solves | steps | median s/step |")
        print("|---|---|---|")
        for k in np.unique(sub):
            m = sub == k
            print(f"| {int(k)} | {m.sum()} | {np.median(step_wall[m]):.3f} |")


if __name__ == "__main__":
    main()
