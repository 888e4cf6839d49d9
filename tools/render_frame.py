#!/usr/bin/python3
"""Render frames of a flotsam run to PNG: water coloured by pressure or speed, walls in grey, bodies in
brown, obstacles in dark grey.

usage: render_frame.py RUN.h5 [--frame N|-1] [--color pressure|speed] [--vmax V] [--top Z] [-o OUT.png]
       render_frame.py RUN.h5 --times 0.5 0.75 1.0 [-o OUT.png]   panels of the frames nearest those times
       render_frame.py RUN.h5 --sequence DIR [--color ...]     every frame, DIR/frame_NNNNNN.png
3D runs are shown as a projection on the x-z plane.
"""
import os
import argparse
import sys

import matplotlib
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_file  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def frame_data(f, name, color):
    """One frame: positions, the colour field and its label, and the masks of water, walls, bodies, obstacles."""
    fr = run_file.frame(f, name)
    x = fr["position"]
    kind = fr["kind"] if "kind" in fr else np.zeros(len(x), dtype=np.uint8)
    if color == "pressure":
        if "pressure" not in fr:
            raise SystemExit(f"frame {name} has no pressure; use --color speed")
        c, label = fr["pressure"], "pressure (Pa)"
    else:
        c, label = np.linalg.norm(fr["velocity"], axis=1), "speed (m/s)"
    water, wall, body = kind == 0, kind == 1, kind >= 2  # 2 a shell, 3 a passive solid, 4 a body solved in the projection
    obstacle = np.zeros(len(x), dtype=bool)
    if "obstacles" in f and "body" in fr:  # an obstacle's particles carry its index after the bodies'
        index = fr["body"]
        for g in f["obstacles"].values():
            obstacle |= index == int(g.attrs["body_index"])
        body &= ~obstacle
    return fr, x, c, label, water, wall, body, obstacle


def draw(ax, f, name, color, s, vmax=None):
    """One frame on ax (x-y, or x-z of a 3D run); returns the water's scatter for a colour bar."""
    fr, x, c, label, water, wall, body, obstacle = frame_data(f, name, color)
    v = 2 if int(f.attrs["dimension"]) == 3 else 1
    ax.scatter(x[wall, 0], x[wall, v], s=s, c="0.6", marker="s", linewidths=0)
    sc = ax.scatter(x[water, 0], x[water, v], s=s, c=c[water], cmap="viridis", linewidths=0, vmin=0 if color == "speed" else None,
                    vmax=vmax)
    if body.any():
        ax.scatter(x[body, 0], x[body, v], s=s, c="#8c4a1c", marker="s", linewidths=0)
    if obstacle.any():
        ax.scatter(x[obstacle, 0], x[obstacle, v], s=s, c="0.25", marker="s", linewidths=0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)" if v == 2 else "y (m)")
    model = f.attrs["fluid_model"]
    if isinstance(model, bytes):
        model = model.decode()
    ax.set_title(f"{model.upper()}  t = {fr.time:.3f} s  ({water.sum()} water particles)")
    return sc, label


def render(f, name, color, out, names=None, vmax=None, top=None):
    """A PNG of one frame, or of several stacked (names), on the tank's extent (cut at height top)."""
    names = names or [name]
    dim = int(f.attrs["dimension"])
    dx = float(f.attrs["spacing"])
    v = 2 if dim == 3 else 1
    first = run_file.frame(f, names[0])
    x0 = first["position"]
    kind0 = first["kind"] if "kind" in first else np.zeros(len(x0))
    box = x0[kind0 != 0] if (kind0 != 0).any() else x0  # the walls frame the picture, not the spray
    lo, hi = box.min(axis=0), box.max(axis=0)
    if top is not None:
        hi[v] = min(hi[v], top)
    w_in, h_in = hi[0] - lo[0], hi[v] - lo[v]
    fig_w = 8.0
    panel_h = max(2.5, fig_w * h_in / max(w_in, 1e-9) * 0.9)
    fig, axes = plt.subplots(len(names), 1, figsize=(fig_w, panel_h * len(names)), squeeze=False)
    # marker area in points^2 from the particle spacing in data units
    pts_per_m = fig_w * 72 * 0.8 / max(w_in, 1e-9)
    s = max(0.5, (dx * pts_per_m) ** 2 * 0.8)
    for ax, n in zip(axes[:, 0], names):
        sc, label = draw(ax, f, n, color, s, vmax)
        pad = 0.02 * w_in
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[v] - pad, hi[v] + pad)
        fig.colorbar(sc, ax=ax, label=label, shrink=0.8)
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
    ap.add_argument("--times", type=float, nargs="+", help="panels, one above the other: the frames nearest these times (s)")
    ap.add_argument("--vmax", type=float, help="top of the colour scale (default: each frame's largest)")
    ap.add_argument("--top", type=float, help="show the tank up to this height (m)")
    a = ap.parse_args()
    with run_file.open_run(a.run) as f:
        names = run_file.frame_names(f)
        if not names:
            print(f"{a.run}: no frames", file=sys.stderr)
            return 1
        if a.sequence:
            os.makedirs(a.sequence, exist_ok=True)
            for name in names:
                render(f, name, a.color, os.path.join(a.sequence, f"frame_{name}.png"))
            print(f"{len(names)} frames -> {a.sequence}")
            return 0
        if a.times:
            times = f["frames"]["time"][:]
            picked = [names[int(np.argmin(np.abs(times - t)))] for t in a.times]
            out = a.output or a.run.rsplit(".", 1)[0] + "_panels.png"
            render(f, picked[0], a.color, out, picked, a.vmax, a.top)
            print(out)
            return 0
        name = names[a.frame]
        out = a.output or a.run.rsplit(".", 1)[0] + f"_{name}.png"
        render(f, name, a.color, out, vmax=a.vmax, top=a.top)
        print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
