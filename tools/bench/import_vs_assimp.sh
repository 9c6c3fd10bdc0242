#!/usr/bin/env bash
# Import per format as whole processes (issue 16): `gyrogauss info` (import, weld,
# validate, connectivity, the topology report) against tools/bench/assimp_read (assimp's
# ReadFile with Triangulate | ValidateDataStructure, nothing else) on the same 1.31M-face
# sphere (generate sphere:R=1 --resolution 8) as binary STL, binary PLY and OBJ.
# Each program runs RUNS times per format, alternating; printed: the median wall time,
# the median and the least CPU time (user + system: on a shared machine the steadier
# figures, the least being the run least disturbed), each with the ratio, and the peak
# resident memory of both.
# usage: tools/bench/import_vs_assimp.sh [BUILD_DIR] [RUNS] [LEVEL]
#   (needs /usr/bin/time, Debian package time; BUILD_DIR defaults to build)
set -euo pipefail
build=${1:-build}
runs=${2:-7}
level=${3:-8}
gg=${GG:-$build/src/gyrogauss}  # GG=path: another gyrogauss binary (e.g. a baseline build)
assimp="$build/tools/bench/assimp_read"
for p in "$gg" "$assimp"; do [[ -x $p ]] || { echo "missing $p (build the gyrogauss and assimp_read targets)" >&2; exit 2; }; done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for ext in ply obj; do "$gg" generate sphere:R=1 --resolution "$level" -o "$tmp/s.$ext" >/dev/null 2>&1; done
# binary STL: from generate when it writes STL, else converted from the binary PLY
# (float32 corners, as any binary STL has)
if ! "$gg" generate sphere:R=1 --resolution "$level" -o "$tmp/s.stl" >/dev/null 2>&1; then
  /usr/bin/python3 - "$tmp/s.ply" "$tmp/s.stl" <<'PY'
import sys, numpy as np
data = open(sys.argv[1], 'rb').read()
end = data.index(b'end_header\n') + len(b'end_header\n')
header = data[:end].decode().split('\n')
nv = nf = 0; vtypes = []; element = None
for line in header:
    w = line.split()
    if not w: continue
    if w[0] == 'element': element = w[1]; n = int(w[2]); nv = n if element == 'vertex' else nv; nf = n if element == 'face' else nf
    if w[0] == 'property' and element == 'vertex': vtypes.append(w[1])
    if w[0] == 'property' and element == 'face': assert w[1:4] == ['list', 'uchar', 'int'] or w[1:4] == ['list', 'uint8', 'int32'], w
    if w[0] == 'element' and element not in ('vertex', 'face'): raise SystemExit('unexpected element ' + element)
names = {'float': 'f4', 'float32': 'f4', 'double': 'f8', 'float64': 'f8'}
vdt = np.dtype([('p%d' % i, '<' + names[t]) for i, t in enumerate(vtypes)])
v = np.frombuffer(data, vdt, nv, end)
xyz = np.stack([v['p0'], v['p1'], v['p2']], axis=1).astype('<f4')
f = np.frombuffer(data, np.dtype([('n', 'u1'), ('i', '<i4', 3)]), nf, end + nv * vdt.itemsize)
assert (f['n'] == 3).all()
rec = np.zeros(nf, np.dtype([('normal', '<f4', 3), ('c', '<f4', (3, 3)), ('attr', '<u2')]))
rec['c'] = xyz[f['i']]
with open(sys.argv[2], 'wb') as out:
    out.write(b'gyrogauss benchmark sphere'.ljust(80, b' ')); out.write(np.uint32(nf).tobytes()); out.write(rec.tobytes())
PY
fi
# once each, unmeasured: the files and both programs in the page cache
for ext in stl ply obj; do "$gg" info "$tmp/s.$ext" >/dev/null; "$assimp" "$tmp/s.$ext" >/dev/null; done
# measure PREFIX COMMAND...: appends to PREFIX.wall the wall time (ns clock, not time's
# 10 ms one), to PREFIX.cpu user + system CPU time, to PREFIX.peak the peak resident kB.
# On a shared machine the CPU time is the steadier figure (waiting for a core is not in
# it); both ratios are printed.
measure() {
  local prefix=$1
  shift
  local t0 t1 u s kb
  t0=$(date +%s%N)
  /usr/bin/time -f "%U %S %M" -o "$tmp/t" "$@" >/dev/null
  t1=$(date +%s%N)
  echo "$(( (t1 - t0) / 1000 ))e-6" >>"$prefix.wall"
  read -r u s kb <"$tmp/t"
  awk -v u="$u" -v s="$s" 'BEGIN { print u + s }' >>"$prefix.cpu"
  echo "$kb" >>"$prefix.peak"
}
minimum() { sort -g | head -1; }
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
echo "medians of $runs runs each, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-5s | %9s %9s %6s | %9s %9s %6s | %9s %9s %6s | %9s %9s\n" format "assimp" "gg info" ratio "assimp" "gg info" ratio "assimp" "gg info" ratio "assimp" "gg info"
printf "%-5s | %9s %9s %6s | %9s %9s %6s | %9s %9s %6s | %9s %9s\n" "" "wall s" "wall s" "" "cpu s" "cpu s" "" "min cpu" "min cpu" "" "peak MB" "peak MB"
for ext in stl ply obj; do
  rm -f "$tmp"/a.* "$tmp"/g.*
  for ((i = 0; i < runs; ++i)); do
    measure "$tmp/a" "$assimp" "$tmp/s.$ext"
    measure "$tmp/g" "$gg" info "$tmp/s.$ext"
  done
  awk -v f="$ext" -v aw="$(median <"$tmp/a.wall")" -v gw="$(median <"$tmp/g.wall")" \
    -v ac="$(median <"$tmp/a.cpu")" -v gc="$(median <"$tmp/g.cpu")" \
    -v an="$(minimum <"$tmp/a.cpu")" -v gn="$(minimum <"$tmp/g.cpu")" \
    -v am="$(median <"$tmp/a.peak")" -v gm="$(median <"$tmp/g.peak")" \
    'BEGIN { printf "%-5s | %9.3f %9.3f %6.2f | %9.3f %9.3f %6.2f | %9.2f %9.2f %6.2f | %9.0f %9.0f\n", f, aw, gw, gw / aw, ac, gc, gc / ac, an, gn, gn / an, am / 1024, gm / 1024 }'
done
