// Convergence studies (docs/validation.md): a refinement sequence of meshes of an analytic
// surface (icosphere levels for spheres and ellipsoids, each halving h; otherwise the grid
// resolution doubled per level), or of a mesh file (the mesh subdivided 1:4 per level,
// every vertex placed on the file's reconstructed surface S_h, which is then the smooth
// reference: mesh/subdivide.h), one error quantity per level and field model, the
// observed order between consecutive levels p_k = log(e_k / e_{k+1}) / log(h_k / h_{k+1})
// and the least-squares order (slope of log e against log h over all levels).
//
// Geometry. mesh (default): the quantities of the exact polyhedral walk and its field
// models. smooth: each level's own reconstruction S_k against the reference, one series
// "smooth": pointwise = max |K_jet(v) - K(closest point)|, weak = |sum over S_k's patches
// of K phi dA - reference|, force = area-weighted RMS of L|v| (K of S_k - K) at the face
// centroids' points of S_k, trajectory / integrated_turning / spin = the smooth disk on
// S_k against the smooth disk on the reference.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/vec.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "reconstruction/jets.h"

namespace gg {

class Surface;

enum class ConvergeQuantity {
  pointwise,   // max_v |K_v - K(closest point)| (geometry/curvature.h), docs/model.md section 3
  weak,        // |sum_v Theta_v phi(v) - integral K phi dA|, phi = weak_test_function
  force,       // area-weighted RMS of L|v|B - L|v|K at face centroids (studies/compare.h)
  trajectory,  // distance mesh walk - smooth path at time T (studies/compare.h)
  holonomy,    // |integrated turning mesh - smooth| at time T (studies/compare.h); "integrated_turning"
  spin,        // |spin_direction_error| at time T: the marked radius carried on both sides
};
// "pointwise" | "weak" | "force" | "trajectory" | "integrated_turning" (alias "holonomy",
// its name until this release) | "spin"; else UsageError.
ConvergeQuantity parse_converge_quantity(const std::string& name);
const char* to_string(ConvergeQuantity quantity);
// pointwise and weak do not depend on the field model (one series, named "curvature").
bool depends_on_field_model(ConvergeQuantity quantity);

// The fixed smooth test function of the weak error: phi = exp(x/3) (1 + z/2) + y^2/5.
// Not a polynomial of degree <= 2 on purpose: icosahedral symmetry makes
// sum_v Theta_v phi(v) exact (to rounding) on every regular icosphere for those (the only
// invariant quadratic form of the icosahedral group is |x|^2), so 1 + x/3 + z^2/5 would
// measure nothing there.
double weak_test_function(const Vec3& p);
// Reference integral of K phi dA over the whole surface: composite Gauss-Legendre
// (16 panels x 20 nodes per parameter direction) of K(p) phi(p) |p_u x p_v| over
// domain(); spectrally accurate for the smooth closed surfaces (sphere, ellipsoid,
// torus). On open patches it integrates over the whole parameter patch.
double weak_reference_integral(const Surface& surface);

// Faces limit of the finest level.
inline constexpr double kMaxConvergeFaces = 5.5e6;

struct ConvergeOptions {
  int levels = 4;
  int start_level = -1;  // -1: default (icosphere level 1, grid resolution 16)
  bool irregular = false;
  unsigned long long seed = 1;
  ConvergeQuantity quantity = ConvergeQuantity::trajectory;
  std::vector<FieldModelKind> fields{FieldModelKind::face};
  double time = 5.0;  // T of trajectory / holonomy
  // The disk of trajectory / force / holonomy, as for compare (studies/compare.h): mass,
  // L, and either the default start at `speed` or an explicit start (projected onto the
  // surface, the velocity's length kept).
  double mass = 1.0, spin_momentum = 1.0, speed = 1.0;
  bool explicit_start = false;
  Vec3 position, velocity;
  bool smooth_geometry = false;  // see above
  JetOptions jets;               // of the reconstructions (smooth geometry, jet field, mesh files)
  // Called before each level is computed: (level index, number of levels, faces).
  std::function<void(int, int, std::size_t)> progress;
};

struct ConvergeLevel {
  int resolution = 0;  // icosphere level or grid segments (mesh file: subdivisions)
  double h = 0;        // mean edge length
  std::size_t faces = 0;
  std::vector<double> errors;  // one per series (ConvergeResult::series)
  // trajectory only: max distance mesh - smooth over [0, T] per series (else empty).
  std::vector<double> max_distances;
};

struct ConvergeSeries {
  std::string name;  // field model, or "curvature"
  std::vector<double> observed_orders;  // levels - 1 entries (NaN where an error is 0)
  double fitted_order = 0;              // least-squares slope of log e on log h
  double max_distance_fitted_order = 0;  // trajectory: same for the max distance over [0, T]
};

struct ConvergeResult {
  std::string surface;
  ConvergeQuantity quantity = ConvergeQuantity::trajectory;
  bool irregular = false;
  double time = 0;
  std::vector<ConvergeLevel> levels;
  std::vector<ConvergeSeries> series;
};

// The resolutions of the study; throws InputError if levels < 2, start out of range or
// the finest mesh would exceed kMaxConvergeFaces (estimated from the first level:
// faces x 4 per level).
std::vector<int> converge_resolutions(const Surface& surface, const ConvergeOptions& options);

// Least-squares slope of log e against log h (points with e <= 0 skipped; NaN if fewer
// than two remain).
double fitted_order(const std::vector<double>& h, const std::vector<double>& e);

// Runs the study. Throws InputError for bad parameters (levels, T <= 0, ...).
ConvergeResult run_convergence_study(const Surface& surface, const ConvergeOptions& options);

// Subdivision counts of a mesh-file study: start_level (default 1) .. start + levels - 1;
// throws InputError if levels < 2 or the finest level would exceed kMaxConvergeFaces.
std::vector<int> mesh_converge_subdivisions(std::size_t base_faces, const ConvergeOptions& options);

// The study of a mesh file: levels subdivide `base` (mesh_converge_subdivisions), the
// reference is base's reconstruction with options.jets. `label` names the file in
// the result. Throws as fit_vertex_jets for a mesh without well-posed jets.
ConvergeResult run_mesh_convergence_study(const HalfedgeMesh& base, const std::string& label,
                                          const ConvergeOptions& options);

}  // namespace gg
