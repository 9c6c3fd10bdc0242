#!/usr/bin/env bash
# Runs the libFuzzer targets of tools/fuzz for a while and reports what they found.
#
#   tools/fuzz/run.sh [SECONDS] [TARGET...]
#
# SECONDS per target (default 600); TARGETs are fuzz_* names (default: every
# tools/fuzz/fuzz_*.cpp). At most two targets run at a time (GG_FUZZ_JOBS to change),
# each under nice -n 10, with -max_total_time=SECONDS -rss_limit_mb=2048 -timeout=10, in
# fork mode (-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1: a crash inside
# assimp, which our code cannot prevent, must not end the run; every crash is still kept
# as an artifact).
#
# Build: the fuzz build in $GG_FUZZ_BUILD (default build-fuzz beside this checkout's
# CMakeLists.txt) is configured if missing (clang, -DGG_FUZZ=ON) and each target is built
# with -j1, unless GG_FUZZ_NO_BUILD=1 (then the executables must exist).
# Layout under the build dir:
#   fuzz-seeds/<fmt>/     seeds from make_seeds.py (rewritten on every run)
#   fuzz-corpus/<target>/ the corpus (kept between runs; new inputs go here)
#   fuzz-artifacts/<target>/ crash-*, leak-*, timeout-*, oom-* inputs
#   fuzz-logs/<target>.log the fuzzer's output
# Report, per target: seconds run, executions, coverage (cov: edges, ft: features),
# corpus size, and the number of artifacts; then the artifacts grouped by what they do
# when re-run with the current executable (an artifact that no longer reproduces was
# fixed since: delete it). Exit status 1 if any target left an artifact.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${GG_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${GG_FUZZ_JOBS:-2}"

seconds=600
if [[ $# -gt 0 && "$1" =~ ^[0-9]+$ ]]; then
  seconds="$1"
  shift
fi
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for f in "$here"/fuzz_*.cpp; do targets+=("$(basename "$f" .cpp)"); done
fi

if [[ "${GG_FUZZ_NO_BUILD:-0}" != 1 ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DGG_FUZZ=ON -DGG_BUILD_TESTS=OFF \
      -DGG_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo
  fi
  built=()
  for t in "${targets[@]}"; do
    if nice -n 10 cmake --build "$build" --target "$t" -j1; then
      built+=("$t")
    else
      echo "run.sh: $t does not build; skipped" >&2
    fi
  done
  targets=("${built[@]}")
  [[ ${#targets[@]} -gt 0 ]] || { echo "run.sh: nothing built" >&2; exit 2; }
fi

python3 "$here/make_seeds.py" "$build/fuzz-seeds" >/dev/null

# The seed directory of a target: fuzz_ply -> fuzz-seeds/ply (none for other targets).
seeds_of() {
  local fmt="${1#fuzz_}"
  [[ -d "$build/fuzz-seeds/$fmt" ]] && echo "$build/fuzz-seeds/$fmt"
  return 0
}

run_one() {
  local t="$1" exe="$build/tools/fuzz/$1"
  local corpus="$build/fuzz-corpus/$t" art="$build/fuzz-artifacts/$t" log="$build/fuzz-logs/$t.log"
  mkdir -p "$corpus" "$art" "$(dirname "$log")"
  local args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -artifact_prefix="$art/"
              -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 -print_final_stats=1)
  [[ -f "$here/$t.dict" ]] && args+=(-dict="$here/$t.dict")
  local seeds
  seeds="$(seeds_of "$t")"
  local start end
  start=$(date +%s)
  # -fork keeps the fuzzing in child jobs; the seeds are read, new inputs go to $corpus.
  nice -n 10 "$exe" "${args[@]}" "$corpus" ${seeds:+"$seeds"} >"$log" 2>&1 || true
  end=$(date +%s)
  echo "$((end - start))" >"$log.seconds"
}

if [[ ! -x "$build/tools/fuzz/${targets[0]}" ]]; then
  echo "run.sh: no $build/tools/fuzz/${targets[0]} (build it, or unset GG_FUZZ_NO_BUILD)" >&2
  exit 2
fi

echo "run.sh: ${#targets[@]} targets, ${seconds} s each, ${jobs} at a time; logs in $build/fuzz-logs"
running=0
for t in "${targets[@]}"; do
  if [[ $running -ge $jobs ]]; then
    wait -n || true
    running=$((running - 1))
  fi
  echo "run.sh: $(date +%H:%M:%S) start $t"
  run_one "$t" &
  running=$((running + 1))
done
wait || true

# One line per kind of finding: the first sanitizer / FUZZ BUG / signal line and the
# first stack frame outside libFuzzer and the sanitizers, addresses stripped.
signature() {
  local exe="$1" input="$2" out
  out="$(ASAN_OPTIONS=symbolize=1 timeout 60 "$exe" -runs=1 "$input" 2>&1 || true)"
  local what frame
  what="$(grep -m1 -E 'FUZZ BUG|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|ALARM|out-of-memory' <<<"$out" |
          sed -E 's/==[0-9]+==//; s/0x[0-9a-f]+/ADDR/g; s/ on address ADDR.*//; s/ \(pid [0-9]+\)//' | cut -c1-110)"
  frame="$(grep -E '^ +#[0-9]+ ' <<<"$out" | grep -vE 'libFuzzer|fuzzer::|__sanitizer|__asan|__lsan|__ubsan|libc\.so|libstdc|raise|abort|gg::fuzz::bug|interceptor|in operator new|in malloc|in calloc|in realloc|in strncmp|in memcpy|in memmove|in strlen' |
           head -n1 | sed -E 's/^ +#[0-9]+ 0x[0-9a-f]+ in //; s/^ +#[0-9]+ 0x[0-9a-f]+ +//; s/\(BuildId.*//; s/\+0x[0-9a-f]+\)/)/' | cut -c1-110)"
  [[ -z "$what" ]] && what="(no report with the current executable: fixed since)"
  echo "$what | ${frame:-?}"
}

status=0
printf '\n%-12s %8s %12s %8s %8s %8s  %s\n' target seconds execs cov ft corpus artifacts
for t in "${targets[@]}"; do
  log="$build/fuzz-logs/$t.log"
  art="$build/fuzz-artifacts/$t"
  secs="$(cat "$log.seconds" 2>/dev/null || echo '?')"
  # Fork mode prints "#N: cov: C ft: F corp: K ..." lines; the last one is the total.
  last="$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)"
  execs="$(sed -E 's/^#([0-9]+).*/\1/' <<<"$last")"
  cov="$(grep -oE 'cov: [0-9]+' <<<"$last" | awk '{print $2}')"
  ft="$(grep -oE 'ft: [0-9]+' <<<"$last" | awk '{print $2}')"
  corp="$(find "$build/fuzz-corpus/$t" -type f | wc -l)"
  arts="$(find "$art" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) \
          -printf '%f\n' 2>/dev/null | sort | tr '\n' ' ')"
  [[ -n "$arts" ]] && status=1
  printf '%-12s %8s %12s %8s %8s %8s  %s\n' "$t" "$secs" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$corp" \
    "$(wc -w <<<"$arts" | tr -d ' ') files"
done

# Triage: artifacts grouped by signature, with one example file each.
for t in "${targets[@]}"; do
  art="$build/fuzz-artifacts/$t"
  files=("$art"/crash-* "$art"/leak-* "$art"/timeout-* "$art"/oom-*)
  declare -A count=() example=()
  for f in "${files[@]}"; do
    [[ -f "$f" ]] || continue
    sig="$(signature "$build/tools/fuzz/$t" "$f")"
    count["$sig"]=$(( ${count["$sig"]:-0} + 1 ))
    example["$sig"]="$(basename "$f")"
  done
  if [[ ${#count[@]} -gt 0 ]]; then
    echo
    echo "$t findings (re-run with the current executable; count, example, signature):"
    for sig in "${!count[@]}"; do printf '  %4d  %s\n        %s\n' "${count[$sig]}" "${example[$sig]}" "$sig"; done
  fi
  unset count example
done
exit $status
