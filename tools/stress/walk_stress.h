// The walk stress run (docs/model.md section 6), shared by tools/stress/walk_stress.cpp (the
// long run) and tests/test_walk_stress.cpp (the CI run): random starts on the meshes of
// stress_meshes.h for every field model, each walked a fixed number of crossings while a
// sample sink checks, at every crossing, the walk's invariants:
//
//   in face    every edge distance d_i >= -kInFaceTolerance * (face diameter). The walk
//              moves a point by more than rounding only when it snaps an exit within
//              vertex_tolerance (1e-10) edge lengths of a corner, and then onto the
//              corner itself (inside). Everything else is a few roundings of frame
//              coordinates of size ~diameter (the crossing maps lambda along the edge,
//              the exit point is a closed form): ~1e-15 diameter. 1e-12 leaves 1000x
//              for that and stays 100x below the vertex tolerance: a violation beyond it
//              would be a missed exit, not rounding. The barycentric coordinate itself
//              (d_i over the altitude) is reported too: on a sliver of aspect 1e7 the
//              same rounding is 1e-8 of the altitude, so it is not the test.
//   path       face and vertex: the middle of every in-face path (closed form) is in
//              the face too, to the same tolerance per path length in diameters (a path
//              that leaves its face and comes back has all its exits on edges).
//              A straight path (no spin or the vertex model, no gravity) is never trapped.
//   time       t never decreases, and no more than kMaxZeroTimeRun crossings in a row
//              happen at the same t (the walk stops with `stalled` only after
//              max_zero_time_crossings = 1000, so a run shorter than that is a bounce
//              between two faces at t = 0 that a crossing limit of <= 1000 hides: seen
//              in a 1e6-start run as runs of 1000 before the grazing fix of arc_exit).
//              Honest zero-time steps are a vertex pass (one) and, at large t, crossings
//              of sliver tips shorter than eps t (a few in a row); 16 leaves room for both.
//   finite     position, velocity, psi, t finite.
//   energy     m|v|^2/2 - m g.x relative to the scale m|v0|^2/2 + m|g| diag. face and
//              vertex are closed forms (arcs, trochoids, parabolas; the crossings rotate
//              v by unit complex numbers): drift below 1e-10 (kExactEnergyTolerance).
//              linear and galerkin integrate the in-face ODE (dopri5, tolerance 1e-12):
//              the exact flow conserves the energy (the magnetic force does no work),
//              the integrator only to its tolerance per step (abs and rel 1e-12: with
//              |v| down to 0.1 that is 1e-11 of |v| per step). Its steps go with the
//              faces crossed and with the turns of the orbit (a small cyclotron circle
//              drifting slowly through one face takes many), so the check is
//              kOdeEnergyPerUnit = 1e-10 per "unit" = crossing or radian of cyclotron
//              phase (|L| mean|k| t / m), plus the exact bound. Measured: below 1e-10
//              per crossing, growing linearly (a systematic drift, not a random walk).
//   stop       crossing_limit, boundary (open mesh, policy stop), trapped (the orbit
//              closes inside a face: small cyclotron radii); stalled only on a path
//              grazing an edge that pulls it out of both faces (run_start); time_limit
//              never (no time limit is given); crossing_cap and other stalls are failures.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "dynamics/walk.h"
#include "geometry/face_frames.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "stress_meshes.h"

namespace gg::stress {

inline constexpr double kInFaceTolerance = 1e-12;       // of the face diameter, see above
inline constexpr double kExactEnergyTolerance = 1e-10;  // relative, face / vertex
inline constexpr double kOdeEnergyPerUnit = 1e-10;  // relative, linear / galerkin, see above
inline constexpr int kMaxZeroTimeRun = 16;           // crossings in a row at the same t, see above

inline constexpr std::array<FieldModelKind, 4> kAllModels = {FieldModelKind::face, FieldModelKind::linear,
                                                             FieldModelKind::vertex, FieldModelKind::galerkin};
inline bool exact_energy(FieldModelKind k) { return k == FieldModelKind::face || k == FieldModelKind::vertex; }

// A stress mesh with its field models and scales.
struct Scene {
  StressMesh info;
  HalfedgeMesh mesh;
  std::vector<FieldModel> fields;  // indexed like kAllModels
  std::vector<double> mean_abs_field;
  double median_edge = 0, min_edge = 0, diag = 0;
  FaceFrames frames;  // the same frames the walk surfaces build (deterministic)
  // Corners (halfedge 3f + i) worth aiming at: all corners at the vertices of largest and
  // smallest angle defect, of smallest and largest valence, and every corner angle below
  // 1e-4 rad (the slivers' and needles' sharp corners).
  std::vector<Index> special_corners;

  explicit Scene(StressMesh m) : Scene(m, HalfedgeMesh::build(m.soup)) {}
  // A mesh built elsewhere (the fuzz target's, through load_soup); m.soup is not used.
  // only_model < 4: build that field model only (the others stay empty).
  Scene(StressMesh m, HalfedgeMesh built, std::size_t only_model = kAllModels.size())
      : info(std::move(m)), mesh(std::move(built)) {
    std::vector<double> len;
    for (Index f = 0; f < mesh.num_faces(); ++f)
      for (int i = 0; i < 3; ++i)
        len.push_back(norm(mesh.position(mesh.triangle(f)[(i + 1) % 3]) - mesh.position(mesh.triangle(f)[i])));
    std::sort(len.begin(), len.end());
    median_edge = len[len.size() / 2], min_edge = len.front();
    Vec3 lo = mesh.position(0), hi = lo;
    for (const Vec3& p : mesh.positions())
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    diag = norm(hi - lo);
    frames = FaceFrames::build(mesh);
    {
      std::vector<double> angle_sum(mesh.num_vertices(), 0.0);
      std::vector<int> valence(mesh.num_vertices(), 0);
      std::vector<double> corner_angle(3 * std::size_t(mesh.num_faces()));
      for (Index f = 0; f < mesh.num_faces(); ++f)
        for (int i = 0; i < 3; ++i) {
          const Triangle& t = mesh.triangle(f);
          const Vec3 a = mesh.position(t[i]);
          corner_angle[3 * f + i] = angle_between(mesh.position(t[(i + 1) % 3]) - a, mesh.position(t[(i + 2) % 3]) - a);
          angle_sum[t[i]] += corner_angle[3 * f + i];
          ++valence[t[i]];
        }
      Index vmax = 0, vmin = 0, lo_val = 0, hi_val = 0;
      for (Index v = 0; v < mesh.num_vertices(); ++v) {
        if (mesh.is_boundary_vertex(v)) continue;
        if (angle_sum[v] < angle_sum[vmax]) vmax = v;  // largest defect 2 pi - sum
        if (angle_sum[v] > angle_sum[vmin]) vmin = v;
        if (valence[v] < valence[lo_val]) lo_val = v;
        if (valence[v] > valence[hi_val]) hi_val = v;
      }
      for (Index f = 0; f < mesh.num_faces(); ++f)
        for (int i = 0; i < 3; ++i) {
          const Index v = mesh.triangle(f)[i];
          if (v == vmax || v == vmin || v == lo_val || v == hi_val || corner_angle[3 * f + i] < 1e-4)
            special_corners.push_back(3 * f + Index(i));
        }
    }
    for (std::size_t i = 0; i < kAllModels.size(); ++i) {
      if (only_model < kAllModels.size() && i != only_model) {
        fields.emplace_back();
        mean_abs_field.push_back(0);
        continue;
      }
      fields.push_back(FieldModel::build(mesh, kAllModels[i]));
      double s = 0;
      for (Index f = 0; f < mesh.num_faces(); ++f) s += std::abs(fields.back().face_mean(f));
      mean_abs_field.push_back(s / mesh.num_faces());
    }
  }
};

inline std::vector<std::unique_ptr<Scene>> build_scenes() {
  std::vector<std::unique_ptr<Scene>> out;
  for (StressMesh& m : stress_meshes()) out.push_back(std::make_unique<Scene>(std::move(m)));
  return out;
}

// Everything random about one start.
struct StartSpec {
  DiskParameters disk;
  Vec3 gravity;
  BoundaryPolicy boundary = BoundaryPolicy::stop;
  Index face = 0;
  double bary[3] = {1, 0, 0};
  Complex velocity;  // in the face's frame
};

// Random face (uniform over faces, so slivers and needles are started on often), uniform
// point of it (barycentric, edges included; a corner one time in twenty), direction
// uniform, speed log-uniform in [0.1, 10]; or, one time in six, aimed: a special corner
// (above), a point of its face, the velocity exactly towards the corner, and half of
// these without spin and gravity, so that the path goes through the vertex (the
// Polthier-Schmies continuation at cones, saddles, valence 3 and sliver tips); the spin momentum for a cyclotron radius log-uniform in [1e-2, 1e3] median
// edges (L = 0 one time in ten); gravity one time in two, direction uniform, |g| with
// v^2 / (|g| h) log-uniform in [0.1, 100]; stop or reflect at random.
inline StartSpec random_start(const Scene& sc, std::size_t model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  constexpr double kPi = std::numbers::pi;
  StartSpec s;
  const bool aimed = !sc.special_corners.empty() && u(rng) < 1.0 / 6;
  const Index target = aimed ? sc.special_corners[rng() % sc.special_corners.size()] : 0;
  s.face = aimed ? target / 3 : Index(rng() % sc.mesh.num_faces());
  double r1 = u(rng), r2 = u(rng);
  if (u(rng) < 0.05) r1 = 1.0;  // on an edge now and then
  const double sq = std::sqrt(r1);
  s.bary[0] = 1 - sq, s.bary[1] = sq * (1 - r2), s.bary[2] = sq * r2;
  if (!aimed && u(rng) < 0.05) {  // at a corner
    const int c = int(rng() % 3);
    s.bary[0] = s.bary[1] = s.bary[2] = 0;
    s.bary[c] = 1;
  }
  const double speed = log_uniform(rng, 0.1, 10.0);
  s.velocity = std::polar(speed, 2 * kPi * u(rng));
  const bool plain = aimed && u(rng) < 0.5;
  if (aimed) {
    const auto c = sc.frames.corners(s.face);
    const Complex p = s.bary[0] * c[0] + s.bary[1] * c[1] + s.bary[2] * c[2];
    const Complex to = c[target % 3] - p;
    if (std::abs(to) > 0) s.velocity = speed * to / std::abs(to);
  }
  s.disk.mass = log_uniform(rng, 0.5, 2.0);
  s.disk.axial_inertia = log_uniform(rng, 0.1, 10.0);
  const double B = sc.mean_abs_field[model];
  const double radius = log_uniform(rng, 1e-2, 1e3) * sc.median_edge;
  s.disk.spin_momentum = plain || u(rng) < 0.1 ? 0.0 : (u(rng) < 0.5 ? -1 : 1) * s.disk.mass * speed / (radius * (B > 0 ? B : 1.0));
  if (!plain && u(rng) < 0.5) {
    const double z = 2 * u(rng) - 1, phi = 2 * kPi * u(rng), rho = std::sqrt(1 - z * z);
    const double g = speed * speed / (sc.median_edge * log_uniform(rng, 0.1, 100.0));
    s.gravity = g * Vec3{rho * std::cos(phi), rho * std::sin(phi), z};
  }
  s.boundary = u(rng) < 0.5 ? BoundaryPolicy::stop : BoundaryPolicy::reflect;
  return s;
}

// The invariant checks, per sample (no allocation).
struct InvariantSink final : WalkSampleSink {
  const WalkSurface* S = nullptr;
  double e0 = 0, e_scale = 1, speed0 = 0;
  double last_t = 0;
  int zero_run = 0;
  // Results.
  double worst_outside = 0;  // max over samples of -min_i d_i / diameter (0 if inside)
  double worst_bary = 0;     // max of -min barycentric
  double worst_energy = 0;   // relative drift
  double worst_speed = 0;    // relative |v| drift (no gravity only)
  double worst_midpoint = 0; // face / vertex: max -min_i d_i / diameter at each in-face path's middle
  int max_zero_run = 0;
  bool backwards = false, nonfinite = false;
  std::uint64_t samples = 0;

  void reset(const WalkSurface& s, double diag) {
    *this = InvariantSink{};
    S = &s;
    e_scale = diag;  // replaced at the start sample
  }
  WalkState prev;  // the previous sample's state
  // Distance outside face f (in its diameters; 0 inside) of a point of its frame.
  double outside(Index f, Complex p) const {
    const WalkFace& F = S->face(f);
    double dmin = kInf();
    for (int i = 0; i < 3; ++i) {
      const Complex r = p - F.corner[i];
      dmin = std::min(dmin, F.edge_dir[i].real() * r.imag() - F.edge_dir[i].imag() * r.real());
    }
    return std::max(0.0, -dmin / F.diameter);
  }
  void on_sample(const WalkSample& sample) override {
    const WalkState& st = sample.state;
    ++samples;
    // The middle of the path since the previous sample (in the previous face): a path that
    // runs outside its face and comes back through an edge has its exits on edges, so
    // only this sees it. Closed form: face and vertex only (cheap); its rounding grows
    // with the path length (|v| tau ~ up to 1e4 diameters for a drifting orbit).
    if (sample.kind != SampleKind::start && sample.kind != SampleKind::end && S->field().constant_in_face() &&
        st.t > prev.t) {
      const WalkFace& F = S->face(prev.face);
      const double tau = st.t - prev.t;
      const InFaceState mid =
          cyclotron_motion(prev.position, prev.velocity, F.acceleration, F.cyclotron_frequency, 0.5 * tau);
      const double path = std::max(1.0, (std::abs(prev.velocity) + std::abs(F.acceleration) * tau) * tau / F.diameter);
      worst_midpoint = std::max(worst_midpoint, outside(prev.face, mid.position) / path);
    }
    prev = st;
    if (!(std::isfinite(st.position.real()) && std::isfinite(st.position.imag()) && std::isfinite(st.velocity.real()) &&
          std::isfinite(st.velocity.imag()) && std::isfinite(st.psi) && std::isfinite(st.t))) {
      nonfinite = true;
      return;
    }
    const WalkFace& F = S->face(st.face);
    double dmin = kInf(), bmin = kInf();
    for (int i = 0; i < 3; ++i) {
      const Complex r = st.position - F.corner[i];
      const double d = F.edge_dir[i].real() * r.imag() - F.edge_dir[i].imag() * r.real();
      // Altitude onto edge i: distance of the opposite corner.
      const Complex ro = F.corner[(i + 2) % 3] - F.corner[i];
      const double alt = F.edge_dir[i].real() * ro.imag() - F.edge_dir[i].imag() * ro.real();
      dmin = std::min(dmin, d);
      bmin = std::min(bmin, d / alt);
    }
    worst_outside = std::max(worst_outside, -dmin / F.diameter);
    worst_bary = std::max(worst_bary, -bmin);
    const double e = S->energy(st);
    if (sample.kind == SampleKind::start) {
      speed0 = std::abs(st.velocity);
      e0 = e;
      e_scale = 0.5 * S->disk().mass * speed0 * speed0 + S->disk().mass * norm(S->gravity()) * e_scale;
      last_t = st.t;
      return;
    }
    worst_energy = std::max(worst_energy, std::abs(e - e0) / e_scale);
    if (!S->has_gravity()) worst_speed = std::max(worst_speed, std::abs(std::abs(st.velocity) - speed0) / speed0);
    if (st.t < last_t) backwards = true;
    if (sample.kind == SampleKind::end) return;  // the end repeats the last crossing's state
    zero_run = st.t == last_t ? zero_run + 1 : 0;
    max_zero_run = std::max(max_zero_run, zero_run);
    last_t = st.t;
  }
  static constexpr double kInf() { return std::numeric_limits<double>::infinity(); }
};

// One start's outcome.
struct StartOutcome {
  WalkResult result;
  InvariantSink checks;
  bool gravity = false;
  bool grazing_stall = false;  // stalled along an edge (see run_start): expected
  double ode_units = 0;  // crossings + cyclotron phase (radians), the ODE energy bound's count
  std::string failure;  // empty: all invariants held
};

inline bool expected_stop(StopReason r, bool closed) {
  return r == StopReason::crossing_limit || r == StopReason::trapped || (!closed && r == StopReason::boundary);
}

// Builds the walk surface for the start's disk and gravity, walks max_crossings
// crossings (CLI-like crossing cap) and judges the invariants.
inline StartOutcome run_start(const Scene& sc, std::size_t model, const StartSpec& spec, std::uint64_t max_crossings,
                              InvariantSink& sink) {
  StartOutcome out;
  const WalkSurface S = WalkSurface::build(sc.mesh, sc.fields[model], spec.disk, spec.gravity);
  out.gravity = S.has_gravity();
  WalkState start;
  start.face = spec.face;
  const WalkFace& F = S.face(spec.face);
  start.position = spec.bary[0] * F.corner[0] + spec.bary[1] * F.corner[1] + spec.bary[2] * F.corner[2];
  start.velocity = spec.velocity;
  WalkLimits lim;
  lim.max_crossings = max_crossings;
  // As cmd_simulate: a cap far above any honest run, so reaching it is a finding.
  const double vmax = std::sqrt(std::norm(spec.velocity) + 2 * norm(spec.gravity) * sc.diag);
  lim.crossing_cap_base = 1e7;
  lim.crossing_cap_per_time = 1e4 * vmax / sc.min_edge;
  WalkOptions opt;
  opt.boundary = spec.boundary;
  sink.reset(S, sc.diag);
  out.result = walk(S, start, lim, opt, &sink);
  out.checks = sink;
  const InvariantSink& c = sink;
  const bool exact = exact_energy(kAllModels[model]);
  const double phase = std::abs(spec.disk.spin_momentum) / spec.disk.mass * sc.mean_abs_field[model] * out.result.final.t;
  out.ode_units = double(out.result.crossings) + phase;
  const double e_bound = kExactEnergyTolerance + (exact ? 0.0 : kOdeEnergyPerUnit * out.ode_units);
  char buf[256];
  if (c.nonfinite) out.failure += "non-finite state; ";
  if (c.backwards) out.failure += "time went back; ";
  if (c.worst_midpoint > kInFaceTolerance) {
    std::snprintf(buf, sizeof buf, "an in-face path runs outside its face by %.3e diameters; ", c.worst_midpoint);
    out.failure += buf;
  }
  const bool straight = (spec.disk.spin_momentum == 0 || kAllModels[model] == FieldModelKind::vertex) &&
                        !(norm2(spec.gravity) > 0);
  if (straight && out.result.stop_reason == StopReason::trapped) out.failure += "a straight path trapped; ";
  if (c.worst_outside > kInFaceTolerance) {
    std::snprintf(buf, sizeof buf, "outside its face by %.3e diameters; ", c.worst_outside);
    out.failure += buf;
  }
  if (c.worst_energy > e_bound) {
    std::snprintf(buf, sizeof buf, "energy drift %.3e > %.3e; ", c.worst_energy, e_bound);
    out.failure += buf;
  }
  // `stalled` is expected in one degenerate case only: a path along an edge (grazing,
  // |inward speed| <= 1e-9 |v|, more on short edges) pulled out of both faces (a valley
  // under gravity, or the field changing sign across the edge): the walk has no motion
  // along an edge, so it bounces between the two faces at t = 0 and stops with
  // `stalled`, as it should (or reaches a crossing limit below 1000 bouncing: the same
  // case, judged the same way).
  if (out.result.stop_reason == StopReason::stalled || c.max_zero_run > kMaxZeroTimeRun) {
    const WalkState& f = out.result.final;
    const WalkFace& G = S.face(f.face);
    int e = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const Complex r = f.position - G.corner[i];
      const double d = std::abs(G.edge_dir[i].real() * r.imag() - G.edge_dir[i].imag() * r.real());
      if (d < best) best = d, e = i;
    }
    const double P = G.edge_dir[e].real() * f.velocity.imag() - G.edge_dir[e].imag() * f.velocity.real();
    // The walk's grazing band grows on short edges (64 eps D / l, their direction noise:
    // walk.h, grazing_band); 1e-9 leaves room for the path's drift along the edge.
    const double band = std::max(1e-9, grazing_band(G, e));
    out.grazing_stall = best <= kInFaceTolerance * G.diameter && std::abs(P) <= band * std::abs(f.velocity);
  }
  if (c.max_zero_run > kMaxZeroTimeRun && !out.grazing_stall) {
    std::snprintf(buf, sizeof buf, "%d crossings in a row at the same t (a bounce); ", c.max_zero_run);
    out.failure += buf;
  }
  if (!expected_stop(out.result.stop_reason, sc.info.closed) && !out.grazing_stall) {
    out.failure += std::string("stop reason ") + to_string(out.result.stop_reason) + "; ";
  }
  if (out.result.stop_reason == StopReason::crossing_limit && out.result.crossings != max_crossings)
    out.failure += "crossing count differs from the limit; ";
  return out;
}

// Totals per (mesh, model).
struct Tally {
  std::uint64_t starts = 0, crossings = 0, vertex_events = 0, boundary_events = 0, failures = 0, grazing_stalls = 0;
  std::uint64_t stops[6] = {};  // by StopReason
  double worst_outside = 0, worst_bary = 0, worst_energy_exact = 0, worst_energy_ode = 0, worst_ode_per_unit = 0;
  double worst_speed = 0, worst_midpoint = 0;
  int max_zero_run = 0;
  double seconds = 0;
  void add(const StartOutcome& o, FieldModelKind kind) {
    ++starts;
    crossings += o.result.crossings;
    vertex_events += o.result.vertex_events;
    boundary_events += o.result.boundary_events;
    ++stops[int(o.result.stop_reason)];
    if (!o.failure.empty()) ++failures;
    if (o.grazing_stall) ++grazing_stalls;
    worst_outside = std::max(worst_outside, o.checks.worst_outside);
    worst_bary = std::max(worst_bary, o.checks.worst_bary);
    if (exact_energy(kind)) {
      worst_energy_exact = std::max(worst_energy_exact, o.checks.worst_energy);
    } else {
      worst_energy_ode = std::max(worst_energy_ode, o.checks.worst_energy);
      worst_ode_per_unit = std::max(worst_ode_per_unit, o.checks.worst_energy / (1.0 + o.ode_units));
    }
    worst_speed = std::max(worst_speed, o.checks.worst_speed);
    worst_midpoint = std::max(worst_midpoint, o.checks.worst_midpoint);
    max_zero_run = std::max(max_zero_run, o.checks.max_zero_run);
  }
  void merge(const Tally& t) {
    starts += t.starts, crossings += t.crossings, vertex_events += t.vertex_events;
    boundary_events += t.boundary_events, failures += t.failures, seconds += t.seconds;
    grazing_stalls += t.grazing_stalls;
    for (int i = 0; i < 6; ++i) stops[i] += t.stops[i];
    worst_outside = std::max(worst_outside, t.worst_outside), worst_bary = std::max(worst_bary, t.worst_bary);
    worst_energy_exact = std::max(worst_energy_exact, t.worst_energy_exact);
    worst_energy_ode = std::max(worst_energy_ode, t.worst_energy_ode);
    worst_ode_per_unit = std::max(worst_ode_per_unit, t.worst_ode_per_unit);
    worst_midpoint = std::max(worst_midpoint, t.worst_midpoint);
    worst_speed = std::max(worst_speed, t.worst_speed), max_zero_run = std::max(max_zero_run, t.max_zero_run);
  }
};

// The start's own generator: the run is reproducible start by start.
inline std::mt19937_64 start_rng(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(index), std::uint32_t(index >> 32)};
  return std::mt19937_64(seq);
}

}  // namespace gg::stress
