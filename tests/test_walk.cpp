// The disk's walk across faces (docs/model.md sections 4, 6 and 9), checked against things
// computed here independently of the walk: straight lines and parabolas on flat meshes,
// the flat development of a cylinder mesh, the sphere's small circle, mirror and
// orientation symmetries, conservation over 1e6 crossings, the loop holonomy against the
// enclosed angle defect (corner angles computed here), boundary stop / reflect, and the
// Polthier-Schmies rule at flat, cone and saddle vertices; and the invariants on every
// mesh of ../shared/meshes.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "geometry/holonomy.h"
#include "geometry/transport.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr double kPi = std::numbers::pi;

HalfedgeMesh generated(const std::string& spec, int resolution, bool irregular = false, unsigned long long seed = 1) {
  auto s = parse_surface(spec);
  return HalfedgeMesh::build(generate_mesh(*s, {resolution, irregular, seed}));
}

// A mesh with its field and walk surface, kept together (the surface references both).
struct Scene {
  HalfedgeMesh mesh;
  FieldModel field;
  WalkSurface surface;
  Scene(HalfedgeMesh m, FieldModelKind kind, DiskParameters disk, Vec3 gravity = {})
      : mesh(std::move(m)), field(FieldModel::build(mesh, kind)), surface(WalkSurface::build(mesh, field, disk, gravity)) {}
  Scene(const Scene&) = delete;
};

// Keeps every sample (tests only).
struct Recorder final : WalkSampleSink {
  std::vector<WalkSample> samples;
  void on_sample(const WalkSample& s) override { samples.push_back(s); }
};

// Barycentric coordinates of a state's position, computed here from the 3D triangle.
std::array<double, 3> barycentric(const HalfedgeMesh& mesh, const WalkSurface& S, const WalkState& st) {
  const Triangle& t = mesh.triangle(st.face);
  const Vec3 p = S.position_3d(st);
  const Vec3 a = mesh.position(t[0]), b = mesh.position(t[1]), c = mesh.position(t[2]);
  const Vec3 n = cross(b - a, c - a);
  const double n2 = norm2(n);
  return {dot(cross(c - b, p - b), n) / n2, dot(cross(a - c, p - c), n) / n2, dot(cross(b - a, p - a), n) / n2};
}

// A random point well inside face f (barycentric >= 0.1) and a random tangent direction.
Vec3 random_point_in_face(const HalfedgeMesh& mesh, Index f, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.1, 1.0);
  double w[3] = {u(rng), u(rng), u(rng)};
  const double s = w[0] + w[1] + w[2];
  const Triangle& t = mesh.triangle(f);
  return (w[0] * mesh.position(t[0]) + w[1] * mesh.position(t[1]) + w[2] * mesh.position(t[2])) / s;
}

// A sample's slot (WalkSample::slot) names the walk's slot of its face, and the energy of
// a sample is the energy of its state in the face's frame, m (vx^2 + vy^2) / 2 - m (g.o +
// (g.e_x) px + (g.e_y) py) with o the face's origin: recomputed here from independent
// stored-axes frames, bit for bit, through the slot and without it. Against the 3D formula
// (m |v_3d|^2 / 2 - m g.x_3d, what the energy took before issue 16's fifth pass) it
// agrees to 8 eps of the energy's scale (m |v|^2 / 2 + m |g| (|o| + |p|)): the axes are
// unit and orthogonal to about 2 eps, and each formula rounds a few times more.
// Every sample of walks on closed and open, regular and jittered meshes, with and without
// field and gravity (the energy reads the state, not the field model: the closed-form
// models keep this quick).
TEST(WalkSample, SlotAndEnergyAgreeWithTheState) {
  std::mt19937_64 rng(91);
  std::normal_distribution<double> n(0, 1);
  std::size_t samples = 0;
  double worst_3d = 0;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (const std::string spec : {"sphere:R=1", "torus:a=2,b=1", "saddle:c=1,size=1"})
    for (bool irregular : {false, true})
      for (FieldModelKind kind : {FieldModelKind::face, FieldModelKind::vertex})
        for (bool gravity : {false, true}) {
          const Vec3 g = gravity ? Vec3{0.1, -0.2, -1} : Vec3{};
          const double m = 1.3;
          Scene sc(generated(spec, 6, irregular, 3), kind, {m, 0.8, 0.6}, g);
          const FaceFrames frames = FaceFrames::build(sc.mesh);
          std::uniform_int_distribution<Index> face(0, sc.mesh.num_faces() - 1);
          for (int trial = 0; trial < 3; ++trial) {
            const Index f = face(rng);
            const Vec3 p0 = random_point_in_face(sc.mesh, f, rng);
            const Vec3 v0{n(rng), n(rng), n(rng)};
            Recorder rec;
            WalkOptions opt;
            opt.sample_dt = 0.03;
            opt.boundary = BoundaryPolicy::reflect;
            WalkLimits lim;
            lim.max_time = 1;
            lim.max_crossings = 2000;
            walk(sc.surface, start_state(sc.surface, p0, v0), lim, opt, &rec);
            for (const WalkSample& s : rec.samples) {
              ASSERT_EQ(s.slot, sc.surface.slot_of_face(s.state.face));
              const double vx = s.state.velocity.real(), vy = s.state.velocity.imag();
              const double kinetic = 0.5 * m * (vx * vx + vy * vy);
              const Index f = s.state.face;
              const Vec3& o = frames.origin(f);
              const Complex p = s.state.position;
              const double ax = dot(g, frames.x_axis(f)), ay = dot(g, frames.y_axis(f));
              const double expected = gravity ? kinetic - m * (dot(g, o) + (ax * p.real() + ay * p.imag())) : kinetic;
              const double a = sc.surface.energy(s), b = sc.surface.energy(s.state);
              ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << spec << " " << a << " " << b;
              ASSERT_EQ(std::memcmp(&a, &expected, sizeof a), 0) << spec << " " << a << " " << expected;
              WalkSample unknown = s;
              unknown.slot = kInvalidIndex;
              const double c = sc.surface.energy(unknown);
              ASSERT_EQ(std::memcmp(&c, &b, sizeof c), 0);
              const Vec3 v3 = frames.vector_to_3d(f, s.state.velocity), x3 = frames.to_3d(f, p);
              const double old_formula = 0.5 * m * norm2(v3) - m * dot(g, x3);
              const double scale = kinetic + m * norm(g) * (norm(o) + std::abs(p));
              worst_3d = std::max(worst_3d, std::abs(old_formula - a) / scale);
              ++samples;
            }
          }
        }
  EXPECT_GT(samples, 2000u);
  EXPECT_LT(worst_3d, 8 * eps);
  EXPECT_GT(worst_3d, 0.0);  // the two formulas do round differently: the test compares something
}

// ---------------------------------------------------------------------------------
// In-face closed forms.

TEST(InFaceMotion, PhaseIntegralsMatchTheirDefinitionsAndSeries) {
  // E(x) = (e^{ix}-1)/(ix), F(x) = (e^{ix}-1-ix)/(ix)^2: direct formulas where they are
  // accurate (|x| >= 1e-2: cancellation costs < 1e-13 there, 1e-12 allowed), and the
  // limits E(0) = 1, F(0) = 1/2 at tiny x.
  for (double x = -30; x <= 30; x += 0.0137) {
    if (std::abs(x) < 1e-2) continue;
    const Complex ix(0, x), ex = std::exp(ix);
    EXPECT_LT(std::abs(phase_integral(x) - (ex - 1.0) / ix), 1e-12) << x;
    EXPECT_LT(std::abs(phase_double_integral(x) - (ex - 1.0 - ix) / (ix * ix)), 1e-12 / std::min(1.0, x * x)) << x;
  }
  for (double x : {0.0, 1e-300, -1e-20, 1e-9}) {
    EXPECT_NEAR(std::abs(phase_integral(x) - 1.0), 0.0, 1e-9 * 1.01);
    EXPECT_NEAR(std::abs(phase_double_integral(x) - 0.5), 0.0, 1e-9);
  }
  // Continuity across the switch points of the evaluations (series / direct).
  // The jump over [x(1-1e-12), x(1+1e-12)] equals the derivative times the width (the
  // derivative by a central difference of step 1e-4, error ~1e-8 relative), to 1e-15.
  for (double x : {2e-3, 0.25}) {
    const double lo = x * (1 - 1e-12), hi = x * (1 + 1e-12), h = 1e-4;
    const Complex dE = (phase_integral(x + h) - phase_integral(x - h)) / (2 * h);
    const Complex dF = (phase_double_integral(x + h) - phase_double_integral(x - h)) / (2 * h);
    EXPECT_LT(std::abs(phase_integral(hi) - phase_integral(lo) - dE * (hi - lo)), 1e-15) << x;
    EXPECT_LT(std::abs(phase_double_integral(hi) - phase_double_integral(lo) - dF * (hi - lo)), 1e-15) << x;
  }
}

TEST(InFaceMotion, CyclotronMotionSolvesTheOdeAndHasTheDrift) {
  // dv/dt = i omega v + a (finite differences, 1e-6 of the scale), and the guiding
  // centre drifts at v_d = J a / omega (docs/model.md section 4): after one period the
  // displacement is v_d T.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 200; ++k) {
    const Complex p0(u(rng), u(rng)), v0(u(rng), u(rng)), a(u(rng), u(rng));
    const double omega = u(rng) + (k % 2 ? 3.0 : 0.0), t = std::abs(u(rng));
    const double h = 1e-5;
    const InFaceState s0 = cyclotron_motion(p0, v0, a, omega, t);
    const InFaceState sp = cyclotron_motion(p0, v0, a, omega, t + h), sm = cyclotron_motion(p0, v0, a, omega, t - h);
    EXPECT_LT(std::abs((sp.position - sm.position) / (2 * h) - s0.velocity), 1e-7);
    EXPECT_LT(std::abs((sp.velocity - sm.velocity) / (2 * h) - (Complex(0, omega) * s0.velocity + a)), 1e-7);
    const double T = 2 * kPi / std::abs(omega);
    const InFaceState st = cyclotron_motion(p0, v0, a, omega, T);
    EXPECT_LT(std::abs(st.position - p0 - Complex(0, 1) * a / omega * T), 1e-9 * (1 + std::abs(a) * T * T));
  }
}

// ---------------------------------------------------------------------------------
// Flat meshes: straight lines (parabolas under gravity), whatever the triangulation.

TEST(Walk, FlatMeshesGiveStraightLinesAndParabolasForEveryFieldModel) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const FieldModelKind kinds[] = {FieldModelKind::face, FieldModelKind::vertex, FieldModelKind::linear,
                                  FieldModelKind::galerkin};
  int checked = 0;
  for (bool irregular : {false, true})
    for (unsigned long long seed : {1ull, 2ull})
      for (FieldModelKind kind : kinds)
        for (bool gravity : {false, true}) {
          if (!irregular && seed == 2) continue;
          const Vec3 g = gravity ? Vec3{0.3 * u(rng), 0.3 * u(rng), -1.0} : Vec3{};
          Scene sc(generated("plane:size=1", 12, irregular, seed), kind, {1.3, 2.5, 0.7}, g);
          const Vec3 a{g.x, g.y, 0};  // gravity projected onto z = 0
          for (int trial = 0; trial < 6; ++trial) {
            const Vec3 p0{0.5 * u(rng), 0.5 * u(rng), 0.0};
            const double ang = kPi * u(rng);
            const Vec3 v0{std::cos(ang), std::sin(ang), 0.0};
            const WalkState start = start_state(sc.surface, p0, v0);
            Recorder rec;
            WalkOptions opt;
            opt.sample_dt = 0.05;
            const WalkResult r = walk(sc.surface, start, WalkLimits{}, opt, &rec);
            EXPECT_EQ(r.stop_reason, StopReason::boundary);
            ASSERT_GE(rec.samples.size(), 3u);
            for (const WalkSample& s : rec.samples) {
              const double t = s.state.t;
              const Vec3 expect = p0 + t * v0 + 0.5 * t * t * a;
              // 1e-12 of the patch size (2), a few hundred roundings of 1e-16 each.
              EXPECT_LT(norm(sc.surface.position_3d(s.state) - expect), 1e-12) << to_string(kind) << " t " << t;
              EXPECT_LT(norm(sc.surface.velocity_3d(s.state) - (v0 + t * a)), 1e-11);
              // The plane's frames all have normal +z: psi plus the frame's x-axis angle is
              // the spin angle in the global xy-plane, and transport on a flat mesh is
              // trivial there, so it grows at exactly omega_a.
              const Vec3 ex = sc.surface.frames().x_axis(s.state.face), ex0 = sc.surface.frames().x_axis(start.face);
              const double global = s.state.psi + std::atan2(ex.y, ex.x);
              const double global0 = start.psi + std::atan2(ex0.y, ex0.x) + sc.surface.disk().spin_rate() * t;
              EXPECT_NEAR(std::remainder(global - global0, 2 * kPi), 0.0, 1e-11);
              const auto b = barycentric(sc.mesh, sc.surface, s.state);
              EXPECT_GE(std::min({b[0], b[1], b[2]}), -1e-12)
                  << "kind " << int(s.kind) << " face " << s.state.face << " t " << t << " trial " << trial
                  << " irregular " << irregular << " gravity " << gravity;
            }
            // The stop is on the boundary of the square.
            const Vec3 e = sc.surface.position_3d(r.final);
            EXPECT_NEAR(std::max(std::abs(e.x), std::abs(e.y)), 1.0, 1e-12);
            ++checked;
          }
        }
  EXPECT_EQ(checked, 3 * 4 * 2 * 6);
}

// ---------------------------------------------------------------------------------
// Cylinder, L = 0: a straightest geodesic, a straight line in the mesh's own flat
// development. The structured cylinder mesh has its vertices on rings at angles
// 2 pi k / n; each quad (with its two triangles) is a flat rectangle of width
// 2 r sin(pi / n), so the development maps a point on the chord of strip k at fraction s
// to ((k + s) * chord, z).

TEST(Walk, CylinderGeodesicsAreStraightInTheDevelopment) {
  for (int res : {12, 24}) {
    Scene sc(generated("cylinder:r=1,h=2", res), FieldModelKind::face, {1.0, 0.0, 1.0});
    // The number of vertices per ring, from the mesh.
    int n = 0;
    for (const Vec3& p : sc.mesh.positions())
      if (std::abs(p.z + 1.0) < 1e-12) ++n;
    ASSERT_GT(n, 2);
    // The rings start at angle 0? Find the phase of the first ring vertex.
    double phase = 0;
    for (const Vec3& p : sc.mesh.positions())
      if (std::abs(p.z + 1.0) < 1e-12) { phase = std::atan2(p.y, p.x); break; }
    const double du = 2 * kPi / n, chord = 2 * std::sin(du / 2);
    auto develop = [&](const Vec3& p, double previous_x) {
      double a = std::atan2(p.y, p.x) - phase;
      a -= 2 * kPi * std::floor(a / (2 * kPi));
      int k = int(std::floor(a / du));
      if (k >= n) k = n - 1;
      const Vec3 c0{std::cos(phase + k * du), std::sin(phase + k * du), 0};
      const Vec3 c1{std::cos(phase + (k + 1) * du), std::sin(phase + (k + 1) * du), 0};
      const double s = dot(Vec3{p.x, p.y, 0} - c0, c1 - c0) / norm2(c1 - c0);
      double x = (k + s) * chord;
      const double C = n * chord;  // circumference of the development
      x += C * std::round((previous_x - x) / C);  // unwrap by continuity
      return Complex(x, p.z);
    };
    std::mt19937_64 rng(res);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 10; ++trial) {
      const double a0 = kPi * u(rng);
      const Vec3 p0{std::cos(a0), std::sin(a0), 0.4 * u(rng)};
      // Mostly around the cylinder, slowly along it: several turns before the rim.
      const Vec3 tangent{-std::sin(a0), std::cos(a0), 0};
      const Vec3 v0 = tangent + Vec3{0, 0, 0.05 * u(rng)};
      const WalkState start = start_state(sc.surface, p0, v0);
      Recorder rec;
      WalkLimits lim;
      lim.max_time = 60;
      const WalkResult r = walk(sc.surface, start, lim, WalkOptions{}, &rec);
      EXPECT_EQ(r.vertex_events, 0u);
      const Complex d0 = develop(sc.surface.position_3d(start), 0.0);
      // The direction in the development, from the first crossing point.
      double px = d0.real();
      std::vector<Complex> pts;
      for (const WalkSample& s : rec.samples) {
        const Complex d = develop(sc.surface.position_3d(s.state), px);
        px = d.real();
        pts.push_back(d);
      }
      ASSERT_GE(pts.size(), 3u);
      const Complex dir = (pts.back() - d0) / std::abs(pts.back() - d0);
      const double speed = std::abs(start.velocity);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        // Off the line through the start, and the arclength equals speed * t.
        const Complex rel = pts[i] - d0;
        EXPECT_LT(std::abs((std::conj(dir) * rel).imag()), 1e-12 * (1 + std::abs(rel)));
        EXPECT_NEAR(std::abs(rel), speed * rec.samples[i].state.t, 1e-12 * (1 + std::abs(rel)));
      }
    }
  }
}

// ---------------------------------------------------------------------------------
// Sphere: the small circle cot(alpha) = L / (m |v| R), pole to the left.

struct CircleError {
  double max_distance;  // max over one period of R |angle(x, pole) - alpha|
  double closure;       // |x(T) - x(0)|
};
CircleError sphere_circle_error(int level, double L, unsigned seed) {
  const double R = 1.0, m = 1.0, speed = 1.0;
  auto sphere = parse_surface("sphere:R=1");
  Scene sc(HalfedgeMesh::build(generate_mesh(*sphere, {level, false, 1})), FieldModelKind::face, {m, L, 1.0});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1);
  const Vec3 p0 = normalized(Vec3{n(rng), n(rng), n(rng)}) * R;
  const Vec3 v0 = normalized(cross(p0, Vec3{n(rng), n(rng), n(rng)})) * speed;
  const WalkState start = start_state(sc.surface, p0, v0);
  const Vec3 x0 = sc.surface.position_3d(start), w0 = sc.surface.velocity_3d(start);
  const double alpha = std::atan2(m * speed * R, L);  // cot(alpha) = L / (m v R)
  // The pole: x cross v + (L / (m R)) x is conserved and points at it (docs/model.md 7).
  const Vec3 pole = normalized(cross(x0, w0) / R + (L / (m * R)) * x0 / R);
  const double T = 2 * kPi * R * std::sin(alpha) / speed;
  Recorder rec;
  WalkLimits lim;
  lim.max_time = T;
  WalkOptions opt;
  opt.sample_dt = T / 200;
  walk(sc.surface, start, lim, opt, &rec);
  CircleError e{0, 0};
  for (const WalkSample& s : rec.samples) {
    const Vec3 x = sc.surface.position_3d(s.state);
    e.max_distance = std::max(e.max_distance, R * std::abs(angle_between(x, pole) - alpha));
  }
  e.closure = norm(sc.surface.position_3d(rec.samples.back().state) - x0);
  return e;
}

TEST(Walk, SphereOrbitsConvergeToTheSmallCircle) {
  for (double L : {1.0, 3.0}) {
    std::vector<CircleError> errs;
    for (int level = 3; level <= 6; ++level) {
      CircleError mean{0, 0};
      for (unsigned seed = 1; seed <= 4; ++seed) {
        const CircleError e = sphere_circle_error(level, L, seed);
        mean.max_distance += e.max_distance / 4;
        mean.closure += e.closure / 4;
      }
      errs.push_back(mean);
    }
    for (std::size_t i = 0; i + 1 < errs.size(); ++i) {
      const double p = std::log2(errs[i].max_distance / errs[i + 1].max_distance);
      const double q = std::log2(errs[i].closure / errs[i + 1].closure);
      std::printf("L %.0f levels %zu->%zu: max distance %.3e -> %.3e (order %.2f), closure %.3e -> %.3e (order %.2f)\n",
                  L, i + 3, i + 4, errs[i].max_distance, errs[i + 1].max_distance, p, errs[i].closure,
                  errs[i + 1].closure, q);
      // Refinement halves the edge: the error must shrink (order > 0.8 observed ~1 or
      // better; the bound is loose on purpose, the printed order is the measurement).
      EXPECT_GT(p, 0.8);
    }
    EXPECT_LT(errs.back().max_distance, 0.05);
  }
}

TEST(Walk, PoleLiesToTheLeftForPositiveL) {
  // After a quarter period the disk has turned towards J v = n x v for L > 0.
  auto sphere = parse_surface("sphere:R=1");
  for (double L : {0.5, -0.5, 2.0, -2.0}) {
    Scene sc(HalfedgeMesh::build(generate_mesh(*sphere, {5, false, 1})), FieldModelKind::face, {1, L, 1});
    const Vec3 p0 = normalized(Vec3{0.3, 0.2, 0.9}), v0 = normalized(cross(p0, Vec3{1, 0, 0}));
    const WalkState start = start_state(sc.surface, p0, v0);
    WalkLimits lim;
    lim.max_time = 0.3;
    const WalkResult r = walk(sc.surface, start, lim, WalkOptions{});
    const Vec3 left = cross(sc.surface.frames().normal(start.face), sc.surface.velocity_3d(start));
    const double side = dot(sc.surface.position_3d(r.final) - sc.surface.position_3d(start), left);
    EXPECT_GT(side * L, 0) << L;
  }
}

TEST(Walk, NegatingLMirrorsAndFlippingOrientationWithNegatedLKeepsThePath) {
  // The icosphere is symmetric under x -> -x: the walk with -L from the mirrored start is
  // the mirror of the walk with L. Reversing every face and negating L is the same
  // physical system: the same path. Compared over about one period, to 1e-9 (rounding
  // differences of the frames grow slowly along a non-chaotic orbit).
  auto sphere = parse_surface("sphere:R=1");
  TriangleSoup soup = generate_mesh(*sphere, {4, false, 1});
  TriangleSoup flipped = soup;
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 1);
  for (double L : {1.0, -2.0}) {
    Scene a(HalfedgeMesh::build(soup), FieldModelKind::face, {1, L, 1});
    Scene b(HalfedgeMesh::build(soup), FieldModelKind::face, {1, -L, 1});
    Scene c(HalfedgeMesh::build(flipped), FieldModelKind::face, {1, -L, 1});
    for (int trial = 0; trial < 5; ++trial) {
      const Vec3 p0 = normalized(Vec3{n(rng), n(rng), n(rng)});
      const Vec3 v0 = normalized(cross(p0, Vec3{n(rng), n(rng), n(rng)}));
      auto mirror = [](Vec3 x) { return Vec3{-x.x, x.y, x.z}; };
      WalkLimits lim;
      lim.max_time = 4.0;
      WalkOptions opt;
      opt.sample_dt = 0.1;
      Recorder ra, rb, rc;
      walk(a.surface, start_state(a.surface, p0, v0), lim, opt, &ra);
      walk(b.surface, start_state(b.surface, mirror(p0), mirror(v0)), lim, opt, &rb);
      walk(c.surface, start_state(c.surface, p0, v0), lim, opt, &rc);
      auto interval = [](const Recorder& r) {
        std::vector<WalkState> out;
        for (const auto& s : r.samples)
          if (s.kind == SampleKind::interval || s.kind == SampleKind::end) out.push_back(s.state);
        return out;
      };
      const auto A = interval(ra), B = interval(rb), C = interval(rc);
      ASSERT_EQ(A.size(), B.size());
      ASSERT_EQ(A.size(), C.size());
      for (std::size_t i = 0; i < A.size(); ++i) {
        EXPECT_LT(norm(a.surface.position_3d(A[i]) - mirror(b.surface.position_3d(B[i]))), 1e-9);
        EXPECT_LT(norm(a.surface.position_3d(A[i]) - c.surface.position_3d(C[i])), 1e-9);
      }
    }
  }
}

// ---------------------------------------------------------------------------------
// Invariants over 1e6 crossings on a 327,680-face icosphere (level 7; the issue asks for
// at least 100k faces, and level 6 has 81,920).

struct InvariantChecker final : WalkSampleSink {
  const HalfedgeMesh* mesh;
  const WalkSurface* S;
  double speed0 = 0, energy0 = 0, max_speed_drift = 0, max_energy_drift = 0, min_bary = 1, last_t = 0;
  std::uint64_t zero_steps = 0, backwards = 0;
  void on_sample(const WalkSample& s) override {
    if (s.kind == SampleKind::start) speed0 = std::abs(s.state.velocity), energy0 = S->energy(s.state);
    max_speed_drift = std::max(max_speed_drift, std::abs(std::abs(s.state.velocity) - speed0) / speed0);
    max_energy_drift = std::max(max_energy_drift, std::abs(S->energy(s.state) - energy0) / std::abs(energy0));
    const auto b = barycentric(*mesh, *S, s.state);
    min_bary = std::min({min_bary, b[0], b[1], b[2]});
    if (s.state.t < last_t) ++backwards;
    if (s.state.t == last_t && s.kind == SampleKind::crossing) ++zero_steps;
    last_t = s.state.t;
  }
};

TEST(Walk, InvariantsHoldOverAMillionCrossings) {
  auto sphere = parse_surface("sphere:R=1");
  const HalfedgeMesh mesh = HalfedgeMesh::build(generate_mesh(*sphere, {7, false, 1}));
  for (bool gravity : {false, true}) {
    const DiskParameters disk{1.0, 0.7, 1.0};
    const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
    const WalkSurface S = WalkSurface::build(mesh, field, disk, gravity ? Vec3{0, 0, -0.5} : Vec3{});
    const WalkState start = start_state(S, normalized(Vec3{0.4, -0.3, 0.2}), Vec3{0.1, 0.9, 0.4});
    InvariantChecker chk;
    chk.mesh = &mesh, chk.S = &S;
    WalkLimits lim;
    lim.max_crossings = 1000000;
    // Samples inside the faces too: a missed exit would leave them outside their face.
    WalkOptions opt;
    opt.sample_dt = 0.05;
    const WalkResult r = walk(S, start, lim, opt, &chk);
    EXPECT_EQ(r.stop_reason, StopReason::crossing_limit);
    EXPECT_EQ(r.crossings, 1000000u);
    std::printf("%s: |v| drift %.3e, energy drift %.3e, min barycentric %.3e, vertex events %llu, t %.6g\n",
                gravity ? "gravity" : "no gravity", chk.max_speed_drift, chk.max_energy_drift, chk.min_bary,
                static_cast<unsigned long long>(r.vertex_events), r.final.t);
    if (!gravity) EXPECT_LT(chk.max_speed_drift, 1e-10);  // docs/model.md 6: |v| constant
    EXPECT_LT(chk.max_energy_drift, 1e-10);
    EXPECT_GE(chk.min_bary, -1e-12);
    EXPECT_EQ(chk.backwards, 0u);
    EXPECT_LT(chk.zero_steps, 10u);
  }
}

// ---------------------------------------------------------------------------------
// Holonomy of the spin: on the sphere, run until the disk is back in its start face
// after about one period; the transport rotation accumulated in psi equals the angle
// defect enclosed by the loop (mod 2 pi). The enclosed vertices are found here by the
// winding number of the path polygon in the gnomonic projection from the orbit's pole
// (central projection keeps straight segments straight), the defects from corner angles.

TEST(Walk, SpinHolonomyEqualsTheEnclosedAngleDefect) {
  auto sphere = parse_surface("sphere:R=1");
  int loops = 0;
  double max_residual = 0, min_enclosed = 1e300;
  for (int level : {3, 4}) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(generate_mesh(*sphere, {level, true, 3}));
    // Angle defects computed here.
    std::vector<double> defect(mesh.num_vertices(), 2 * kPi);
    for (const Triangle& t : mesh.triangles())
      for (int i = 0; i < 3; ++i) {
        const Vec3 p = mesh.position(t[i]);
        defect[t[i]] -= angle_between(mesh.position(t[(i + 1) % 3]) - p, mesh.position(t[(i + 2) % 3]) - p);
      }
    const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
    std::mt19937_64 rng(level);
    std::normal_distribution<double> n(0, 1);
    for (int trial = 0; trial < 8; ++trial) {
      const double L = trial % 2 ? 1.5 : -0.8;
      const DiskParameters disk{1.0, L, 0.3};
      const WalkSurface S = WalkSurface::build(mesh, field, disk, {});
      const Vec3 p0 = normalized(Vec3{n(rng), n(rng), n(rng)});
      const WalkState start = start_state(S, p0, normalized(cross(p0, Vec3{n(rng), n(rng), n(rng)})));
      const Vec3 x0 = S.position_3d(start), w0 = S.velocity_3d(start);
      const double speed = norm(w0), alpha = std::atan2(speed, L);
      // The conserved x cross v + L x / (m R) points at the centre of the small circle for
      // L > 0 (angular radius alpha < pi/2) and away from it for L < 0.
      const Vec3 pole = normalized(cross(x0, w0) + L * x0) * (L > 0 ? 1.0 : -1.0);
      const double T = 2 * kPi * std::sin(alpha) / speed;
      // Walk until back in the start face after 0.7 of the period.
      struct LoopSink final : WalkSampleSink {
        Index start_face;
        double t_min;
        bool closed = false;
        WalkState back;
        std::vector<Vec3> pts;
        const WalkSurface* S;
        std::vector<Index> visited;  // the faces, as the walk enters them
        void on_sample(const WalkSample& s) override {
          if (closed) return;
          pts.push_back(S->position_3d(s.state));
          if (visited.empty() || visited.back() != s.state.face) visited.push_back(s.state.face);
          if (s.kind == SampleKind::crossing && s.state.face == start_face && s.state.t > t_min)
            closed = true, back = s.state;
        }
      } sink;
      sink.start_face = start.face, sink.t_min = 0.7 * T, sink.S = &S;
      WalkLimits lim;
      lim.max_time = 1.5 * T;
      const WalkResult r = walk(S, start, lim, WalkOptions{}, &sink);
      if (!sink.closed || r.vertex_events > 0) continue;
      ++loops;
      // Gnomonic projection onto the plane tangent at the pole.
      const Vec3 e1 = normalized(cross(pole, std::abs(pole.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
      const Vec3 e2 = cross(pole, e1);
      auto project = [&](const Vec3& x) {
        const double h = dot(x, pole);
        return Complex(dot(x, e1) / h, dot(x, e2) / h);
      };
      std::vector<Complex> poly;
      for (const Vec3& x : sink.pts) poly.push_back(project(x));
      poly.push_back(project(x0));  // close inside the start face
      double enclosed = 0;
      for (Index v = 0; v < mesh.num_vertices(); ++v) {
        if (dot(mesh.position(v), pole) <= 0.05) continue;  // outside the cap (alpha < 80 deg)
        const Complex q = project(mesh.position(v));
        double winding = 0;
        for (std::size_t i = 0; i + 1 < poly.size(); ++i) winding += std::arg((poly[i + 1] - q) / (poly[i] - q));
        if (std::abs(winding) > kPi) enclosed += defect[v] * (winding > 0 ? 1 : -1);
      }
      // The left-hand region: the path turns left for L > 0 (counter-clockwise around
      // the pole), right for L < 0; the enclosed-with-sign sum is the defect of the
      // region to the left for L > 0 and minus the defect to the right for L < 0 ...
      // which is, modulo 2 pi, the defect to the left in both cases (total 4 pi).
      // The spin angle itself (not a counter incremented beside it): back in the start
      // face, psi - psi0 = omega_a T + the enclosed defect (mod 2 pi), and = omega_a T +
      // the holonomy of the ring of faces visited, computed by the holonomy module
      // (geometry/holonomy.h, a code path apart from the walk). A flipped omega_a is off
      // by 2 omega_a T (here 1.6 to 10 rad); a transport with the wrong sign by twice the
      // enclosed defect (>= 0.2).
      const double dpsi = sink.back.psi - start.psi - disk.spin_rate() * sink.back.t;
      EXPECT_NEAR(std::remainder(dpsi - enclosed, 2 * kPi), 0.0, 1e-9) << "level " << level << " trial " << trial;
      const LoopHolonomy ring = trajectory_holonomy(mesh, S.frames(), S.transport(), sink.visited);
      EXPECT_NEAR(std::remainder(dpsi - ring.holonomy, 2 * kPi), 0.0, 1e-9) << "level " << level << " trial " << trial;
      max_residual = std::max(max_residual, std::abs(std::remainder(dpsi - enclosed, 2 * kPi)));
      min_enclosed = std::min(min_enclosed, std::abs(enclosed));
    }
  }
  std::printf("%d loops: |enclosed defect| >= %.3f, max |holonomy - enclosed| mod 2 pi %.3e\n", loops, min_enclosed,
              max_residual);
  EXPECT_GE(loops, 10);
  EXPECT_GT(min_enclosed, 0.1);  // every loop encloses real curvature (not a trivial 0 = 0)
}

// ---------------------------------------------------------------------------------
// Boundary: stop ends on the boundary; reflect keeps the speed and mirrors the velocity.

TEST(Walk, BoundaryStopEndsOnTheBoundaryAndReflectMirrors) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (bool irregular : {false, true}) {
    Scene sc(generated("plane:size=1", 9, irregular, 4), FieldModelKind::face, {1, 0.3, 1});
    for (int trial = 0; trial < 10; ++trial) {
      const Vec3 p0{0.8 * u(rng), 0.8 * u(rng), 0};
      const double ang = kPi * u(rng);
      const Vec3 v0{std::cos(ang), std::sin(ang), 0};
      const WalkState start = start_state(sc.surface, p0, v0);
      const WalkResult stop = walk(sc.surface, start, WalkLimits{}, WalkOptions{});
      EXPECT_EQ(stop.stop_reason, StopReason::boundary);
      EXPECT_EQ(stop.boundary_events, 1u);
      const Vec3 e = sc.surface.position_3d(stop.final);
      EXPECT_NEAR(std::max(std::abs(e.x), std::abs(e.y)), 1.0, 1e-12);
      // The straight line reaches the square's boundary at the time computed here.
      double t_hit = 1e300;
      for (int axis = 0; axis < 2; ++axis) {
        const double v = axis ? v0.y : v0.x, x = axis ? p0.y : p0.x;
        if (v != 0) t_hit = std::min(t_hit, ((v > 0 ? 1.0 : -1.0) - x) / v);
      }
      EXPECT_NEAR(stop.final.t, t_hit, 1e-12);

      Recorder rec;
      WalkOptions opt;
      opt.boundary = BoundaryPolicy::reflect;
      WalkLimits lim;
      lim.max_time = 7.0;
      const WalkResult r = walk(sc.surface, start, lim, opt, &rec);
      EXPECT_EQ(r.stop_reason, StopReason::time_limit);
      EXPECT_GE(r.boundary_events, 2u);
      for (std::size_t i = 1; i < rec.samples.size(); ++i) {
        if (rec.samples[i].kind != SampleKind::boundary) continue;
        const WalkState& after = rec.samples[i].state;
        const WalkState& prev = rec.samples[i - 1].state;
        const WalkState before = advance_in_face(sc.surface, prev, after.t - prev.t);
        const Vec3 vin = sc.surface.velocity_3d(before), vout = sc.surface.velocity_3d(after);
        const Vec3 x = sc.surface.position_3d(after);
        EXPECT_NEAR(norm(vout), 1.0, 1e-12);
        if (std::abs(std::abs(x.x) - 1) < 1e-9 && std::abs(std::abs(x.y) - 1) > 1e-6) {
          EXPECT_NEAR(vout.x, -vin.x, 1e-12);
          EXPECT_NEAR(vout.y, vin.y, 1e-12);
        } else if (std::abs(std::abs(x.y) - 1) < 1e-9 && std::abs(std::abs(x.x) - 1) > 1e-6) {
          EXPECT_NEAR(vout.y, -vin.y, 1e-12);
          EXPECT_NEAR(vout.x, vin.x, 1e-12);
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------
// Vertex hits: the Polthier-Schmies direction leaves theta_v / 2 on each side.

// The counter-clockwise angle at vertex a from direction d_in (in face fi) to d_out (in
// face fo), around a's fan, computed from the 3D triangles.
double ccw_angle_around(const HalfedgeMesh& mesh, Index a, Index fi, const Vec3& d_in, Index fo, const Vec3& d_out,
                        double* total) {
  // For each face at a: (first edge vertex, second edge vertex) counter-clockwise at a.
  std::map<Index, Index> face_by_first;
  std::vector<std::pair<Index, Index>> legs(mesh.num_faces(), {kInvalidIndex, kInvalidIndex});
  *total = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    for (int i = 0; i < 3; ++i)
      if (t[i] == a) {
        legs[f] = {t[(i + 1) % 3], t[(i + 2) % 3]};
        face_by_first[t[(i + 1) % 3]] = f;
        *total += angle_between(mesh.position(t[(i + 1) % 3]) - mesh.position(a),
                                mesh.position(t[(i + 2) % 3]) - mesh.position(a));
      }
  }
  const Vec3 pa = mesh.position(a);
  if (fi == fo) {
    // Same face: the direct angle, assuming d_out is ccw of d_in within the face.
    return angle_between(d_in, d_out);
  }
  double angle = angle_between(d_in, mesh.position(legs[fi].second) - pa);
  Index f = face_by_first.at(legs[fi].second);
  for (int guard = 0; f != fo && guard < 1000; ++guard) {
    angle += angle_between(mesh.position(legs[f].first) - pa, mesh.position(legs[f].second) - pa);
    f = face_by_first.at(legs[f].second);
  }
  return angle + angle_between(mesh.position(legs[fo].first) - pa, d_out);
}

void check_vertex_passes(const HalfedgeMesh& mesh, Index a, const char* what) {
  const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
  const WalkSurface S = WalkSurface::build(mesh, field, {1, 0.0, 1}, {});
  std::vector<Index> fan;
  for (Index f = 0; f < mesh.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      if (mesh.triangle(f)[i] == a) fan.push_back(f);
  std::mt19937_64 rng(a);
  int passes = 0;
  for (Index f : fan)
    for (int trial = 0; trial < 3; ++trial) {
      const Vec3 p0 = random_point_in_face(mesh, f, rng);
      const Vec3 v0 = mesh.position(a) - p0;
      const WalkState start = start_state(S, p0, v0);
      ASSERT_EQ(start.face, f);
      Recorder rec;
      WalkLimits lim;
      lim.max_crossings = 1;
      const WalkResult r = walk(S, start, lim, WalkOptions{}, &rec);
      ASSERT_EQ(r.vertex_events, 1u) << what;
      const WalkState& out = r.final;
      EXPECT_LT(norm(S.position_3d(out) - mesh.position(a)), 1e-12);
      EXPECT_NEAR(std::abs(out.velocity), std::abs(start.velocity), 1e-12 * std::abs(start.velocity));
      double total = 0;
      const double ccw = ccw_angle_around(mesh, a, f, p0 - mesh.position(a), out.face, S.velocity_3d(out), &total);
      EXPECT_NEAR(ccw, total / 2, 1e-9) << what << " total angle " << total;
      // Through the vertex psi keeps its angle to the velocity (each in its face's frame;
      // L = 0, so the velocity is constant up to the vertex): psi - omega_a t - arg(v)
      // is the same before and after, mod 2 pi.
      EXPECT_NEAR(std::remainder((out.psi - S.disk().spin_rate() * out.t - std::arg(out.velocity)) -
                                     (start.psi - std::arg(start.velocity)),
                                 2 * kPi),
                  0.0, 1e-12);
      // Polthier-Schmies: the pass transports psi by the mean of the two one-sided
      // transports round the vertex (geometry/transport.h, apart from the walk), i.e. half
      // the vertex's defect away from either side. A pass that took one side would be
      // off by Theta / 2 (0.26 at this cone's apex, 0.4 at the saddle's centre).
      if (out.face != f) {
        const std::vector<Index> ring = vertex_ring_faces(mesh, a);
        const std::size_t n = ring.size();
        const std::size_t i0 = std::size_t(std::find(ring.begin(), ring.end(), f) - ring.begin());
        const std::size_t i1 = std::size_t(std::find(ring.begin(), ring.end(), out.face) - ring.begin());
        ASSERT_LT(i0, n);
        ASSERT_LT(i1, n);
        std::vector<Index> ccw, cw;
        for (std::size_t k = i0;; k = (k + 1) % n) {
          ccw.push_back(ring[k]);
          if (k == i1) break;
        }
        for (std::size_t k = i0;; k = (k + n - 1) % n) {
          cw.push_back(ring[k]);
          if (k == i1) break;
        }
        const double r_ccw = std::arg(transport_along_path(mesh, S.transport(), ccw, Complex(1, 0)));
        const double r_cw = std::arg(transport_along_path(mesh, S.transport(), cw, Complex(1, 0)));
        // The two sides differ by the vertex's defect (up to 2 pi), which may exceed pi (a
        // sharp cone): its unwrapped value, from the holonomy module, picks the branch.
        const double theta = vertex_ring_holonomy(mesh, S.frames(), S.transport(), a).unwrapped;
        const double sign = std::abs(std::remainder(r_ccw - r_cw - theta, 2 * kPi)) <
                                    std::abs(std::remainder(r_ccw - r_cw + theta, 2 * kPi))
                                ? 1.0
                                : -1.0;
        ASSERT_NEAR(std::remainder(r_ccw - r_cw - sign * theta, 2 * kPi), 0.0, 1e-9) << what;
        const double mean = r_cw + 0.5 * sign * theta;
        EXPECT_NEAR(std::remainder(out.psi - start.psi - S.disk().spin_rate() * out.t - mean, 2 * kPi), 0.0, 1e-9)
            << what;
      }
      ++passes;
    }
  EXPECT_GE(passes, 9);
}

TEST(Walk, VertexHitsTakeTheStraightestDirection) {
  {  // flat interior vertex of a plane: total angle 2 pi, the path goes straight on
    const HalfedgeMesh mesh = generated("plane:size=1", 8, true, 9);
    Index best = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v)
      if (norm(mesh.position(v)) < norm(mesh.position(best))) best = v;
    ASSERT_FALSE(mesh.is_boundary_vertex(best));
    check_vertex_passes(mesh, best, "flat");
  }
  {  // cone apex: total angle 2 pi r / slant < 2 pi
    const HalfedgeMesh mesh = generated("cone:r=1,h=2", 16);
    Index apex = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v)
      if (mesh.position(v).z > mesh.position(apex).z) apex = v;
    check_vertex_passes(mesh, apex, "cone");
  }
  {  // saddle centre: total angle > 2 pi
    const HalfedgeMesh mesh = generated("saddle:c=2,size=1", 8);
    Index best = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v)
      if (norm(mesh.position(v)) < norm(mesh.position(best))) best = v;
    ASSERT_LT(norm(mesh.position(best)), 1e-12);
    check_vertex_passes(mesh, best, "saddle");
  }
}

// ---------------------------------------------------------------------------------
// linear / galerkin (numerical in-face integration) against the closed form: on the
// icosahedron every vertex is alike, so the corner K_v are equal and linear, galerkin
// and face are the same constant field; the dopri5 walk (tolerance 1e-12 per face) must
// follow the closed-form arcs and trochoids to 1e-8 over a few hundred faces.

TEST(Walk, NumericalModelsMatchTheClosedFormWhereTheFieldIsConstant) {
  const HalfedgeMesh base = HalfedgeMesh::build(unit_icosphere(0));
  std::mt19937_64 rng(23);
  std::normal_distribution<double> n(0, 1);
  for (bool gravity : {false, true}) {
    const Vec3 g = gravity ? Vec3{0.2, -0.1, -0.8} : Vec3{};
    const DiskParameters disk{1.2, 0.9, 0.5};
    Scene exact(HalfedgeMesh::build(unit_icosphere(0)), FieldModelKind::face, disk, g);
    for (FieldModelKind kind : {FieldModelKind::linear, FieldModelKind::galerkin}) {
      Scene num(HalfedgeMesh::build(unit_icosphere(0)), kind, disk, g);
      for (Index f = 0; f < base.num_faces(); ++f) {
        const std::array<double, 3> c = num.field.face_corners(f);
        ASSERT_NEAR(c[0], exact.field.face_mean(f), 1e-12);
        ASSERT_NEAR(c[1], c[2], 1e-12);
      }
      for (int trial = 0; trial < 4; ++trial) {
        const Vec3 p0 = normalized(Vec3{n(rng), n(rng), n(rng)});
        const Vec3 v0 = normalized(cross(p0, Vec3{n(rng), n(rng), n(rng)}));
        WalkLimits lim;
        lim.max_time = 20;
        WalkOptions opt;
        opt.sample_dt = 0.5;
        Recorder ra, rb;
        const WalkResult a = walk(exact.surface, start_state(exact.surface, p0, v0), lim, opt, &ra);
        walk(num.surface, start_state(num.surface, p0, v0), lim, opt, &rb);
        EXPECT_GT(a.crossings, 20u);
        std::vector<WalkState> A, B;
        for (const auto& s : ra.samples)
          if (s.kind == SampleKind::interval) A.push_back(s.state);
        for (const auto& s : rb.samples)
          if (s.kind == SampleKind::interval) B.push_back(s.state);
        ASSERT_EQ(A.size(), B.size());
        for (std::size_t i = 0; i < A.size(); ++i)
          EXPECT_LT(norm(exact.surface.position_3d(A[i]) - num.surface.position_3d(B[i])), 1e-8)
              << to_string(kind) << " gravity " << gravity << " t " << A[i].t;
        // Speed (no gravity) and energy drift of the numerical walk: tolerance-sized.
        EXPECT_NEAR(num.surface.energy(rb.samples.back().state), num.surface.energy(rb.samples.front().state), 1e-9);
      }
    }
  }
}

// ---------------------------------------------------------------------------------
// Start location and bad input.

TEST(Locate, ClosestPointIsOnTheMeshAndNoFartherThanAnyVertexOrSample) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> n(0, 1);
  for (const char* spec : {"sphere:R=1", "torus:a=2,b=1", "saddle:c=1,size=1"}) {
    const HalfedgeMesh mesh = generated(spec, spec[0] == 's' && spec[1] == 'p' ? 2 : 10, true, 2);
    const FaceFrames frames = FaceFrames::build(mesh);
    for (int k = 0; k < 30; ++k) {
      const Vec3 p{1.5 * n(rng), 1.5 * n(rng), 1.5 * n(rng)};
      const MeshPoint m = closest_point_on_mesh(frames, p);
      EXPECT_NEAR(norm(m.point - p), m.distance, 1e-12);
      for (Index v = 0; v < mesh.num_vertices(); ++v) EXPECT_LE(m.distance, norm(mesh.position(v) - p) + 1e-12);
      for (int s = 0; s < 50; ++s) {
        const Index f = Index(rng() % mesh.num_faces());
        EXPECT_LE(m.distance, norm(random_point_in_face(mesh, f, rng) - p) + 1e-12);
      }
    }
  }
}

// A start exactly on an interior vertex goes where the user points, in the face whose
// corner contains that direction; it used to begin with a vertex pass from an arbitrary
// face and, at the saddle's origin with L != 0, cycle through the vertex until the
// crossing cap. Checked on the saddle (total angle > 2 pi) and the sphere's vertices, for
// both signs of L: no vertex event at the start, the first motion along the given
// direction, and the end point the same on refined meshes (the path converges).
TEST(Walk, StartOnAVertexLeavesInTheGivenDirection) {
  auto saddle = parse_surface("saddle:c=1,size=1");
  for (double L : {1.0, -1.0, 0.0}) {
    std::vector<Vec3> ends;
    for (int res : {32, 64, 128}) {
      const HalfedgeMesh mesh = HalfedgeMesh::build(generate_mesh(*saddle, {res, false, 1}));
      const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
      const WalkSurface S = WalkSurface::build(mesh, field, DiskParameters{1.0, L, 1.0}, Vec3{});
      const Vec3 dir = normalized(Vec3{1.0, 0.3, 0.0});
      const WalkState start = start_state(S, Vec3{0, 0, 0}, dir);
      // The start velocity is the given direction, in the plane of the start face.
      EXPECT_GT(dot(normalized(S.frames().vector_to_3d(start.face, start.velocity)), dir), 0.999);
      WalkLimits lim;
      lim.max_time = 0.5;
      const WalkResult r = walk(S, start, lim, WalkOptions{}, nullptr);
      EXPECT_EQ(r.stop_reason, StopReason::time_limit) << "L " << L << " resolution " << res;
      EXPECT_EQ(r.vertex_events, 0u);
      ends.push_back(S.frames().to_3d(r.final.face, r.final.position));
    }
    // Converging: successive end points closer than the coarse mesh's edge (1/32 * 2).
    EXPECT_LT(norm(ends[1] - ends[2]), 0.02) << "L " << L;
    EXPECT_LT(norm(ends[1] - ends[2]), norm(ends[0] - ends[1]) + 1e-3) << "L " << L;
  }
  auto sphere = parse_surface("sphere:R=1");
  const HalfedgeMesh mesh = HalfedgeMesh::build(generate_mesh(*sphere, {3, false, 1}));
  const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
  for (double L : {2.0, -2.0}) {
    const WalkSurface S = WalkSurface::build(mesh, field, DiskParameters{1.0, L, 1.0}, Vec3{});
    for (Index v = 0; v < mesh.num_vertices(); v += 37) {
      const Vec3 p = mesh.position(v);
      const Vec3 dir = normalized(cross(p, Vec3{0.3, 0.5, 0.8}));
      const WalkState start = start_state(S, p, dir);
      EXPECT_GT(dot(normalized(S.frames().vector_to_3d(start.face, start.velocity)), dir), 0.99);
      WalkLimits lim;
      lim.max_time = 2.0;
      const WalkResult r = walk(S, start, lim, WalkOptions{}, nullptr);
      EXPECT_EQ(r.stop_reason, StopReason::time_limit) << "vertex " << v;
      EXPECT_LT(r.vertex_events, 3u) << "vertex " << v;
    }
  }
}

TEST(Walk, BadStartsAreInputErrors) {
  Scene sc(generated("plane:size=1", 4), FieldModelKind::face, {1, 1, 1});
  EXPECT_THROW(start_state(sc.surface, {0, 0, 0}, {0, 0, 0}), InputError);
  EXPECT_THROW(start_state(sc.surface, {0, 0, 0}, {0, 0, 1}), InputError);  // normal to the face
  EXPECT_THROW(start_state(sc.surface, {0, 0, 0}, {NAN, 0, 0}), InputError);
  EXPECT_THROW(start_state(sc.surface, {INFINITY, 0, 0}, {1, 0, 0}), InputError);
  const HalfedgeMesh mesh = generated("plane:size=1", 4);
  const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
  EXPECT_THROW(WalkSurface::build(mesh, field, {0.0, 1, 1}, {}), InputError);
  EXPECT_THROW(WalkSurface::build(mesh, field, {1.0, 1, -1}, {}), InputError);
  EXPECT_THROW(parse_boundary_policy("bounce"), UsageError);
  WalkLimits lim;
  lim.max_time = -1;
  EXPECT_THROW(walk(sc.surface, start_state(sc.surface, {0, 0, 0}, {1, 0, 0}), lim, WalkOptions{}), InputError);
}

TEST(Walk, OrbitInsideOneFaceIsTrappedOrRunsToTheTimeLimit) {
  // A field strong enough that the cyclotron circle fits in a face: radius m v / |L B|.
  auto sphere = parse_surface("sphere:R=1");
  Scene sc(HalfedgeMesh::build(generate_mesh(*sphere, {1, false, 1})), FieldModelKind::face, {1, 1e4, 1});
  const Index f = 0;
  const Triangle& t = sc.mesh.triangle(f);
  const Vec3 c = (sc.mesh.position(t[0]) + sc.mesh.position(t[1]) + sc.mesh.position(t[2])) / 3.0;
  const WalkState start = start_state(sc.surface, c, sc.mesh.position(t[0]) - c);
  WalkLimits lim;
  lim.max_crossings = 10;
  EXPECT_EQ(walk(sc.surface, start, lim, WalkOptions{}).stop_reason, StopReason::trapped);
  Recorder rec;  // sampling a trapped orbit without a time limit must end too
  WalkOptions sampled;
  sampled.sample_dt = 0.1;
  EXPECT_EQ(walk(sc.surface, start, lim, sampled, &rec).stop_reason, StopReason::trapped);
  EXPECT_EQ(rec.samples.size(), 2u);  // start and end
  lim.max_time = 3.0;
  rec.samples.clear();
  walk(sc.surface, start, lim, sampled, &rec);
  EXPECT_EQ(rec.samples.size(), 2u + 29u);  // 0.1 .. 2.9 (the end at 3.0 is the end sample)
  for (const auto& s : rec.samples) {
    const auto b = barycentric(sc.mesh, sc.surface, s.state);
    EXPECT_GE(std::min({b[0], b[1], b[2]}), 0.0);
  }
  const WalkResult r = walk(sc.surface, start, lim, WalkOptions{});
  EXPECT_EQ(r.stop_reason, StopReason::time_limit);
  EXPECT_EQ(r.final.t, 3.0);
  EXPECT_EQ(r.final.face, f);
}

}  // namespace
}  // namespace gg

namespace gg {
namespace {

TEST(Walk, CrossingCapStopsEndlessRunsWithItsReason) {
  auto sphere = parse_surface("sphere:R=1");
  Scene sc(HalfedgeMesh::build(generate_mesh(*sphere, {3, false, 1})), FieldModelKind::face, {1, 0.5, 1});
  const WalkState start = start_state(sc.surface, normalized(Vec3{1, 2, 3}), Vec3{1, 0, 0});
  WalkLimits lim;
  lim.max_time = 1e9;
  lim.crossing_cap_base = 50;
  lim.crossing_cap_per_time = 0;
  const WalkResult r = walk(sc.surface, start, lim, WalkOptions{});
  EXPECT_EQ(r.stop_reason, StopReason::crossing_cap);
  EXPECT_EQ(r.crossings, 51u);
  EXPECT_STREQ(to_string(r.stop_reason), "crossing_cap");
  lim = WalkLimits{};
  lim.max_crossings = 0;
  EXPECT_EQ(walk(sc.surface, start, lim, WalkOptions{}).stop_reason, StopReason::crossing_limit);
}

}  // namespace
}  // namespace gg

// ---------------------------------------------------------------------------------
// Every mesh of ../shared/meshes the loader accepts: real scans with skinny faces,
// high-valence and nearly flat vertices. The walk must run through them keeping its
// invariants: the speed (no gravity), the position inside its face, time never going
// back, and only the regular stop reasons.

namespace gg {
namespace {

// Barycentric coordinates in the face's own 2D frame (rounding relative to the face's
// size, not to the model's coordinates, so tiny faces are judged fairly).
double min_barycentric_2d(const WalkSurface& S, const WalkState& st) {
  const auto c = S.frames().corners(st.face);
  auto cross2 = [](Complex a, Complex b) { return a.real() * b.imag() - a.imag() * b.real(); };
  const double twice_area = cross2(c[1] - c[0], c[2] - c[0]);
  double m = 1;
  for (int i = 0; i < 3; ++i)
    m = std::min(m, cross2(c[(i + 2) % 3] - c[(i + 1) % 3], st.position - c[(i + 1) % 3]) / twice_area);
  return m;
}

TEST(Walk, SharedMeshesKeepTheInvariants) {
  GG_REQUIRE_SHARED_MESHES();
  int meshes = 0;
  for (const auto& path : test::shared_mesh_files()) {
    LoadedMesh lm;
    try {
      lm = load_mesh(path);
    } catch (const InputError&) {
      continue;  // refused meshes are the loader's business
    }
    ++meshes;
    const HalfedgeMesh& mesh = lm.mesh;
    Vec3 lo = mesh.position(0), hi = lo;
    for (const Vec3& p : mesh.positions())
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    const double diag = norm(hi - lo);
    const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
    std::mt19937_64 rng(meshes);
    for (double L : {0.0, 1.0}) {
      // L = diag: orbits of radius ~ diag |v| / (L K diag^2) ~ the model's size.
      const WalkSurface S = WalkSurface::build(mesh, field, {1.0, L * diag, 1.0}, {});
      for (int trial = 0; trial < 3; ++trial) {
        const Index f = Index(rng() % mesh.num_faces());
        const Vec3 p0 = random_point_in_face(mesh, f, rng);
        const double ang = 2 * kPi * std::uniform_real_distribution<double>(0, 1)(rng);
        const Vec3 v0 = std::cos(ang) * S.frames().x_axis(f) + std::sin(ang) * S.frames().y_axis(f);
        const WalkState start = start_state(S, p0, v0);
        struct Checker final : WalkSampleSink {
          const WalkSurface* S;
          double speed0 = 0, drift = 0, min_b = 1, last_t = 0;
          int backwards = 0;
          void on_sample(const WalkSample& s) override {
            if (s.kind == SampleKind::start) speed0 = std::abs(s.state.velocity);
            drift = std::max(drift, std::abs(std::abs(s.state.velocity) - speed0) / speed0);
            min_b = std::min(min_b, min_barycentric_2d(*S, s.state));
            if (s.state.t < last_t) ++backwards;
            last_t = s.state.t;
          }
        } chk;
        chk.S = &S;
        WalkLimits lim;
        lim.max_crossings = 20000;
        const WalkResult r = walk(S, start, lim, WalkOptions{}, &chk);
        const std::string what = path.filename().string() + " L " + std::to_string(L);
        EXPECT_TRUE(r.stop_reason == StopReason::crossing_limit || r.stop_reason == StopReason::boundary ||
                    r.stop_reason == StopReason::trapped)
            << what << ": " << to_string(r.stop_reason);
        EXPECT_LT(chk.drift, 1e-10) << what;
        EXPECT_GE(chk.min_b, -1e-12) << what;
        EXPECT_EQ(chk.backwards, 0) << what;
      }
    }
  }
  EXPECT_GT(meshes, 5);
}

}  // namespace
}  // namespace gg
