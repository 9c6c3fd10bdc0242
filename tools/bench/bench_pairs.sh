#!/usr/bin/env bash
# Two builds of a Google Benchmark executable compared case by case, in pairs: for each
# case, N rounds of (A, then B), each a separate process running that case alone, so that
# a change in the machine's load (this project's VMs share their host) falls on both builds
# of a pair alike. Per case: each build's minimum and median, and the median and range of
# the N per-round ratios B / A. The figure is a case's `crossings_per_second` counter where
# it has one (bench_walk; a ratio above 1: B is faster), else its real time per iteration
# (a ratio below 1: B is faster). Every repetition of a round counts as one sample of its
# build; the ratio of a round is that of its two medians.
#
# usage: tools/bench/bench_pairs.sh A_EXECUTABLE B_EXECUTABLE ROUNDS CASE_REGEX [REPETITIONS]
#   e.g. tools/bench/bench_pairs.sh old/tools/bench/bench_walk build/tools/bench/bench_walk 3 \
#        'BM_Wander(Big|Cached)L0$|BM_SetUpBoth/1$'
# (docs/performance.md quotes its figures from this script since the end of the eighth pass.)
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
a=$1 b=$2 rounds=$3 regex=$4 reps=${5:-3}
for x in "$a" "$b"; do
  [ -x "$x" ] || { echo "bench_pairs.sh: $x: not an executable" >&2; exit 1; }
done
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench_pairs.sh: ROUNDS must be a positive integer" >&2; exit 2; }
[[ "$reps" =~ ^[1-9][0-9]*$ ]] || { echo "bench_pairs.sh: REPETITIONS must be a positive integer" >&2; exit 2; }
cases=$("$a" --benchmark_list_tests=true --benchmark_filter="$regex" 2>/dev/null || true)
[ -n "$cases" ] || { echo "bench_pairs.sh: no case of $a matches '$regex'" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# one CASE BINARY LABEL ROUND: appends "case label round value" lines
one() {
  local filter="^$(printf '%s' "$1" | sed 's/[][\.*^$()+?{}|]/\\&/g')\$"  # (POSIX: no \/)
  "$2" --benchmark_filter="$filter" --benchmark_repetitions="$reps" --benchmark_format=json 2>/dev/null \
    >"$tmp/out.json" || { echo "bench_pairs.sh: $2 failed on $1" >&2; exit 1; }
  python3 - "$tmp/out.json" "$1" "$3" "$4" >>"$tmp/samples" <<'EOF'
import json, sys
path, case, label, rnd = sys.argv[1:]
for r in json.load(open(path))["benchmarks"]:
    if r.get("run_type") == "aggregate" or r.get("run_name", r["name"]) != case:
        continue
    v = r.get("crossings_per_second")
    kind = "rate"
    if v is None:
        v, kind = r["real_time"], "time_" + r.get("time_unit", "ns")
    print(case, label, rnd, kind, v)
EOF
}
for c in $cases; do
  for r in $(seq "$rounds"); do
    one "$c" "$a" A "$r"
    one "$c" "$b" B "$r"
    [ -t 2 ] && printf '\r%s: round %d of %d' "$c" "$r" "$rounds" >&2
  done
  [ -t 2 ] && printf '\r\033[K' >&2
done
python3 - "$tmp/samples" <<'EOF'
import collections, statistics, sys
rows = collections.defaultdict(lambda: collections.defaultdict(list))
kinds, order = {}, []
for line in open(sys.argv[1]):
    case, label, rnd, kind, v = line.split()
    if case not in kinds:
        order.append(case)
    kinds[case] = kind
    rows[case][(label, int(rnd))].append(float(v))
unit = lambda k: "M/s" if k == "rate" else k[5:]
scale = lambda k: 1e-6 if k == "rate" else 1.0
print(f"{'case':34s} {'A min':>9s} {'A med':>9s} {'B min':>9s} {'B med':>9s}  B/A median [range]")
for case in order:
    k, d = kinds[case], rows[case]
    rounds = sorted({r for (_, r) in d})
    A = [v for r in rounds for v in d[("A", r)]]
    B = [v for r in rounds for v in d[("B", r)]]
    ratios = sorted(statistics.median(d[("B", r)]) / statistics.median(d[("A", r)]) for r in rounds)
    s = scale(k)
    print(f"{case:34s} {min(A)*s:9.2f} {statistics.median(A)*s:9.2f} {min(B)*s:9.2f} {statistics.median(B)*s:9.2f}"
          f"  {statistics.median(ratios):.3f} [{ratios[0]:.3f}-{ratios[-1]:.3f}] ({unit(k)})")
EOF
