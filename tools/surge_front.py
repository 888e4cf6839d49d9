#!/usr/bin/python3
"""Surge front of a dam-break run against Martin & Moyce (1952).

Front = largest x of the water (kind 0) minus the tank's origin, Z = x/a against T = t sqrt(2 g / a).
Prints the relative error at each experimental point with 0.5 <= T <= 3 and writes a plot.
usage: surge_front.py RUN.h5 --column-width A [--reference CSV] [--plot OUT.png]
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_file  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_REF = os.path.join(HERE, "..", "tests", "data", "martin_moyce_1952_surge_front_n2_2.csv")


def read_reference(path):
    rows = [l for l in open(path) if not l.startswith("#")]
    header = rows[0].strip().split(",")
    data = np.array([[float(v) for v in l.strip().split(",")] for l in rows[1:] if l.strip()])
    return data[:, header.index("T")], data[:, header.index("Z")]


def front_history(path):
    with run_file.open_run(path) as f:
        g = float(np.linalg.norm(f.attrs["gravity"]))
        times, fronts = [], []
        for name in run_file.frame_names(f):
            fr = run_file.frame(f, name)
            kind = fr["kind"]
            x = fr["position"][:, 0][kind == 0]
            times.append(fr.time)
            fronts.append(x.max())
    return g, np.array(times), np.array(fronts)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--column-width", type=float, required=True, help="a, m")
    ap.add_argument("--origin", type=float, default=0.0, help="x of the tank's back wall, m")
    ap.add_argument("--reference", default=DEFAULT_REF)
    ap.add_argument("--plot")
    a = ap.parse_args()
    g, t, xf = front_history(a.run)
    T = t * np.sqrt(2 * g / a.column_width)
    Z = (xf - a.origin) / a.column_width
    Tr, Zr = read_reference(a.reference)
    sel = (Tr >= 0.5) & (Tr <= 3.0) & (Tr <= T.max())
    Zs = np.interp(Tr[sel], T, Z)
    err = (Zs - Zr[sel]) / Zr[sel]
    for tr, zr, zs, e in zip(Tr[sel], Zr[sel], Zs, err):
        print(f"T = {tr:5.3f}  Z_exp = {zr:5.3f}  Z_sim = {zs:5.3f}  error = {100 * e:+6.2f} %")
    worst = np.abs(err).max() if len(err) else float("nan")
    print(f"max |error| over 0.5 <= T <= 3: {100 * worst:.2f} % ({len(err)} points)")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        shown = T <= 3.2
        ax.plot(T[shown], Z[shown], "-", label="flotsam")
        keep = Tr <= 3.2
        ax.plot(Tr[keep], Zr[keep], "o", mfc="none", label="experiment")
        order = np.argsort(Tr[sel])
        ax.fill_between(Tr[sel][order], 0.9 * Zr[sel][order], 1.1 * Zr[sel][order], color="grey", alpha=0.2,
                        label="experiment ±10 %")
        ax.set_ylim(0.8, 1.15 * max(Z[shown].max(), Zr[keep].max()))
        ax.set_xlabel("T = t sqrt(2g/a)")
        ax.set_ylabel("Z = x_front / a")
        ax.set_xlim(0, 3.2)
        ax.legend()
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
    return 0 if worst <= 0.10 else 1


if __name__ == "__main__":
    sys.exit(main())
