#!/usr/bin/env bash
# The view page of a 1.3M-face sphere (icosphere level 8, 1,310,720 faces) with a path:
# its size, the time gyrogauss view takes to write it, and the time to the first frame in
# headless Chromium (software WebGL): the page's own performance.now() at the end of its
# first render (gl.finish), i.e. from navigation start: reading, base64 decoding, normals,
# upload and drawing. Usage: tools/view/bench_page.sh [BUILD_DIR] [LEVEL]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
level=${2:-8}
gg="$build/src/gyrogauss"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$gg" generate sphere:R=1 --resolution "$level" -o "$work/sphere.ply" >/dev/null
start=$(date +%s.%N)
"$gg" view "$work/sphere.ply" --simulate "--position 1,0,0.2 --velocity 0,1,0.3 --mass 1 --spin-momentum 4 --time 3" \
  -o "$work/sphere.html" 2>/dev/null
end=$(date +%s.%N)
echo "view: $(echo "$end - $start" | bc) s to write, $(stat -c %s "$work/sphere.html") bytes"
for run in 1 2; do
  profile=$(mktemp -d -p "$work")
  t0=$(date +%s.%N)
  dom=$(chromium --headless --no-sandbox --enable-unsafe-swiftshader --use-angle=swiftshader --disable-gpu \
    --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --window-size=1200,800 --dump-dom "file://$work/sphere.html?t=1" 2>/dev/null)
  t1=$(date +%s.%N)
  echo "chromium run $run: $(grep -o '<title>[^<]*' <<<"$dom" | head -1 | sed 's/<title>//'); first frame at" \
       "$(grep -o 'data-first-frame-ms="[0-9]*"' <<<"$dom" | grep -o '[0-9]*') ms after navigation" \
       "(page script $(grep -o 'data-setup-ms="[0-9]*"' <<<"$dom" | grep -o '[0-9]*') ms); chromium process $(echo "$t1 - $t0" | bc) s"
done
