// The field the disk feels, docs/model.md section 4: each vertex's holonomy Theta_v spread
// over its faces, as one of four models selected by name. Every model reads as three
// corner values per face (face_corners(f), corner_values()[3 f + i] at corner i of face f),
// the field at barycentric (b0, b1, b2) being b0 c0 + b1 c1 + b2 c2; for the
// piecewise-constant models the three are equal, and stored once (one value per face: 16
// bytes per face less; docs/performance.md, "Third pass").
//
//   face      B_f = Phi_f / A_f = mean of the corner K_v, constant in the face
//   linear    barycentric interpolation of the corner K_v (same flux per face as face)
//   vertex    zero (all curvature concentrated at vertices)
//   galerkin  piecewise-linear k solving M k = mu, M the consistent P1 mass matrix,
//             mu the vertex measure below (the L2 projection of the vertex measure)
//   jet       B_f = (integral of the reconstructed surface's K over the patch of f) / A_f,
//             constant in the face (reconstruction/surface_fields.h builds it)
//   exact     B_f = (integral of an analytic surface's K over the projection of f) / A_f,
//             constant in the face: the control that separates field error from
//             geometry error (reconstruction/surface_fields.h builds it)
//
// K_v is always the barycentric density (docs/model.md section 4), so the flux is exact:
// the vertex measure is mu_v = Theta_v at interior vertices and mu_v = K_v A_v at
// boundary vertices (K_v extrapolated from the interior, section 3), and for face,
// linear and galerkin
//     sum_f Phi_f = sum_v mu_v = sum_interior Theta_v + sum_boundary K_v A_v,
// which on a closed mesh is sum_v Theta_v = 2 pi chi. For vertex, sum_f Phi_f = 0. For jet
// and exact the fluxes come from the surface; their vertex measure is each face's flux
// handed in thirds to its corners (so both totals agree), their vertex values the
// area-weighted mean of B_f over the faces at the vertex.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "geometry/face_frames.h"  // UninitAllocator
#include "mesh/halfedge_mesh.h"

namespace gg {

enum class FieldModelKind { face, linear, vertex, galerkin, jet, exact };

// "face" | "linear" | "vertex" | "galerkin" | "jet" | "exact"; anything else is a UsageError.
FieldModelKind parse_field_model_kind(const std::string& name);
// True for jet and exact: built from a surface (reconstruction/surface_fields.h), not from
// the mesh alone.
bool needs_surface(FieldModelKind kind);
// As parse_field_model_kind, and "all" for the four mesh models face, linear, vertex,
// galerkin (a study that has the surfaces adds jet and exact itself).
std::vector<FieldModelKind> parse_field_model_kinds(const std::string& name);
// The --field list of compare and converge: comma-separated names, duplicates dropped, or
// "all": the four mesh models, jet, and exact when the smooth side is an analytic surface
// (analytic_surface; a mesh file's smooth side is its reconstruction, so exact is then a
// UsageError).
std::vector<FieldModelKind> parse_field_list(const std::string& text, bool analytic_surface);
const char* to_string(FieldModelKind kind);

// What a FieldModel keeps once built. `all`: everything below. `values`: only what a walk
// reads (face_corners, field_at, face_mean) and the scalar totals; face_flux(),
// vertex_measure() and vertex_values() are then empty and flux(f) throws std::logic_error.
// For a caller that walks a big mesh and reads nothing else (`simulate`): 16 bytes per face
// less for face, vertex, jet and exact (docs/performance.md, "Sixth pass"). The values are
// the same bits either way.
enum class FieldArrays { all, values };

class FieldModel {
 public:
  FieldModel() = default;

  // Computes the barycentric curvature of the mesh and the model's field. galerkin
  // throws InputError if the mass matrix cannot be factorised; jet and exact throw
  // InputError (they need a surface: from_face_flux).
  static FieldModel build(const HalfedgeMesh& mesh, FieldModelKind kind, FieldArrays arrays = FieldArrays::all);
  // A field constant in each face, B_f = flux[f] / A_f (jet, exact). Throws InputError for
  // a flux array of the wrong size or a non-finite flux.
  static FieldModel from_face_flux(const HalfedgeMesh& mesh, FieldModelKind kind, std::vector<double> flux,
                                   FieldArrays arrays = FieldArrays::all);

  FieldModelKind kind() const { return kind_; }
  // True for face and vertex: the field is one value per face (the in-face motion is a
  // circular arc, docs/model.md section 4).
  bool constant_in_face() const {
    return kind_ != FieldModelKind::linear && kind_ != FieldModelKind::galerkin;
  }

  // --- hot-loop lookups --------------------------------------------------------------
  // The three corner values of face f.
  std::array<double, 3> face_corners(Index f) const {
    if (constant_in_face()) {
      const double b = values_[f];
      return {b, b, b};
    }
    const double* c = values_.data() + 3 * std::size_t(f);
    return {c[0], c[1], c[2]};
  }
  // The field at barycentric coordinates (1 - b1 - b2, b1, b2) of face f.
  double field_at(Index f, double b1, double b2) const {
    const std::array<double, 3> c = face_corners(f);
    return c[0] + b1 * (c[1] - c[0]) + b2 * (c[2] - c[0]);
  }
  // Mean field of face f, Phi_f / A_f; the constant B_f for face and vertex (the mean of
  // its three equal corners, as it has always been computed: the same bits).
  double face_mean(Index f) const {
    const std::array<double, 3> c = face_corners(f);
    return (c[0] + c[1] + c[2]) / 3.0;
  }
  // Flux Phi_f = integral of the field over face f = A_f * face_mean(f).
  double flux(Index f) const {
    if (!keeps_all_arrays()) throw_values_only("flux");
    return face_flux_[f];
  }
  // False when built with FieldArrays::values.
  bool keeps_all_arrays() const { return arrays_ == FieldArrays::all; }

  // --- whole arrays ------------------------------------------------------------------
  std::vector<double> corner_values() const;                                  // 3F (a copy)
  std::span<const double> face_flux() const { return face_flux_; }          // F
  // The vertex measure mu_v the model spreads (see above); zero for vertex.
  std::span<const double> vertex_measure() const { return vertex_measure_; }
  // Per-vertex values the field interpolates: K_v (face, linear), k_v (galerkin), 0 (vertex).
  std::span<const double> vertex_values() const { return vertex_values_; }
  // sum_f Phi_f, compensated.
  double total_flux() const { return total_flux_; }
  // sum_v mu_v, compensated (sum_interior Theta_v + sum_boundary K_v A_v).
  double total_vertex_measure() const { return total_vertex_measure_; }
  // galerkin only: max_v |(M k - mu)_v| after the solve (0 for the others).
  double galerkin_residual() const { return galerkin_residual_; }

 private:
  friend class WalkSurface;  // takes a constant field's values (WalkSurface::build(mesh, FieldModel&&, ...))
  [[noreturn]] static void throw_values_only(const char* what);
  // Gives up the value array (the model is left with none: a moved-from state).
  std::vector<double, UninitAllocator<double>> take_values() { return std::move(values_); }
  // FieldArrays::values: frees the arrays the walk does not read (after the totals).
  void keep_values_only();
  FieldModelKind kind_ = FieldModelKind::face;
  FieldArrays arrays_ = FieldArrays::all;
  // The two face arrays are filled without a zero fill first (build(), in parallel blocks).
  // values_: F values (constant_in_face()) or 3F corner values.
  std::vector<double, UninitAllocator<double>> values_;
  std::vector<double, UninitAllocator<double>> face_flux_;
  std::vector<double> vertex_measure_;
  std::vector<double> vertex_values_;
  double total_flux_ = 0, total_vertex_measure_ = 0, galerkin_residual_ = 0;
};

// The consistent P1 mass matrix M applied to a vertex function x: (M x)_v =
// sum over faces f at v of A_f/12 (2 x_v + sum of x at the other two corners).
// Exposed for tests (checking M k = mu independently of the solver).
std::vector<double> apply_p1_mass_matrix(const HalfedgeMesh& mesh, std::span<const double> x);

}  // namespace gg
