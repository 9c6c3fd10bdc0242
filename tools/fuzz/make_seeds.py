#!/usr/bin/env python3
"""Seed corpora for the importer fuzz targets (tools/fuzz/fuzz_*.cpp).

    make_seeds.py OUTDIR

writes OUTDIR/<format>/<name> for format in obj, off, ply, stl, gltf: small valid files
(a tetrahedron, an octahedron, a cube of quads, an open square, ...) in every encoding
the readers know (ASCII and binary PLY/STL, .gltf with data-URI buffers, .glb), and
near-valid ones (an index out of range, a truncated binary file, a non-manifold edge,
a repeated vertex, an inward orientation, NaN coordinates), so that the fuzzer starts
on both sides of every check. Python 3 standard library only; the output is the same
on every run.
"""
import base64
import json
import os
import struct
import sys

# ---- shapes: (positions, faces) with outward counter-clockwise faces ----

TETRA = (
    [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)],
    [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)],
)
OCTA = (
    [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)],
    [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)],
)
CUBE_QUADS = (
    [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
    [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)],
)
SQUARE = ([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], [(0, 1, 2), (0, 2, 3)])
# Three triangles on one edge (0-1): non-manifold.
FIN = ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)], [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
# Two tetrahedra sharing one vertex: a non-manifold (bow-tie) vertex.
BOWTIE = (
    TETRA[0] + [(-1, 0, 0), (0, -1, 0), (0, 0, -1)],
    TETRA[1] + [(0, 5, 4), (0, 4, 6), (0, 6, 5), (4, 5, 6)],
)
INWARD = (TETRA[0], [(a, c, b) for a, b, c in TETRA[1]])
MIXED = (TETRA[0], [TETRA[1][0], (0, 3, 1)] + TETRA[1][2:])  # one face flipped
REPEATED = (TETRA[0], TETRA[1] + [(0, 0, 1)])
DUPLICATE = (TETRA[0], TETRA[1] + [(1, 0, 2)])
COLLINEAR = ([(0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0)], [(0, 1, 2), (0, 1, 3)])


def tri(faces):
    out = []
    for f in faces:
        for k in range(1, len(f) - 1):
            out.append((f[0], f[k], f[k + 1]))
    return out


def write(outdir, fmt, name, data):
    d = os.path.join(outdir, fmt)
    os.makedirs(d, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def num(x):
    return repr(float(x)) if isinstance(x, float) else str(x)


# ---- OBJ ----

def obj(shape, extra=""):
    p, f = shape
    s = "# seed\n" + "".join("v %s %s %s\n" % tuple(map(num, v)) for v in p)
    s += "".join("f " + " ".join(str(i + 1) for i in face) + "\n" for face in f)
    return s + extra


def obj_seeds(out):
    write(out, "obj", "tetra.obj", obj(TETRA))
    write(out, "obj", "cube-quads.obj", obj(CUBE_QUADS))
    p, f = OCTA
    s = "o octa\nmtllib x.mtl\n" + "".join("v %d %d %d\nvn 0 0 1\nvt 0.5 0.5\n" % v for v in p)
    s += "g all\ns 1\nusemtl m\n" + "".join("f %d/%d/%d %d/%d %d//%d\n" % (a + 1, a + 1, a + 1, b + 1, b + 1, c + 1, c + 1)
                                              for a, b, c in f)
    write(out, "obj", "octa-slashes.obj", s)
    # Negative (relative) indices, faces before their vertices, comments, CRLF.
    s = "f 1 2 3 # forward\r\n" + "".join("v %s %s %s\r\n" % tuple(map(num, v)) for v in TETRA[0])
    s += "f -4 -2 -3\r\nf -4 -3 -1\r\nf -4 -1 -2\r\nl 1 2\r\np 3\r\n"
    write(out, "obj", "negative-forward.obj", s)
    write(out, "obj", "square-floats.obj", obj(([(0.5, -1e-3, 2.5e10), (1e-300, 0, 0), (1, 1, 0), (0, 1, 1e150)], SQUARE[1])))
    write(out, "obj", "fin.obj", obj(FIN))
    write(out, "obj", "bowtie.obj", obj(BOWTIE))
    write(out, "obj", "inward.obj", obj(INWARD))
    write(out, "obj", "mixed.obj", obj(MIXED))
    write(out, "obj", "repeated.obj", obj(REPEATED))
    write(out, "obj", "duplicate.obj", obj(DUPLICATE))
    write(out, "obj", "collinear.obj", obj(COLLINEAR))
    write(out, "obj", "nan.obj", "v nan 0 0\nv 1 inf 0\nv 0 1 -inf\nf 1 2 3\n")
    write(out, "obj", "bad-index.obj", obj(TETRA, "f 1 2 9\n"))
    write(out, "obj", "zero-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
    write(out, "obj", "two-corners.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n")


# ---- OFF ----

def off(shape, header="OFF", same_line=False, extra_vertex="", extra_face=""):
    p, f = shape
    counts = "%d %d 0" % (len(p), len(f))
    s = (header + " " + counts + "\n") if same_line else (header + "\n# comment\n" + counts + "\n\n")
    s += "".join("%s %s %s%s\n" % (tuple(map(num, v)) + (extra_vertex,)) for v in p)
    s += "".join("%d %s%s\n" % (len(face), " ".join(map(str, face)), extra_face) for face in f)
    return s


def off_seeds(out):
    write(out, "off", "tetra.off", off(TETRA))
    write(out, "off", "cube-quads.off", off(CUBE_QUADS, same_line=True))
    write(out, "off", "octa-coff.off", off(OCTA, header="COFF", extra_vertex=" 255 0 0 255"))
    write(out, "off", "octa-noff.off", off(OCTA, header="NOFF", extra_vertex=" 0 0 1"))
    write(out, "off", "tetra-face-colour.off", off(TETRA, extra_face=" 1 0 0"))
    write(out, "off", "fin.off", off(FIN))
    write(out, "off", "bowtie.off", off(BOWTIE))
    write(out, "off", "inward.off", off(INWARD))
    write(out, "off", "repeated.off", off(REPEATED))
    write(out, "off", "collinear.off", off(COLLINEAR))
    write(out, "off", "bad-index.off", off(TETRA)[:-6] + "3 0 1 7\n")
    write(out, "off", "truncated.off", off(OCTA)[:-20])
    write(out, "off", "too-few-faces.off", "OFF\n4 9 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n")
    write(out, "off", "binary.off", b"OFF BINARY\n" + struct.pack(">iii", 3, 1, 0) + struct.pack(">9f", *range(9)))


# ---- PLY ----

def ply_header(fmt, nv, nf, vertex_props, face_line, extra_elements=""):
    s = "ply\nformat %s 1.0\ncomment seed\nelement vertex %d\n" % (fmt, nv)
    s += "".join("property %s %s\n" % vp for vp in vertex_props)
    if nf is not None:
        s += "element face %d\n%s\n" % (nf, face_line)
    return s + extra_elements + "end_header\n"


def ply_ascii(shape, vertex_props=(("float", "x"), ("float", "y"), ("float", "z")), extra=None):
    p, f = shape
    s = ply_header("ascii", len(p), len(f), vertex_props, "property list uchar int vertex_indices")
    for v in p:
        s += " ".join(map(num, v)) + (" " + extra if extra else "") + "\n"
    s += "".join("%d %s\n" % (len(face), " ".join(map(str, face))) for face in f)
    return s


def ply_binary(shape, big=False, coord="f", index="i", count="B", with_normals=False):
    p, f = shape
    e = ">" if big else "<"
    names = {"f": "float", "d": "double", "i": "int", "I": "uint", "H": "ushort", "h": "short", "B": "uchar",
             "b": "char"}
    props = [(names[coord], "x"), (names[coord], "y"), (names[coord], "z")]
    if with_normals:
        props += [("float", "nx"), ("float", "ny"), ("float", "nz"), ("uchar", "red")]
    s = ply_header("binary_big_endian" if big else "binary_little_endian", len(p), len(f), props,
                   "property list %s %s vertex_indices" % (names[count], names[index])).encode()
    for v in p:
        s += struct.pack(e + "3" + coord, *v)
        if with_normals:
            s += struct.pack(e + "3fB", 0, 0, 1, 200)
    for face in f:
        s += struct.pack(e + count + str(len(face)) + index, len(face), *face)
    return s


def ply_seeds(out):
    write(out, "ply", "tetra-ascii.ply", ply_ascii(TETRA))
    write(out, "ply", "cube-quads-ascii.ply", ply_ascii(CUBE_QUADS))
    write(out, "ply", "octa-ascii-colour.ply",
          ply_ascii(OCTA, (("double", "x"), ("double", "y"), ("double", "z"), ("uchar", "red"), ("uchar", "green")),
                    extra="10 20"))
    write(out, "ply", "tetra-le.ply", ply_binary(TETRA))
    write(out, "ply", "tetra-be.ply", ply_binary(TETRA, big=True))
    write(out, "ply", "octa-le-double-uint.ply", ply_binary(OCTA, coord="d", index="I", with_normals=True))
    write(out, "ply", "cube-be-short-ushort.ply", ply_binary(CUBE_QUADS, big=True, coord="h", index="H", count="b"))
    # Triangle strips with a -1 restart (igea.ply style), ASCII and binary.
    p = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 2, 0), (1, 2, 0)]
    strip = [0, 1, 2, 3, -1, 2, 3, 4, 5]
    head = ply_header("ascii", len(p), None, (("float", "x"), ("float", "y"), ("float", "z")), "",
                      "element tristrips 1\nproperty list int int vertex_indices\n")
    write(out, "ply", "strips-ascii.ply",
          head + "".join("%d %d %d\n" % v for v in p) + "%d %s\n" % (len(strip), " ".join(map(str, strip))))
    headb = ply_header("binary_little_endian", len(p), None, (("float", "x"), ("float", "y"), ("float", "z")), "",
                       "element tristrips 1\nproperty list int int vertex_indices\n").encode()
    body = b"".join(struct.pack("<3f", *v) for v in p) + struct.pack("<i%di" % len(strip), len(strip), *strip)
    write(out, "ply", "strips-le.ply", headb + body)
    # Face element before the vertex element, and an extra element skipped.
    s = "ply\nformat ascii 1.0\nelement face 4\nproperty list uchar int vertex_index\nproperty uchar flags\n"
    s += "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    s += "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n"
    s += "".join("3 %d %d %d 0\n" % face for face in TETRA[1]) + "".join("%d %d %d\n" % v for v in TETRA[0]) + "0 1\n"
    write(out, "ply", "face-first-ascii.ply", s)
    write(out, "ply", "fin-ascii.ply", ply_ascii(FIN))
    write(out, "ply", "bowtie-le.ply", ply_binary(BOWTIE))
    write(out, "ply", "inward-le.ply", ply_binary(INWARD))
    write(out, "ply", "mixed-ascii.ply", ply_ascii(MIXED))
    write(out, "ply", "repeated-le.ply", ply_binary(REPEATED))
    write(out, "ply", "duplicate-ascii.ply", ply_ascii(DUPLICATE))
    write(out, "ply", "collinear-le.ply", ply_binary(COLLINEAR, coord="d"))
    write(out, "ply", "truncated-le.ply", ply_binary(OCTA)[:-7])
    write(out, "ply", "truncated-header.ply", ply_ascii(TETRA)[:40])
    write(out, "ply", "bad-index-le.ply", ply_binary((TETRA[0], TETRA[1] + [(0, 1, 4)])))
    write(out, "ply", "huge-count-le.ply",
          ply_header("binary_little_endian", 3, 1, (("float", "x"), ("float", "y"), ("float", "z")),
                     "property list uint int vertex_indices").encode()
          + struct.pack("<9f", *range(9)) + struct.pack("<I", 0xFFFFFFF0))
    write(out, "ply", "nan-le.ply", ply_binary(([(float("nan"), 0, 0), (1, float("inf"), 0), (0, 1, 0)], [(0, 1, 2)])))


# ---- STL ----

def stl_ascii(shape, name="seed"):
    p, f = shape
    s = "solid %s\n" % name
    for a, b, c in tri(f):
        s += "  facet normal 0 0 0\n    outer loop\n"
        for i in (a, b, c):
            s += "      vertex %s %s %s\n" % tuple(map(num, p[i]))
        s += "    endloop\n  endfacet\n"
    return s + "endsolid %s\n" % name


def stl_binary(shape, header=b"binary seed"):
    p, f = shape
    t = tri(f)
    s = header.ljust(80, b"\0")[:80] + struct.pack("<I", len(t))
    for a, b, c in t:
        s += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *p[i]) for i in (a, b, c)) + struct.pack("<H", 0)
    return s


def stl_seeds(out):
    write(out, "stl", "tetra-ascii.stl", stl_ascii(TETRA))
    write(out, "stl", "octa-ascii-crlf.stl", stl_ascii(OCTA).replace("\n", "\r\n"))
    write(out, "stl", "two-solids-ascii.stl", stl_ascii(TETRA, "a") + stl_ascii(SQUARE, "b"))
    write(out, "stl", "tetra-binary.stl", stl_binary(TETRA))
    write(out, "stl", "cube-binary-solid-header.stl", stl_binary(CUBE_QUADS, b"solid but binary"))
    write(out, "stl", "fin-binary.stl", stl_binary(FIN))
    write(out, "stl", "bowtie-ascii.stl", stl_ascii(BOWTIE))
    write(out, "stl", "inward-binary.stl", stl_binary(INWARD))
    write(out, "stl", "collinear-ascii.stl", stl_ascii(COLLINEAR))
    write(out, "stl", "truncated-binary.stl", stl_binary(OCTA)[:-10])
    write(out, "stl", "truncated-ascii.stl", stl_ascii(TETRA)[:-60])
    write(out, "stl", "four-vertex-facet.stl",
          "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nvertex 1 1 0\n"
          "endloop\nendfacet\nendsolid x\n")
    write(out, "stl", "nan-binary.stl",
          b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12fH", 0, 0, 0, float("nan"), 0, 0, 1, 0, 0, 0, 1, 0, 0))


# ---- glTF 2 ----

def gltf_parts(shape, index_type=5125, translation=None, two_nodes=False, mode=None):
    """The JSON (without buffers[0].uri) and the binary buffer of a one-mesh glTF."""
    p, f = shape
    t = tri(f)
    fmt = {5121: "B", 5123: "H", 5125: "I"}[index_type]
    idx = b"".join(struct.pack("<3" + fmt, *face) for face in t)
    idx += b"\0" * (-len(idx) % 4)
    pos = b"".join(struct.pack("<3f", *v) for v in p)
    buf = idx + pos
    lo = [min(v[k] for v in p) for k in range(3)]
    hi = [max(v[k] for v in p) for k in range(3)]
    prim = {"attributes": {"POSITION": 1}, "indices": 0}
    if mode is not None:
        prim["mode"] = mode
    node = {"mesh": 0}
    if translation:
        node["translation"] = translation
    nodes = [node]
    if two_nodes:
        nodes = [{"children": [1], "scale": [2, 2, 2]}, {"mesh": 0, "rotation": [0, 0, 0.7071068, 0.7071068]}]
    j = {
        "asset": {"version": "2.0", "generator": "make_seeds.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": nodes,
        "meshes": [{"primitives": [prim]}],
        "buffers": [{"byteLength": len(buf)}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(t) * 3 * struct.calcsize(fmt), "target": 34963},
            {"buffer": 0, "byteOffset": len(idx), "byteLength": len(pos), "target": 34962},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": index_type, "count": len(t) * 3, "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": len(p), "type": "VEC3", "min": lo, "max": hi},
        ],
    }
    return j, buf


def gltf_text(j, buf):
    j = json.loads(json.dumps(j))
    j["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(buf).decode()
    return json.dumps(j, indent=1)


def glb(j, buf):
    js = json.dumps(j, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    buf = buf + b"\0" * (-len(buf) % 4)
    body = struct.pack("<I4s", len(js), b"JSON") + js + struct.pack("<I4s", len(buf), b"BIN\0") + buf
    return struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


def gltf_seeds(out):
    for name, shape, kw in [
        ("tetra", TETRA, {}),
        ("octa-u16-translated", OCTA, {"index_type": 5123, "translation": [1, 2, 3]}),
        ("cube-u8-two-nodes", CUBE_QUADS, {"index_type": 5121, "two_nodes": True}),
        ("fin", FIN, {}),
        ("inward", INWARD, {}),
        ("square-strip-mode", SQUARE, {"mode": 5}),
    ]:
        j, buf = gltf_parts(shape, **kw)
        write(out, "gltf", name + ".gltf", gltf_text(j, buf))
        write(out, "gltf", name + ".glb", glb(j, buf))
    # Near-valid: an index out of range, an accessor past its view, a truncated GLB, a
    # missing buffer uri, lines only, a wrong byteLength.
    j, buf = gltf_parts(TETRA)
    bad = bytearray(buf)
    bad[0:4] = struct.pack("<I", 77)
    write(out, "gltf", "bad-index.gltf", gltf_text(j, bytes(bad)))
    write(out, "gltf", "bad-index.glb", glb(j, bytes(bad)))
    j2 = json.loads(json.dumps(j))
    j2["accessors"][1]["count"] = 1000
    write(out, "gltf", "accessor-past-view.gltf", gltf_text(j2, buf))
    write(out, "gltf", "accessor-past-view.glb", glb(j2, buf))
    write(out, "gltf", "truncated.glb", glb(j, buf)[:-9])
    write(out, "gltf", "no-uri.gltf", json.dumps(j))
    j3 = json.loads(json.dumps(j))
    j3["meshes"][0]["primitives"][0]["mode"] = 1
    write(out, "gltf", "lines.gltf", gltf_text(j3, buf))
    j4 = json.loads(json.dumps(j))
    j4["buffers"][0]["byteLength"] = len(buf) + 100
    write(out, "gltf", "wrong-length.glb", glb(j4, buf))
    j5 = json.loads(json.dumps(j))
    del j5["meshes"][0]["primitives"][0]["indices"]
    write(out, "gltf", "no-indices.gltf", gltf_text(j5, buf))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_seeds.py OUTDIR")
    out = sys.argv[1]
    obj_seeds(out)
    off_seeds(out)
    ply_seeds(out)
    stl_seeds(out)
    gltf_seeds(out)
    n = sum(len(files) for _, _, files in os.walk(out))
    print("make_seeds.py: %d seed files in %s" % (n, out))


if __name__ == "__main__":
    main()
