#!/usr/bin/env bash
# The whole set-up and the main job on a bundled mesh: install, build, then show what the
# engine makes of it (for now: the mesh report and its curvature summary).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
build=${BUILD_DIR:-build}
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$jobs" --target gyrogauss
gg="$build/src/gyrogauss"
mesh=meshes/torus.obj
"$gg" info "$mesh"
mkdir -p out
"$gg" curvature "$mesh" --reference torus:a=2,b=1 -o out/torus-curvature.ply
echo "wrote out/torus-curvature.ply (K as a per-vertex scalar and colour: open it in MeshLab or ParaView)"
