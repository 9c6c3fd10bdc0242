// The field models built from a surface rather than from the mesh alone (docs/model.md,
// "Field models"): jet from the reconstructed surface S_h, exact from an analytic surface.
// Both are constant in each face, B_f = Phi_f / A_f, so the walk keeps its exact arcs:
//   jet    Phi_f = integral of S_h's K over the patch of face f (ReconstructedSurface::
//          face_total_curvature, the degree-5 rule on 4 sub-triangles);
//   exact  Phi_f = integral of the analytic K over the projection of face f onto the
//          surface (exact_face_flux, 16 sub-triangles).
// build_field_model dispatches every model: the mesh models go to FieldModel::build.
#pragma once

#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "reconstruction/jets.h"

namespace gg {

class Surface;
class ReconstructedSurface;

struct FieldSources {
  // S_h of the mesh for jet; built from the mesh (with `jets`) when null.
  const ReconstructedSurface* reconstruction = nullptr;
  JetOptions jets;
  // The analytic surface for exact (--reference); exact throws InputError without one.
  const Surface* reference = nullptr;
};

inline constexpr int kJetFluxQuadratureLevels = 1;
inline constexpr int kExactFluxQuadratureLevels = 2;

// `arrays`: what the model keeps (geometry/field_model.h, FieldArrays).
FieldModel build_field_model(const HalfedgeMesh& mesh, FieldModelKind kind, const FieldSources& sources = {},
                             FieldArrays arrays = FieldArrays::all);

}  // namespace gg
