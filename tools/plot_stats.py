#!/usr/bin/python3
"""Plot the per-step statistics of a flotsam run (/stats) against time.

usage: plot_stats.py RUN.h5 [-o OUT.png] [--columns dt,kinetic_energy,...]
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--output")
    ap.add_argument("--columns", default="dt,kinetic_energy,max_velocity,ppe_iterations,ppe_residual,water_volume")
    a = ap.parse_args()
    with h5py.File(a.run, "r", swmr=True) as f:
        s = f["stats"]
        t = s["time"][:]
        cols = [c for c in a.columns.split(",") if c in s]
        missing = [c for c in a.columns.split(",") if c not in s]
        if missing:
            print(f"{a.run}: no /stats column {', '.join(missing)}; it has {', '.join(s.keys())}", file=sys.stderr)
        data = {c: s[c][:] for c in cols}
    fig, axes = plt.subplots(len(cols), 1, figsize=(7, 1.8 * len(cols)), sharex=True, squeeze=False)
    for ax, c in zip(axes[:, 0], cols):
        ax.plot(t, data[c], lw=0.8)
        ax.set_ylabel(c, fontsize=8)
        if c in ("ppe_residual", "dt"):
            ax.set_yscale("log")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    out = a.output or a.run.rsplit(".", 1)[0] + "_stats.png"
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
