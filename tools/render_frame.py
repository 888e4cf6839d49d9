#!/usr/bin/python3
"""Render frames of a flotsam run to PNG: water coloured by pressure or speed, walls in grey, bodies in
brown, obstacles in dark grey.

usage: render_frame.py RUN.h5 [--frame N|-1] [--color pressure|speed] [-o OUT.png]
       render_frame.py RUN.h5 --sequence DIR [--color ...]     every frame, DIR/frame_NNNNNN.png
3D runs are shown as a projection on the x-z plane.
"""
import os
import argparse
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def render(f, name, color, out):
    fr = f["frames"][name]
    dim = int(f.attrs["dimension"])
    dx = float(f.attrs["spacing"])
    x = fr["position"][:]
    kind = fr["kind"][:] if "kind" in fr else np.zeros(len(x), dtype=np.uint8)
    if color == "pressure":
        if "pressure" not in fr:
            raise SystemExit(f"frame {name} has no pressure; use --color speed")
        c, label = fr["pressure"][:], "pressure (Pa)"
    else:
        c, label = np.linalg.norm(fr["velocity"][:], axis=1), "speed (m/s)"
    t = fr.attrs["time"]
    model = f.attrs["fluid_model"]
    if isinstance(model, bytes):
        model = model.decode()
    v = 2 if dim == 3 else 1
    water, wall, body = kind == 0, kind == 1, (kind == 2) | (kind == 3)  # 3: a passive solid's particles
    obstacle = np.zeros(len(x), dtype=bool)
    if "obstacles" in f and "body" in fr:  # an obstacle's particles carry its index after the bodies'
        index = fr["body"][:]
        for g in f["obstacles"].values():
            obstacle |= index == int(g.attrs["body_index"])
        body &= ~obstacle
    lo, hi = x.min(axis=0), x.max(axis=0)
    w_in, h_in = hi[0] - lo[0], hi[v] - lo[v]
    fig_w = 8.0
    fig, ax = plt.subplots(figsize=(fig_w, max(2.5, fig_w * h_in / max(w_in, 1e-9) * 0.9)))
    # marker area in points^2 from the particle spacing in data units
    pts_per_m = fig_w * 72 * 0.8 / max(w_in, 1e-9)
    s = max(0.5, (dx * pts_per_m) ** 2 * 0.8)
    ax.scatter(x[wall, 0], x[wall, v], s=s, c="0.6", marker="s", linewidths=0)
    sc = ax.scatter(x[water, 0], x[water, v], s=s, c=c[water], cmap="viridis", linewidths=0)
    if body.any():
        ax.scatter(x[body, 0], x[body, v], s=s, c="#8c4a1c", marker="s", linewidths=0)
    if obstacle.any():
        ax.scatter(x[obstacle, 0], x[obstacle, v], s=s, c="0.25", marker="s", linewidths=0)
    fig.colorbar(sc, ax=ax, label=label, shrink=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)" if dim == 3 else "y (m)")
    ax.set_title(f"{model.upper()}  t = {t:.3f} s  ({water.sum()} water particles)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--frame", type=int, default=-1, help="frame index, -1 for the last")
    ap.add_argument("--color", choices=["pressure", "speed"], default="pressure")
    ap.add_argument("-o", "--output", help="PNG file (default: RUN_frameNNNNNN.png)")
    ap.add_argument("--sequence", metavar="DIR", help="render every frame into DIR")
    a = ap.parse_args()
    with h5py.File(a.run, "r") as f:
        names = sorted(f["frames"].keys())
        if not names:
            print(f"{a.run}: no frames", file=sys.stderr)
            return 1
        if a.sequence:
            os.makedirs(a.sequence, exist_ok=True)
            for name in names:
                render(f, name, a.color, os.path.join(a.sequence, f"frame_{name}.png"))
            print(f"{len(names)} frames -> {a.sequence}")
            return 0
        name = names[a.frame]
        out = a.output or a.run.rsplit(".", 1)[0] + f"_{name}.png"
        render(f, name, a.color, out)
        print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
