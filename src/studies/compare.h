// Discrete against smooth (docs/model.md section 8): on a mesh generated from an analytic
// surface, the force field of each field model against the exact L |v| K, the flux per
// face against the exact integral of K over the face's projection onto the surface, and
// the walk (dynamics/walk.h) against the smooth integrator (smooth/surface_integrator.h)
// from the same start. Only this layer sees both the mesh and the exact surface.
//
// Spin holonomy, compared the same way on both sides: chi(t) = the angle from the
// velocity direction to the parallel-transported marked radius of the disk, minus its
// initial value, unwrapped. Mesh: psi - omega_a t is the accumulated transport rotation
// (WalkState::holonomy) measured in the current face's frame, and so is arg(velocity),
// so chi = holonomy - (arg velocity - arg velocity_0), unwrapped over every sample the
// walk reports (crossings included, where both jump by the same transport angle).
// Smooth: chi' = -(D_t v . J v) / |v|^2, integrated with the ODE. Without gravity both
// are minus the integral of the (discrete / exact) geodesic turning of the path.
#pragma once

#include <string>
#include <vector>

#include "core/vec.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "reconstruction/jets.h"
#include "surfaces/face_flux.h"
#include "surfaces/surface.h"

namespace gg {

enum class CompareSamples { centroids, random };
// "centroids" | "random"; anything else is a UsageError.
CompareSamples parse_compare_samples(const std::string& name);

// The rule of an explicit start for compare and converge, for every front end (the
// program's --position/--velocity/--speed, the Python module's keywords): a position and a
// velocity go together or not at all (UsageError), not with a speed (UsageError); returns
// whether the start is explicit. Then check_start_velocity on the parsed velocity: a zero
// velocity is an InputError. The messages name the program's options.
bool explicit_start_given(bool position_given, bool velocity_given, bool speed_given);
void check_start_velocity(const Vec3& velocity);

struct CompareOptions {
  std::vector<FieldModelKind> fields{FieldModelKind::face};
  CompareSamples samples = CompareSamples::centroids;
  unsigned long long sample_seed = 1;  // random: one uniform point per face
  double mass = 1.0;
  double spin_momentum = 1.0;  // L
  double axial_inertia = 1.0;
  // Start: explicit (position projected onto the surface, velocity onto its tangent
  // plane, its length kept), or the default point of default_start() at `speed`.
  bool explicit_start = false;
  Vec3 position{}, velocity{};
  double speed = 1.0;
  double time = 5.0;         // T
  int trajectory_samples = 400;  // samples at T / trajectory_samples on both sides
  // Sub-triangle levels of the flux quadrature: 4^levels copies of the 7-point
  // degree-5 rule per face.
  int flux_quadrature_levels = 2;
  bool keep_trajectories = false;  // fill FieldComparison::mesh_path / smooth_path
  // false: skip the force and flux errors (left 0, and exact_total_flux too): a study of
  // trajectories only, where the exact flux per face would cost the most.
  bool field_errors = true;
  JetOptions jets;                 // of the reconstruction behind the jet field model
};

struct PathPoint {
  double t;
  Vec3 position;
};

struct FieldComparison {
  FieldModelKind kind;
  // Force L |v| B(x) - L |v| K(closest point), over the sample points.
  double force_max = 0, force_l2 = 0;  // l2: area-weighted RMS
  // Flux per face Phi_f - integral of K over the face's projection.
  double flux_max = 0;                          // max_f |dPhi_f|
  double flux_density_max = 0, flux_density_l2 = 0;  // L |v| dPhi_f / A_f: max, area-weighted RMS
  // Trajectory.
  double end_time = 0;  // T, or earlier if the walk stopped (boundary)
  std::string stop_reason;
  unsigned long long crossings = 0, vertex_events = 0;
  double distance_at_end = 0, max_distance = 0;
  // The integrated turning chi (the header comment): mesh, smooth, mesh - smooth. It was
  // called "spin holonomy" (JSON holonomy_mesh / _smooth / _difference, kept as aliases
  // for one release); it is the same path integral of the field on both sides.
  double holonomy_mesh = 0, holonomy_smooth = 0, holonomy_difference = 0;
  // The spin itself: the angle, in the smooth side's tangent plane at the end, from the
  // smooth disk's marked radius (carried by D_t u = omega_a J u) to the mesh disk's
  // (carried across faces by the discrete transport, psi in the face frame, projected),
  // both starting along the start face's first edge. In (-pi, pi].
  double spin_direction_error = 0;
  std::vector<PathPoint> mesh_path, smooth_path;
};

struct CompareResult {
  std::string surface;  // spec
  Index vertices = 0, faces = 0;
  double mean_edge_length = 0;
  Vec3 start_position, start_velocity;  // on the smooth surface
  double exact_total_flux = 0;          // sum over faces of the exact integrals
  long long smooth_steps = 0;
  // A reconstructed surface: faces where it turns against the mesh (ReconstructedSurface::
  // folded_faces, or a closest point whose normal opposes the face), and the first.
  std::size_t folded_faces = 0;
  Index first_folded_face = kInvalidIndex;
  std::vector<FieldComparison> fields;
};

// The default start: the surface point at 0.3708 / 0.5424 of its parameter domain
// (irrational fractions: never a vertex of a structured grid), heading
// 0.3 rad from the u-direction towards the v-direction (a generic point, no symmetry).
void default_start(const Surface& surface, double speed, Vec3& position, Vec3& velocity);
// The default start of a surface without a parametrisation (the reconstruction of a mesh
// file): in the best-resolved face of the mesh (the smallest max |k1|, |k2| at its corners
// times its longest edge; face floor(0.3708 F) if the surface is not the mesh's own
// reconstruction), at barycentric (0.29, 0.33), projected onto the surface, heading
// 0.3 rad from that face's first edge towards n x edge.
void default_start_on_mesh(const HalfedgeMesh& mesh, const Surface& surface, double speed, Vec3& position,
                           Vec3& velocity);


// Everything above for mesh (which must approximate surface: every vertex on it). The
// surface may be the mesh's own reconstruction (reconstruction/reconstructed_surface.h):
// the jet field then uses it, and exact is refused (it needs an analytic surface).
// Throws InputError for bad parameters (non-positive mass, time, ...).
CompareResult compare_with_surface(const Surface& surface, const HalfedgeMesh& mesh, const CompareOptions& options);

}  // namespace gg
