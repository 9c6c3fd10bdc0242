#include "reconstruction/jet_curvature.h"

namespace gg {

JetCurvatureColumns apply_jet_curvature(const Jets& jets, Curvature& c) {
  const std::size_t nv = c.curvature_density.size();
  JetCurvatureColumns out;
  out.H.assign(nv, 0.0), out.k1.assign(nv, 0.0), out.k2.assign(nv, 0.0);
  for (std::size_t v = 0; v < nv; ++v) {
    const VertexJet& j = jets.vertex[v];
    if (!j.valid) {
      c.curvature_density[v] = 0;
      continue;
    }
    c.curvature_density[v] = j.gaussian_curvature();
    out.H[v] = j.mean_curvature();
    out.k1[v] = j.k1;
    out.k2[v] = j.k2;
    out.sum_K_area += c.curvature_density[v] * c.vertex_area[v];
  }
  return out;
}

}  // namespace gg
