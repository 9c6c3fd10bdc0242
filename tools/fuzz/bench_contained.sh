#!/usr/bin/env bash
# Measures the overhead of containment (io/contained.h) at 1.3M faces, for our own PLY
# reader and for glTF (assimp): builds tools/fuzz/bench_contained.cpp against the library
# of a normal Release build and runs it on two generated files.
#
#   tools/fuzz/bench_contained.sh [BUILD_DIR=build-fuzzio] [REPEATS=7]
#
# BUILD_DIR must have gyrogauss and libgyrogauss.a built (cmake --build DIR --target
# gyrogauss). The files go to BUILD_DIR/bench-contained/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$(cd "${1:-$root/build-fuzzio}" && pwd)"
repeats="${2:-7}"
out="$build/bench-contained"
mkdir -p "$out"
# The library's link dependencies, as CMake resolved them for the program.
libs="$(sed -E 's/.* -o gyrogauss +//' "$build/src/CMakeFiles/gyrogauss.dir/link.txt")"
(cd "$build/src" && nice -n 10 c++ -std=c++20 -O2 -DNDEBUG -I"$root/src" "$here/bench_contained.cpp" \
   -o "$out/bench_contained" $libs)
[[ -f "$out/sphere.ply" ]] || "$build/src/gyrogauss" generate sphere:R=1 --resolution 8 -o "$out/sphere.ply"
[[ -f "$out/sphere.glb" ]] || python3 "$here/make_big_glb.py" "$out/sphere.glb" 570
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
for f in "$out/sphere.ply" "$out/sphere.glb"; do
  echo "== warm: $repeats repeats in one process"
  nice -n 10 "$out/bench_contained" "$f" "$repeats"
  echo "== cold: one import per fresh process, median of $repeats"
  for mode in direct contained file; do
    ms="$(for i in $(seq "$repeats"); do nice -n 10 "$out/bench_contained" "$f" once "$mode"; done | median)"
    eval "cold_$mode=$ms"
    printf '  %-10s %9s ms\n' "$mode" "$ms"
  done
  awk -v d="$cold_direct" -v c="$cold_contained" 'BEGIN {printf "  contained / direct = %.2f (+%.1f ms)\n", c / d, c - d}'
done
