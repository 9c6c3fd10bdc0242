// STL reader, binary and ASCII, our own. Binary: 80-byte header, uint32 triangle count
// n, 50 bytes per triangle (normal, three float32 corners, uint16 attribute); a file is
// binary exactly when 84 + 50 n equals its size, whatever its header says (many binary
// files start their header with "solid", e.g. trimesh's torus.STL). Checking the size
// first means a header that claims 2^31 triangles, or a truncated file, is refused
// before anything is allocated. ASCII: `facet ... outer loop vertex x y z (x3) endloop
// endfacet`, any number of `solid` blocks. Every corner is its own vertex (welding is
// mesh/weld.h); the stored normals are ignored.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "io/huge_pages.h"
#include "io/readers.h"
#include "mesh/weld.h"

namespace gg::io_detail {
namespace {

constexpr std::size_t kHeaderBytes = 80, kTriangleBytes = 50;

inline float read_float_le(const char* p) {
  std::uint32_t bits;
  std::memcpy(&bits, p, 4);
  if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

void read_stl_binary(std::string_view data, std::uint64_t n, ImportResult& out) {
  out.format = "stl-binary";
  auto& positions = out.soup.positions;
  auto& triangles = out.soup.triangles;
  reserve_huge(positions, std::size_t(3 * n));  // n is bounded by the file size here
  reserve_huge(triangles, std::size_t(n));
  const char* p = data.data() + kHeaderBytes + 4;
  for (std::size_t f = 0; f < n; ++f, p += kTriangleBytes) {
    const char* corner = p + 12;  // skip the normal
    for (std::size_t c = 0; c < 3; ++c, corner += 12)
      positions.push_back(Vec3{read_float_le(corner), read_float_le(corner + 4), read_float_le(corner + 8)});
    triangles.push_back({Index(3 * f), Index(3 * f + 1), Index(3 * f + 2)});
  }
}

void read_stl_ascii(std::string_view data, ImportResult& out) {
  out.format = "stl-ascii";
  auto& positions = out.soup.positions;
  auto& triangles = out.soup.triangles;
  LineReader lines(data);
  std::string_view line;
  int corners_in_facet = -1;  // -1: outside a facet
  bool saw_solid = false;
  auto where = [&] { return "line " + std::to_string(lines.line_number()) + ": "; };
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view keyword = next_token(rest);
    if (keyword.empty()) continue;
    if (keyword == "solid") {
      saw_solid = true;
    } else if (keyword == "facet") {
      if (corners_in_facet >= 0) throw InputError(where() + "'facet' inside a facet (missing 'endfacet')");
      corners_in_facet = 0;
    } else if (keyword == "vertex") {
      if (corners_in_facet < 0) throw InputError(where() + "'vertex' outside a facet");
      if (corners_in_facet == 3) throw InputError(where() + "a facet with more than 3 vertices");
      Vec3 p;
      for (int c = 0; c < 3; ++c) {
        const std::string_view token = next_token(rest);
        if (!parse_double(token, p[c])) throw InputError(where() + "bad vertex coordinate " + quoted(token));
      }
      positions.push_back(p);
      ++corners_in_facet;
    } else if (keyword == "endfacet") {
      if (corners_in_facet != 3)
        throw InputError(where() + "a facet with " + std::to_string(std::max(corners_in_facet, 0)) +
                         " vertices (3 needed)");
      const Index base = Index(positions.size() - 3);
      triangles.push_back({base, base + 1, base + 2});
      corners_in_facet = -1;
    } else if (keyword == "outer" || keyword == "endloop" || keyword == "endsolid") {
      // structure only
    } else {
      throw InputError(where() + "unexpected " + quoted(keyword) + " in an ASCII STL file");
    }
  }
  if (!saw_solid) throw InputError("not an STL file: no 'solid' line");
  if (corners_in_facet >= 0) throw InputError("truncated: the file ends inside a facet");
}

}  // namespace

void read_stl(std::string_view data, ImportResult& out, bool weld, std::size_t* vertices_read) {
  const std::size_t size = data.size();
  if (size >= kHeaderBytes + 4) {
    std::uint32_t n;
    std::memcpy(&n, data.data() + kHeaderBytes, 4);
    if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
    const std::uint64_t expected = kHeaderBytes + 4 + kTriangleBytes * std::uint64_t(n);
    if (expected == size) {
      // Welded while read (the load pipeline): the same soup weld_vertices(.., 0) makes of
      // the unwelded one, without its 3 positions per face. Not when the corner count is
      // beyond 32-bit indices: import_data refuses that after the plain read, as before.
      if (weld && vertices_read != nullptr && 3 * std::uint64_t(n) < std::uint64_t(kInvalidIndex)) {
        out.format = "stl-binary";
        weld_float32_triangles(data.data() + kHeaderBytes + 4 + 12, n, kTriangleBytes, out.soup);
        *vertices_read = 3 * std::size_t(n);
        return;
      }
      return read_stl_binary(data, n, out);
    }
    // Not binary by size. ASCII STL starts with "solid" and is text; anything else is a
    // binary STL whose size does not match its triangle count.
    const bool starts_solid = data.substr(0, 5) == "solid";
    const bool has_nul = data.find('\0') != std::string_view::npos;
    if (!starts_solid || has_nul) {
      throw InputError("truncated or corrupt binary STL: the header says " + std::to_string(n) +
                       " triangles, which needs " + std::to_string(expected) + " bytes, but the file has " +
                       std::to_string(size) + " bytes");
    }
  } else if (data.substr(0, 5) != "solid") {
    throw InputError("not an STL file: " + std::to_string(size) +
                     " bytes is too short for binary STL (84 bytes or more) and it does not start with 'solid'");
  }
  read_stl_ascii(data, out);
}

}  // namespace gg::io_detail
