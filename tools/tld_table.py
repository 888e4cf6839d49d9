#!/usr/bin/python3
"""A body's angle history as a tank.motion table (CSV: time, angle in rad), to impose it on a tank.

usage: tld_table.py RUN.h5 OUT.csv [--body NAME] [--every S] [--until S]

Seed 001 imposes the measured motion of its absorber's container on the water ("imposed" scenes). The
paper's measured histories are not in ../shared/reference, so scenes/tld_imposed_*.yaml impose instead
the motion that flotsam's own fluid-structure run of the same depth predicted (scenes/tld_fsi_*.yaml):
the water then sees the same container motion both ways, and the torques it exerts can be compared.
The angle is the turn about z from /bodies/<name>/orientation, sampled every --every seconds (default
0.01 s; the scene's natural spline passes through the rows). The table is held at its first row back to
t = -1 s and at its last row for 1 s past the run, so that it covers any run inside it.
"""
import argparse
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("out")
    ap.add_argument("--body")
    ap.add_argument("--every", type=float, default=0.01)
    ap.add_argument("--until", type=float)
    a = ap.parse_args()
    import h5py

    with h5py.File(a.run, "r", swmr=True) as f:
        names = list(f["bodies"].keys()) if "bodies" in f else []
        if not names:
            sys.exit(f"{a.run}: no /bodies in this run")
        name = a.body or names[0]
        g = f["bodies"][name]
        t = g["time"][:]
        q = g["orientation"][:]
    angle = 2 * np.arctan2(q[:, 3], q[:, 0])
    end = min(t[-1], a.until) if a.until else t[-1]
    times = np.arange(0.0, end + 1e-12, a.every)
    rows = np.interp(times, t, angle)
    with open(a.out, "w") as out:
        out.write(f"# the turn about z of body '{name}' in {a.run} (flotsam's own prediction), rad; tools/tld_table.py\n")
        out.write("time,angle\n")
        out.write(f"-1,{rows[0]:.9f}\n")
        for ti, ai in zip(times, rows):
            out.write(f"{ti:.4f},{ai:.9f}\n")
        out.write(f"{end + 1:.4f},{rows[-1]:.9f}\n")
    print(f"{a.out}: {len(times) + 2} rows, 0 to {end:.3f} s, angle from {np.degrees(rows[0]):.3f} to {np.degrees(rows[-1]):.3f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
