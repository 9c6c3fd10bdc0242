#include "dynamics/walk.h"

#include <algorithm>
#include <array>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <cmath>
#include <exception>
#include <new>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "io/huge_pages.h"

namespace gg {

BoundaryPolicy parse_boundary_policy(const std::string& name) {
  if (name == "stop") return BoundaryPolicy::stop;
  if (name == "reflect") return BoundaryPolicy::reflect;
  throw UsageError("unknown boundary policy '" + name + "' (expected stop or reflect)");
}
const char* to_string(BoundaryPolicy policy) { return policy == BoundaryPolicy::stop ? "stop" : "reflect"; }

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::time_limit: return "time_limit";
    case StopReason::crossing_limit: return "crossing_limit";
    case StopReason::boundary: return "boundary";
    case StopReason::crossing_cap: return "crossing_cap";
    case StopReason::stalled: return "stalled";
    case StopReason::trapped: return "trapped";
  }
  return "unknown";
}

namespace {

// The lookahead (WalkSurface::ahead, lookahead_word in walk.h): 10-bit signed slot offsets.
inline std::int64_t ahead_offset(std::uint64_t ahead, int e, int k) {
  const std::int64_t d = std::int64_t((ahead >> (kAheadBits * (2 * e + k))) & ((1u << kAheadBits) - 1));
  return d >= -kAheadNone ? d + 2 * kAheadNone : d;  // sign extension
}

// Whether the entry mask names two edges (the disk stands at their common corner). Not
// std::popcount: without -mpopcnt that is a call into libgcc (1.6% of the cached walk).
inline bool stands_at_vertex(unsigned mask) { return (mask & (mask - 1)) != 0; }

// The face of a packed record as the exit searches read it: corners, edge directions and
// lengths exactly as WalkFace holds them (corner 0 is the frame's origin, corner 1 on its
// x-axis, so edge 0 runs along (1, 0)).
struct FaceView {
  const PackedWalkFace* p;
  Complex acceleration;
  double max_band;  // WalkSurface::max_grazing_band

  [[gnu::always_inline]] Complex corner(int i) const {
    return i == 0 ? Complex(0.0, 0.0) : (i == 1 ? Complex(p->c1x, 0.0) : Complex(p->c2x, p->c2y));
  }
  [[gnu::always_inline]] Complex edge_dir(int i) const {
    return i == 0 ? Complex(p->c1x > 0 ? 1.0 : 0.0, 0.0) : (i == 1 ? Complex(p->d1x, p->d1y) : Complex(p->d2x, p->d2y));
  }
  // 1 / length as build() divided it (edge 0's length is c1x: its vector is (c1x, +0)).
  // Indexed, not selected: the exit edge is a coin toss for the branch predictor.
  [[gnu::always_inline]] double inv_edge_len(int i) const {
    const double inv[3] = {1.0 / p->c1x, p->inv_len1, p->inv_len2};
    return inv[i];
  }
  double edge_len(int i) const { return i == 0 ? p->c1x : std::abs(corner((i + 1) % 3) - corner(i)); }
  // The longest edge, as build() took it (the same lengths, the same max, in the same
  // order); not stored: read only by the bracketed exits (twice per face: kept once
  // computed) and the grazing band's exact test.
  double diameter() const {
    if (diameter_ < 0) {
      double d = 0;
      for (int i = 0; i < 3; ++i) d = std::max(d, edge_len(i));
      diameter_ = d;
    }
    return diameter_;
  }
  mutable double diameter_ = -1;
  double omega() const { return p->omega; }
  // 1 / omega as WalkSurface::build once stored it (the same division, the same bits;
  // infinite for omega = 0).
  double inv_omega() const { return 1.0 / p->omega; }
};

inline double grazing_band(const FaceView& F, int i) {
  return std::max(1e-12, kEdgeDirectionNoise * F.diameter() * F.inv_edge_len(i));
}

inline FaceView view(const WalkSurface& S, Index w) {
  const Complex* acc = S.packed_acceleration();
  return {S.packed() + w, acc ? acc[w] : Complex(0.0, 0.0), S.max_grazing_band()};
}

// Corner angle at corner i of a record, atan2(|a x b|, a.b) in the face plane (docs/model.md
// section 3), as the surface has always computed it.
inline double packed_corner_angle(const FaceView& F, int i) {
  const Complex a = F.corner((i + 1) % 3) - F.corner(i), b = F.corner((i + 2) % 3) - F.corner(i);
  return std::atan2(std::abs(a.real() * b.imag() - a.imag() * b.real()), a.real() * b.real() + a.imag() * b.imag());
}

}  // namespace

WalkFace WalkSurface::face(Index f) const {
  const FaceView F = view(*this, slot_of_face(f));
  WalkFace w;
  for (int i = 0; i < 3; ++i) {
    w.corner[i] = F.corner(i);
    w.edge_dir[i] = F.edge_dir(i);
    w.edge_len[i] = F.edge_len(i);
    w.inv_edge_len[i] = F.inv_edge_len(i);
  }
  w.cyclotron_frequency = F.omega();
  w.inv_cyclotron_frequency = F.inv_omega();
  w.acceleration = F.acceleration;
  w.diameter = F.diameter();
  return w;
}

namespace {
// The crossing of slot halfedge h (packed_transport, walk.h), twin in slot numbering.
inline WalkCrossing slot_crossing(const PackedWalkFace* rec, Index h) {
  const PackedWalkFace& p = rec[h / 3];
  const int i = int(h % 3);
  const Index t = p.twin[i];
  if (t == kInvalidIndex) return {Complex(1.0, 0.0), 0.0, kInvalidIndex};
  const PackedTransport x = packed_transport(p, i, rec[t / 3], int(t % 3), h < t);
  return {x.rotation, x.angle, t};
}
}  // namespace

WalkCrossing WalkSurface::crossing(Index h) const {
  WalkCrossing c = slot_crossing(packed(), 3 * slot_of_face(h / 3) + h % 3);
  if (c.twin != kInvalidIndex) c.twin = 3 * face_of_slot_[c.twin / 3] + c.twin % 3;
  return c;
}

double WalkSurface::corner_angle(Index h) const {
  return packed_corner_angle(view(*this, slot_of_face(h / 3)), int(h % 3));
}

namespace {
// The angle sum at vertex v, summed in the order of the mesh's faces from 0 (as the
// surface once summed it face by face, so that the value is the same to the bit).
double angle_sum_at(const WalkSurface& S, Index v) {
  const HalfedgeMesh& mesh = S.mesh();
  std::array<std::pair<Index, double>, 64> small;
  std::vector<std::pair<Index, double>> big;
  std::size_t n = 0;
  mesh.for_each_outgoing(v, [&](Index h) {
    const std::pair<Index, double> c{h / 3, packed_corner_angle(view(S, S.slot_of_face(h / 3)), int(h % 3))};
    if (n < small.size()) small[n] = c;
    else { if (big.empty()) big.assign(small.begin(), small.end()); big.push_back(c); }
    ++n;
  });
  auto* first = big.empty() ? small.data() : big.data();
  std::sort(first, first + n);
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) sum += first[k].second;
  return sum;
}
}  // namespace

double WalkSurface::vertex_angle_sum(Index v) const { return angle_sum_at(*this, v); }

void WalkSurface::throw_no_field() {
  throw std::logic_error(
      "WalkSurface::field: the surface was built by taking a field constant in each face, which it does not keep");
}

std::size_t WalkSurface::memory_bytes() const {
  return packed_.capacity() * sizeof(PackedWalkFace) + acceleration_.capacity() * sizeof(Complex) +
         gravity_origin_.capacity() * sizeof(double) +
         face_of_slot_.capacity() * sizeof(Index) + ahead_.capacity() * sizeof(double);
}

// The energy in the face's frame (orthonormal, to rounding): the kinetic part from the 2D
// velocity, |v|^2 = vx^2 + vy^2, the potential from g.x = g.o + (g.e_x) px + (g.e_y) py
// with o the face's origin, (g.e_x, g.e_y) the projected gravity the walk reads anyway
// (packed_acceleration) and g.o stored beside it. The 3D formula this replaced (issue 16's
// fifth pass; docs/performance.md) read the face's stored axes at every sample, a
// scattered line per crossing on a big mesh; the two differ by a few ulps. Without gravity
// the potential is not read: the energy reads nothing but the state.
double WalkSurface::energy_in_slot(const WalkState& st, Index w) const {
  const double vx = st.velocity.real(), vy = st.velocity.imag();
  const double kinetic = 0.5 * disk_.mass * (vx * vx + vy * vy);
  if (acceleration_.empty()) return kinetic;
  const Complex a = acceleration_[w];
  const double height = gravity_origin_[w] + (a.real() * st.position.real() + a.imag() * st.position.imag());
  return kinetic - disk_.mass * height;
}

// The slot is looked up only when the potential reads it (with gravity).
double WalkSurface::energy(const WalkState& st) const {
  return energy_in_slot(st, acceleration_.empty() ? kInvalidIndex : slot_of_face(st.face));
}

double WalkSurface::energy(const WalkSample& s) const {
  const bool lookup = !acceleration_.empty() && s.slot == kInvalidIndex;
  return energy_in_slot(s.state, lookup ? slot_of_face(s.state.face) : s.slot);
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The first meeting of the in-face path with an edge; edge = -1 if there is none.
struct FaceExit {
  double t = kInf;
  int edge = -1;
  Complex position, velocity;
};

// Signed distance of p to edge i, positive inside (the face is counter-clockwise).
inline double edge_distance(const FaceView& F, int i, Complex p) {
  const Complex r = p - F.corner(i);
  return F.edge_dir(i).real() * r.imag() - F.edge_dir(i).imag() * r.real();  // Im(conj(dir) r)
}
// Inward normal component of a vector.
inline double inward_component(const FaceView& F, int i, Complex w) {
  return F.edge_dir(i).real() * w.imag() - F.edge_dir(i).imag() * w.real();
}
// The distance used for the exit search: zero on the edges we stand on (mask), and never
// negative (rounding can put a point 1e-17 outside; a negative d0 would hide the root).
inline double start_distance(const FaceView& F, int i, Complex p, unsigned mask) {
  return (mask >> i) & 1u ? 0.0 : std::max(0.0, edge_distance(F, i, p));
}
// The grazing band (walk.h, grazing_band): a direction within it of an edge runs along
// the edge. Inside the band the sign of the inward speed is rounding: on a needle edge
// the transported velocity of a path along it can point out of both faces by ~5e-11 rad,
// and with a bare sign test (or a flat 1e-12) the disk bounced between them at t = 0
// until `stalled` (found by tools/stress/walk_stress). Every exit search (lines,
// parabolas, arcs, bracketed paths) uses this one band. Running along the edge while
// pointing out by less than the band leaves the face by at most band * l = max(1e-12 l,
// 64 eps D) before the next exit.
// Whether the inward speed P of velocity v is within edge i's grazing band.
// First against the surface's largest band (a bound of this one: x -> x * x * n rounds
// monotonically, so P^2 above it is above the exact test's right side too), which decides
// all but the near-grazing velocities without the edge's length and the face's diameter.
// The exact test out of line: inlined three times into each exit search, the diameter's
// two hypot calls cost the cached walk 5-10% (bench_walk) for a branch hardly ever taken.
[[gnu::noinline, gnu::cold]] bool grazing_exact(const FaceView& F, int i, double P, double n) {
  const double band = grazing_band(F, i);
  return P * P <= band * band * n;
}
[[gnu::always_inline]] inline bool grazing(const FaceView& F, int i, double P, Complex v) {
  const double n = std::norm(v);
  if (P * P > F.max_band * F.max_band * n) [[likely]] return false;
  return grazing_exact(F, i, P, n);
}
// A root at t = 0 (we stand on edge i) counts as an exit only if the path heads out
// through it beyond the grazing band, and never right after a vertex (the straightest
// direction points inside).
inline bool zero_root_exits(const FaceView& F, int i, double inward_speed, Complex v, bool at_vertex) {
  return !at_vertex && inward_speed < 0 && !grazing(F, i, inward_speed, v);
}

// atan2(n, d) for n >= 0. A face is usually a short arc of the orbit (phi/2 = n/d below
// 1e-2): there the series of atan to x^7 is exact to rounding (the next term is x^9/9,
// relative 1e-17), which is cheaper than the library call.
inline double half_angle(double n, double d) {
  if (d > 0 && n < 1e-2 * d) {
    const double x = n / d, x2 = x * x;
    return x * (1.0 - x2 * (1.0 / 3.0 - x2 * (1.0 / 5.0 - x2 * (1.0 / 7.0))));
  }
  return std::atan2(n, d);
}

// Circular arc, omega != 0, no acceleration (docs/model.md section 9). Along edge i with
// z = conj(dir_i) v0 and phi = |omega| t:  |omega| d(phi) = |omega| d0 + P sin(phi) +
// Q (1 - cos(phi)), P = Im z (inward speed), Q = sign(omega) Re z. With s = tan(phi/2):
//     (|omega| d0 + 2Q) s^2 + 2P s + |omega| d0 = 0,
// solved by the stable formula; each root s = num/den becomes the half-angle vector
// (sign(num) den, |num|) of phi/2 in [0, pi), roots compared by cross products (one
// atan2, for the winner only).
// Inlined into the walk loop: when GCC stopped doing so on its own (a larger exit search
// beside it), the face model ran at 0.81x (bench_walk).
[[gnu::always_inline]] inline FaceExit arc_exit(const FaceView& F, Complex p0, Complex v0, double omega, unsigned mask) {
  const bool at_vertex = stands_at_vertex(mask);
  const double Om = std::abs(omega);
  const double sigma = omega > 0 ? 1.0 : -1.0;
  const double inv_omega = F.inv_omega();  // divided first: its latency hides behind the roots
  // The best root so far as its half-angle vector (d, n), n >= 0: angles in [0, pi] are
  // ordered by the sign of the cross product, so no division and no atan2 per root.
  double best_num = 0, best_den = 0;
  int best = -1;
  // One edge; called with constant i (unrolled, so that the packed record's corner and
  // direction selects fold away).
  auto edge = [&](const int i) __attribute__((always_inline)) {
    const Complex dir = F.edge_dir(i);
    const double zr = dir.real() * v0.real() + dir.imag() * v0.imag();  // conj(dir) v0
    const double zi = dir.real() * v0.imag() - dir.imag() * v0.real();
    const double P = zi, Q = sigma * zr;
    const double C = (mask >> i) & 1u ? 0.0 : std::max(0.0, edge_distance(F, i, p0)) * Om;
    // Earlier than the best: angle(d, n) < angle(best_den, best_num).
    auto offer = [&](double n, double d) {
      if (best < 0 || best_den * n - best_num * d < 0) best_num = n, best_den = d, best = i;
    };
    if (C == 0) {
      // Standing on the edge: |omega| d(phi) = 2 sin(phi/2) (P cos(phi/2) + Q sin(phi/2)),
      // roots phi = 0 and phi/2 along (Q, -P) (or (-Q, P), whichever has n >= 0). The
      // path leaves at phi = 0 if it heads out (P < 0); heading in, at the other root.
      // Within the grazing band (|P| <= band |v|: the sign of P is rounding, Q is +-|v|
      // to 1e-16) the curvature decides, not the sign of P alone:
      //  - curving in (Q > 0): the path stays, whatever P's sign. Its other root, at
      //    tan(phi/2) = -P/Q <= band, closes an excursion of ~band^2 radii, not an exit.
      //  - curving out (Q < 0), heading out (P < 0): phi = 0. Skipping it as grazing took
      //    the root near 2 pi, and the arc ran outside its face (walk_stress seed 2,
      //    starts 7475 and 10933: aimed along a sliver's edge).
      //  - curving out, heading in (P >= 0), or after a vertex (pass_vertex takes the
      //    face the arc curves into; should rounding leave it curving out): the tiny arc
      //    back to the edge, tan(phi/2) = |P| / -Q <= band, never the root near 2 pi. Its
      //    end velocity is mirrored about the edge and points into the neighbour. Leaving
      //    at phi = 0 instead handed the neighbour a velocity pointing out of it, beyond
      //    its own band when its diameter is smaller (the band scales with the face), and
      //    the disk bounced between the two at t = 0 (tests/test_walk_stress.cpp, arcs
      //    tilted by half the band along short edges of mixed_closed and mixed_open).
      if (grazing(F, i, P, v0)) {
        if (!(Q < 0)) return;  // curves in (or P = Q = 0: v = 0, refused at the start)
        if (P < 0 && !at_vertex) offer(0.0, 1.0);
        else offer(std::abs(P), -Q);
        return;
      }
      if (P < 0 && !at_vertex) {
        offer(0.0, 1.0);  // heading out: phi = 0, nothing is earlier
        return;
      }
      // Heading in, or after a vertex (the zero root is never an exit there): the other.
      if (P > 0) offer(P, -Q);
      else offer(-P, Q);
      return;
    }
    const double A = C + 2.0 * Q;
    const double disc = P * P - A * C;
    if (disc < 0) return;  // the circle misses the edge's line
    const double q = -(P + std::copysign(std::sqrt(disc), P));
    // s = q/A and s = C/q, as half-angle vectors (sign(num) den, |num|); C > 0, so
    // neither is at phi = 0. q = 0 only if P = A = 0: then s = C/q is phi = pi, and q/A
    // is no root.
    if (q != 0) offer(std::abs(q), q > 0 ? A : -A);
    offer(C, q);
  };
  edge(0);
  edge(1);
  edge(2);
  FaceExit x;
  if (best < 0) return x;  // a full circle inside the face
  x.edge = best;
  // e^{i phi} - 1 = 2 i sin(phi/2) e^{i phi/2}, from the half-angle vector (d, n).
  const double r2 = best_den * best_den + best_num * best_num;
  const double k = 2.0 * best_num / r2;
  // D = e^{i omega t} - 1 (omega t = sigma phi).
  const Complex D(-k * best_num, sigma * k * best_den);
  x.t = 2.0 * half_angle(best_num, best_den) * std::abs(inv_omega);
  // p = p0 + v0 D / (i omega) = p0 - i v0 D / omega.
  const Complex vD = v0 * D;
  x.position = p0 + Complex(vD.imag(), -vD.real()) * inv_omega;
  x.velocity = v0 + vD;
  return x;
}

// Straight line (no field, no acceleration): d(t) = d0 + P t.
FaceExit line_exit(const FaceView& F, Complex p0, Complex v0, unsigned mask) {
  const bool at_vertex = stands_at_vertex(mask);
  FaceExit x;
  for (int i = 0; i < 3; ++i) {
    const double P = inward_component(F, i, v0);
    if (!(P < 0)) continue;
    const double d0 = start_distance(F, i, p0, mask);
    if (d0 == 0 && !zero_root_exits(F, i, P, v0, at_vertex)) continue;
    const double t = d0 / -P;
    if (t < x.t) x.t = t, x.edge = i;
  }
  if (x.edge >= 0) x.position = p0 + v0 * x.t, x.velocity = v0;
  return x;
}

// Parabola (no field, constant acceleration a): d(t) = d0 + P t + alpha t^2 / 2, roots
// by the stable quadratic formula.
FaceExit parabola_exit(const FaceView& F, Complex p0, Complex v0, Complex a, unsigned mask) {
  const bool at_vertex = stands_at_vertex(mask);
  FaceExit x;
  for (int i = 0; i < 3; ++i) {
    const double P = inward_component(F, i, v0);
    const double alpha = inward_component(F, i, a);
    const double d0 = start_distance(F, i, p0, mask);
    double cand[2] = {kInf, kInf};
    if (alpha == 0) {
      if (P < 0) cand[0] = d0 / -P;
    } else {
      const double disc = P * P - 2.0 * alpha * d0;
      if (disc < 0) continue;
      const double q = -0.5 * (P + std::copysign(std::sqrt(disc), P));
      if (q != 0) cand[0] = 2.0 * q / alpha, cand[1] = d0 / q;
      else if (alpha < 0) cand[0] = 0;  // tangent at the start and pulled out
    }
    for (double t : cand) {
      if (!(t >= 0) || t == kInf) continue;
      // At t = 0: heading out, or grazing (zero_root_exits's sense) and pulled out.
      if (t == 0 && !(d0 == 0 && !at_vertex &&
                      (zero_root_exits(F, i, P, v0, false) || (grazing(F, i, P, v0) && alpha < 0))))
        continue;
      if (t < x.t) x.t = t, x.edge = i;
    }
  }
  if (x.edge >= 0) x.position = p0 + v0 * x.t + 0.5 * a * x.t * x.t, x.velocity = v0 + a * x.t;
  return x;
}

// Largest s such that a distance d >= 0 with rate dd and |d''| <= acc cannot reach 0
// within s: the positive root of d + dd s - acc s^2 / 2.
inline double safe_step(double d, double dd, double acc) {
  if (acc == 0) return dd < 0 ? d / -dd : kInf;
  const double r = std::sqrt(dd * dd + 2.0 * acc * d);
  return dd <= 0 ? 2.0 * d / (r - dd) : (dd + r) / acc;
}

// The first exit of a general in-face path (trochoid or numerically integrated). Motion
// provides at(t) -> InFaceState, the displacement p(t) - p0 and the velocity, and
// window_end(t): the end of the interval on which at() may be called once t is reached
// (dense output), kInf for a closed form. Edge distances are the start's plus the
// displacement's inward component: near t = 0 a grazing path's distance (v_n t + a_n t^2
// / 2, 1e-19 at t = 1e-9) is far below the rounding of an absolute position (eps |p| ~
// 1e-17), and reading it off p0 + displacement made a path heading into its face look
// outside from the start: it left at t = 0 and bounced between two faces until `stalled`
// (walk_stress --seed 4, face model with gravity, 25 of 1e6 starts). Steps are the
// safe steps above (no edge can be skipped), floored at 1e-9 of the face's crossing time
// (a grazing dip shallower than ~acc h_min^2 / 8 could be missed there), then each
// bracketed sign change is polished by toms748.
template <class Motion>
FaceExit bracketed_exit(const FaceView& F, Motion& motion, Complex p0, Complex v0, unsigned mask, double acc,
                        double vmax, double t_max) {
  const bool at_vertex = stands_at_vertex(mask);
  double t = 0, d[3], d_start[3];
  Complex v = v0;
  for (int i = 0; i < 3; ++i) {
    d[i] = d_start[i] = start_distance(F, i, p0, mask);
    if (d[i] == 0 && zero_root_exits(F, i, inward_component(F, i, v0), v0, at_vertex)) {
      FaceExit x;
      x.t = 0, x.edge = i, x.position = p0, x.velocity = v0;
      return x;
    }
  }
  const double h_min = 1e-9 * F.diameter() / vmax;
  for (int iter = 0; iter < 1000000 && t < t_max; ++iter) {
    // Per edge: no crossing before the safe step; a crossing for sure by the root of the
    // upper bound d + d' s + acc s^2 / 2. If the edge that must be crossed soonest is
    // reached before any other edge can be, step straight to that bound: its sign change
    // is then bracketed in one step.
    double safe[3], sure[3];
    for (int i = 0; i < 3; ++i) {
      const double dd = inward_component(F, i, v);
      safe[i] = safe_step(d[i], dd, acc);
      const double disc = dd * dd - 2.0 * acc * d[i];
      sure[i] = dd < 0 && disc >= 0 ? 2.0 * d[i] / (std::sqrt(disc) - dd) : kInf;
    }
    const int first = int(std::min_element(sure, sure + 3) - sure);
    double s = std::max(std::min({safe[0], safe[1], safe[2]}), h_min);
    if (sure[first] < kInf && sure[first] <= safe[(first + 1) % 3] && sure[first] <= safe[(first + 2) % 3])
      s = std::max(s, sure[first] * (1 + 1e-9));
    const double t1 = std::min({t + s, motion.window_end(t), t_max});
    const InFaceState s1 = motion.at(t1);
    double d1[3];
    int best = -1;
    double best_t = kInf;
    for (int i = 0; i < 3; ++i) {
      d1[i] = d_start[i] + inward_component(F, i, s1.position);
      if (!(d1[i] < 0)) continue;
      auto f = [&](double tau) { return d_start[i] + inward_component(F, i, motion.at(tau).position); };
      double lo = t, flo = d[i];
      if (flo <= 0) {  // standing on the edge at t: find a point inside the bracket
        lo = t1;
        for (int k = 1; k <= 60; ++k) {
          const double tk = t + (t1 - t) * std::ldexp(1.0, -k);
          const double fk = f(tk);
          if (fk > 0) { lo = tk, flo = fk; break; }
        }
        if (lo == t1) { best_t = t, best = i; continue; }  // outside from the start
      }
      boost::uintmax_t max_iter = 200;
      const auto r = boost::math::tools::toms748_solve(f, lo, t1, flo, d1[i],
                                                       boost::math::tools::eps_tolerance<double>(52), max_iter);
      // The end of the bracket still inside or on the edge: the first point reached.
      const double root = f(r.first) >= 0 ? r.first : r.second;
      if (root < best_t) best_t = root, best = i;
    }
    if (best >= 0) {
      const InFaceState e = motion.at(best_t);
      FaceExit x;
      x.t = best_t, x.edge = best, x.position = p0 + e.position, x.velocity = e.velocity;
      return x;
    }
    t = t1, v = s1.velocity;
    for (int i = 0; i < 3; ++i) d[i] = std::max(0.0, d1[i]);
  }
  return {};
}

// Closed-form trochoid (constant field, constant acceleration).
struct TrochoidMotion {
  Complex v0, a;
  double omega;
  double window_end(double) const { return kInf; }
  InFaceState at(double t) const { return cyclotron_displacement(v0, a, omega, t); }  // p - p0, v
};

// Barycentric coordinates (b1, b2) of a point of face F: distances to the opposite edges
// over the altitudes (len0, len2: the lengths of edges 0 and 2).
inline std::pair<double, double> barycentric12(const FaceView& F, double len0, double len2, Complex p) {
  const Complex e0 = F.corner(1) - F.corner(0), e2 = F.corner(2) - F.corner(0);
  const double twice_area = e0.real() * e2.imag() - e0.imag() * e2.real();
  return {edge_distance(F, 2, p) * len2 / twice_area, edge_distance(F, 0, p) * len0 / twice_area};
}

// The in-face ODE of a linearly varying field (linear, galerkin):
//     dp/dt = v,  dv/dt = i (L k(p) / m) v + a,
// by runge_kutta_dopri5 with dense output, abs and rel tolerance 1e-12 (the speed drift
// per face is of that order; it is reported, not corrected). The state holds the
// displacement p - p0 (bracketed_exit reads edge distances off it, see there).
struct OdeMotion {
  using State = std::array<double, 4>;  // px - p0x, py - p0y, vx, vy
  using Stepper = boost::numeric::odeint::dense_output_runge_kutta<
      boost::numeric::odeint::controlled_runge_kutta<boost::numeric::odeint::runge_kutta_dopri5<State>>>;
  static constexpr double kTolerance = 1e-12;

  FaceView F;
  double len0, len2;           // edges 0 and 2
  std::array<double, 3> corner_field;  // three corner values
  double coupling;             // L / m
  Complex a, p0;
  Stepper stepper;

  OdeMotion(const FaceView& face, const std::array<double, 3>& corners, double l_over_m, Complex accel, Complex start, Complex v0)
      : F(face), len0(face.edge_len(0)), len2(face.edge_len(2)), corner_field(corners), coupling(l_over_m), a(accel), p0(start),
        stepper(boost::numeric::odeint::make_dense_output(kTolerance, kTolerance,
                                                          boost::numeric::odeint::runge_kutta_dopri5<State>())) {
    const double speed = std::abs(v0) + 1e-300;
    stepper.initialize(State{0.0, 0.0, v0.real(), v0.imag()}, 0.0, 0.05 * face.diameter() / speed);
  }
  void operator()(const State& x, State& dx, double) const {
    const auto [b1, b2] = barycentric12(F, len0, len2, p0 + Complex(x[0], x[1]));
    const double k = corner_field[0] + b1 * (corner_field[1] - corner_field[0]) + b2 * (corner_field[2] - corner_field[0]);
    const double w = coupling * k;
    dx = {x[2], x[3], -w * x[3] + a.real(), w * x[2] + a.imag()};
  }
  double window_end(double t) {
    while (stepper.current_time() <= t) stepper.do_step(std::ref(*this));
    return stepper.current_time();
  }
  InFaceState at(double t) {  // p - p0, v
    State x;
    stepper.calc_state(t, x);
    return {Complex(x[0], x[1]), Complex(x[2], x[3])};
  }
};

// Bounds of the in-face motion for the safe steps: the speed by energy conservation
// (|v|^2 <= |v0|^2 + 2 |a| diameter), the acceleration |omega|max vmax + |a|.
struct MotionBounds {
  double vmax, acc;
};
inline MotionBounds motion_bounds(const FaceView& F, double max_abs_omega, Complex v0, Complex a) {
  const double vmax = std::sqrt(std::norm(v0) + 2.0 * std::abs(a) * F.diameter()) * (1 + 1e-12);
  return {vmax, max_abs_omega * vmax + std::abs(a)};
}

// Inside this file a WalkState's face is a slot of the locality order (WalkSurface::
// slot_of_face); the public entry points convert from and to the mesh's numbering.
inline Index mesh_face(const WalkSurface& S, Index w) { return S.face_of_slot(w); }
inline WalkCrossing slot_crossing(const WalkSurface& S, Index h) { return slot_crossing(S.packed(), h); }
inline double slot_corner_angle(const WalkSurface& S, Index h) {
  return packed_corner_angle(view(S, h / 3), int(h % 3));
}
inline Index next_in_face(Index h) { return h % 3 == 2 ? h - 2 : h + 1; }
inline Index prev_in_face(Index h) { return h % 3 == 0 ? h + 2 : h - 1; }

double max_abs_omega(const WalkSurface& S, Index f) {
  const std::array<double, 3> c = S.field().face_corners(f);
  const double kmax = std::max({std::abs(c[0]), std::abs(c[1]), std::abs(c[2])});
  return std::abs(S.disk().spin_momentum / S.disk().mass) * kmax;
}

// The exit from the current face: the solver the field model and gravity call for.
FaceExit find_exit(const WalkSurface& S, const WalkState& st, unsigned mask, double t_max) {
  const FaceView F = view(S, st.face);
  const Complex a = F.acceleration;
  const bool accelerated = a != Complex(0.0, 0.0);
  if (S.constant_field()) {
    const double omega = F.omega();
    if (!accelerated) return omega == 0 ? line_exit(F, st.position, st.velocity, mask)
                                        : arc_exit(F, st.position, st.velocity, omega, mask);
    if (omega == 0) return parabola_exit(F, st.position, st.velocity, a, mask);
    TrochoidMotion m{st.velocity, a, omega};
    const MotionBounds b = motion_bounds(F, std::abs(omega), st.velocity, a);
    return bracketed_exit(F, m, st.position, st.velocity, mask, b.acc, b.vmax, t_max);
  }
  const Index f = mesh_face(S, st.face);
  OdeMotion m(F, S.field().face_corners(f), S.disk().spin_momentum / S.disk().mass, a, st.position, st.velocity);
  const MotionBounds b = motion_bounds(F, max_abs_omega(S, f), st.velocity, a);
  return bracketed_exit(F, m, st.position, st.velocity, mask, b.acc, b.vmax, t_max);
}

// Straightest continuation through interior vertex `corner` of the state's face
// (Polthier & Schmies 1998): measured counter-clockwise around the vertex from the
// reversed incoming direction, leave at half the total angle theta_v. Always measured
// counter-clockwise, so the side taken never depends on rounding. psi keeps its angle to
// the velocity. Returns the new entry mask (the two edges at the vertex).
unsigned pass_vertex(const WalkSurface& S, WalkState& st, int corner) {
  const HalfedgeMesh& mesh = S.mesh();
  const Index v = mesh.triangle(mesh_face(S, st.face))[corner];
  const FaceView F = view(S, st.face);
  Index h = 3 * st.face + Index(corner);
  const double speed = std::abs(st.velocity);
  const Complex back = -st.velocity / speed;
  double beta = std::arg(back * std::conj(F.edge_dir(corner)));
  beta = std::clamp(beta, 0.0, slot_corner_angle(S, h));
  double r = 0.5 * angle_sum_at(S, v) + beta;  // from the first edge of the current corner
  double turned = 0;
  Complex rot(1.0, 0.0);
  for (int guard = 0; guard < 100000 && r > slot_corner_angle(S, h); ++guard) {
    r -= slot_corner_angle(S, h);
    const Index hp = prev_in_face(h);  // from the corner's second edge into the next face ccw
    const WalkCrossing c = slot_crossing(S, hp);
    turned += c.angle;
    rot *= c.rotation;
    h = c.twin;
  }
  // A straightest direction along one of the corner's edges (r at 0 or at the corner
  // angle, e.g. when beta was clamped): take the face the arc curves into (omega > 0
  // turns left, docs/model.md section 4), not the one it would leave at once through that
  // edge, which would send it straight back into this vertex.
  constexpr double kAlongEdge = 1e-12;  // rad
  const double omega = S.packed()[h / 3].omega;
  if (r <= kAlongEdge && omega < 0) {  // along the corner's first edge, turning right
    const WalkCrossing c = slot_crossing(S, h);  // into the face clockwise before
    turned += c.angle;
    rot *= c.rotation;
    h = next_in_face(c.twin);
    r = slot_corner_angle(S, h);
  } else if (r >= slot_corner_angle(S, h) - kAlongEdge && omega > 0) {  // along the second, turning left
    const WalkCrossing c = slot_crossing(S, prev_in_face(h));  // into the face counter-clockwise after
    turned += c.angle;
    rot *= c.rotation;
    h = c.twin;
    r = 0;
  }
  const Index g = h / 3;
  const int j = int(h % 3);
  const FaceView G = view(S, g);
  const Complex v_in_g = rot * st.velocity;  // the incoming velocity transported ccw
  const Complex v_out = speed * G.edge_dir(j) * std::polar(1.0, r);
  const double delta = std::arg(v_out / v_in_g);
  st.psi += turned + delta;
  st.holonomy += turned + delta;
  st.face = g;
  st.position = G.corner(j);
  st.velocity = v_out;
  return (1u << j) | (1u << ((j + 2) % 3));
}

// advance_in_face on a state whose face is a slot.
WalkState advance_in_slot(const WalkSurface& S, const WalkState& st, double tau) {
  WalkState out = st;
  const FaceView F = view(S, st.face);
  InFaceState e;
  if (S.constant_field()) {
    e = cyclotron_motion(st.position, st.velocity, F.acceleration, F.omega(), tau);
  } else {
    OdeMotion m(F, S.field().face_corners(mesh_face(S, st.face)), S.disk().spin_momentum / S.disk().mass,
                F.acceleration, st.position, st.velocity);
    while (m.stepper.current_time() < tau) m.stepper.do_step(std::ref(m));
    e = m.at(tau);
    e.position += st.position;
  }
  out.position = e.position;
  out.velocity = e.velocity;
  out.t = st.t + tau;
  out.psi = st.psi + S.disk().spin_rate() * tau;
  return out;
}

inline WalkState to_mesh_numbering(const WalkSurface& S, WalkState st) {
  st.face = mesh_face(S, st.face);
  return st;
}

// The walk is memory-bound on large meshes (the next face's record is a cache miss):
// start loading the three neighbours' records (two lines each) while the exit is being
// computed.
// The prefetch helpers must be always_inline: GCC 12 finds a function whose only effect is
// __builtin_prefetch "pure" (ipa-pure-const) and deletes the calls to it, which it did to
// every prefetch of walk() until issue 16's second pass (objdump showed no prefetcht0 in
// gg::walk; the earlier measurements of "prefetching changes nothing" measured nothing).
// What a sample reads of the neighbours (their mesh face index, for the sample's
// numbering), with a listener only. Out of line: inlined into the walk loop (the
// no-listener case too) it cost the face model 10-15% (bench_walk), from the code around
// the untaken branch alone. The empty asm keeps GCC from finding the function "pure" (see
// above) and deleting the call.
[[gnu::noinline]] void prefetch_sample_data(const WalkSurface& S, const PackedWalkFace& p) {
  for (int i = 0; i < 3; ++i) {
    const Index t = p.twin[i];
    if (t == kInvalidIndex) continue;
    const Index* f = S.face_of_slot_data() + t / 3;
    __builtin_prefetch(f);
    asm volatile("" : : "r"(f));
  }
}

[[gnu::always_inline]] inline void prefetch_neighbours(const WalkSurface& S, Index w, bool with_sink) {
  const PackedWalkFace* base = S.packed();
  const PackedWalkFace& p = base[w];
  for (int i = 0; i < 3; ++i) {
    const Index t = p.twin[i];
    if (t == kInvalidIndex) continue;
    const char* q = reinterpret_cast<const char*>(base + t / 3);
    __builtin_prefetch(q);
    __builtin_prefetch(q + 64);
  }
  if (with_sink) [[unlikely]] prefetch_sample_data(S, p);
}

// Leaving face w through edge e: the records two faces on (the face across e is already
// on its way, prefetched with the neighbours). Without them the walk out of cache waits
// on one dependent miss per crossing: a face's record names its neighbours, so the next
// but one can be asked for only once the next has arrived (docs/performance.md, "Out of
// cache"). With each, the records on either side of it in the locality order: a guess at
// the faces three crossings on that needs no stored data (a face's neighbours in the
// Morton order are near it on the surface). The guess took the wander on 1.31M faces from
// 11.1 to 12.4 M/s at L = 0 and the random starts from 11.9 to 13.1 (bench_walk, five runs
// in turn); the cached closed orbits on the 1.31M sphere, which prefetch too, moved by
// 0.96-1.02 (within this machine's noise); two on either side gained no more and cost them
// 1.5-4% (docs/performance.md, "Sixth pass"). The pads around the records make the
// neighbours of the first and last slots safe to name without a test.
[[gnu::always_inline]] inline void prefetch_onward(const WalkSurface& S, Index w, int e) {
  const PackedWalkFace& p = S.packed()[w];
  const Index t = p.twin[e];
  if (t == kInvalidIndex) return;
  const std::int64_t g = std::int64_t(t / 3);
  const std::uint64_t ahead = S.ahead(w);
  for (int k = 0; k < 2; ++k) {
    const std::int64_t d = ahead_offset(ahead, e, k);
    if (d == kAheadNone) continue;
    const std::int64_t u = g + d;
    const char* q = reinterpret_cast<const char*>(S.packed() + u);
    __builtin_prefetch(q);
    __builtin_prefetch(q + 64);
    __builtin_prefetch(S.ahead_address(u));  // read at that face's exit
    __builtin_prefetch(q - 128);  // slot u - 1, or the zeroed record before slot 0
    __builtin_prefetch(q - 64);
    __builtin_prefetch(q + 128);  // slot u + 1, or the one after the last
    __builtin_prefetch(q + 192);
  }
}

// Entering another 4 KiB page of the records: a line of each of the two pages on either
// side of it in memory, so that their address translations are ready when the path goes on
// to one of them (docs/performance.md, "Ninth pass"). On this project's VM a read on a page
// not translated recently costs about 110 ns more than one on a translated page (130
// against 20 ns; guest huge pages do not help: the host maps the guest's memory in 4 KiB
// pages; bench_memory_latency BM_PageWalk), and the wander on the 1.31M-face ellipsoid
// enters a page not seen in its last 3000 crossings at one crossing in five. In the Morton
// order a page's 32 records are a patch of the surface, and the page the path leaves for is
// within two pages of it in memory at 65% of the page changes (within one: 54%). Only the
// translation is the point (which line does not matter: the middle one, measured even with
// the first and last); addresses past the records' ends are harmless (a prefetch never
// faults). Wander and random starts at L = 0 1.13 and 1.08 of the rate without
// (bench_walk); against a table of each page's six most-bordering pages (built in the
// set-up: 7% more set-up time, 0.4 byte per face) as fast or faster.
constexpr std::uintptr_t kPage = 4096;
constexpr std::uintptr_t kWarmPages = 2;
[[gnu::always_inline]] inline void warm_pages(const WalkSurface& S, Index w, std::uintptr_t& page) {
  const std::uintptr_t p = reinterpret_cast<std::uintptr_t>(S.packed() + w) / kPage;
  if (p == page) return;
  page = p;
  for (std::uintptr_t k = 1; k <= kWarmPages; ++k) {
    __builtin_prefetch(reinterpret_cast<const void*>((p + k) * kPage + kPage / 2));
    __builtin_prefetch(reinterpret_cast<const void*>((p - k) * kPage + kPage / 2));
  }
}

#ifdef GG_WALK_ORACLE
}  // namespace
// Only in tools/bench/bench_walk_oracle (docs/performance.md, "Seventh pass"), never in the
// library: the walk told its own future, to measure what knowing the faces ahead is worth.
// sequence[k] is the slot of the face entered by crossing k + 1 of the same walk, recorded
// before; the record (two lines) and lookahead word of the face `depth` crossings on are
// prefetched at each face's entry (before its exit search) or at its exit; `own` keeps or
// drops the walk's own prefetches.
namespace walk_oracle {
const Index* sequence = nullptr;
std::uint64_t size = 0;
int depth = 2;
bool at_entry = false;
bool own = true;
}  // namespace walk_oracle
namespace {
[[gnu::always_inline]] inline void oracle_prefetch(const WalkSurface& S, std::uint64_t crossings) {
  const std::uint64_t k = crossings + std::uint64_t(walk_oracle::depth) - 1;
  if (k >= walk_oracle::size) return;
  const Index u = walk_oracle::sequence[k];
  const char* q = reinterpret_cast<const char*>(S.packed() + u);
  __builtin_prefetch(q);
  __builtin_prefetch(q + 64);
  __builtin_prefetch(S.ahead_address(u));
}
inline bool own_prefetches() { return walk_oracle::own || !walk_oracle::sequence; }
#else
constexpr bool own_prefetches() { return true; }
#endif

// What leaving the face through an edge (or its end vertex) did.
enum class FaceChange { crossed_edge, passed_vertex, reflected, stopped };

// The disk stands at the exit point on edge e of its face: cross into the neighbour by
// the edge's transport map (docs/model.md section 5), go straight on through a vertex
// (Polthier-Schmies), or meet the boundary (stop / reflect). Updates the state and the
// entry mask (the new face's edges the disk stands on).
FaceChange leave_face(const WalkSurface& S, WalkState& st, int e, const WalkOptions& options, unsigned& mask) {
  const HalfedgeMesh& mesh = S.mesh();
  const FaceView F = view(S, st.face);
  // Where on the edge: lambda in [0, 1] from corner e to corner e+1.
  const double lambda =
      std::clamp((std::conj(F.edge_dir(e)) * (st.position - F.corner(e))).real() * F.inv_edge_len(e), 0.0, 1.0);
  const int corner =
      lambda < options.vertex_tolerance ? e : (lambda > 1.0 - options.vertex_tolerance ? (e + 1) % 3 : -1);
  if (corner >= 0) {  // through a vertex
    st.position = F.corner(corner);
    if (!mesh.is_boundary_vertex(mesh.triangle(mesh_face(S, st.face))[corner])) {
      mask = pass_vertex(S, st, corner);
      return FaceChange::passed_vertex;
    }
    if (options.boundary == BoundaryPolicy::stop) return FaceChange::stopped;
    // A boundary corner sends the disk back the way it came. Arriving from inside the
    // face, -v points into the corner's wedge; it does not when the disk started at the
    // corner heading off the face, or when an exit snapped to the corner ran nearly along
    // an edge away from it. Then -v leaves the face at once: the walk ping-ponged at t = 0
    // until `stalled`, or found no exit (`trapped`), or let an arc run outside the face.
    // There the disk leaves along the wedge's bisector instead, at the same speed.
    const int before = (corner + 2) % 3;  // the corner's other edge, ending at it
    st.velocity = -st.velocity;
    if (!(inward_component(F, corner, st.velocity) > 0 && inward_component(F, before, st.velocity) > 0)) {
      // Non-zero: the corner angle is below pi (zero-area faces are refused).
      const Complex bisector = F.edge_dir(corner) - F.edge_dir(before);
      st.velocity = (std::abs(st.velocity) / std::abs(bisector)) * bisector;
    }
    mask = (1u << corner) | (1u << before);
    return FaceChange::reflected;
  }
  const PackedWalkFace& P = *F.p;
  const Index twin = P.twin[e];
  if (twin == kInvalidIndex) {  // a boundary edge
    st.position = F.corner(e) + lambda * (F.corner((e + 1) % 3) - F.corner(e));
    if (options.boundary == BoundaryPolicy::stop) return FaceChange::stopped;
    // Specular reflection: flip the velocity's component along the inward normal i dir.
    st.velocity -= 2.0 * inward_component(F, e, st.velocity) * (Complex(0.0, 1.0) * F.edge_dir(e));
    mask = 1u << e;
    return FaceChange::reflected;
  }
  // Discrete parallel transport into the neighbour g: the same point of the edge (at
  // lambda from g's corner j+1, which is f's corner e), the velocity and the spin's
  // reference direction rotated by rho_h.
  const int j = int(twin % 3);
  const FaceView G = view(S, twin / 3);
  const Complex from = G.corner((j + 1) % 3);
  st.position = from + lambda * (G.corner(j) - from);
  const PackedTransport x = packed_transport(P, e, *G.p, j, 3 * st.face + Index(e) < twin);
  st.velocity = x.rotation * st.velocity;
  st.psi += x.angle;
  st.holonomy += x.angle;
  st.face = twin / 3;
  mask = 1u << j;
  return FaceChange::crossed_edge;
}

}  // namespace

WalkState advance_in_face(const WalkSurface& S, const WalkState& st, double tau) {
  if (st.face >= S.mesh().num_faces()) throw InputError("advance_in_face: face out of range");
  WalkState in = st;
  in.face = S.slot_of_face(st.face);
  return to_mesh_numbering(S, advance_in_slot(S, in, tau));
}

namespace {

// One walk as a resumable run (docs/model.md section 6), one face per step in two phases:
//   exit()  find the exit from the current face (section 9), emit the samples on the way,
//           move to the exit point with psi growing at omega_a (section 4);
//   leave() leave the face (transport, vertex or boundary), emit, check the limits.
// walk() runs them in turn; walk_many() interleaves several runs in one thread, between a
// run's exit() (which names the next face) and its leave() (which reads that face's
// record), so that the record's cache miss overlaps the other runs' work. Either way a
// run performs the same operations in the same order: the same bits. Inside, st.face is
// a slot of the locality order; every sample and the result are in the mesh's numbering.
class WalkRun {
 public:
  WalkRun(const WalkSurface& S, const WalkState& start, const WalkLimits& limits, const WalkOptions& options,
          WalkSampleSink* sink)
      : S_(S), limits_(limits), options_(options), sink_(sink) {
    if (start.face >= S.mesh().num_faces()) throw InputError("walk: start face out of range");
    if (!(std::abs(start.velocity) > 0) || !std::isfinite(std::abs(start.velocity)))
      throw InputError("walk: the start velocity must be non-zero and finite");
    if (!(limits.max_time >= 0)) throw InputError("walk: the time limit must be non-negative");
    omega_a_ = S.disk().spin_rate();
    dt_sample_ = options.sample_dt > 0 ? options.sample_dt : kInf;
    next_sample_ = dt_sample_;
    st_ = start;
    st_.face = S.slot_of_face(start.face);
    emit(SampleKind::start, st_);
    if (limits.max_crossings == 0) finish(StopReason::crossing_limit);
  }

  bool done() const { return done_; }
  const WalkResult& result() const { return res_; }
  // The slot of the current face (after exit(): the face being left).
  Index slot() const { return st_.face; }
  // After exit(): the slot the disk crosses into if it leaves through the edge's interior
  // (kInvalidIndex on the boundary); a vertex pass reads more faces than this one.
  Index next_slot() const {
    const Index t = S_.packed()[st_.face].twin[exit_edge_];
    return t == kInvalidIndex ? kInvalidIndex : t / 3;
  }

  // Returns false when the walk ended (a limit, trapped, stalled).
  [[gnu::always_inline]] bool exit(bool prefetch) {
#ifdef GG_WALK_ORACLE
    if (prefetch && walk_oracle::sequence && walk_oracle::at_entry) oracle_prefetch(S_, res_.crossings);
#endif
    if (prefetch && own_prefetches()) prefetch_neighbours(S_, st_.face, sink_ != nullptr);
    if (prefetch && own_prefetches()) warm_pages(S_, st_.face, page_);
    const double remaining = limits_.max_time - st_.t;
    const FaceExit x = find_exit(S_, st_, mask_, remaining);
    const double span = x.edge < 0 ? remaining : std::min(x.t, remaining);  // time spent in this face
    if (sink_ && span < kInf)
      for (; next_sample_ < st_.t + span; next_sample_ += dt_sample_)
        emit(SampleKind::interval, advance_in_slot(S_, st_, next_sample_ - st_.t));
    if (x.edge < 0 || !(x.t <= remaining)) {  // the limit comes first, or no exit at all
      if (remaining == kInf) return finish(StopReason::trapped);
      st_ = advance_in_slot(S_, st_, remaining);
      st_.t = limits_.max_time;
      return finish(StopReason::time_limit);
    }
    // To the exit point: the in-face motion of section 4, psi at the spin rate.
    st_.t += x.t;
    st_.psi += omega_a_ * x.t;
    st_.position = x.position;
    st_.velocity = x.velocity;
    zero_time_run_ = x.t > 0 ? 0 : zero_time_run_ + 1;
    if (zero_time_run_ > limits_.max_zero_time_crossings) return finish(StopReason::stalled);
    exit_edge_ = x.edge;
#ifdef GG_WALK_ORACLE
    if (prefetch && walk_oracle::sequence && !walk_oracle::at_entry) oracle_prefetch(S_, res_.crossings);
#endif
    if (prefetch && own_prefetches()) prefetch_onward(S_, st_.face, x.edge);
    return true;
  }

  // Returns false when the walk ended (the boundary under stop, a crossing limit or cap).
  [[gnu::always_inline]] bool leave() {
    SampleKind kind = SampleKind::crossing;
    switch (leave_face(S_, st_, exit_edge_, options_, mask_)) {
      case FaceChange::crossed_edge: ++res_.crossings; break;
      case FaceChange::passed_vertex: ++res_.crossings, ++res_.vertex_events, kind = SampleKind::vertex; break;
      case FaceChange::reflected: ++res_.boundary_events, kind = SampleKind::boundary; break;
      case FaceChange::stopped: ++res_.boundary_events; return finish(StopReason::boundary);
    }
    emit(kind, st_);
    if (res_.crossings >= limits_.max_crossings) return finish(StopReason::crossing_limit);
    if (double(res_.crossings) > limits_.crossing_cap_base + limits_.crossing_cap_per_time * st_.t)
      return finish(StopReason::crossing_cap);
    return true;
  }

 private:
  void emit(SampleKind kind, const WalkState& s) {
    if (sink_) sink_->on_sample({kind, to_mesh_numbering(S_, s), s.face});
  }
  bool finish(StopReason reason) {
    res_.final = to_mesh_numbering(S_, st_);
    res_.stop_reason = reason;
    done_ = true;
    emit(SampleKind::end, st_);
    return false;
  }

  const WalkSurface& S_;
  const WalkLimits& limits_;
  const WalkOptions& options_;
  WalkSampleSink* sink_;
  double omega_a_ = 0, dt_sample_ = kInf, next_sample_ = kInf;
  WalkResult res_;
  WalkState st_;
  unsigned mask_ = 0;  // edges of the current face the disk stands on (none at the start)
  int zero_time_run_ = 0;
  int exit_edge_ = -1;
  std::uintptr_t page_ = 0;  // the 4 KiB page of memory the current record is on (warm_pages)
  bool done_ = false;
};

[[gnu::always_inline]] inline void prefetch_record(const WalkSurface& S, Index w) {
  const char* q = reinterpret_cast<const char*>(S.packed() + w);
  __builtin_prefetch(q);
  __builtin_prefetch(q + 64);
  __builtin_prefetch(q + 128);
}

}  // namespace

// Prefetching pays only once the records outgrow the core's own caches: `simulate`, 1e7
// crossings of the wander on the ellipsoid a=1, b=1.5, c=2 (CPU seconds, prefetching on /
// off): 1,280 faces (0.25 MB of records) 0.72 / 0.64 (L = 0) and 1.08 / 0.99 (face);
// 20,480 faces (3.9 MB) about even; 81,920 faces (15.7 MB) 1.04 / 1.74 and 1.29 / 1.98.
// Below this size the walk runs without (the cached rate of before the prefetch).
constexpr std::size_t kPrefetchAboveBytes = std::size_t(2) << 20;

WalkResult walk(const WalkSurface& S, const WalkState& start, const WalkLimits& limits, const WalkOptions& options,
                WalkSampleSink* sink) {
  WalkRun run(S, start, limits, options, sink);
  if (run.done()) return run.result();
  if (S.memory_bytes() > kPrefetchAboveBytes) {
    while (run.exit(true) && run.leave()) {
    }
  } else {
    while (run.exit(false) && run.leave()) {
    }
  }
  return run.result();
}

void walk_many(const WalkSurface& S, std::span<const WalkState> starts, const WalkLimits& limits,
               const WalkOptions& options, std::span<WalkResult> results, std::span<std::exception_ptr> errors,
               int interleave) {
  if (results.size() != starts.size() || errors.size() != starts.size())
    throw InputError("walk_many: " + std::to_string(starts.size()) + " starts but " +
                     std::to_string(results.size()) + " results and " + std::to_string(errors.size()) +
                     " error slots (one of each per start)");
  if (interleave < 1) throw InputError("walk_many: interleave must be >= 1, got " + std::to_string(interleave));
  constexpr int kMaxInterleave = 64;
  const int k = std::min(interleave, kMaxInterleave);
  // The active runs, in place (WalkRun holds references, so no assignment): lane l runs
  // start index[l]; `pending` after exit(), before leave().
  alignas(WalkRun) unsigned char storage[kMaxInterleave][sizeof(WalkRun)];
  auto lane = [&](int l) { return std::launder(reinterpret_cast<WalkRun*>(storage[l])); };
  std::size_t index[kMaxInterleave];
  bool pending[kMaxInterleave], live[kMaxInterleave];
  std::size_t next = 0;
  // Starts the next start in lane l (or leaves it empty); a start that throws, or ends at
  // once, is stored and the next one tried.
  auto refill = [&](int l) {
    live[l] = false;
    while (next < starts.size()) {
      const std::size_t i = next++;
      try {
        WalkRun* r = ::new (storage[l]) WalkRun(S, starts[i], limits, options, nullptr);
        if (r->done()) {
          results[i] = r->result();
          r->~WalkRun();
          continue;
        }
        index[l] = i, pending[l] = false, live[l] = true;
        prefetch_record(S, r->slot());
        return;
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  int active = 0;
  for (int l = 0; l < k; ++l) {
    refill(l);
    active += live[l];
  }
  auto end_lane = [&](int l) {
    WalkRun* r = lane(l);
    results[index[l]] = r->result();
    r->~WalkRun();
    refill(l);
    if (!live[l]) --active;
  };
  while (active > 0) {
    for (int l = 0; l < k; ++l) {
      if (!live[l]) continue;
      WalkRun* r = lane(l);
      try {
        if (pending[l] && !r->leave()) {
          end_lane(l);
          continue;
        }
        if (!r->exit(false)) {
          end_lane(l);
          continue;
        }
      } catch (...) {
        errors[index[l]] = std::current_exception();
        r->~WalkRun();
        refill(l);
        if (!live[l]) --active;
        continue;
      }
      // Each lane asks only for the record it enters next: the single walk's neighbour
      // and onward prefetches (exit(true)) slowed the interleaved walks (1.31M-face sphere,
      // 8 lanes: L = 0 13.8 -> 11.3 M/s, face 9.4 -> 8.2 M/s, bench_walk).
      pending[l] = true;
      const Index g = r->next_slot();
      if (g != kInvalidIndex) prefetch_record(S, g);
    }
  }
}

}  // namespace gg
