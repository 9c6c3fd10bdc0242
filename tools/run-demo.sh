#!/usr/bin/env bash
# The whole set-up and the main job: install, build, then Lagrange's top as a spinning
# disk walking on a triangle mesh (an icosphere of 81,920 faces), beside the rigid-body
# integration and the classical quadrature: one table, one plot.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
build=${BUILD_DIR:-build}
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$jobs" --target gyrogauss
gg="$build/src/gyrogauss"
mkdir -p out
# A fast top: I1 = 1, I3 = 0.5, M = 1, l = 1, g = 9.81, spin 60 rad/s, tilted 0.8 rad.
"$gg" top --I1 1 --I3 0.5 --mass 1 --length 1 --gravity 9.81 --omega3 60 \
  --theta0 0.8 --phidot0 0.2 --thetadot0 0.5 --time 1.5 --resolution 6 \
  -o out/top.csv --plot out/top.png --html out/top.html
echo "wrote out/top.csv (theta, phi of all three) and out/top.png (the plot)"
echo "wrote out/top.html: the disk's walk in 3D (mesh coloured by K, the path, the spinning disk); open it in a browser, offline"
# The mesh it walked on, and the curvature the disk feels there, for MeshLab/ParaView:
"$gg" generate sphere:R=1 --resolution 6 -o out/sphere6.obj
"$gg" curvature out/sphere6.obj --reference sphere:R=1 -o out/sphere6-curvature.ply
