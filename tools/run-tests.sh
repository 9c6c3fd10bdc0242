#!/usr/bin/env bash
# The whole set-up and every test: install packages, configure, build, run ctest; then
# the sanitizer stage (below). Used by .ci/run. BUILD_DIR overrides the build folder
# (default build/; the sanitizer build goes to BUILD_DIR-asan). GG_SANITIZE_STAGE=0
# skips the sanitizer stage, GG_SANITIZE_STAGE=all runs every test binary under it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
build=${BUILD_DIR:-build}
jobs=$(nproc 2>/dev/null || echo 2)
# CI (CI=true) skips building the benchmarks to stay inside its 20 minutes on 2 cores
# (docs/robustness.md, "Rerunning the checks"); a plain run builds them.
bench=ON
if [[ ${CI:-} == true ]]; then bench=OFF; fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DGG_BUILD_BENCHMARKS=$bench
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 900

stage=${GG_SANITIZE_STAGE:-ci}
if [[ $stage == 0 ]]; then
  echo "run-tests: sanitizer stage skipped (GG_SANITIZE_STAGE=0)"
  exit 0
fi
exec bash tools/run-sanitized.sh "$build-asan" "$stage"
