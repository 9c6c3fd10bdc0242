// jet and exact field models: see surface_fields.h.
#include "reconstruction/surface_fields.h"

#include <optional>

#include "core/error.h"
#include "reconstruction/reconstructed_surface.h"
#include "surfaces/face_flux.h"

namespace gg {

FieldModel build_field_model(const HalfedgeMesh& mesh, FieldModelKind kind, const FieldSources& sources,
                             FieldArrays arrays) {
  if (!needs_surface(kind)) return FieldModel::build(mesh, kind, arrays);
  std::vector<double> flux(mesh.num_faces(), 0.0);
  if (kind == FieldModelKind::exact) {
    if (!sources.reference)
      throw InputError("--field exact needs --reference SURFACE (the analytic surface the mesh approximates)");
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const Triangle& t = mesh.triangle(f);
      flux[f] = exact_face_flux(*sources.reference, mesh.position(t[0]), mesh.position(t[1]), mesh.position(t[2]),
                                kExactFluxQuadratureLevels);
    }
  } else {
    std::optional<ReconstructedSurface> own;
    const ReconstructedSurface* s = sources.reconstruction;
    if (!s) s = &own.emplace(ReconstructedSurface::build(mesh, sources.jets));
    if (s->num_faces() != mesh.num_faces()) throw InputError("field model jet: the reconstruction is of another mesh");
    for (Index f = 0; f < mesh.num_faces(); ++f) flux[f] = s->face_total_curvature(f, kJetFluxQuadratureLevels);
  }
  return FieldModel::from_face_flux(mesh, kind, std::move(flux), arrays);
}

}  // namespace gg
