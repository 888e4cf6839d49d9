#!/bin/sh
# Installs what is missing, builds flotsam, runs the demo scene (the 2D flood carrying debris into a
# wall, scenes/flood_2d.yaml) and renders it at 0.5, 0.75 and 1.0 s.
# Results: out/flood-2d.h5 (+ .xdmf for ParaView) and out/flood-2d.png.
set -eu
cd "$(dirname "$0")/.."
tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
mkdir -p out
export OMP_WAIT_POLICY=passive
./build/src/flotsam run scenes/flood_2d.yaml -o out/flood-2d.h5 --overwrite
/usr/bin/python3 tools/render_frame.py out/flood-2d.h5 --times 0.5 0.75 1.0 --color speed --vmax 3 --top 0.7 -o out/flood-2d.png
