#!/usr/bin/python3
"""How far each run of a study is from the study's run with the most steps, per validation entry.

    /usr/bin/python3 tools/step_convergence.py out/studies/time-step-dam-break-2d [--plot F.svg]

A study over the step length (time.cfl, time.max_dt) has no exact answer to measure against, and an
experiment's error can hide the step's own: a run's distance from the shortest-step run is what the step
costs. For every entry the run recorded (/validation/<entry>/time and value, docs/output.md), the run's
quantity is interpolated onto the reference run's samples and its RMS difference over the window is
divided by the reference table's peak, as the entry's own error is. Prints a markdown table: the grid's
values, steps, wall time, the entry's error against its reference, and the distance.
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np


def read_study(directory):
    with open(os.path.join(directory, "study.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{directory}/study.csv: no runs")
    return rows


def entries(path):
    with h5py.File(path, "r") as f:
        return [name for name in f["validation"]] if "validation" in f else []


def series(path, entry):
    with h5py.File(path, "r") as f:
        g = f["validation"][entry]
        return np.asarray(g["time"]), np.asarray(g["value"]), float(g["reference_peak"][()])


def distance(run, reference):
    """RMS of run - reference on the reference's samples, over the reference table's peak."""
    t, v, _ = run
    tr, vr, peak = reference
    inside = (tr >= t[0]) & (tr <= t[-1])
    diff = np.interp(tr[inside], t, v) - vr[inside]
    return float(np.sqrt(np.mean(diff**2)) / abs(peak))


def grid_keys(row):
    fixed = {"run", "status", "wall_s", "steps", "peak_memory_mb"}
    return [k for k in row if k not in fixed and not k.endswith(("_rms", "_max", "_passed"))]


def plot(path, rows, names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(names), figsize=(5 * len(names), 4), squeeze=False)
    for ax, name in zip(axes[0], names):
        for r in rows:
            d = r.get(name + "_distance")
            if d is None or d <= 0:
                continue
            ax.loglog(float(r["wall_s"]), d, "o", color="C0")
            ax.annotate(r["run"], (float(r["wall_s"]), d), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(f"{name}: distance from the shortest-step run")
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", help="a study's output directory (its study.csv and run_NNN.h5)")
    ap.add_argument("--plot", help="an SVG of each entry's distance against wall time")
    args = ap.parse_args()
    rows = [r for r in read_study(args.study) if r["status"] in ("0", "4")]
    if not rows:
        sys.exit("no run finished")
    h5 = {r["run"]: os.path.join(args.study, f"run_{int(r['run']):03d}.h5") for r in rows}
    reference = max(rows, key=lambda r: int(r["steps"]))
    names = entries(h5[reference["run"]])
    keys = grid_keys(rows[0])
    for name in names:
        ref = series(h5[reference["run"]], name)
        for r in rows:
            r[name + "_distance"] = distance(series(h5[r["run"]], name), ref)
    head = ["run", *keys, "steps", "wall (s)"]
    for name in names:
        head += [f"{name} rms", f"{name} distance"]
    print(f"reference: run {reference['run']} ({reference['steps']} steps)\n")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        cells = [r["run"], *(r[k] for k in keys), r["steps"], r["wall_s"]]
        for name in names:
            cells += [f"{float(r[name + '_rms']):.4f}", f"{r[name + '_distance']:.4f}"]
        print("| " + " | ".join(cells) + " |")
    if args.plot:
        plot(args.plot, rows, names)


if __name__ == "__main__":
    main()
