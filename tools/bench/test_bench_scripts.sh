#!/usr/bin/env bash
# ctest bench_scripts: bench_pairs.sh and walk_ratios.sh refuse bad arguments with the
# documented exit codes (2 usage, 1 bad input) and a message, and bench_pairs.sh reports a
# case of a real benchmark (bench_walk against itself, one round): its arguments and output,
# not its speed. usage: test_bench_scripts.sh BENCH_WALK
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bw=$1
fail=0
expect() {  # expect CODE PATTERN COMMAND...: exit code CODE, stdout+stderr matching PATTERN
  local code=$1 pattern=$2
  shift 2
  local out rc
  out=$("$@" 2>&1)
  rc=$?
  if [ "$rc" != "$code" ] || ! grep -Eq "$pattern" <<<"$out"; then
    echo "FAIL: $* -> exit $rc (wanted $code), output: $out"
    fail=1
  fi
}
expect 2 "usage:" bash "$here/bench_pairs.sh"
expect 2 "ROUNDS" bash "$here/bench_pairs.sh" "$bw" "$bw" x 'BM_WanderCachedL0$'
expect 2 "REPETITIONS" bash "$here/bench_pairs.sh" "$bw" "$bw" 1 'BM_WanderCachedL0$' 0
expect 1 "not an executable" bash "$here/bench_pairs.sh" /nonexistent "$bw" 1 'x'
expect 1 "no case" bash "$here/bench_pairs.sh" "$bw" "$bw" 1 'NoSuchCase'
expect 0 "^BM_WanderCachedL0 +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ \[[0-9.]+-[0-9.]+\] \(M/s\)" \
  bash "$here/bench_pairs.sh" "$bw" "$bw" 1 'BM_WanderCachedL0$' 1
expect 2 "usage:" bash "$here/walk_ratios.sh"
expect 2 "ROUNDS" bash "$here/walk_ratios.sh" "$bw" 0
expect 1 "not an executable" bash "$here/walk_ratios.sh" /nonexistent
exit $fail
