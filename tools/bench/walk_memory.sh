#!/usr/bin/env bash
# Whole-process time and peak resident memory of `simulate` (issue 16): the ellipsoid
# a=1, b=1.5, c=2 as binary PLY at level 8 (1.31M faces) and level 3 (1,280 faces),
#   --crossings 1         load + field + walk set-up (the set-up's whole-process cost)
#   --crossings 5000000   a disk with L = 0.3 wandering (face model), and L = 0
# Times are CPU seconds (user + sys: on a shared machine wall time measures the other
# jobs). The wandering rate is net of the set-up (5e6 / (t_5e6 - t_1)); the level-3 rate
# is the cached rate of the same binary in the same run. With a second build directory, every
# line is run by both binaries (the baseline first), so each figure has its ratio.
# usage: tools/bench/walk_memory.sh BUILD_DIR [BASELINE_BUILD_DIR] [LEVEL_BIG] [CROSSINGS]
# (CROSSINGS, default 5000000: more makes the net rate less sensitive to the set-up's noise)
# (needs /usr/bin/time: Debian package time)
set -euo pipefail
build=${1:-build}
base=${2:-}
big=${3:-8}
n=${4:-5000000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
gg="$build/src/gyrogauss"
"$gg" generate ellipsoid:a=1,b=1.5,c=2 --resolution "$big" -o "$tmp/big.ply" >/dev/null
"$gg" generate ellipsoid:a=1,b=1.5,c=2 --resolution 3 -o "$tmp/small.ply" >/dev/null
common=(--position 0.6,0.7,1.1 --velocity 0.3,0.9,-0.2 --mass 1 --json)
# run BINARY MESH L CROSSINGS -> "seconds peak_kB"
run() {
  /usr/bin/time -f "%U %S %M" -o "$tmp/t" "$1/src/gyrogauss" simulate "$2" "${common[@]}" --spin-momentum "$3" \
    --crossings "$4" >"$tmp/out.json"
  awk '{ printf "%.2f %d\n", $1 + $2, $3 }' "$tmp/t"
}
builds=("$build")
[ -n "$base" ] && builds=("$base" "$build")
printf '%-10s %-6s %5s %10s %10s %12s %14s\n' build mesh L "setup cpu s" "peak MB" "walk cpu s" "M crossings/s"
for L in 0 0.3; do
  for mesh in small big; do
    for b in "${builds[@]}"; do
      read -r t1 kb1 < <(run "$b" "$tmp/$mesh.ply" "$L" 1)
      read -r t5 kb5 < <(run "$b" "$tmp/$mesh.ply" "$L" "$n")
      label=$([ "$b" = "$build" ] && echo new || echo baseline)
      awk -v b="$label" -v m="$mesh" -v L="$L" -v t1="$t1" -v k1="$kb1" -v t5="$t5" -v k5="$kb5" -v n="$n" 'BEGIN {
        k = k1 > k5 ? k1 : k5; net = t5 - t1; if (net <= 0) net = 1e-9;
        printf "%-10s %-6s %5s %10.2f %10.0f %12.2f %14.2f\n", b, m, L, t1, k / 1024, t5, n / 1e6 / net }'
    done
  done
done
