// The unit icosphere (docs/model.md section 7): icosahedron, each level splitting every face
// into four at its edge midpoints, new vertices pushed out onto the unit sphere. Flat
// arrays and a flat edge -> midpoint table (no tree, no hashing), so level 8 (1.3M faces) takes
// well under a second.
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "surfaces/surface.h"

namespace gg {

namespace {

// Edge (a, b) -> midpoint vertex for one level, stored with the smaller endpoint: every
// vertex of an icosphere has at most 6 neighbours, so each vertex owns 6 slots of a
// flat array, scanned linearly. Faces of one patch share nearby vertex numbers, so the
// lookups stay in cache (a hash table scatters them: ~3x slower at level 8).
class EdgeMidpointTable {
 public:
  static constexpr int kSlots = 6;  // maximum valence of an icosphere vertex
  explicit EdgeMidpointTable(std::size_t vertices)
      : other_(vertices * kSlots, kInvalidIndex), midpoint_(vertices * kSlots) {}
  // The midpoint of (a, b) if present; else stores `fresh` and returns it.
  Index find_or_insert(Index a, Index b, Index fresh) {
    const Index lo = a < b ? a : b, hi = a < b ? b : a;
    const std::size_t base = std::size_t(lo) * kSlots;
    for (int k = 0; k < kSlots; ++k) {
      Index& o = other_[base + k];
      if (o == hi) return midpoint_[base + k];
      if (o == kInvalidIndex) {
        o = hi;
        midpoint_[base + k] = fresh;
        return fresh;
      }
    }
    throw std::logic_error("icosphere vertex with more than 6 neighbours");
  }

 private:
  std::vector<Index> other_, midpoint_;
};

TriangleSoup unit_icosahedron() {
  const double phi = (1 + std::sqrt(5.0)) / 2;
  TriangleSoup s;
  s.positions = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                 {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                 {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (Vec3& p : s.positions) p = normalized(p);
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // Outward: the face normal points away from the centre (checked, not assumed).
  for (Triangle& t : s.triangles) {
    const Vec3& a = s.positions[t[0]];
    const Vec3 n = cross(s.positions[t[1]] - a, s.positions[t[2]] - a);
    if (dot(n, a + s.positions[t[1]] + s.positions[t[2]]) < 0) std::swap(t[1], t[2]);
  }
  return s;
}

}  // namespace

TriangleSoup unit_icosphere(int level) {
  if (level < 0 || level > kMaxIcosphereLevel)
    throw UsageError("icosphere level " + std::to_string(level) + " is out of range 0.." +
                     std::to_string(kMaxIcosphereLevel));
  TriangleSoup s = unit_icosahedron();
  for (int l = 0; l < level; ++l) {
    const std::size_t nf = s.triangles.size();
    const std::size_t ne = nf * 3 / 2;  // closed triangle mesh: 3F = 2E
    s.positions.reserve(s.positions.size() + ne);
    std::vector<Triangle> faces(4 * nf);
    EdgeMidpointTable table(s.positions.size());
    auto midpoint = [&](Index a, Index b) {
      const Index fresh = Index(s.positions.size());
      const Index m = table.find_or_insert(a, b, fresh);
      if (m == fresh) s.positions.push_back(normalized(s.positions[a] + s.positions[b]));
      return m;
    };
    for (std::size_t f = 0; f < nf; ++f) {
      const auto [a, b, c] = s.triangles[f];
      const Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      faces[4 * f + 0] = {a, ab, ca};
      faces[4 * f + 1] = {ab, b, bc};
      faces[4 * f + 2] = {ca, bc, c};
      faces[4 * f + 3] = {ab, bc, ca};
    }
    s.triangles = std::move(faces);
  }
  return s;
}

}  // namespace gg
