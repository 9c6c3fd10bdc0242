#!/usr/bin/env bash
# Regenerates the README's 3D pictures (docs/images/view-*.png) with the program's own
# pages (gyrogauss view / top --html) photographed by headless Chromium (software WebGL),
# the same browser the tests use, so the pictures are what anyone gets:
#   view-torus.png  the disk on a torus, K colour (outer ring warm, inner cool) and its path
#   view-top.png    Lagrange's top: the disk's walk on the 81,920-face icosphere (top --html)
#   view-mesh.png   a path on bunny.ply or spot.obj of the test meshes (GG_TEST_MESHES, default
#                   the shared/meshes folder beside the clone; a bundled mesh where there is none)
# Usage: tools/make-pictures.sh [BUILD_DIR]   (default build; builds gyrogauss there)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-${BUILD_DIR:-build}}
gg="$build/src/gyrogauss"
[[ -x "$gg" ]] || { cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null && cmake --build "$build" -j2 --target gyrogauss; }
chromium=$(command -v chromium || true)
[[ -n "$chromium" ]] || { echo "make-pictures: chromium missing (bash tools/setup.sh installs it)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/images

shoot() {  # shoot PAGE.html QUERY OUT.png
  local profile
  profile=$(mktemp -d -p "$work")
  "$chromium" --headless --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader --disable-gpu \
    --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --user-data-dir="$profile" --window-size=1200,800 --screenshot="$3" \
    "file://$(realpath "$1")?$2" >/dev/null 2>&1
  [[ -s "$3" ]] || { echo "make-pictures: no screenshot $3" >&2; exit 1; }
  echo "wrote $3"
}

# 1. The disk on a torus: K colour and its path, seen from above and a little aside.
"$gg" generate torus:a=2,b=1 --resolution 96 -o "$work/torus.obj" >/dev/null
"$gg" view "$work/torus.obj" --title "The spinning disk on a torus: K > 0 outside (red), K < 0 inside (blue)" \
  --simulate "--position 2.6,0,0.9 --velocity 0,1,0.25 --mass 1 --spin-momentum 1.2 --axial-inertia 0.2 --time 14 --sample-dt 0.01" \
  -o "$work/torus.html" >/dev/null
shoot "$work/torus.html" "t=9&view=0.25,-0.55,1&up=0,0,1&zoom=1.1" docs/images/view-torus.png

# 2. The top of the demo: the disk's walk on the icosphere of level 6 (81,920 faces).
"$gg" top --I1 1 --I3 0.5 --mass 1 --length 1 --gravity 9.81 --omega3 60 --theta0 0.8 --phidot0 0.2 \
  --thetadot0 0.5 --time 1.5 --resolution 6 --html "$work/top.html" >/dev/null
shoot "$work/top.html" "t=1.2&view=0.72,0.2,0.69&up=0,0,1&zoom=1.6" docs/images/view-top.png

# 3. A path on a real mesh: the Stanford bunny (y up, facing +z), else spot.obj, else the
#    bundled ellipsoid; the start in front of the mesh (simulate takes its closest point).
query="view=0.35,0.6,1&up=0,1,0&zoom=1.15"
test_meshes=${GG_TEST_MESHES:-$(cd .. && pwd)/shared/meshes}
if [[ -f $test_meshes/bunny.ply ]]; then
  mesh=$test_meshes/bunny.ply
  opts="--position 0.04,0.21,0.16 --velocity 0.05,-0.02,0 --mass 1 --spin-momentum 0.00002 --axial-inertia 0.000002 --time 2.5 --sample-dt 0.002"
  query="t=0.5&$query"
elif [[ -f $test_meshes/spot.obj ]]; then
  mesh=$test_meshes/spot.obj
  opts="--position 0.7,0.2,0.25 --velocity 0,0.3,0.1 --mass 1 --spin-momentum 0.6 --axial-inertia 0.1 --time 8 --sample-dt 0.005"
  query="t=1.5&view=1,0.35,0.6&up=0,1,0&zoom=1.05"
else
  echo "make-pictures: no bunny.ply or spot.obj in $test_meshes; the bundled meshes/ellipsoid.obj stands in"
  mesh=meshes/ellipsoid.obj
  opts="--position 1.2,0,0.3 --velocity 0,0.3,0.1 --mass 1 --spin-momentum 0.6 --axial-inertia 0.1 --time 8 --sample-dt 0.005"
  query="t=1.5&view=1,0.35,0.6&up=0,0,1"
fi
"$gg" view "$mesh" --method jet --jet-rings 3 --title "A disk's path on $(basename "$mesh") (K of the vertex jets)" \
  --simulate "$opts" -o "$work/mesh.html" >/dev/null
shoot "$work/mesh.html" "$query" docs/images/view-mesh.png
