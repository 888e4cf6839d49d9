#!/usr/bin/python3
"""Run one scene under each coupling model and compare the bodies' trajectories.

usage: compare_coupling.py SCENE [--out DIR] [--flotsam PATH] [--threads N]
                           [--couplings bullet,bullet-shell,bullet-explicit,koshizuka-oka] [--set KEY=VALUE ...]

Each run is `flotsam run SCENE --set coupling=C` (the scene-level default; a body that names its own
coupling keeps it, and the table says so). The first coupling is the reference: the others' trajectories
are interpolated onto its steps over the time they share. Writes DIR/NAME-coupling.md (the table: final
pose, largest and RMS distance of each body's centre from the reference's and of its turn, run time,
steps) and DIR/NAME-coupling.png (the trajectories), and prints the table. A scene with obstacles gets a
second table: each force and contact probe's peak magnitude, its time and its impulse (the integral of
the force over the run) per coupling. A run that stops (an unstable explicit hand-off, say) is compared
up to its last good step and its message is kept.
"""
import argparse
import os
import re
import subprocess
import sys
import time

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def run(flotsam, scene, coupling, out, threads, sets):
    cmd = [flotsam, "run", scene, "-o", out, "--overwrite", "--set", f"coupling={coupling}"]
    if threads:
        cmd += ["--threads", str(threads)]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    start = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    stopped = ""
    if p.returncode != 0:
        m = re.search(r"run stopped: (.*)", p.stderr)
        stopped = m.group(1) if m else p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"
        if not os.path.exists(out):
            sys.exit(f"compare_coupling.py: {' '.join(cmd)} failed: {stopped}")
    return wall, stopped


def turn(q):
    """The rotation angle of unit quaternions (rows w, x, y, z) from the identity, rad; about z in 2D."""
    return 2 * np.arctan2(np.linalg.norm(q[:, 1:], axis=1), np.abs(q[:, 0]))


def relative_turn(q, r):
    """The angle of the rotation between two orientations, row by row, rad."""
    return 2 * np.arccos(np.clip(np.abs(np.sum(q * r, axis=1)), 0, 1))


def read(path):
    with h5py.File(path, "r", swmr=True) as f:
        dim = int(f.attrs["dimension"]) if "dimension" in f.attrs else 3
        steps = len(f["stats/time"])
        sim_wall = float(f["stats/wall_time"][-1]) if steps else 0.0
        end = float(f["stats/time"][-1]) if steps else 0.0
        bodies = {}
        for name, g in f["bodies"].items():
            bodies[name] = dict(time=g["time"][:], position=g["position"][:], orientation=g["orientation"][:],
                                coupling=g.attrs["coupling"].decode() if isinstance(g.attrs["coupling"], bytes)
                                else str(g.attrs["coupling"]))
        forces = {}  # the obstacles' force and contact probes: T x 3 values
        for pname, g in f["probes"].items() if "probes" in f else []:
            if g["value"].ndim == 2:
                forces[pname] = dict(time=g["time"][:], value=g["value"][:])
    return dict(dim=dim, steps=steps, wall=sim_wall, end=end, bodies=bodies, forces=forces)


def interp_rows(t, tt, a):
    return np.column_stack([np.interp(t, tt, a[:, k]) for k in range(a.shape[1])])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--out", default="coupling-comparison")
    ap.add_argument("--flotsam", default=os.path.join(os.path.dirname(__file__), "..", "build", "src", "flotsam"))
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--couplings", default="bullet,bullet-shell,bullet-explicit,koshizuka-oka")
    ap.add_argument("--set", dest="sets", action="append", default=[], help="passed to flotsam run")
    a = ap.parse_args()
    couplings = a.couplings.split(",")
    os.makedirs(a.out, exist_ok=True)
    name = os.path.splitext(os.path.basename(a.scene))[0]

    runs = {}
    for c in couplings:
        path = os.path.join(a.out, f"{name}-{c}.h5")
        print(f"running {a.scene} with coupling {c} ...", file=sys.stderr)
        wall, stopped = run(a.flotsam, a.scene, c, path, a.threads, a.sets)
        r = read(path)
        r.update(process_wall=wall, stopped=stopped)
        runs[c] = r

    ref = runs[couplings[0]]
    lines = [f"# {a.scene}: coupling models compared", "",
             f"Reference: {couplings[0]}. Distances are of each body's centre of mass from the reference's, "
             "and turns the angle of the rotation between the two orientations, over the time both runs "
             "reached, at the reference's steps." + (f" Overrides: {' '.join(a.sets)}." if a.sets else ""), "",
             "| body | coupling | final position (m) | final turn (deg) | max distance (m) | RMS distance (m) "
             "| max turn diff (deg) | steps | run time (s) | reached t (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    notes = []
    for body in ref["bodies"]:
        rb = ref["bodies"][body]
        for c in couplings:
            r = runs[c]
            b = r["bodies"][body]
            t_end = min(rb["time"][-1], b["time"][-1])
            m = rb["time"] <= t_end + 1e-12
            t = rb["time"][m]
            x = interp_rows(t, b["time"], b["position"])
            q = interp_rows(t, b["time"], b["orientation"])
            q /= np.linalg.norm(q, axis=1)[:, None]
            d = np.linalg.norm(x - rb["position"][m], axis=1)
            dq = np.degrees(relative_turn(q, rb["orientation"][m]))
            final = b["position"][-1][: r["dim"]]
            label = c if b["coupling"] == c else f"{c} (body keeps {b['coupling']})"
            lines.append(f"| {body} | {label} | [{', '.join(f'{v:.4f}' for v in final)}] | "
                         f"{np.degrees(turn(b['orientation'][-1:]))[0]:.2f} | {d.max():.4f} | "
                         f"{np.sqrt(np.mean(d ** 2)):.4f} | {dq.max():.2f} | {r['steps']} | {r['process_wall']:.1f} | "
                         f"{r['end']:.4g} |")
    if ref["forces"]:
        lines += ["", "| probe | coupling | peak force (N) | at t (s) | impulse (N s) | impulse's x, y, z (N s) |",
                  "|---|---|---|---|---|---|"]
        for probe in ref["forces"]:
            for c in couplings:
                fp = runs[c]["forces"].get(probe)
                if fp is None or len(fp["time"]) < 2:
                    continue
                size = np.linalg.norm(fp["value"], axis=1)
                k = int(np.argmax(size))
                impulse = np.trapz(fp["value"], fp["time"], axis=0)
                lines.append(f"| {probe} | {c} | {size[k]:.4g} | {fp['time'][k]:.4f} | {np.linalg.norm(impulse):.4g} | "
                             f"[{', '.join(f'{v:.4g}' for v in impulse)}] |")
    for c in couplings:
        if runs[c]["stopped"]:
            notes.append(f"- {c} stopped: {runs[c]['stopped']}")
    if notes:
        lines += [""] + notes
    table = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, f"{name}-coupling.md"), "w") as f:
        f.write(table)
    print(table)

    # trajectories: each body's centre (horizontal and vertical) and its turn against time
    dim = ref["dim"]
    up = dim - 1
    nb = len(ref["bodies"])
    fig, axes = plt.subplots(nb, 3, figsize=(12, 3 * nb), squeeze=False)
    for row, body in enumerate(ref["bodies"]):
        for c in couplings:
            b = runs[c]["bodies"][body]
            axes[row, 0].plot(b["time"], b["position"][:, 0], lw=1, label=c)
            axes[row, 1].plot(b["time"], b["position"][:, up], lw=1, label=c)
            axes[row, 2].plot(b["time"], np.degrees(turn(b["orientation"])), lw=1, label=c)
        axes[row, 0].set_ylabel(f"{body}: x (m)")
        axes[row, 1].set_ylabel(f"{body}: {'yz'[dim - 2]} (m)")
        axes[row, 2].set_ylabel(f"{body}: turn (deg)")
        for ax in axes[row]:
            ax.grid(alpha=0.3)
            ax.set_xlabel("time (s)")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"{a.scene}: body trajectories by coupling")
    fig.tight_layout()
    png = os.path.join(a.out, f"{name}-coupling.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {os.path.join(a.out, name + '-coupling.md')} and {png}", file=sys.stderr)


if __name__ == "__main__":
    main()
