// Writing meshes and per-vertex results: OBJ, PLY (binary little-endian, with any number
// of per-vertex double scalars and optional RGB colours) and legacy VTK polydata (ASCII,
// scalars as POINT_DATA) for ParaView. The later issues write their results through
// these. Output is written to a temporary file beside the target and renamed, so a
// failed write never leaves a half file or clobbers an existing one.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/soup.h"

namespace gg {

struct VertexScalar {
  std::string name;            // a plain identifier: letters, digits, underscore
  std::vector<double> values;  // one per vertex
};

struct VertexAttributes {
  std::vector<VertexScalar> scalars;
  std::vector<std::array<std::uint8_t, 3>> colors;  // empty, or one RGB per vertex
};

// Throws InputError if the path cannot be written or the attributes do not match the
// vertex count. The format follows the extension (.obj, .ply, .vtk); anything else is a
// UsageError. OBJ carries geometry only.
void write_mesh(const std::filesystem::path& path, const TriangleSoup& soup,
                const VertexAttributes& attributes = {});

// The atomic write of write_mesh (temporary file in the target's folder, then rename) and
// its shortest round-trip decimal, for the other writers (io/path_export.h, view/).
// Throws InputError naming the path when it cannot be written.
void write_file_atomically(const std::filesystem::path& path, const std::string& bytes);
void append_shortest_double(std::string& s, double x);

// Diverging colour map for signed scalars: blue for -range, white for 0, red for +range.
std::array<std::uint8_t, 3> diverging_color(double value, double range);

}  // namespace gg
