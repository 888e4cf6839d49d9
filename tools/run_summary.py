#!/usr/bin/python3
"""A run's probes and bodies summed up, to compare runs of one scene (realisations, builds, settings):
for every probe its peak and when, for a force or contact probe also the time it first exceeds
--threshold (N), the 99th percentile of its magnitude and its impulse along x; for every body where it
ends and its largest speed. The run's file may still be being written (HDF5_USE_FILE_LOCKING=FALSE).

usage: run_summary.py RUN.h5 [RUN.h5 ...] [--threshold 10] [--until T]
"""
import argparse
import sys

import h5py
import numpy as np


def probe_rows(f, threshold, until):
    rows = []
    for name, g in f.get("probes", {}).items():
        t, v = g["time"][:], g["value"][:]
        keep = t <= until
        t, v = t[keep], v[keep]
        if len(t) < 2:
            continue
        kind, unit = g.attrs.get("kind", ""), g.attrs.get("unit", "")
        kind = kind.decode() if isinstance(kind, bytes) else str(kind)
        unit = unit.decode() if isinstance(unit, bytes) else str(unit)
        if v.ndim == 2:  # a force: T x 3
            mag = np.linalg.norm(v, axis=1)
            k = int(np.argmax(mag))
            above = np.nonzero(mag > threshold)[0]
            first = f"{t[above[0]]:.4g} s" if len(above) else "never"
            impulse = np.trapz(v[:, 0], t)
            rows.append(f"| {name} | {kind} | {mag[k]:.4g} {unit} at {t[k]:.4g} s | first > {threshold:g} N: {first}; "
                        f"99th percentile {np.percentile(mag, 99):.4g} {unit}; impulse along x {impulse:.4g} N s |")
        else:
            vv = np.where(np.isfinite(v), v, -np.inf)
            k = int(np.argmax(vv))
            rows.append(f"| {name} | {kind} | {v[k]:.4g} {unit} at {t[k]:.4g} s | |")
    return rows


def body_rows(f, until):
    rows = []
    for name, g in f.get("bodies", {}).items():
        t = g["time"][:]
        keep = t <= until
        t = t[keep]
        if len(t) == 0:
            continue
        x, u = g["position"][:][keep], g["velocity"][:][keep]
        speed = np.linalg.norm(u, axis=1)
        pos = ", ".join(f"{c:.3f}" for c in x[-1])
        rows.append(f"| {name} | ({pos}) m at {t[-1]:.4g} s | {speed.max():.3g} m/s at {t[int(np.argmax(speed))]:.4g} s |")
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--threshold", type=float, default=10.0, help="force probes: report when |F| first exceeds it (N)")
    ap.add_argument("--until", type=float, default=float("inf"), help="only the samples up to this time (s)")
    a = ap.parse_args()
    for path in a.runs:
        try:
            f = h5py.File(path, "r", swmr=True)
        except OSError as e:
            sys.exit(f"run_summary.py: cannot open {path}: {e}")
        with f:
            print(f"## {path}\n")
            probes = probe_rows(f, a.threshold, a.until)
            if probes:
                print("| probe | kind | peak | |\n|---|---|---|---|")
                print("\n".join(probes))
                print()
            bodies = body_rows(f, a.until)
            if bodies:
                print("| body | last position | largest speed |\n|---|---|---|")
                print("\n".join(bodies))
                print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
