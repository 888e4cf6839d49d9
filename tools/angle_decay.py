#!/usr/bin/python3
"""A body's angle history, as seed 001 reports its sloshing absorber: the peaks, the damping ratio of each
full cycle ending at a peak (logarithmic decrement), the frequency and the settling time.

usage: angle_decay.py RUN.h5 [RUN2.h5 ...] [--label L ...] [--body NAME] [--axis x|y|z] [--settle DEG] [--release S] [--until S] [--plot OUT.png]
       angle_decay.py --self-test

The angle is the body's turn about the axis (default z, the 2D bodies' axis), from
/bodies/<name>/orientation, in degrees. A peak is the largest |angle| between two zero crossings. For the
peak k, delta_k = ln(|theta_(k-2)| / |theta_k|) over the full cycle that ends there, and the damping ratio
zeta_k = delta_k / sqrt(4 pi^2 + delta_k^2) (for a damped oscillator theta0 e^(-zeta w t) cos(w_d t),
delta = 2 pi zeta / sqrt(1 - zeta^2), the same for every cycle). The settling time is the last time |angle|
exceeds --settle degrees (default: 1 % of the first peak). Times are from the body's release: a body held by
a stop (`held_until` in the run's scene) is analysed from then on, as seed 001 times its structure from the
instant of release (--release overrides).
--self-test checks all of it on a damped oscillator with known zeta and frequency.
"""
import argparse
import math
import sys

import numpy as np


def turn_about(q, axis):
    """Rotation angle (rad) of unit quaternions (rows w, x, y, z) about a coordinate axis, by the swing-twist split."""
    k = {"x": 1, "y": 2, "z": 3}[axis]
    return 2 * np.arctan2(q[:, k], q[:, 0])


def analyse(t, angle, settle=None):
    """Peaks (time, angle), per-peak damping ratios, mean damped frequency (rad/s) and settling time."""
    sign = np.sign(angle)
    crossings = np.nonzero(sign[1:] * sign[:-1] < 0)[0] + 1
    bounds = [0] + list(crossings) + [len(angle)]
    peaks = []
    for a, b in zip(bounds[:-1], bounds[1:]):
        if b - a < 2:
            continue
        k = a + int(np.argmax(np.abs(angle[a:b])))
        if 0 < k < len(angle) - 1 or a == 0:  # not a half-cycle cut short by the end of the run
            peaks.append((t[k], angle[k]))
    zetas = []
    for i in range(2, len(peaks)):
        ratio = abs(peaks[i - 2][1]) / abs(peaks[i][1])
        delta = math.log(ratio)
        zetas.append((peaks[i][0], delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)))
    omega = None
    if len(peaks) >= 3:
        omega = math.pi * (len(peaks) - 1) / (peaks[-1][0] - peaks[0][0])  # peaks are half a period apart
    limit = settle if settle is not None else 0.01 * abs(peaks[0][1]) if peaks else 0.0
    above = np.nonzero(np.abs(angle) > limit)[0]
    settling = t[above[-1]] if len(above) else t[0]
    return peaks, zetas, omega, settling, limit


def self_test():
    zeta, wn, theta0 = 0.015, 2.03, 16.0
    wd = wn * math.sqrt(1 - zeta ** 2)
    t = np.arange(0, 200, 1e-3)
    angle = theta0 * np.exp(-zeta * wn * t) * np.cos(wd * t)
    peaks, zetas, omega, settling, limit = analyse(t, angle)
    worst = max(abs(z - zeta) for _, z in zetas)
    expected_settle = -math.log(0.01) / (zeta * wn)  # where the envelope falls to 1 % (the last peak above it)
    ok = worst < 1e-3 * zeta * 10 and abs(omega / wd - 1) < 1e-3 and abs(settling - expected_settle) < math.pi / wd
    print(f"self-test: {len(peaks)} peaks; zeta per cycle within {worst:.2e} of {zeta}; "
          f"frequency {omega:.5f} rad/s against {wd:.5f}; settling {settling:.2f} s, envelope at 1 % {expected_settle:.2f} s")
    return 0 if ok else 1


def load(run, body, axis, release):
    """The body's name, times from its release, and angles (deg) of one run."""
    import h5py

    with h5py.File(run, "r", swmr=True) as f:
        names = list(f["bodies"].keys()) if "bodies" in f else []
        if not names:
            sys.exit(f"{run}: no /bodies in this run")
        name = body or names[0]
        if name not in names:
            sys.exit(f"{run}: no body '{name}'; it has {', '.join(names)}")
        g = f["bodies"][name]
        t = g["time"][:]
        angle = np.degrees(turn_about(g["orientation"][:], axis))
        if release is None:
            import yaml

            scene = yaml.safe_load(f.attrs["scene"]) if "scene" in f.attrs else {}
            held = [b.get("held_until", 0) for b in scene.get("bodies", []) if b.get("name") == name]
            release = float(held[0]) if held else 0.0
    keep = t >= release - 1e-9
    return name, t[keep] - release, angle[keep], release


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="*", help="one run, or several to plot together")
    ap.add_argument("--body")
    ap.add_argument("--axis", default="z", choices=["x", "y", "z"])
    ap.add_argument("--settle", type=float, help="settled once |angle| stays below this (deg)")
    ap.add_argument("--release", type=float, help="analyse from this time (s); default: the body's held_until")
    ap.add_argument("--until", type=float, help="analyse and plot up to this time from the release (s)")
    ap.add_argument("--label", action="append", help="the plot's label of each run, in order (default: file names)")
    ap.add_argument("--plot")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    if not a.runs:
        ap.error("give a run, or --self-test")
    curves = []
    for k, run in enumerate(a.runs):
        name, t, angle, release = load(run, a.body, a.axis, a.release)
        if a.until is not None:
            t, angle = t[t <= a.until + 1e-9], angle[t <= a.until + 1e-9]
        peaks, zetas, omega, settling, limit = analyse(t, angle, a.settle)
        print(f"{run}: body '{name}', turn about {a.axis}; {len(peaks)} peaks"
              + (f"; times from its release at {release:g} s" if release > 0 else ""))
        for (tp, ap_), z in zip(peaks, [None, None] + [z for _, z in zetas]):
            print(f"  peak at {tp:8.3f} s: {ap_:+8.3f} deg" + (f"   zeta of the cycle ending here {z:.4f}" if z is not None else ""))
        if omega:
            print(f"damped frequency {omega:.4f} rad/s ({omega / (2 * math.pi):.4f} Hz, period {2 * math.pi / omega:.3f} s)")
        if np.abs(angle[-1]) > limit or settling > t[-1] - 1.0:
            print(f"not settled by the end of the run at {t[-1]:.3f} s (|angle| {abs(angle[-1]):.3g} deg there; "
                  f"settled means below {limit:.3g} deg from then on)")
        else:
            print(f"settling time {settling:.3f} s (|angle| below {limit:.3g} deg from then on, to the end of the run at {t[-1]:.3f} s)")
        label = a.label[k] if a.label and k < len(a.label) else run.rsplit("/", 1)[-1]
        curves.append((label, t, angle, peaks, zetas, settling))
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(9, 3.5))
        for label, t, angle, peaks, zetas, settling in curves:
            ax.plot(t, angle, lw=1, label=label)
            if len(curves) == 1:  # the damping ratio of each cycle above its peak, as seed 001's Fig. 3
                for tp, z in zetas:
                    pk = [p for p in peaks if p[0] == tp][0][1]
                    ax.annotate(f"{z:.3f}", (tp, pk), textcoords="offset points", xytext=(0, 6 if pk > 0 else -12),
                                ha="center", fontsize=7)
                ax.axvline(settling, color="0.5", ls="--", lw=0.8)
        if len(curves) > 1:
            ax.legend(fontsize=8)
        ax.set_xlabel("time from the release (s)")
        ax.set_ylabel("angle (deg)")
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
