// The walk under stress (docs/model.md section 6): the CI version of tools/stress/walk_stress
// (same meshes, same random starts, same checks: see tools/stress/walk_stress.h for the
// tolerances and why), the stress meshes' own properties (they do contain what they
// claim: slivers, needles, valence 3 and 20, a cone and a saddle vertex, and the loader
// accepts them), and the two safety stops, `stalled` and `crossing_cap`, provoked with
// their reasons. Regression tests for what the stress run and the fuzz target found are
// at the end.
//
// The count of starts scales with GG_WALK_STRESS_SCALE (a factor, default 1) and is cut
// by 8 under AddressSanitizer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "../tools/stress/walk_stress.h"
#include "mesh/load.h"

namespace gg::stress {
namespace {

constexpr double kPi = std::numbers::pi;

#if defined(__SANITIZE_ADDRESS__)
constexpr double kSanitizerFactor = 1.0 / 8;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kSanitizerFactor = 1.0 / 8;
#else
constexpr double kSanitizerFactor = 1.0;
#endif
#else
constexpr double kSanitizerFactor = 1.0;
#endif

double scale() {
  const char* s = std::getenv("GG_WALK_STRESS_SCALE");
  const double f = s ? std::atof(s) : 1.0;
  return (f > 0 ? f : 1.0) * kSanitizerFactor;
}

// The start the along-edge tests use: the midpoint of edge e of face f, the velocity
// (|v| = 1) along the edge (dir = +-1) turned counter-clockwise by `angle` rad (the inward
// normal is i dir_e: into the face when dir * angle > 0); 20 crossings, each sample to
// `sink`.
WalkResult walk_from_edge_midpoint(const WalkSurface& S, Index f, int e, double dir, double angle,
                                   WalkSampleSink& sink) {
  const WalkFace& F = S.face(f);
  WalkState start;
  start.face = f;
  start.position = F.corner[e] + 0.5 * (F.corner[(e + 1) % 3] - F.corner[e]);
  start.velocity = dir * F.edge_dir[e] * std::polar(1.0, angle);
  WalkLimits lim;
  lim.max_crossings = 20;
  return walk(S, start, lim, WalkOptions{}, &sink);
}
// Whether the cyclotron frequency changes sign (or vanishes) across edge e of face f:
// then a path along the edge curves out of both faces.
bool field_changes_sign(const WalkSurface& S, Index f, int e) {
  return S.face(f).cyclotron_frequency * S.face(S.crossing(3 * f + Index(e)).twin / 3).cyclotron_frequency <= 0;
}

const std::vector<std::unique_ptr<Scene>>& scenes() {
  static const auto s = build_scenes();
  return s;
}

// Corner angle sums per vertex and valences, computed here from the soup.
struct VertexFacts {
  std::vector<double> angle_sum;
  std::vector<int> valence;
  double min_angle = kPi, min_edge_ratio = 1;  // smallest corner angle, shortest / longest edge of a face
};
VertexFacts facts(const HalfedgeMesh& mesh) {
  VertexFacts v;
  v.angle_sum.assign(mesh.num_vertices(), 0.0);
  v.valence.assign(mesh.num_vertices(), 0);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    double lmin = 1e300, lmax = 0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = mesh.position(t[i]), b = mesh.position(t[(i + 1) % 3]), c = mesh.position(t[(i + 2) % 3]);
      const double ang = angle_between(b - a, c - a);
      v.angle_sum[t[i]] += ang;
      v.min_angle = std::min(v.min_angle, ang);
      lmin = std::min(lmin, norm(b - a)), lmax = std::max(lmax, norm(b - a));
    }
    v.min_edge_ratio = std::min(v.min_edge_ratio, lmin / lmax);
  }
  for (Index vtx = 0; vtx < mesh.num_vertices(); ++vtx) mesh.for_each_outgoing(vtx, [&](Index) { ++v.valence[vtx]; });
  return v;
}

TEST(WalkStress, MeshesHaveWhatTheyClaimAndLoad) {
  for (const auto& sc : scenes()) {
    SCOPED_TRACE(sc->info.name);
    // The loader's own validation accepts every stress mesh unchanged.
    const LoadedMesh lm = load_soup(sc->info.soup);
    EXPECT_EQ(lm.mesh.num_faces(), sc->mesh.num_faces());
    const VertexFacts v = facts(sc->mesh);
    const bool has_v3 = std::count(v.valence.begin(), v.valence.end(), 3) > 0;
    EXPECT_TRUE(has_v3);
    bool boundary = false;
    for (Index i = 0; i < sc->mesh.num_vertices(); ++i) boundary = boundary || sc->mesh.is_boundary_vertex(i);
    EXPECT_EQ(boundary, !sc->info.closed);
    if (sc->info.name == "sliver_sphere" || sc->info.name == "mixed_closed" || sc->info.name == "mixed_open")
      EXPECT_LT(v.min_angle, 1e-5);
    if (sc->info.name == "needle_sphere" || sc->info.name == "mixed_closed" || sc->info.name == "mixed_open")
      EXPECT_LT(v.min_edge_ratio, 1e-4);
    if (sc->info.name == "saddle_cone" || sc->info.name == "mixed_closed") {
      // The saddle pole and the cone apex: valence 20 in saddle_cone, more where the
      // defects of mixed_closed touch them.
      const Index pole = kSaddlePole, apex = kConeApex;
      if (sc->info.name == "saddle_cone") {
        EXPECT_EQ(v.valence[pole], 20);
        EXPECT_EQ(v.valence[apex], 20);
      } else {
        EXPECT_GT(v.valence[pole], 20);
        EXPECT_GT(v.valence[apex], 20);
      }
      EXPECT_LT(2 * kPi - v.angle_sum[pole], -0.1);  // saddle: negative defect
      EXPECT_GT(2 * kPi - v.angle_sum[apex], 3.0);   // sharp cone: large positive defect
    }
  }
}

// Every stress mesh x every field model: the starts of walk_stress (same generator),
// every invariant of walk_stress.h; 1e4 crossings each for face and vertex (closed
// forms, ~1e6 crossings/s), 500 for linear and galerkin (the ODE costs ~30x more per
// crossing, and up to ~1 ms where a small orbit drifts slowly through a face): about
// 1e7 crossings in ~20 s of CPU in Release. walk_stress runs the long version.
TEST(WalkStress, RandomStartsKeepTheInvariantsOnEveryMeshAndModel) {
  const auto& sc = scenes();
  const std::uint64_t starts = std::uint64_t(std::max(1.0, 2000 * scale()));
  const std::size_t nm = sc.size(), nk = kAllModels.size();
  std::vector<Tally> tally(nm * nk);
  InvariantSink sink;
  for (std::uint64_t k = 0; k < starts; ++k) {
    const std::size_t mi = k % nm, model = (k / nm) % nk;
    std::mt19937_64 rng = start_rng(7, k);
    const StartSpec spec = random_start(*sc[mi], model, rng);
    const std::uint64_t crossings = exact_energy(kAllModels[model]) ? 10000 : 500;
    const StartOutcome o = run_start(*sc[mi], model, spec, crossings, sink);
    tally[mi * nk + model].add(o, kAllModels[model]);
    EXPECT_TRUE(o.failure.empty()) << "start " << k << " " << sc[mi]->info.name << " " << to_string(kAllModels[model])
                                   << ": " << o.failure;
  }
  for (std::size_t mi = 0; mi < nm; ++mi)
    for (std::size_t m = 0; m < nk; ++m) {
      const Tally& t = tally[mi * nk + m];
      std::printf("%-14s %-9s starts %4llu crossings %9llu outside %.2e bary %.2e E %.2e E_ode %.2e zrun %d stops",
                  sc[mi]->info.name.c_str(), to_string(kAllModels[m]), static_cast<unsigned long long>(t.starts),
                  static_cast<unsigned long long>(t.crossings), t.worst_outside, t.worst_bary, t.worst_energy_exact,
                  t.worst_energy_ode, t.max_zero_run);
      for (int r = 0; r < 6; ++r)
        if (t.stops[r]) std::printf(" %s=%llu", to_string(StopReason(r)), static_cast<unsigned long long>(t.stops[r]));
      std::printf("\n");
      if (t.starts == 0) continue;
      // Most walks go the full distance: trapped needs a cyclotron circle inside a face
      // (radius below ~1/4 of the median edge: about a tenth of the radii drawn).
      const std::uint64_t full = t.stops[int(StopReason::crossing_limit)] + t.stops[int(StopReason::boundary)];
      EXPECT_GT(full, t.starts / 2) << sc[mi]->info.name << " " << to_string(kAllModels[m]);
    }
}

// ---------------------------------------------------------------------------------
// The safety stops, with their reasons.

// `stalled`: a crossing at t = 0 happens when a start lies exactly on an edge (not a
// vertex) with the velocity pointing out through it: the exit is at t = 0 (the only
// zero-time crossings; after a crossing the entry edge is masked and the transported
// velocity points inward, after a vertex the straightest direction points inside). So a
// run of max_zero_time_crossings + 1 of them cannot happen on a valid mesh with the
// default limit (1000); a limit of 0 makes the first one a stall.
TEST(WalkStress, StalledStopsWithItsReason) {
  for (const auto& sc : scenes()) {
    SCOPED_TRACE(sc->info.name);
    const WalkSurface S = WalkSurface::build(sc->mesh, sc->fields[0], {1, 0.3, 1}, {});
    for (Index f = 0; f < sc->mesh.num_faces(); f += 17) {
      if (S.crossing(3 * f).twin == kInvalidIndex) continue;  // a boundary edge would stop, not stall
      const WalkFace& F = S.face(f);
      WalkState start;
      start.face = f;
      start.position = F.corner[0] + 0.37 * (F.corner[1] - F.corner[0]);  // exactly on edge 0 (frame axis)
      ASSERT_EQ(start.position.imag(), 0.0);
      start.velocity = Complex(0.3, -1.0);  // out through edge 0
      WalkLimits lim;
      lim.max_crossings = 5;
      lim.max_zero_time_crossings = 0;
      const WalkResult r = walk(S, start, lim, WalkOptions{});
      EXPECT_EQ(r.stop_reason, StopReason::stalled);
      EXPECT_STREQ(to_string(r.stop_reason), "stalled");
      EXPECT_EQ(r.final.t, 0.0);
      lim.max_zero_time_crossings = 1;  // one zero-time crossing allowed: it goes on
      const WalkResult r2 = walk(S, start, lim, WalkOptions{});
      EXPECT_NE(r2.stop_reason, StopReason::stalled);
      EXPECT_GE(r2.crossings, 1u);
    }
  }
}

// `crossing_cap`: more crossings than base + per_time * t. On every stress mesh and
// model, a cap of 100 + 0 t stops a long walk after exactly 101 crossings.
TEST(WalkStress, CrossingCapStopsWithItsReason) {
  for (const auto& sc : scenes()) {
    for (std::size_t m = 0; m < kAllModels.size(); ++m) {
      SCOPED_TRACE(sc->info.name + " " + to_string(kAllModels[m]));
      const WalkSurface S = WalkSurface::build(sc->mesh, sc->fields[m], {1, 0.2, 1}, {});
      // Start in the largest face, moving fast: it crosses many faces.
      Index f = 0;
      for (Index g = 0; g < sc->mesh.num_faces(); ++g)
        if (S.face(g).diameter > S.face(f).diameter) f = g;
      const WalkFace& F = S.face(f);
      WalkState start;
      start.face = f;
      start.position = (F.corner[0] + F.corner[1] + F.corner[2]) / 3.0;
      start.velocity = Complex(3.0, 1.0);
      WalkLimits lim;
      lim.max_crossings = 1000;
      lim.crossing_cap_base = 100;
      lim.crossing_cap_per_time = 0;
      WalkOptions opt;
      opt.boundary = BoundaryPolicy::reflect;
      const WalkResult r = walk(S, start, lim, opt);
      EXPECT_EQ(r.stop_reason, StopReason::crossing_cap);
      EXPECT_STREQ(to_string(r.stop_reason), "crossing_cap");
      EXPECT_EQ(r.crossings, 101u);
    }
  }
}

// ---------------------------------------------------------------------------------
// Regressions: what walk_stress found.

// A start at a boundary corner heading off the face, in a direction whose reverse leaves
// the face too (both outside the corner's wedge), under `reflect`: the corner reflection
// sent v to -v, which exited again at t = 0, and the disk bounced at the corner until
// `stalled` (walk_stress start 289: mixed_open, linear). Now it leaves along the wedge's
// bisector: time advances and the walk goes on, for every model.
TEST(WalkStressRegression, BoundaryCornerStartHeadingOffTheFaceReflectsIntoIt) {
  const Scene& sc = *scenes().back();
  ASSERT_FALSE(sc.info.closed);
  int tried = 0;
  for (std::size_t m = 0; m < kAllModels.size(); ++m) {
    for (double L : {0.0, 0.3, -2.0}) {
      const WalkSurface S = WalkSurface::build(sc.mesh, sc.fields[m], {1, L, 1}, {});
      for (Index f = 0; f < sc.mesh.num_faces(); f += 7) {
        for (int c = 0; c < 3; ++c) {
          if (!sc.mesh.is_boundary_vertex(sc.mesh.triangle(f)[c])) continue;
          const WalkFace& F = S.face(f);
          const Complex bisector = F.edge_dir[c] - F.edge_dir[(c + 2) % 3];
          WalkState start;
          start.face = f;
          start.position = F.corner[c];
          start.velocity = Complex(0, 1) * bisector / std::abs(bisector);  // v and -v off the wedge
          WalkLimits lim;
          lim.max_crossings = 200;
          WalkOptions opt;
          opt.boundary = BoundaryPolicy::reflect;
          InvariantSink chk;
          chk.reset(S, sc.diag);
          const WalkResult r = walk(S, start, lim, opt, &chk);
          SCOPED_TRACE(std::string(to_string(kAllModels[m])) + " L " + std::to_string(L) + " face " + std::to_string(f));
          EXPECT_NE(r.stop_reason, StopReason::stalled);
          EXPECT_GT(r.final.t, 0.0);
          EXPECT_LE(chk.worst_outside, kInFaceTolerance);
          EXPECT_LE(chk.worst_midpoint, kInFaceTolerance);
          if (L == 0 || kAllModels[m] == FieldModelKind::vertex) EXPECT_NE(r.stop_reason, StopReason::trapped);
          ++tried;
        }
      }
    }
  }
  EXPECT_GT(tried, 50);
}

// A path tangent to an interior edge (a start on the edge, moving along it): rounding in
// the transport map could make the velocity point out of both faces, and the disk
// bounced between them at t = 0 until `stalled` (walk_stress start 1524: mixed_open,
// face, aimed along an edge at a needle's tip). Directions within 1e-12 rad of an edge
// now run along it: time advances, for straight lines and arcs, along every interior
// edge of every stress mesh, the velocity exactly along the edge, 1e-14 rad either way,
// or half the edge's grazing band either way (on needle edges beyond 1e-12: there the
// line and parabola searches once used a flat 1e-12 and the arcs the band).
TEST(WalkStressRegression, PathAlongAnInteriorEdgeDoesNotBounceAtTimeZero) {
  int tried = 0;
  for (const auto& scp : scenes()) {
    const Scene& sc = *scp;
    for (std::size_t m : {std::size_t(0), std::size_t(2)}) {  // face (arcs), vertex (lines)
      const WalkSurface S = WalkSurface::build(sc.mesh, sc.fields[m], {1, 0.5, 1}, {});
      for (Index f = 0; f < sc.mesh.num_faces(); ++f) {
        for (int e = 0; e < 3; ++e) {
          if (S.crossing(3 * f + Index(e)).twin == kInvalidIndex) continue;
          const WalkFace& F = S.face(f);
          const double band = grazing_band(F, e);
          for (double tilt : {0.0, 1e-14, -1e-14, 0.5 * band, -0.5 * band}) {
            for (double dir : {1.0, -1.0}) {
              InvariantSink chk;
              chk.reset(S, sc.diag);
              const WalkResult r = walk_from_edge_midpoint(S, f, e, dir, tilt, chk);
              EXPECT_NE(r.stop_reason, StopReason::stalled)
                  << sc.info.name << " " << to_string(kAllModels[m]) << " face " << f << " edge " << e;
              // 20 crossings cannot reach `stalled` (1000 at t = 0): a bounce shows as a
              // run of crossings at the same t. At most one (leaving at t = 0 through
              // the edge), except for arcs where the field changes sign across the edge
              // (both faces curve out: no motion along an edge, walk_stress.h).
              if (m == 2 || !field_changes_sign(S, f, e))
                EXPECT_LE(chk.max_zero_run, 1) << sc.info.name << " " << to_string(kAllModels[m]) << " face " << f
                                               << " edge " << e << " tilt " << tilt << " dir " << dir;
              ++tried;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(tried, 10000);
}


// A start on a sliver's edge aimed at its sharp corner, so nearly along the edge: after
// the first crossing the transported velocity pointed out through the entry edge by
// ~1e-15 |v| (within the 1e-12 grazing band) while the arc curved out of the face. The
// zero-time exit was skipped as grazing, the circle's other root (near 2 pi) taken, and
// the in-face path ran outside its face (walk_stress --seed 2 --field face, starts 7475:
// sliver_sphere, by 2.7e-7 diameters, and 10933: mixed_closed, by 3.8e-2). Now a grazing
// arc on an edge leaves at once if it curves out and stays if it curves in. The same
// starts, parameters and crossing count, every walk_stress invariant, the midpoint one
// by name.
TEST(WalkStressRegression, TangentArcCurvingOutOfItsEntryEdgeLeavesAtOnce) {
  const auto& sc = scenes();
  for (std::uint64_t k : {std::uint64_t(7475), std::uint64_t(10933)}) {
    const std::size_t mi = k % sc.size(), model = 0;  // --field face: one model
    ASSERT_EQ(kAllModels[model], FieldModelKind::face);
    std::mt19937_64 rng = start_rng(2, k);
    const StartSpec spec = random_start(*sc[mi], model, rng);
    InvariantSink sink;
    const StartOutcome o = run_start(*sc[mi], model, spec, 1000, sink);
    SCOPED_TRACE("start " + std::to_string(k) + " " + sc[mi]->info.name);
    EXPECT_EQ(sc[mi]->info.name, k == 7475 ? "sliver_sphere" : "mixed_closed");
    EXPECT_TRUE(o.failure.empty()) << o.failure;
    EXPECT_LE(o.checks.worst_midpoint, kInFaceTolerance);
    EXPECT_LE(o.checks.worst_outside, kInFaceTolerance);
    // 7475 leaves the sliver at t = 0 into a face that holds its whole circle (tangent
    // to the entry edge from inside): trapped, which is right; 10933 goes the distance.
    EXPECT_EQ(o.result.stop_reason, k == 7475 ? StopReason::trapped : StopReason::crossing_limit);
  }
}

// A trochoid (face model with gravity) standing on its entry edge and heading in by
// 3e-9 rad while curving in: its distance to that edge, 4e-10 t + 0.1 t^2, is below the
// rounding of an absolute position (1e-17) for t < 1e-8, and bracketed_exit read it off
// p0 + displacement: the path looked outside from the start, left at t = 0, and bounced
// between the two faces until `stalled` (walk_stress --seed 4 --field face, 1e6 starts x
// 1e4 crossings: these 25, on every mesh but the sliver one mostly, after 1000 to 1800
// crossings). Distances now come from the displacement. The same starts, every
// invariant.
TEST(WalkStressRegression, TrochoidHeadingIntoItsFaceIsNotOutsideFromTheStart) {
  const auto& sc = scenes();
  int stalls = 0;
  for (std::uint64_t k : {48497, 54898, 97402, 100543, 272194, 273658, 447717, 452248, 557285, 560223, 563189, 673142,
                          706274, 724814, 731827, 746697, 762814, 766359, 826258, 850964, 883122, 929779, 955921,
                          966587, 978634}) {
    const std::size_t mi = k % sc.size(), model = 0;  // --field face: one model
    std::mt19937_64 rng = start_rng(4, k);
    const StartSpec spec = random_start(*sc[mi], model, rng);
    InvariantSink sink;
    const StartOutcome o = run_start(*sc[mi], model, spec, 10000, sink);
    SCOPED_TRACE("start " + std::to_string(k) + " " + sc[mi]->info.name);
    EXPECT_TRUE(norm2(spec.gravity) > 0);
    // Every invariant; a run of zero-time crossings only along an edge that both faces
    // pull out of (the model's one honest stall, run_start): 7 of the 25 end so, after
    // moving on for a while (their paths meet such an edge later).
    EXPECT_TRUE(o.failure.empty()) << o.failure;
    if (o.checks.max_zero_run > kMaxZeroTimeRun) EXPECT_TRUE(o.grazing_stall);
    stalls += o.result.stop_reason == StopReason::stalled;
  }
  std::printf("trochoid regressions: 25 starts, %d end along an edge both faces pull out of\n", stalls);
}

// The property behind it: on every interior edge of every stress mesh, a trochoid
// starting at the edge's midpoint heading into the face by 1e-9 or 1e-6 rad (beyond the
// grazing band), along the edge either way, turning either way, with gravity of several
// directions: its first crossing is at t > 0 (it is inside its face for a while), and it
// stays in its faces. (Where both faces pull out of the edge it then zig-zags along it,
// t advancing by tiny steps: the model's along-edge limit, not checked here.)
TEST(WalkStressRegression, TrochoidStartingIntoItsFaceLeavesAfterTimeZero) {
  int tried = 0;
  std::mt19937_64 rng(20261217);
  for (const auto& scp : scenes()) {
    const Scene& sc = *scp;
    const double B = sc.mean_abs_field[0] > 0 ? sc.mean_abs_field[0] : 1.0;
    for (double turn : {1.0, -1.0}) {
      // |v| = 1, m = 1: cyclotron radius 0.3 median edges; |g| ~ v^2 / median edge.
      std::uniform_real_distribution<double> u(-1, 1);
      const Vec3 g = (1.0 / sc.median_edge) * Vec3{u(rng), u(rng), u(rng)};
      const WalkSurface S = WalkSurface::build(sc.mesh, sc.fields[0], {1, turn / (0.3 * sc.median_edge * B), 1}, g);
      for (Index f = 0; f < sc.mesh.num_faces(); f += 2) {
        for (int e = 0; e < 3; ++e) {
          if (S.crossing(3 * f + Index(e)).twin == kInvalidIndex) continue;
          for (double tilt : {1e-9, 1e-6}) {
            for (double dir : {1.0, -1.0}) {
              InvariantSink chk;
              chk.reset(S, sc.diag);
              struct FirstCrossing final : WalkSampleSink {
                InvariantSink* inner;
                double t = -1;
                void on_sample(const WalkSample& s) override {
                  if (t < 0 && s.kind != SampleKind::start) t = s.state.t;
                  inner->on_sample(s);
                }
              } first;
              first.inner = &chk;
              walk_from_edge_midpoint(S, f, e, dir, dir * tilt, first);  // into the face
              EXPECT_GT(first.t, 0.0) << sc.info.name << " face " << f << " edge " << e << " tilt " << tilt << " dir "
                                      << dir << " turn " << turn;
              EXPECT_LE(chk.worst_outside, kInFaceTolerance);
              EXPECT_LE(chk.worst_midpoint, kInFaceTolerance);
              ++tried;
            }
          }
        }
      }
    }
  }
  EXPECT_GT(tried, 3000);
}

// The property behind it, on every interior edge of every stress mesh: a start on the
// edge's midpoint with the velocity along the edge, 1e-14 rad or half the grazing band
// either way (inside the band, so the sign of the inward speed is rounding), both senses, arcs turning
// either way with radii of 1e-2 to 10 face diameters: the first exit is never missed
// (the midpoint of every in-face path stays in its face, walk_stress's tolerance), and
// the path leaves at t = 0 at most once (out of the face it curves away from), never
// bouncing between the two, except where the field changes sign across the edge (both
// faces curve out). Needle edges (3e-7 long) are included: there the transported
// direction is off by ~5e-11 rad, beyond 1e-12, and the walk bounced at t = 0 until the
// grazing band followed the edge's direction noise.
TEST(WalkStressRegression, GrazingArcOnAnEdgeNeverRunsOutsideItsFace) {
  int tried = 0, flips = 0;
  for (const auto& scp : scenes()) {
    const Scene& sc = *scp;
    for (double radius : {1e-2, 0.3, 10.0}) {  // in median edges
      for (double turn : {1.0, -1.0}) {
        // |v| = 1, m = 1: L = 1 / (radius B) gives that cyclotron radius where |B| = mean.
        const double B = sc.mean_abs_field[0] > 0 ? sc.mean_abs_field[0] : 1.0;
        const WalkSurface S =
            WalkSurface::build(sc.mesh, sc.fields[0], {1, turn / (radius * sc.median_edge * B), 1}, {});
        for (Index f = 0; f < sc.mesh.num_faces(); f += 3) {
          for (int e = 0; e < 3; ++e) {
            if (S.crossing(3 * f + Index(e)).twin == kInvalidIndex) continue;
            const WalkFace& F = S.face(f);
            const double band = grazing_band(F, e);
            for (double tilt : {0.0, 1e-14, -1e-14, 0.5 * band, -0.5 * band}) {
              for (double dir : {1.0, -1.0}) {
                InvariantSink chk;
                chk.reset(S, sc.diag);
                walk_from_edge_midpoint(S, f, e, dir, tilt, chk);
                EXPECT_LE(chk.worst_midpoint, kInFaceTolerance)
                    << sc.info.name << " radius " << radius << " turn " << turn << " face " << f << " edge " << e
                    << " tilt " << tilt << " dir " << dir;
                EXPECT_LE(chk.worst_outside, kInFaceTolerance);
                // Leaving at t = 0 once, out of the face it curves away from; a bounce at
                // t = 0 only where the field changes sign across the edge, so that both
                // faces curve out (walk_stress.h, `stop`: the walk has no motion along
                // an edge).
                const bool flip = field_changes_sign(S, f, e);
                if (!flip)
                  EXPECT_LE(chk.max_zero_run, 1) << sc.info.name << " face " << f << " edge " << e << " tilt " << tilt
                                                 << " dir " << dir << " radius " << radius << " turn " << turn;
                flips += flip;
                ++tried;
              }
            }
          }
        }
      }
    }
  }
  EXPECT_GT(tried, 10000);
  std::printf("grazing arcs: %d starts, %d on an edge where the field changes sign\n", tried, flips);
}

}  // namespace
}  // namespace gg::stress
