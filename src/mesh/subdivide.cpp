// Midpoint subdivision with charts on the base mesh: see subdivide.h.
#include "mesh/subdivide.h"

#include <algorithm>
#include <unordered_map>

#include "core/error.h"

namespace gg {

SubdividedMesh subdivision_level_zero(const HalfedgeMesh& base) {
  SubdividedMesh s;
  s.soup = base.soup();
  const Index nf = base.num_faces(), nv = base.num_vertices();
  s.parent.resize(nf);
  s.corner_chart.resize(3 * std::size_t(nf));
  s.vertex_parent.assign(nv, kInvalidIndex);
  s.vertex_chart.assign(nv, {0.0, 0.0});
  const std::array<double, 2> corner[3] = {{0, 0}, {1, 0}, {0, 1}};
  for (Index f = 0; f < nf; ++f) {
    s.parent[f] = f;
    for (int i = 0; i < 3; ++i) {
      s.corner_chart[3 * f + i] = corner[i];
      const Index v = s.soup.triangles[f][i];
      if (s.vertex_parent[v] == kInvalidIndex) s.vertex_parent[v] = f, s.vertex_chart[v] = corner[i];
    }
  }
  return s;
}

SubdividedMesh subdivide_once(const SubdividedMesh& level) {
  SubdividedMesh out;
  const auto& tris = level.soup.triangles;
  const std::size_t nf = tris.size();
  out.soup.positions = level.soup.positions;
  out.vertex_parent = level.vertex_parent;
  out.vertex_chart = level.vertex_chart;
  std::unordered_map<std::uint64_t, Index> midpoint;
  midpoint.reserve(3 * nf);
  auto mid = [&](std::size_t f, int i) {
    const Index a = tris[f][i], b = tris[f][(i + 1) % 3];
    const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const Index v = Index(out.soup.positions.size());
    if (v == kInvalidIndex) throw InputError("subdivision: too many vertices for 32-bit indices");
    out.soup.positions.push_back(0.5 * (level.soup.positions[a] + level.soup.positions[b]));
    const auto& ca = level.corner_chart[3 * f + i];
    const auto& cb = level.corner_chart[3 * f + (i + 1) % 3];
    out.vertex_parent.push_back(level.parent[f]);
    out.vertex_chart.push_back({0.5 * (ca[0] + cb[0]), 0.5 * (ca[1] + cb[1])});
    midpoint.emplace(key, v);
    return v;
  };
  out.soup.triangles.reserve(4 * nf);
  out.parent.reserve(4 * nf);
  out.corner_chart.reserve(12 * nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index c[3] = {tris[f][0], tris[f][1], tris[f][2]};
    const Index m[3] = {mid(f, 0), mid(f, 1), mid(f, 2)};  // m[i] on edge i -> i+1
    std::array<double, 2> cc[3], mc[3];
    for (int i = 0; i < 3; ++i) {
      cc[i] = level.corner_chart[3 * f + i];
      const auto& n = level.corner_chart[3 * f + (i + 1) % 3];
      mc[i] = {0.5 * (cc[i][0] + n[0]), 0.5 * (cc[i][1] + n[1])};
    }
    auto add = [&](Index a, const std::array<double, 2>& ca, Index b, const std::array<double, 2>& cb, Index d,
                   const std::array<double, 2>& cd) {
      out.soup.triangles.push_back({a, b, d});
      out.parent.push_back(level.parent[f]);
      out.corner_chart.push_back(ca);
      out.corner_chart.push_back(cb);
      out.corner_chart.push_back(cd);
    };
    add(c[0], cc[0], m[0], mc[0], m[2], mc[2]);
    add(m[0], mc[0], c[1], cc[1], m[1], mc[1]);
    add(m[2], mc[2], m[1], mc[1], c[2], cc[2]);
    add(m[0], mc[0], m[1], mc[1], m[2], mc[2]);
  }
  return out;
}

}  // namespace gg
