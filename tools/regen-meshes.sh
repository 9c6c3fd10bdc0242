#!/bin/sh
# Rebuilds the small generated meshes in meshes/ with the built gyrogauss.
#   tools/regen-meshes.sh [PATH/TO/gyrogauss]    (default: build/src/gyrogauss)
# Every mesh is `gyrogauss generate` output (docs/model.md section 7): vertices exactly on
# the analytic surface (written with round-trip precision), outward on closed ones.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
gg=${1:-"$here/build/src/gyrogauss"}
if [ ! -x "$gg" ]; then
  echo "regen-meshes: no gyrogauss executable at $gg (build it, or pass its path)" >&2
  exit 1
fi
out="$here/meshes"
mkdir -p "$out"

gen() {  # gen FILE SURFACE RESOLUTION [--irregular --seed S]
  file=$1 surface=$2 res=$3
  shift 3
  "$gg" generate "$surface" --resolution "$res" "$@" -o "$out/$file"
}

gen sphere.obj            sphere:R=1               3
gen sphere-irregular.obj  sphere:R=1               3  --irregular --seed 1
gen ellipsoid.obj         ellipsoid:a=1,b=1.5,c=2  3
gen torus.obj             torus:a=2,b=1            32
gen torus-irregular.obj   torus:a=2,b=1            32 --irregular --seed 1
gen cylinder.obj          cylinder:r=1,h=2         24
gen cone.obj              cone:r=1,h=2             32
gen saddle.obj            saddle:c=1,size=1        16
gen catenoid.obj          catenoid:c=1,h=1         32
gen plane-irregular.obj   plane:size=1             16 --irregular --seed 1
