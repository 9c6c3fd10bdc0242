#!/usr/bin/env bash
# Issue 16's acceptance figures from one bench_walk executable: each out-of-cache walk's
# rate over the cached rate of the same kind, measured in turn in the same rounds (each
# case a separate process; N rounds, the medians of each case's runs, and the range of the
# per-round ratios). The cached reference of the wander on the 1.31M-face ellipsoid is the
# same wander on the level-3 ellipsoid (1,280 faces); that of the 1000 random starts on the
# 1.31M-face sphere (one after the other, or 4 at a time by walk_many) is the closed orbit
# on that sphere, which stays in cache (docs/performance.md, "Out of cache").
#
# usage: tools/bench/walk_ratios.sh BENCH_WALK_EXECUTABLE [ROUNDS]   (ROUNDS: default 3)
set -euo pipefail
if [ $# -lt 1 ]; then
  sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
bin=$1 rounds=${2:-3}
[ -x "$bin" ] || { echo "walk_ratios.sh: $bin: not an executable" >&2; exit 1; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "walk_ratios.sh: ROUNDS must be a positive integer" >&2; exit 2; }
python3 - "$bin" "$rounds" <<'EOF'
import json, re, statistics, subprocess, sys
binary, rounds = sys.argv[1], int(sys.argv[2])
# (label, out-of-cache case, cached case)
pairs = [
    ("wander, L = 0", "BM_WanderBigL0", "BM_WanderCachedL0"),
    ("wander, face (L = 0.3)", "BM_WanderBigFace", "BM_WanderCachedFace"),
    ("random starts, L = 0", "BM_RandomStartsL0", "BM_WalkGeodesicL0"),
    ("random starts, face (L = 0.3)", "BM_RandomStartsFace", "BM_WalkFaceModel"),
    ("walk_many of 4, L = 0", "BM_RandomStartsInterleavedL0/4", "BM_WalkGeodesicL0"),
    ("walk_many of 4, face", "BM_RandomStartsInterleavedFace/4", "BM_WalkFaceModel"),
]
cases = []
for _, big, cached in pairs:
    for c in (big, cached):
        if c not in cases:
            cases.append(c)
def rate(case):
    out = subprocess.run([binary, "--benchmark_filter=^" + re.escape(case) + "$", "--benchmark_format=json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"walk_ratios.sh: {binary} failed on {case}: {out.stderr.strip()[-300:]}")
    for r in json.loads(out.stdout)["benchmarks"]:
        if r.get("run_name", r["name"]) == case and "crossings_per_second" in r:
            return r["crossings_per_second"]
    sys.exit(f"walk_ratios.sh: {binary} has no case {case} with a crossings_per_second counter")
runs = {c: [] for c in cases}
for k in range(rounds):
    for c in cases:
        if sys.stderr.isatty():
            print(f"\rround {k + 1} of {rounds}: {c:40s}", end="", file=sys.stderr)
        runs[c].append(rate(c))
if sys.stderr.isatty():
    print("\r\033[K", end="", file=sys.stderr)
print(f"{'walk':32s} {'M/s':>7s} {'cached M/s':>11s}  ratio median [range over rounds]")
for label, big, cached in pairs:
    ratios = sorted(b / c for b, c in zip(runs[big], runs[cached]))
    print(f"{label:32s} {statistics.median(runs[big]) / 1e6:7.2f} {statistics.median(runs[cached]) / 1e6:11.2f}"
          f"  {statistics.median(ratios):.3f} [{ratios[0]:.3f}-{ratios[-1]:.3f}]")
EOF
