#!/usr/bin/env bash
# Installs every Debian 12 package gyrogauss needs to build, test and plot: the C++
# libraries, the Python module's (pybind11, pytest, Dask), and the 3D view's (chromium for
# its browser test, python3-vtk9 to read the VTK files back).
# A no-op when all are there; otherwise runs apt-get update, then installs what is missing.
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

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
