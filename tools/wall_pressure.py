#!/usr/bin/python3
"""Wall pressure of a dam-break run against Buchner (2002): impact time and first peak at a probe.

Reads /probes/<name> of one or more runs, in the experiment's units T = t sqrt(g/H), p / (rho g H), and
compares with the digitised experiment (tests/data/buchner_2002_dambreak_pressure_P1.csv by default):
  - impact time: the first T at which the pressure reaches 0.1 rho g H;
  - first peak: the largest pressure within 0.6 of the impact time (the experiment's rise and first
    maximum, before the plateau);
  - plateau: the mean over 3 <= T <= 5 (P1: the run-up of the wall).
The SPH signal is a moving average over a window of T = 0.05 (12 ms for H = 0.6 m) first: the sensor
averages over its face and response time, while a particle signal carries acoustic noise at the
time-step scale. Prints a table; with --plot writes the curves.
usage: wall_pressure.py RUN.h5 [RUN2.h5 ...] [--probe P1] [--height 0.6] [--reference CSV] [--plot OUT.png]
"""
import argparse
import os

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_REF = os.path.join(HERE, "..", "tests", "data", "buchner_2002_dambreak_pressure_P1.csv")
THRESHOLD, PEAK_WINDOW, SMOOTH = 0.1, 0.6, 0.05


def read_reference(path):
    rows = [l for l in open(path) if not l.startswith("#")]
    data = np.array([[float(v) for v in l.strip().split(",")] for l in rows[1:] if l.strip()])
    return data[:, 0], data[:, 1]


def smooth(T, p, width):
    """Moving average over a window of T (the samples are not evenly spaced)."""
    c = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(T))])
    lo = np.interp(T - width / 2, T, c, left=0.0)
    hi = np.interp(T + width / 2, T, c, right=c[-1])
    span = np.clip(np.minimum(T + width / 2, T[-1]) - np.maximum(T - width / 2, T[0]), 1e-12, None)
    return (hi - lo) / span


def measures(T, p):
    above = np.nonzero(p >= THRESHOLD)[0]
    if len(above) == 0:
        return float("nan"), float("nan"), float("nan")
    k = above[0]
    impact = T[k] if k == 0 else T[k - 1] + (T[k] - T[k - 1]) * (THRESHOLD - p[k - 1]) / (p[k] - p[k - 1])
    window = (T >= impact) & (T <= impact + PEAK_WINDOW)
    plateau = (T >= 3.0) & (T <= 5.0)
    return impact, p[window].max(), p[plateau].mean() if plateau.any() else float("nan")


def run_curve(path, probe, H):
    with h5py.File(path, "r", swmr=True) as f:
        g = float(np.linalg.norm(f.attrs["gravity"]))
        rho = float(f.attrs["water_density"])
        model = f.attrs["fluid_model"]
        model = model.decode() if isinstance(model, bytes) else str(model)
        t = f[f"probes/{probe}/time"][:]
        v = f[f"probes/{probe}/value"][:]
    T = t * np.sqrt(g / H)
    return model, T, v / (rho * g * H)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--probe", default="P1")
    ap.add_argument("--height", type=float, default=0.6, help="H, the column's height, m")
    ap.add_argument("--reference", default=DEFAULT_REF)
    ap.add_argument("--plot")
    a = ap.parse_args()
    Tr, pr = read_reference(a.reference)
    ri, rp, rq = measures(Tr, pr)
    print(f"{'run':<34} {'impact T':>9} {'error':>7} {'1st peak':>9} {'error':>7} {'plateau':>8} {'error':>7}")
    print(f"{'experiment (Buchner 2002)':<34} {ri:9.3f} {'':>7} {rp:9.3f} {'':>7} {rq:8.3f} {'':>7}")
    curves = []
    worst = 0.0
    for path in a.runs:
        model, T, p = run_curve(path, a.probe, a.height)
        ps = smooth(T, p, SMOOTH)
        i, pk, q = measures(T, ps)
        ei, ep, eq = (i - ri) / ri, (pk - rp) / rp, (q - rq) / rq
        worst = max(worst, abs(ei) / 0.05, abs(ep) / 0.25)
        name = f"{os.path.basename(path)} ({model})"
        print(f"{name:<34} {i:9.3f} {100 * ei:+6.1f}% {pk:9.3f} {100 * ep:+6.1f}% {q:8.3f} {100 * eq:+6.1f}%")
        curves.append((name, T, ps))
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        for name, T, ps in curves:
            ax.plot(T, ps, "-", lw=1, label=name)
        ax.plot(Tr, pr, "k.", ms=3, label="experiment (Buchner 2002)")
        ax.set_xlim(2, max(T.max() for _, T, _ in curves))
        ax.set_ylim(-0.2, 1.5)
        ax.set_xlabel("T = t sqrt(g/H)")
        ax.set_ylabel(f"p / (rho g H) at {a.probe}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
    return 0 if worst <= 1 else 1


if __name__ == "__main__":
    raise SystemExit(main())
