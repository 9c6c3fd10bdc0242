#include "geometry/curvature_summary.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace gg {

CurvatureSummary summarize_curvature(const HalfedgeMesh& mesh, const Curvature& c) {
  CurvatureSummary s;
  bool any = false;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.is_isolated_vertex(v)) continue;
    const double k = c.curvature_density[v];
    s.K_min = any ? std::min(s.K_min, k) : k;
    s.K_max = any ? std::max(s.K_max, k) : k;
    any = true;
  }
  for (double a : c.face_area) s.total_area += a;
  return s;
}

double symmetric_colour_range(const HalfedgeMesh& mesh, const std::vector<double>& k) {
  std::vector<double> a;
  a.reserve(k.size());
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.is_isolated_vertex(v)) a.push_back(std::abs(k[v]));
  if (a.empty()) return 0;
  const std::size_t i = std::min(a.size() - 1, std::size_t(0.98 * double(a.size())));
  std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(i), a.end());
  double r = a[i];
  if (r == 0) r = *std::max_element(a.begin(), a.end());
  return r;
}

}  // namespace gg
