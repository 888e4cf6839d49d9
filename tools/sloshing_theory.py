#!/usr/bin/python3
"""Linear sloshing theory of a tank swayed as x = A sin(w t) from rest, as a CSV table that a scene's
validation entry can read: the water level at xi (from the left wall) of a tank L long with still water
H deep, eta summed over the first --modes odd modes (the formula in tools/sway_linear.py, whose sum near a
wall converges as 1/n^2: 100 modes are within 0.05 mm of 1000 here).

usage: sloshing_theory.py --length L --depth H --amplitude A --omega W --xi XI --until T [--step DT]
                          [--modes 100] -o OUT.csv
"""
import argparse
import sys

import numpy as np

G = 9.81


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for k, h in [("length", "L (m)"), ("depth", "H (m)"), ("amplitude", "A (m)"), ("omega", "w (rad/s)"),
                 ("xi", "the point, from the left wall (m)"), ("until", "the table's end (s)")]:
        ap.add_argument(f"--{k}", type=float, required=True, help=h)
    ap.add_argument("--step", type=float, default=0.01, help="time between rows (s)")
    ap.add_argument("--modes", type=int, default=100)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    if min(a.length, a.depth, a.amplitude, a.omega, a.until, a.step) <= 0 or not 0 <= a.xi <= a.length:
        sys.exit("sloshing_theory.py: lengths, amplitude, omega, until and step must be positive, xi in [0, L]")
    t = np.arange(0.0, a.until + 0.5 * a.step, a.step)
    eta = np.zeros_like(t)
    for n in range(1, 2 * a.modes, 2):
        k = n * np.pi / a.length
        wn = np.sqrt(G * k * np.tanh(k * a.depth))
        K = 4 * a.length * wn ** 2 / (n ** 2 * np.pi ** 2 * G)
        eta += K * a.amplitude * a.omega * (wn * np.sin(wn * t) - a.omega * np.sin(a.omega * t)) / (wn ** 2 - a.omega ** 2) \
            * np.cos(k * a.xi)
    with open(a.output, "w") as f:
        f.write(f"# Linear sloshing theory (tools/sloshing_theory.py): tank L = {a.length} m, still water H = {a.depth} m, "
                f"swayed x = {a.amplitude} sin({a.omega} t) m from rest; water level at xi = {a.xi} m, {a.modes} odd modes.\n")
        f.write(f"# sloshing_theory.py --length {a.length} --depth {a.depth} --amplitude {a.amplitude} --omega {a.omega} "
                f"--xi {a.xi} --until {a.until} --step {a.step} --modes {a.modes}\n")
        f.write("t,level\n")
        for ti, e in zip(t, eta):
            f.write(f"{ti:.4f},{a.depth + e:.7f}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
