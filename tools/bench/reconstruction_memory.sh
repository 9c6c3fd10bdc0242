#!/usr/bin/env bash
# Whole-process time and peak resident memory of the reconstruction on a 1.31M-face
# icosphere (level 8), beside the mesh walk's set-up on the same file in the same run:
#   simulate --geometry mesh   --time 0.01   (load, field, walk set-up, a short walk)
#   simulate --geometry smooth --time 0.01   (load, jets, S_h, a short smooth walk)
#   curvature --method jet                   (load, jets)
# usage: tools/bench/reconstruction_memory.sh [BUILD_DIR]   (needs /usr/bin/time: Debian package time)
set -euo pipefail
build=${1:-build}
gg="$build/src/gyrogauss"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$gg" generate sphere:R=1 --resolution 8 -o "$tmp/s8.ply" >/dev/null 2>&1
common=(--position 0.6,0,0.8 --velocity 0,1,0 --mass 1 --spin-momentum 1 --time 0.01 --json)
run() {
  local label=$1
  shift
  /usr/bin/time -f "%e %M" -o "$tmp/t" "$@" >/dev/null
  read -r secs kb <"$tmp/t"
  awk -v l="$label" -v s="$secs" -v k="$kb" 'BEGIN { printf "%-28s %7.2f s  %7.0f MB peak resident\n", l, s, k / 1024 }'
}
run "simulate --geometry mesh" "$gg" simulate "$tmp/s8.ply" "${common[@]}"
run "simulate --geometry smooth" "$gg" simulate "$tmp/s8.ply" "${common[@]}" --geometry smooth
run "curvature --method jet" "$gg" curvature "$tmp/s8.ply" --method jet --json
