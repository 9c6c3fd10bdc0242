// The spinning disk walking across the faces of a mesh (docs/model.md section 6): a charge L
// in the field of a field model (section 4), its spin angle psi carried by the discrete
// parallel transport (section 5). The walk never sees an exact surface: only the mesh,
// its face frames and transport maps, and the field model.
//
//   WalkSurface   everything the inner loop reads, precomputed once in flat arrays
//   WalkState     face, 2D position and velocity in the face frame, psi, time
//   walk()        advances face by face until a limit, a boundary (policy stop) or a
//                 safety cap; reports samples to an optional sink (no allocation)
//
// Exits (section 9): without gravity, the circle/line intersection of the arc with each
// edge as a quadratic in tan(phi/2) (phi = |omega| t), stable formula, smallest positive
// root, the root at the entry point excluded (not the entry edge: an arc may come back to
// it). With gravity (trochoid), steps that provably cannot skip an edge (a lower bound
// from the acceleration) bracket the first sign change of each edge distance, polished by
// boost::math::tools::toms748_solve. For ``linear`` / ``galerkin`` the in-face ODE
// m dv/dt = L k(x) J v + m a is integrated by Boost.Odeint (runge_kutta_dopri5, dense
// output, abs/rel tolerance 1e-12) with the same bracketing on the dense output.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/vec.h"
#include "dynamics/in_face_motion.h"
#include "geometry/face_frames.h"
#include "geometry/field_model.h"
#include "geometry/transport.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

// What happens at a boundary edge (docs/model.md section 6).
enum class BoundaryPolicy { stop, reflect };
// "stop" | "reflect"; anything else is a UsageError.
BoundaryPolicy parse_boundary_policy(const std::string& name);
const char* to_string(BoundaryPolicy policy);

// Why a walk ended.
enum class StopReason {
  time_limit,      // reached WalkLimits::max_time
  crossing_limit,  // made WalkLimits::max_crossings face crossings
  boundary,        // met the boundary under BoundaryPolicy::stop (edge or boundary vertex)
  crossing_cap,    // more crossings than crossing_cap_base + crossing_cap_per_time * t
  stalled,         // too many consecutive crossings without time advancing
  trapped,         // the orbit closes inside one face and no time limit was given
};
const char* to_string(StopReason reason);

// The disk (docs/model.md section 1): mass m, axial angular momentum L = I_a omega_a.
struct DiskParameters {
  double mass = 1.0;
  double spin_momentum = 0.0;  // L
  double axial_inertia = 1.0;  // I_a; the spin rate omega_a = L / I_a
  double spin_rate() const { return spin_momentum / axial_inertia; }
};

struct WalkLimits {
  double max_time = std::numeric_limits<double>::infinity();
  std::uint64_t max_crossings = std::numeric_limits<std::uint64_t>::max();
  // Guard against endless loops (a path circling a vertex ever faster, a ping-pong at a
  // corner): stop with crossing_cap once crossings > base + per_time * t.
  double crossing_cap_base = 1e12;
  double crossing_cap_per_time = std::numeric_limits<double>::infinity();
  // Stop with `stalled` after this many consecutive crossings at the same time t.
  int max_zero_time_crossings = 1000;
};

struct WalkOptions {
  BoundaryPolicy boundary = BoundaryPolicy::stop;
  // An exit point closer to a corner than vertex_tolerance * (edge length) goes through
  // the vertex (Polthier-Schmies straightest continuation). Exits by rounding land within
  // ~1e-15 relative; 1e-10 also catches paths aimed at a vertex through a few faces.
  double vertex_tolerance = 1e-10;
  // > 0: a sample at every multiple of sample_dt (closed form inside the face).
  double sample_dt = 0.0;
};

// The disk's state (docs/model.md section 6). position / velocity are in face's 2D frame.
struct WalkState {
  Index face = kInvalidIndex;
  Complex position, velocity;
  double psi = 0.0;       // spin angle of a marked radius, unwrapped (a real number)
  double holonomy = 0.0;  // accumulated transport rotation: psi - psi0 - omega_a t, summed exactly
  double t = 0.0;
};

enum class SampleKind { start, interval, crossing, vertex, boundary, end };
struct WalkSample {
  SampleKind kind;
  WalkState state;
};
// Receives samples; called from inside the walk (no buffering there).
class WalkSampleSink {
 public:
  virtual ~WalkSampleSink() = default;
  virtual void on_sample(const WalkSample& sample) = 0;
};

struct WalkResult {
  WalkState final;
  std::uint64_t crossings = 0;        // face crossings (edges and vertices)
  std::uint64_t vertex_events = 0;    // passages through a vertex
  std::uint64_t boundary_events = 0;  // boundary edges / vertices met
  StopReason stop_reason = StopReason::time_limit;
};

// What the inner loop reads, per face (array of structs: one cache line and a half).
struct WalkFace {
  Complex corner[3];    // corners in the face frame
  Complex edge_dir[3];  // unit direction of edge i (corner i -> i+1); inward normal = i * dir
  double edge_len[3];
  double inv_edge_len[3];
  double cyclotron_frequency;      // omega = L B_f / m (constant-field models)
  double inv_cyclotron_frequency;  // 1 / omega (infinite for omega = 0; then unused)
  Complex acceleration;        // gravity projected onto the face, in its frame
  double diameter;             // longest edge
};

// The grazing band of edge i of F, in radians: a velocity within it of the edge runs
// along the edge (walk.cpp, where every exit search uses it). 1e-12, or the edge's
// direction noise if larger: a short edge's direction (and the transport rotation built
// from it) is known to about eps D / l rad in frames of size D (measured 5e-11 rad on
// 3e-7 edges of a unit mesh, eps D / l = 2e-10); 64 eps D / l keeps clear of it.
inline constexpr double kEdgeDirectionNoise = 64 * std::numeric_limits<double>::epsilon();
inline double grazing_band(const WalkFace& F, int i) {
  return std::max(1e-12, kEdgeDirectionNoise * F.diameter * F.inv_edge_len[i]);
}
// Per interior halfedge h = 3f + i: the crossing into the neighbour.
struct WalkCrossing {
  Complex rotation;     // transport rotation f -> g
  double angle;         // its argument rho_h in (-pi, pi]
  Index twin;           // interior twin halfedge 3g + j, kInvalidIndex on the boundary
};

class WalkSurface {
 public:
  // Keeps references to mesh and field (they must outlive the surface). gravity is a 3D
  // vector (zero: none); each face gets its orthogonal projection.
  static WalkSurface build(const HalfedgeMesh& mesh, const FieldModel& field, const DiskParameters& disk,
                           const Vec3& gravity);

  const HalfedgeMesh& mesh() const { return *mesh_; }
  const FieldModel& field() const { return *field_; }
  const FaceFrames& frames() const { return frames_; }
  const FaceTransport& transport() const { return transport_; }
  const DiskParameters& disk() const { return disk_; }
  const Vec3& gravity() const { return gravity_; }
  bool has_gravity() const { return has_gravity_; }

  const WalkFace& face(Index f) const { return faces_[f]; }
  const WalkCrossing& crossing(Index h) const { return crossings_[h]; }
  double corner_angle(Index h) const { return corner_angle_[h]; }  // at corner h%3 of face h/3
  double vertex_angle_sum(Index v) const { return vertex_angle_sum_[v]; }

  // 3D position / velocity of a state; energy m|v|^2/2 - m g.x (docs/model.md section 6).
  Vec3 position_3d(const WalkState& s) const { return frames_.to_3d(s.face, s.position); }
  Vec3 velocity_3d(const WalkState& s) const { return frames_.vector_to_3d(s.face, s.velocity); }
  double energy(const WalkState& s) const;

 private:
  const HalfedgeMesh* mesh_ = nullptr;
  const FieldModel* field_ = nullptr;
  FaceFrames frames_;
  FaceTransport transport_;
  DiskParameters disk_;
  Vec3 gravity_;
  bool has_gravity_ = false;
  std::vector<WalkFace> faces_;            // F
  std::vector<WalkCrossing> crossings_;    // 3F
  std::vector<double> corner_angle_;       // 3F
  std::vector<double> vertex_angle_sum_;   // V
};

// Walks from `start` (a state inside start.face, velocity tangent) until a limit.
// sink may be null. Throws InputError for a start outside the mesh's faces or a zero
// velocity.
WalkResult walk(const WalkSurface& surface, const WalkState& start, const WalkLimits& limits,
                const WalkOptions& options, WalkSampleSink* sink = nullptr);

// The in-face state at time tau after `state` (no crossing): closed form for the
// constant-field models; numerical for linear / galerkin. For samples and tests.
WalkState advance_in_face(const WalkSurface& surface, const WalkState& state, double tau);

}  // namespace gg
