#!/usr/bin/env bash
# Installs every Debian 12 package gyrogauss needs to build, test and plot: the C++
# libraries, the Python module's (pybind11, pytest, Dask), and the 3D view's (chromium for
# its browser test, python3-vtk9 to read the VTK files back).
# A no-op when all are there; otherwise runs apt-get update, then installs what is missing.
# Then three.js for the 3D view's page: npm ci in tools/view (see below).
set -euo pipefail

packages=(
  ca-certificates cmake make g++ pkgconf git
  libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libassimp-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libboost-dev libboost-math-dev libtbb-dev
  python3 python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-distributed python3-pandas
  python3-venv python3-vtk9 chromium time
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
apt_updated=0
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  apt_updated=1
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# three.js for `gyrogauss view` (docs/view.md): the npm package pinned by
# tools/view/package-lock.json, into tools/view/node_modules (git-ignored), embedded into
# the program at build time. npm: Debian's package (it brings nodejs) only when there is no
# npm at all; a machine with another nodejs that provides npm (e.g. nodesource's) keeps it,
# since Debian's npm conflicts with that nodejs.
view_dir="$(cd "$(dirname "$0")" && pwd)/view"
if [[ -f "$view_dir/package-lock.json" ]]; then
  if ! command -v npm >/dev/null 2>&1; then
    echo "setup: installing npm (Debian) for three.js"
    if ((apt_updated == 0)); then $SUDO apt-get update -qq; fi
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends npm
  fi
  if [[ -f "$view_dir/node_modules/three/package.json" ]] &&
     [[ "$(cd "$view_dir" && node -p "require('./node_modules/three/package.json').version" 2>/dev/null)" == \
        "$(cd "$view_dir" && node -p "require('./package-lock.json').packages['node_modules/three'].version" 2>/dev/null)" ]]; then
    echo "setup: three.js present in tools/view/node_modules"
  else
    echo "setup: npm ci in tools/view (three.js)"
    (cd "$view_dir" && npm ci --no-audit --no-fund --loglevel=error)
  fi
fi
