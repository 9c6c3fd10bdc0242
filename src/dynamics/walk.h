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
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <new>
#include <numbers>
#include <span>
#include <type_traits>
#include <utility>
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
  // The walk's slot of state.face (WalkSurface::slot_of_face), so that energy(sample)
  // needs no lookup; kInvalidIndex: not known.
  Index slot = kInvalidIndex;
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

// The geometry of one face as the walk sees it, in the face's frame (a value: WalkSurface
// stores it packed, see PackedWalkFace below, and rebuilds this on request).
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

// What one face crossing reads, packed into two 64-byte cache lines per face (128 bytes,
// 128-byte aligned, so a record is one adjacent-line pair; docs/performance.md, "The walk's
// memory"): line 0 the exit search (the face's corners (0,0), (c1x,0), (c2x,c2y) in its
// frame, the directions of edges 1 and 2, edge 0's being (1,0), and omega), line 1 the
// crossing (the edge transports, the twins in slot numbering, 1/length of edges 1 and 2;
// edge 0's is 1/c1x, the same division build() made). Every value the walk reads is the
// one the unpacked WalkFace / WalkCrossing hold, bit for bit.
//
// An interior edge's transport (rotation rho and its angle, docs/model.md section 5) is
// stored once for its two halfedges, split between the two records, both of which a
// crossing reads (the one it leaves and the one it enters): the halfedge with the lower
// slot number (3 w + i) holds rho's real part and the high 32 bits of the angle's IEEE
// bits, its twin rho's imaginary part and the low 32 bits, rho being the rotation from the
// lower halfedge's face into its twin's. The other direction is conj(rho) and
// conjugate_angle(angle), what build() has always stored there (packed_transport below).
struct alignas(128) PackedWalkFace {
  double c1x, c2x, c2y;
  double d1x, d1y, d2x, d2y;
  double omega;
  double half[3];                  // per edge: Re rho (lower halfedge) or Im rho (its twin)
  std::uint32_t angle_half[3];     // per edge: high (lower halfedge) or low 32 bits of the angle
  Index twin[3];  // slot halfedge 3w + j of the neighbour, kInvalidIndex on the boundary
  double inv_len1, inv_len2;       // 1 / length of edges 1 and 2
};
static_assert(sizeof(PackedWalkFace) == 128);

// principal_angle(conj(rho)) given a = principal_angle(rho), without a second atan2:
// glibc's atan2 (and any that is odd in y, as IEEE 754 recommends) gives atan2(-y, x) =
// -atan2(y, x) bit for bit, signed zeros included, so the two angles are negatives of each
// other, except where principal_angle maps -pi to pi: both are pi there (atan2(+-0, x < 0)
// = +-pi). A NaN (no finite input gives one) goes through atan2 again, for its sign bit.
inline double conjugate_angle(double a, Complex back) {
  if (a == std::numbers::pi) return a;
  if (a != a) return principal_angle(back);
  return -a;
}

// The transport of slot halfedge h = 3w + i (record f = w) into its twin t = 3u + j
// (record g = u), from the two halves (see PackedWalkFace).
struct PackedTransport {
  Complex rotation;
  double angle;
};
// Branch-free in `lower` (which a path meets at random): the other direction's rotation is
// rho with the imaginary part's sign flipped (std::conj), its angle the stored one with the
// sign flipped (conjugate_angle), except for pi and NaN, never met in practice.
inline PackedTransport packed_transport(const PackedWalkFace& f, int i, const PackedWalkFace& g, int j, bool lower) {
  const PackedWalkFace* lo = lower ? &f : &g;
  const PackedWalkFace* hi = lower ? &g : &f;
  const int il = lower ? i : j, ih = lower ? j : i;
  const std::uint64_t bits = (std::uint64_t(lo->angle_half[il]) << 32) | hi->angle_half[ih];
  const double re = lo->half[il], im = hi->half[ih];
  double a;
  std::memcpy(&a, &bits, sizeof a);
  if (a == std::numbers::pi || a != a) [[unlikely]] {
    const Complex rho(re, im), back = std::conj(rho);
    return lower ? PackedTransport{rho, a} : PackedTransport{back, conjugate_angle(a, back)};
  }
  const std::uint64_t flip = std::uint64_t(!lower) << 63;
  std::uint64_t im_bits;
  std::memcpy(&im_bits, &im, sizeof im_bits);
  im_bits ^= flip;
  const std::uint64_t a_bits = bits ^ flip;
  double im_out, a_out;
  std::memcpy(&im_out, &im_bits, sizeof im_out);
  std::memcpy(&a_out, &a_bits, sizeof a_out);
  return {Complex(re, im_out), a_out};
}

// The lookahead word of slot w (WalkSurface::ahead) from the records' twins in slot
// numbering: for each edge e and k = 0, 1, the offset from the face across e to the face
// across its edge j + 1 + k (j: the edge it was entered by), as a 10-bit signed field at
// bits 20 e + 10 k; kAheadNone for a boundary on the way or an offset out of range.
inline constexpr int kAheadBits = 10;
inline constexpr std::int64_t kAheadNone = -(std::int64_t(1) << (kAheadBits - 1));
inline std::uint64_t lookahead_word(const PackedWalkFace* rec, Index w) {
  std::uint64_t bits = 0;
  for (int e = 0; e < 3; ++e) {
    const Index t = rec[w].twin[e];
    for (int k = 0; k < 2; ++k) {
      std::int64_t d = kAheadNone;
      if (t != kInvalidIndex) {
        const Index u = rec[t / 3].twin[(t % 3 + 1 + Index(k)) % 3];
        if (u != kInvalidIndex) d = std::int64_t(u / 3) - std::int64_t(t / 3);
        if (d <= kAheadNone || d >= -kAheadNone) d = kAheadNone;
      }
      bits |= (std::uint64_t(d) & ((1u << kAheadBits) - 1)) << (kAheadBits * (2 * e + k));
    }
  }
  return bits;
}

// Everything the walk reads, precomputed once. The walk's own arrays are stored in a
// locality order (faces along a Morton curve of their centroids, so that a face's
// neighbours are near it in memory; docs/performance.md, "The walk's memory"), but every
// index this class and walk() take or return is the mesh's own (the file's) numbering:
// faces, halfedges 3f + i and vertices are converted at the boundary of the API.
// Read-only after build: walk() may run concurrently on one surface from many threads.
class WalkSurface {
 public:
  // Keeps references to mesh and field (they must outlive the surface). gravity is a 3D
  // vector (zero: none); each face gets its orthogonal projection.
  static WalkSurface build(const HalfedgeMesh& mesh, const FieldModel& field, const DiskParameters& disk,
                           const Vec3& gravity);
  // The same, taking the field (the mesh must still outlive the surface). A field that
  // varies in the face (linear, galerkin) is kept by the surface, field() returns it. One
  // constant in each face (face, vertex, jet, exact) is not: the walk reads nothing of it
  // once each face's omega is in its record, and the surface reuses its value array for
  // its own lookahead (8 bytes per face less at the set-up's peak: docs/performance.md,
  // "Sixth pass"); field() then throws std::logic_error. Every walk is the same, bit for
  // bit, as on a surface built from the same field by reference.
  static WalkSurface build(const HalfedgeMesh& mesh, FieldModel&& field, const DiskParameters& disk,
                           const Vec3& gravity);

  const HalfedgeMesh& mesh() const { return *mesh_; }
  // The field (see the second build() for when there is none).
  const FieldModel& field() const {
    if (field_ == nullptr) throw_no_field();
    return *field_;
  }
  // Whether the field is constant in each face (field().constant_in_face(), kept when the
  // field is not).
  bool constant_field() const { return constant_field_; }
  const FaceFrames& frames() const { return frames_; }
  // The transport maps of the mesh (built on each call: the walk keeps its own packed
  // copy of the rotations, and the translations only the tests and studies need).
  FaceTransport transport() const { return FaceTransport::build(*mesh_, frames_); }
  const DiskParameters& disk() const { return disk_; }
  const Vec3& gravity() const { return gravity_; }
  bool has_gravity() const { return has_gravity_; }

  // Face f / halfedge h / vertex v in the mesh's numbering. face() and crossing() return
  // the same values the walk uses, unpacked (twin in the mesh's numbering).
  WalkFace face(Index f) const;
  WalkCrossing crossing(Index h) const;
  double corner_angle(Index h) const;  // at corner h%3 of face h/3, atan2(|a x b|, a.b)
  // Sum of the corner angles at v (computed on each call, in the order of the mesh's faces).
  double vertex_angle_sum(Index v) const;

  // 3D position / velocity of a state; energy m|v|^2/2 - m g.x (docs/model.md section 6).
  // The frames store no axes (FaceFrames::without_axes): position_3d and velocity_3d
  // recompute the face's frame, the same bits stored axes held. energy() is taken in the
  // face's frame (walk.cpp): no memory read without gravity, two values of the face's
  // slot with it.
  Vec3 position_3d(const WalkState& s) const { return frames_.to_3d(s.face, s.position); }
  Vec3 velocity_3d(const WalkState& s) const { return frames_.vector_to_3d(s.face, s.velocity); }
  double energy(const WalkState& s) const;
  // The same for a sample, through its slot when it has one (the same bits).
  double energy(const WalkSample& s) const;

  // The locality order: the walk's slot of mesh face f, and the mesh face of slot w.
  Index slot_of_face(Index f) const { return frames_.slot(f); }
  Index face_of_slot(Index w) const { return face_of_slot_[w]; }
  const Index* face_of_slot_data() const { return face_of_slot_.data(); }
  // Bytes held by the walk's own arrays (not the mesh, field or frames).
  std::size_t memory_bytes() const;

  // Internal (walk.cpp): the packed records, in slot order.
  // (The array holds one zeroed record before the first slot and one after the last, so
  // that the walk may prefetch a slot's neighbours in the order without bounds checks.)
  const PackedWalkFace* packed() const { return packed_.data() + !packed_.empty(); }
  Index num_slots() const { return packed_.empty() ? 0 : Index(packed_.size() - 2); }
  const Complex* packed_acceleration() const { return acceleration_.data(); }
  // Where the path may go two faces on, for the prefetch only (walk.cpp), one word per
  // slot: for each edge e the two other neighbours of the face across it, as 10-bit
  // signed slot offsets from that face (bits 20 e + 10 k, k = 0, 1; -512: none or out of
  // range; ~96% of the faces two crossings ahead on the wandering benchmark paths are in
  // range). Beside the records, not in them: read at each exit, prefetched with them.
  // (Stored in an array of doubles, the bits as they are: the storage a consumed field's
  // values leave; read through ahead(w), never as numbers.)
  std::uint64_t ahead(Index w) const { return std::bit_cast<std::uint64_t>(ahead_[w]); }
  const void* ahead_address(std::int64_t w) const { return ahead_.data() + w; }
  // An upper bound of every edge's grazing band (walk.h, grazing_band): a velocity
  // farther than it from an edge is outside the edge's band, which is then not computed.
  double max_grazing_band() const { return max_band_; }

 private:
  const HalfedgeMesh* mesh_ = nullptr;
  const FieldModel* field_ = nullptr;
  std::shared_ptr<const FieldModel> owned_field_;  // a field taken by the second build(), if kept
  bool constant_field_ = true;
  FaceFrames frames_;
  DiskParameters disk_;
  Vec3 gravity_;
  bool has_gravity_ = false;
  // F records, 128-byte aligned, slot order, between two zeroed ones (packed()).
  std::vector<PackedWalkFace, UninitAllocator<PackedWalkFace>> packed_;
  std::vector<Complex> acceleration_;       // F, slot order; empty without gravity
  // g . (the face's origin), F, slot order; empty without gravity (energy()).
  std::vector<double, UninitAllocator<double>> gravity_origin_;
  std::vector<Index, UninitAllocator<Index>> face_of_slot_;  // F: the mesh face of each slot
  std::vector<double, UninitAllocator<double>> ahead_;  // F words (their bits), slot order
  double max_band_ = 0;

  static WalkSurface build_impl(const HalfedgeMesh& mesh, const FieldModel& field, const DiskParameters& disk,
                                const Vec3& gravity, FieldModel* consume);
  [[noreturn]] static void throw_no_field();
  double energy_in_slot(const WalkState& st, Index w) const;  // energy() with the slot known (read only with gravity)
};

// Walks from `start` (a state inside start.face, velocity tangent) until a limit.
// sink may be null. Throws InputError for a start outside the mesh's faces or a zero
// velocity.
WalkResult walk(const WalkSurface& surface, const WalkState& start, const WalkLimits& limits,
                const WalkOptions& options, WalkSampleSink* sink = nullptr);

// Many walks in one thread, interleaved (docs/performance.md, "Second pass"): up to
// `interleave` walks advance in turn, one face each, and each prefetches
// the record of the face it is about to enter while the others work, so that its cache
// miss overlaps their arithmetic instead of stalling the thread. results[i] is, bit for
// bit, walk(surface, starts[i], limits, options) (no sink); a start that walk() would
// refuse, or a walk that throws, leaves results[i] as it was and its exception in
// errors[i] (the others go on). results and errors must have starts.size() entries
// (InputError otherwise), interleave >= 1 (1: one walk after the other; values above 64
// are taken as 64).
inline constexpr int kDefaultInterleave = 4;
void walk_many(const WalkSurface& surface, std::span<const WalkState> starts, const WalkLimits& limits,
               const WalkOptions& options, std::span<WalkResult> results, std::span<std::exception_ptr> errors,
               int interleave = kDefaultInterleave);

// The in-face state at time tau after `state` (no crossing): closed form for the
// constant-field models; numerical for linear / galerkin. For samples and tests.
WalkState advance_in_face(const WalkSurface& surface, const WalkState& state, double tau);

}  // namespace gg
