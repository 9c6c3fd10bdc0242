// A triangle soup: positions and index triples, exactly as read from a file (or made
// by a generator). Nothing is assumed about it: indices may be out of range, faces
// degenerate, the surface non-manifold. mesh/validate.h says what is wrong with it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/vec.h"

namespace gg {

using Triangle = std::array<Index, 3>;

struct TriangleSoup {
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
};

}  // namespace gg
