// Wavefront OBJ reader: `v` and `f` statements (f a, a/b, a/b/c, a//c; negative indices
// relative to the vertices read so far), polygons triangulated as fans, `l`/`p` dropped
// with a warning, everything else (vt, vn, g, o, s, usemtl, mtllib) ignored. Our own
// rather than assimp's: assimp 5.2 refuses bad indices without naming the line, and is
// slower. Every index is checked; the message names the line.
#include <cstdint>
#include <string>
#include <vector>

#include "io/readers.h"

namespace gg::io_detail {
namespace {

struct ForwardReference {
  std::size_t line;
  long long index;  // 1-based, larger than the vertex count when it was read
};

}  // namespace

void read_obj(std::string_view data, ImportResult& out) {
  if (const std::size_t nul = data.find('\0'); nul != std::string_view::npos)
    throw InputError("no triangles: not a text OBJ file (binary data, a NUL byte at offset " +
                     std::to_string(nul) + ")");
  out.format = "obj";
  auto& positions = out.soup.positions;
  auto& triangles = out.soup.triangles;
  LineReader lines(data);
  std::string_view line;
  std::vector<Index> polygon;
  std::vector<ForwardReference> forward;  // positive indices beyond the vertices so far
  std::size_t lines_dropped = 0, points_dropped = 0;
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view keyword = next_token(rest);
    if (keyword == "v") {
      Vec3 p;
      for (int c = 0; c < 3; ++c) {
        const std::string_view token = next_token(rest);
        if (!parse_double(token, p[c]))
          throw InputError("line " + std::to_string(lines.line_number()) + ": bad vertex coordinate " +
                           quoted(token));
      }
      positions.push_back(p);
    } else if (keyword == "f") {
      polygon.clear();
      for (std::string_view corner = next_token(rest); !corner.empty(); corner = next_token(rest)) {
        if (corner.front() == '#') break;  // trailing comment
        const std::string_view vertex = corner.substr(0, corner.find('/'));
        long long index = 0;
        if (!parse_int(vertex, index))
          throw InputError("line " + std::to_string(lines.line_number()) + ": bad face corner " +
                           quoted(corner));
        const long long count = static_cast<long long>(positions.size());
        if (index == 0)
          throw InputError("line " + std::to_string(lines.line_number()) +
                           ": vertex index 0 (OBJ indices start at 1)");
        if (index < 0) {
          if (-index > count)
            throw InputError("line " + std::to_string(lines.line_number()) + ": negative vertex index " +
                             std::to_string(index) + " out of range (only " + std::to_string(count) +
                             " vertices before this line)");
          polygon.push_back(Index(count + index));
        } else {
          if (index > count) forward.push_back({lines.line_number(), index});
          if (index > static_cast<long long>(kInvalidIndex))
            throw InputError("line " + std::to_string(lines.line_number()) + ": vertex index " +
                             std::to_string(index) + " out of range");
          polygon.push_back(Index(index - 1));
        }
      }
      if (polygon.size() < 3)
        throw InputError("line " + std::to_string(lines.line_number()) + ": face with " +
                         std::to_string(polygon.size()) + " corners (at least 3 needed)");
      if (polygon.size() > 3) ++out.polygons_triangulated;
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
        triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
    } else if (keyword == "l") {
      ++lines_dropped;
    } else if (keyword == "p") {
      ++points_dropped;
    }
  }
  // OBJ files in the wild sometimes list faces before their vertices; a positive index
  // is therefore checked against the final vertex count.
  for (const ForwardReference& r : forward)
    if (r.index > static_cast<long long>(positions.size()))
      throw InputError("line " + std::to_string(r.line) + ": vertex index " + std::to_string(r.index) +
                       " out of range (the file has " + std::to_string(positions.size()) + " vertices)");
  if (lines_dropped > 0)
    out.warnings.push_back(std::to_string(lines_dropped) + " line elements ('l') dropped");
  if (points_dropped > 0)
    out.warnings.push_back(std::to_string(points_dropped) + " point elements ('p') dropped");
}

}  // namespace gg::io_detail
