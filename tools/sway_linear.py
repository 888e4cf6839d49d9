#!/usr/bin/python3
"""Compare water-level probes of a swayed tank with linear sloshing theory.

usage: sway_linear.py RUN.h5 --length L --depth H [--probe NAME=XI ...] [--until T] [--plot OUT.png]

The run's tank must sway as x = A sin(w t) from rest (tank.motion: harmonic_translation along x; A and
w are read from the run's scene). Theory (../shared/reference/README.md): the elevation at xi, measured
from the left wall, is eta = sum over odd n of beta_n(t) cos(k_n xi), k_n = n pi / L,
w_n^2 = g k_n tanh(k_n H), beta_n = K_n A w (w_n sin w_n t - w sin w t) / (w_n^2 - w^2),
K_n = 4 L w_n^2 / (n^2 pi^2 g). A probe's position along x is its xi unless given as NAME=XI. Prints,
per probe, the largest elevation of run and theory and their RMS difference up to --until.
"""
import argparse

import h5py
import matplotlib
import numpy as np
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G = 9.81


def linear_elevation(xi, t, L, H, A, w, modes=100):
    eta = np.zeros_like(t)
    for n in range(1, 2 * modes, 2):
        k = n * np.pi / L
        wn = np.sqrt(G * k * np.tanh(k * H))
        K = 4 * L * wn ** 2 / (n ** 2 * np.pi ** 2 * G)
        eta += K * A * w * (wn * np.sin(wn * t) - w * np.sin(w * t)) / (wn ** 2 - w ** 2) * np.cos(k * xi)
    return eta


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--length", type=float, required=True, help="tank length L (m)")
    ap.add_argument("--depth", type=float, required=True, help="still-water depth H (m)")
    ap.add_argument("--probe", action="append", default=[], help="NAME=XI: a water-level probe and its xi (m)")
    ap.add_argument("--until", type=float, default=None, help="compare up to this time (s)")
    ap.add_argument("--plot")
    a = ap.parse_args()
    with h5py.File(a.run, "r", swmr=True) as f:
        scene = yaml.safe_load(f.attrs["scene"])
        motion = scene["tank"].get("motion", {})
        if motion.get("kind") != "harmonic_translation":
            raise SystemExit(f"{a.run}: the tank does not sway (tank.motion.kind is {motion.get('kind')})")
        A, w = float(motion["amplitude"]), float(motion["angular_frequency"])
        origin = float(scene["tank"]["origin"][0])
        positions = {p["name"]: float(p["position"][0]) - origin for p in scene.get("probes", [])
                     if p["kind"] == "water_level"}
        for spec in a.probe:
            name, xi = spec.split("=")
            positions[name] = float(xi)
        series = {name: (f[f"probes/{name}/time"][:], f[f"probes/{name}/value"][:]) for name in positions}
    fig, axes = plt.subplots(len(series), 1, figsize=(8, 2.6 * len(series)), sharex=True, squeeze=False)
    print(f"sway A = {A} m at w = {w} rad/s; tank L = {a.length} m, H = {a.depth} m; "
          f"first mode w_1 = {np.sqrt(G * np.pi / a.length * np.tanh(np.pi / a.length * a.depth)):.4f} rad/s")
    for ax, (name, (t, level)) in zip(axes[:, 0], series.items()):
        m = t <= (a.until if a.until else t[-1]) + 1e-12
        t, eta = t[m], level[m] - a.depth
        theory = linear_elevation(positions[name], t, a.length, a.depth, A, w)
        big, big_t = np.abs(eta).max(), np.abs(theory).max()
        rms = np.sqrt(np.mean((eta - theory) ** 2))
        print(f"{name} (xi = {positions[name]} m): largest elevation {big * 1000:.2f} mm, theory {big_t * 1000:.2f} mm "
              f"({100 * (big / big_t - 1):+.1f} %); RMS difference {rms * 1000:.2f} mm ({100 * rms / big_t:.1f} % of theory's largest)")
        ax.plot(t, 1000 * eta, lw=1, label="flotsam")
        ax.plot(t, 1000 * theory, lw=1, ls="--", label="linear theory")
        ax.set_ylabel(f"{name}: elevation (mm)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    if a.plot:
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main()
