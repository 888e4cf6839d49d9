#!/usr/bin/python3
"""Render every frame of a flotsam run to a PNG sequence, and to an MP4 when ffmpeg is installed.

2D runs: tools/render_frame.py's picture (water by speed or pressure, walls grey, bodies brown,
obstacles dark grey). 3D runs: ParaView's Python (pvpython) on the run's XDMF when it is installed
(under xvfb-run when there is no X display: Debian's ParaView renders through X; water by speed or
pressure, bodies and obstacles brown, walls left out), otherwise a matplotlib perspective view of the
particles (walls left out, water by speed or pressure, bodies brown, obstacles dark grey, the tank's
outline).

usage: render_sequence.py RUN.h5 -o DIR [--color speed|pressure] [--every K] [--mp4 OUT.mp4] [--fps 20]
       [--max-points N] [--renderer auto|matplotlib|paraview]
DIR/frame_NNNNNN.png, one per frame (every K-th); the MP4 (H.264) with --mp4, if ffmpeg is on PATH.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_frame  # noqa: E402
import run_file  # noqa: E402


def render_3d(f, name, color, out, limits, max_points):
    """A perspective view from upstream and above: x along the flume, z up."""
    fr, x, c, label, water, _, body, obstacle = render_frame.frame_data(f, name, color)
    w = np.flatnonzero(water)
    if len(w) > max_points:  # an even subsample keeps the picture and the time per frame bounded
        w = w[:: int(np.ceil(len(w) / max_points))]
    lo, hi = limits
    fig = plt.figure(figsize=(10, 6))
    ax = fig.add_subplot(projection="3d")
    sc = ax.scatter(x[w, 0], x[w, 1], x[w, 2], c=c[w], cmap="viridis", s=1.5, linewidths=0, depthshade=False,
                    vmin=0 if color == "speed" else None)
    for mask, col in ((body, "#8c4a1c"), (obstacle, "0.25")):
        if mask.any():
            ax.scatter(x[mask, 0], x[mask, 1], x[mask, 2], c=col, s=2.5, linewidths=0, depthshade=False)
    # the tank's outline
    for a in (lo[1], hi[1]):
        for b in (lo[2], hi[2]):
            ax.plot([lo[0], hi[0]], [a, a], [b, b], c="0.6", lw=0.6)
    for a in (lo[0], hi[0]):
        for b in (lo[2], hi[2]):
            ax.plot([a, a], [lo[1], hi[1]], [b, b], c="0.6", lw=0.6)
        for b in (lo[1], hi[1]):
            ax.plot([a, a], [b, b], [lo[2], hi[2]], c="0.6", lw=0.6)
    ax.set_xlim(lo[0], hi[0]), ax.set_ylim(lo[1], hi[1]), ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo))
    ax.view_init(elev=28, azim=-62)
    ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.set_zlabel("z (m)")
    model = f.attrs["fluid_model"]
    model = model.decode() if isinstance(model, bytes) else model
    ax.set_title(f"{model.upper()}  t = {fr.attrs['time']:.3f} s  ({water.sum()} water particles)")
    fig.colorbar(sc, ax=ax, label=label, shrink=0.6)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


PARAVIEW_SCRIPT = r"""
import sys
from paraview.simple import *
xdmf, out_dir, every, color = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
reader = XDMFReader(FileNames=[xdmf])
view = GetActiveViewOrCreate('RenderView')
view.ViewSize = [1280, 720]
view.UseColorPaletteForBackground = 0
view.Background = [1, 1, 1]
# the water coloured, the bodies and obstacles brown, the tank's walls left out (kind: 0 water, 2-4 bodies)
water = Threshold(Input=reader, Scalars=['POINTS', 'kind'], LowerThreshold=0, UpperThreshold=0)
bodies = Threshold(Input=reader, Scalars=['POINTS', 'kind'], LowerThreshold=2, UpperThreshold=4)
display = Show(water, view)
display.SetRepresentationType('Points')
display.PointSize = 2
ColorBy(display, ('POINTS', 'velocity' if color == 'speed' else 'pressure', 'Magnitude'))
display.SetScalarBarVisibility(view, True)
bar = GetScalarBar(GetColorTransferFunction('velocity' if color == 'speed' else 'pressure'), view)
bar.TitleColor = bar.LabelColor = [0, 0, 0]  # on the white background
bar.Title = 'speed (m/s)' if color == 'speed' else 'pressure (Pa)'
bar.ComponentTitle = ''
solid = Show(bodies, view)
solid.SetRepresentationType('Points')
solid.PointSize = 3
ColorBy(solid, None)
solid.AmbientColor = solid.DiffuseColor = [0.55, 0.35, 0.17]
view.CameraPosition = [-1.0, -3.0, 2.0]
view.CameraViewUp = [0, 0, 1]
ResetCamera()
times = reader.TimestepValues
for k, t in enumerate(times):
    if k % every:
        continue
    view.ViewTime = t
    water.UpdatePipeline(t)
    display.RescaleTransferFunctionToDataRange(False, True)  # each frame's range, as the 2D pictures
    SaveScreenshot('%s/frame_%06d.png' % (out_dir, k), view, ImageResolution=[1280, 720])
"""


def encode(out_dir, mp4, fps):
    ffmpeg = shutil.which("ffmpeg")
    if not ffmpeg:
        print(f"ffmpeg is not installed (Debian: apt-get install ffmpeg): no MP4, the PNGs are in {out_dir}")
        return False
    frames = sorted(p for p in os.listdir(out_dir) if p.startswith("frame_") and p.endswith(".png"))
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as listing:
        for p in frames:  # a concat list: the frame numbers need not be consecutive (--every)
            listing.write(f"file '{os.path.abspath(os.path.join(out_dir, p))}'\nduration {1.0 / fps}\n")
    subprocess.run([ffmpeg, "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", listing.name,
                    "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-r",
                    str(fps), mp4], check=True)
    os.unlink(listing.name)
    print(f"{len(frames)} frames -> {mp4}")
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--out", required=True, help="directory for frame_NNNNNN.png")
    ap.add_argument("--color", choices=["speed", "pressure"], default="speed")
    ap.add_argument("--every", type=int, default=1, help="render every K-th frame")
    ap.add_argument("--mp4", help="also encode the frames to this MP4 (needs ffmpeg)")
    ap.add_argument("--fps", type=float, default=20)
    ap.add_argument("--max-points", type=int, default=200000, help="3D matplotlib: water points drawn per frame")
    ap.add_argument("--renderer", choices=["auto", "matplotlib", "paraview"], default="auto")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with run_file.open_run(a.run) as f:
        names = run_file.frame_names(f)
        if not names:
            print(f"{a.run}: no frames", file=sys.stderr)
            return 1
        dim = int(f.attrs["dimension"])
        pvpython = shutil.which("pvpython")
        use_paraview = dim == 3 and (a.renderer == "paraview" or (a.renderer == "auto" and pvpython))
        if use_paraview and not pvpython:
            print("pvpython is not installed: use --renderer matplotlib", file=sys.stderr)
            return 1
        if not use_paraview:
            limits = None
            if dim == 3:  # the first frame's extent (the tank and its walls) frames every picture
                x0 = run_file.frame(f, names[0])["position"]
                limits = (x0.min(axis=0), x0.max(axis=0))
            for k, name in enumerate(names):
                if k % a.every:
                    continue
                out = os.path.join(a.out, f"frame_{name}.png")
                if dim == 2:
                    render_frame.render(f, name, a.color, out)
                else:
                    render_3d(f, name, a.color, out, limits, a.max_points)
            print(f"{len(names[:: a.every])} frames -> {a.out}")
    if use_paraview:
        xdmf = os.path.splitext(a.run)[0] + ".xdmf"
        with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as script:
            script.write(PARAVIEW_SCRIPT)
        command = [pvpython, script.name, xdmf, a.out, str(a.every), a.color]
        if not os.environ.get("DISPLAY"):  # Debian's ParaView renders through X: a virtual one
            xvfb = shutil.which("xvfb-run")
            if not xvfb:
                print("no X display and no xvfb-run (Debian: apt-get install xvfb): ParaView cannot render; "
                      "use --renderer matplotlib", file=sys.stderr)
                return 1
            command = [xvfb, "-a"] + command
        subprocess.run(command, check=True)
        os.unlink(script.name)
        print(f"ParaView: frames -> {a.out}")
    if a.mp4:
        encode(a.out, a.mp4, a.fps)
    return 0


if __name__ == "__main__":
    sys.exit(main())
