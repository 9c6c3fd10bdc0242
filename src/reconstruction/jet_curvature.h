// Curvature by the vertex jets (`curvature --method jet`, the Python module's
// curvature(method="jet"), the 3D view's --method jet): the jets' K in place of the angle
// defect's K, and their H, k1, k2 (docs/model.md section 10).
#pragma once

#include <vector>

#include "geometry/curvature.h"
#include "reconstruction/jets.h"

namespace gg {

struct JetCurvatureColumns {
  std::vector<double> H, k1, k2;  // per vertex; 0 where the vertex has no jet (isolated)
  double sum_K_area = 0;          // sum_v K_jet(v) A_v over vertices with a jet
};

// Replaces curvature.curvature_density by the jets' K (0 where the vertex has no valid
// jet) and returns H, k1, k2 and sum K A_v. The Gauss-Bonnet balance in `curvature` stays
// the angle defect's (exact); sum_K_area - 2 pi chi is the jets' own balance.
JetCurvatureColumns apply_jet_curvature(const Jets& jets, Curvature& curvature);

}  // namespace gg
