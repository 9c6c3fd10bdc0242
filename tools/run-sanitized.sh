#!/usr/bin/env bash
# The sanitizer stage: AddressSanitizer + UndefinedBehaviorSanitizer (gcc,
# -fno-sanitize-recover=undefined: any UB report fails) on the program and the tests.
#   tools/run-sanitized.sh [BUILD_DIR] [ci|all]
# ci (what tools/run-tests.sh runs): the bad-input corpus through the sanitized program,
#   and the test binaries listed in CI_TESTS below (the input paths, the walk, the CLI
#   contract); the rest of the suite is numerics that the Release run covers and that
#   run 3-10x slower here (see README "Bad input").
# all: every test binary of the suite, then the corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-asan}
stage=${2:-ci}
jobs=$(nproc 2>/dev/null || echo 2)
CI_TESTS=(test_import test_import_contained test_fuzz_regressions test_validate test_weld
          test_repair test_halfedge_mesh test_load_fast_paths test_walk test_walk_stress
          test_cli_simulate test_reconstruction)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# -O1 -g1 (line tables for the reports), asserts on: quicker to compile on 2 cores than
# RelWithDebInfo, and what the sanitizers' documentation recommends.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g1" -DGG_SANITIZE=ON \
  -DGG_BUILD_BENCHMARKS=OFF >/dev/null
if [[ $stage == all ]]; then
  cmake --build "$build" -j"$jobs"
  mapfile -t tests < <(cd "$build/tests" && ls test_* | grep -v '\.' || true)
else
  tests=()
  for t in "${CI_TESTS[@]}"; do [[ -f tests/$t.cpp ]] && tests+=("$t"); done
  cmake --build "$build" -j"$jobs" --target gyrogauss "${tests[@]}"
fi

failed=()
start=$(date +%s)
# The binaries run $jobs at a time (each its own log; the lines below in list order).
run_one() {
  local t=$1 exe="$build/tests/$1" t0
  t0=$(date +%s)
  if [[ ! -x $exe ]]; then echo "not built" >"$build/$t.status"; return; fi
  if "$exe" --gtest_brief=1 >"$build/$t.log" 2>&1; then
    echo "ok ($(( $(date +%s) - t0 )) s)" >"$build/$t.status"
  else
    echo "FAILED" >"$build/$t.status"
  fi
}
running=0
for t in "${tests[@]}"; do
  rm -f "$build/$t.status"
  run_one "$t" &
  if (( ++running >= jobs )); then wait -n || true; running=$((running - 1)); fi
done
wait
for t in "${tests[@]}"; do
  status=$(cat "$build/$t.status" 2>/dev/null || echo "FAILED (no status)")
  echo "sanitize: $t $status"
  case $status in
    ok*) ;;
    FAILED*) echo "sanitize: log: $build/$t.log"; tail -40 "$build/$t.log"; failed+=("$t") ;;
    *) failed+=("$t") ;;
  esac
done
t0=$(date +%s)
if /usr/bin/python3 tests/corpus/run_corpus.py --binary "$build/src/gyrogauss" --out "$build/corpus" >"$build/corpus.log" 2>&1; then
  echo "sanitize: bad-input corpus ok ($(( $(date +%s) - t0 )) s)"
else
  echo "sanitize: bad-input corpus FAILED (log: $build/corpus.log)"; tail -40 "$build/corpus.log"; failed+=(corpus)
fi
echo "sanitize: ${#tests[@]} test binaries and the corpus in $(( $(date +%s) - start )) s"
if ((${#failed[@]})); then
  echo "sanitize: FAILED: ${failed[*]}"
  exit 1
fi
