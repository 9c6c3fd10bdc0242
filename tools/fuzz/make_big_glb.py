#!/usr/bin/env python3
"""A large GLB for timing (tools/fuzz/bench_contained.sh): a closed UV sphere of radius 1.

    make_big_glb.py OUT.glb [RINGS=570]

RINGS latitude bands and 2*RINGS longitude segments: 4 * RINGS * (RINGS - 1) faces, so
RINGS=570 gives 1,297,320 (uint32 indices, float positions, one BIN chunk).
"""
import array
import json
import math
import struct
import sys


def main():
    out = sys.argv[1]
    rings = int(sys.argv[2]) if len(sys.argv) > 2 else 570
    seg = 2 * rings
    pos = array.array("f")
    pos.extend((0.0, 0.0, 1.0))  # north pole: vertex 0
    for i in range(1, rings):
        th = math.pi * i / rings
        z, r = math.cos(th), math.sin(th)
        for j in range(seg):
            ph = 2 * math.pi * j / seg
            pos.extend((r * math.cos(ph), r * math.sin(ph), z))
    pos.extend((0.0, 0.0, -1.0))  # south pole
    nv = len(pos) // 3
    south = nv - 1
    idx = array.array("I")

    def ring(i, j):
        return 1 + (i - 1) * seg + (j % seg)

    for j in range(seg):  # north cap, counter-clockwise seen from outside
        idx.extend((0, ring(1, j), ring(1, j + 1)))
    for i in range(1, rings - 1):
        for j in range(seg):
            a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
            idx.extend((a, c, d, a, d, b))
    for j in range(seg):
        idx.extend((south, ring(rings - 1, j + 1), ring(rings - 1, j)))
    if sys.byteorder != "little":
        pos.byteswap()
        idx.byteswap()
    ib, pb = idx.tobytes(), pos.tobytes()
    buf = ib + pb
    j = {
        "asset": {"version": "2.0", "generator": "make_big_glb.py"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(ib)},
                        {"buffer": 0, "byteOffset": len(ib), "byteLength": len(pb)}],
        "accessors": [
            {"bufferView": 0, "componentType": 5125, "count": len(idx), "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": nv, "type": "VEC3",
             "min": [-1, -1, -1], "max": [1, 1, 1]}],
    }
    js = json.dumps(j).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(buf), b"BIN\0") + buf
    with open(out, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)
    print("%s: %d vertices, %d faces" % (out, nv, len(idx) // 3))


if __name__ == "__main__":
    main()
