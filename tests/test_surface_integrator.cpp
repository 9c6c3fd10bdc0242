// The smooth-disk integrator (docs/model.md sections 1 and 7) against independent forms: the
// closed-form small circle on a sphere, and on the torus the ODE in (u, v) coordinates
// with Christoffel symbols (a different stepper, Bulirsch-Stoer), plus the torus's
// axial invariant m rho^2 u' + L sin v and the speed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "core/error.h"
#include "smooth/surface_integrator.h"
#include "smooth/torus_coordinates.h"
#include "surfaces/analytic_surfaces.h"

namespace gg {
namespace {

using std::numbers::pi;

// Rotation of x by angle phi about the unit axis k (Rodrigues).
Vec3 rotate(const Vec3& x, const Vec3& k, double phi) {
  return std::cos(phi) * x + std::sin(phi) * cross(k, x) + (1 - std::cos(phi)) * dot(k, x) * k;
}

// Sphere, no gravity: the small circle of angular radius alpha, cot(alpha) = L/(m v R),
// its pole p = cos(alpha) n0 + sin(alpha) (n0 x v0/|v0|) to the left of the velocity
// for L > 0, traversed about p at the angular rate Omega = |v| / (R sin alpha).
TEST(SurfaceIntegrator, SphereSmallCircleClosedForm) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 8; ++trial) {
    const double R = 0.5 + 1.5 * std::abs(U(rng)), m = 0.5 + std::abs(U(rng));
    const double L = (trial % 2 ? -1.0 : 1.0) * (0.2 + 2 * std::abs(U(rng)));
    const double speed = 0.3 + std::abs(U(rng));
    Sphere sphere(R);
    const Vec3 x0 = sphere.closest_point(Vec3{U(rng), U(rng), U(rng)});
    const Vec3 n0 = sphere.normal(x0);
    Vec3 d{U(rng), U(rng), U(rng)};
    d = normalized(d - dot(d, n0) * n0);
    const Vec3 v0 = speed * d;
    const double alpha = std::atan2(m * speed * R, L);
    const Vec3 pole = std::cos(alpha) * n0 + std::sin(alpha) * cross(n0, d);
    const double omega = speed / (R * std::sin(alpha));
    const double period = 2 * pi / omega;
    SCOPED_TRACE(::testing::Message() << "R=" << R << " m=" << m << " L=" << L << " v=" << speed);

    SmoothDiskOptions o;
    o.mass = m;
    o.spin_momentum = L;
    o.sample_dt = period / 16;
    const SmoothTrajectory tr = integrate_smooth_disk(sphere, x0, v0, 10 * period, o);
    const Vec3 C0 = cross(x0, v0) + (L / (m * R)) * x0;  // docs/model.md section 7
    double max_err = 0, max_c = 0, max_speed = 0;
    for (const SmoothSample& s : tr.samples) {
      max_err = std::max(max_err, norm(s.position - rotate(x0, pole, omega * s.t)));
      max_c = std::max(max_c, norm(cross(s.position, s.velocity) + (L / (m * R)) * s.position - C0));
      max_speed = std::max(max_speed, std::abs(norm(s.velocity) - speed));
      // chi' = -L K / m with K = 1 / R^2.
      EXPECT_NEAR(s.holonomy, -L / (m * R * R) * s.t, 1e-9 * (1 + std::abs(L / (m * R * R) * s.t)));
    }
    // The contract: 1e-9 (relative to R) after 10 periods. Measured ~1e-11.
    EXPECT_LT(max_err, 1e-9 * R);
    EXPECT_LT(max_c, 1e-9 * R * speed);
    EXPECT_LT(max_speed, 1e-12 * speed);  // enforced by the projection, to rounding
    EXPECT_NEAR(tr.samples.back().t, 10 * period, 1e-12 * period);
    if (trial == 0) std::printf("sphere circle: max position error %.3g (R = %.3g), %lld steps\n", max_err, R, tr.steps);
  }
}

// Without projection the stepper alone must still be accurate (the projection only
// removes drift): circle error after 10 periods, and the drift off the sphere.
TEST(SurfaceIntegrator, SphereWithoutProjectionStaysClose) {
  Sphere sphere(1.0);
  const Vec3 x0{1, 0, 0}, v0{0, 1, 0};
  SmoothDiskOptions o;
  o.spin_momentum = 1.0;
  o.project = false;
  const double alpha = std::atan2(1.0, 1.0);
  const double period = 2 * pi * std::sin(alpha);
  const SmoothTrajectory tr = integrate_smooth_disk(sphere, x0, v0, 10 * period, o);
  // Local error 1e-12 per step over ~1e3 steps: 1e-9.
  EXPECT_LT(std::abs(sphere.distance(tr.samples.back().position)), 1e-9);
  EXPECT_LT(norm(tr.samples.back().position - x0), 1e-9);
}

struct TorusCase {
  double a, b, m, L, u0, v0, du0, dv0;
  Vec3 g;
};

void check_torus(const TorusCase& c) {
  Torus torus(c.a, c.b);
  const double T = 10, dt = 0.25;
  const Vec3 x0 = torus.point(c.u0, c.v0);
  const Vec3 v0 = c.du0 * torus.point_du(c.u0, c.v0) + c.dv0 * torus.point_dv(c.u0, c.v0);
  SmoothDiskOptions o;
  o.mass = c.m;
  o.spin_momentum = c.L;
  o.gravity = c.g;
  o.sample_dt = dt;
  const SmoothTrajectory emb = integrate_smooth_disk(torus, x0, v0, T, o);
  TorusChartOptions co;
  co.mass = c.m;
  co.spin_momentum = c.L;
  co.gravity = c.g;
  co.sample_dt = dt;
  const auto chart = integrate_torus_chart(torus, {0, c.u0, c.v0, c.du0, c.dv0}, T, co);
  ASSERT_EQ(emb.samples.size(), chart.size());
  const double J0 = torus_axial_invariant(torus, chart.front(), c.m, c.L);
  const double speed0 = norm(v0);
  const double energy0 = 0.5 * speed0 * speed0 - dot(c.g, x0);
  double max_dist = 0, max_j = 0, max_j_chart = 0, max_speed = 0, max_energy_chart = 0;
  for (std::size_t i = 0; i < chart.size(); ++i) {
    const SmoothSample& s = emb.samples[i];
    const TorusChartState& q = chart[i];
    ASSERT_NEAR(s.t, q.t, 1e-12);
    max_dist = std::max(max_dist, norm(s.position - torus.point(q.u, q.v)));
    // The embedded state in chart terms: rho^2 u' = x v_y - y v_x, sin v = z / b.
    const Vec3& x = s.position;
    const Vec3& v = s.velocity;
    const double j = c.m * (x.x * v.y - x.y * v.x) + c.L * x.z / c.b;
    max_j = std::max(max_j, std::abs(j - J0));
    max_j_chart = std::max(max_j_chart, std::abs(torus_axial_invariant(torus, q, c.m, c.L) - J0));
    max_speed = std::max(max_speed, std::abs(norm(v) - speed0));
    const Vec3 vq = q.du * torus.point_du(q.u, q.v) + q.dv * torus.point_dv(q.u, q.v);
    max_energy_chart =
        std::max(max_energy_chart, std::abs(0.5 * norm2(vq) - dot(c.g, torus.point(q.u, q.v)) - energy0));
  }
  // Contract: agreement 1e-8 at T = 10 (relative to the torus size a + b);
  // invariants 1e-9 (relative to their scale m (a+b) |v| + |L|).
  const double scale_j = c.m * (c.a + c.b) * speed0 + std::abs(c.L);
  EXPECT_LT(max_dist, 1e-8 * (c.a + c.b));
  EXPECT_LT(norm(emb.samples.back().position - torus.point(chart.back().u, chart.back().v)), 1e-8 * (c.a + c.b));
  EXPECT_LT(max_energy_chart, 1e-9 * (0.5 * speed0 * speed0 + norm(c.g) * (c.a + c.b)));
  if (norm(c.g) == 0) {
    EXPECT_LT(max_j, 1e-9 * scale_j);
    EXPECT_LT(max_j_chart, 1e-9 * scale_j);
    EXPECT_LT(max_speed, 1e-9 * speed0);
  }
  std::printf("torus a=%g b=%g L=%g |g|=%g: max |emb - chart| %.3g, axial invariant drift (conserved for g = 0 only) emb %.3g chart %.3g\n", c.a,
              c.b, c.L, norm(c.g), max_dist, max_j, max_j_chart);
}

TEST(SurfaceIntegrator, TorusEmbeddedAgreesWithChartOde) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    TorusCase c;
    c.a = trial < 3 ? 2.0 : 3.0;
    c.b = trial < 3 ? 1.0 : 0.5;
    c.m = 0.5 + std::abs(U(rng));
    c.L = 2 * U(rng);
    c.u0 = pi * U(rng);
    c.v0 = pi * U(rng);
    c.du0 = 0.5 * U(rng);
    c.dv0 = U(rng);
    c.g = trial % 3 == 2 ? Vec3{0.1 * U(rng), 0.1 * U(rng), -0.5} : Vec3{};
    SCOPED_TRACE(trial);
    check_torus(c);
  }
}

// chi' = -(D_t v . J v) / |v|^2: a geodesic (L = 0, no gravity) keeps chi = 0.
TEST(SurfaceIntegrator, GeodesicHasNoSpinHolonomy) {
  Torus torus(2, 1);
  SmoothDiskOptions o;
  o.sample_dt = 1;
  const auto tr = integrate_smooth_disk(torus, torus.point(0.3, 0.7), Vec3{0.2, 0.5, 0.7}, 10, o);
  for (const auto& s : tr.samples) EXPECT_NEAR(s.holonomy, 0.0, 1e-14);
}

// The right-hand side on a sphere of radius R: normal part -|v|^2/R n (towards the
// centre for the outward normal), tangential part (L K / m) J v, J v = n x v.
TEST(SurfaceIntegrator, SphereAccelerationClosedForm) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const double R = 0.5 + std::abs(U(rng));
    Sphere sphere(R);
    const Vec3 x = sphere.closest_point(Vec3{U(rng), U(rng), U(rng)});
    const Vec3 n = x / R;
    Vec3 v{U(rng), U(rng), U(rng)};
    v -= dot(v, n) * n;
    SmoothDiskOptions o;
    o.mass = 0.5 + std::abs(U(rng));
    o.spin_momentum = U(rng);
    const Vec3 a = smooth_disk_acceleration(sphere, x, v, o).acceleration;
    const Vec3 expected = -(norm2(v) / R) * n + (o.spin_momentum / (o.mass * R * R)) * cross(n, v);
    EXPECT_LT(norm(a - expected), 1e-14 * (1 + norm(expected)));
  }
}

// On a surface of revolution about z with x_u x x_v along n, the rotation about z is a
// symmetry: J = m (x x v)_z + L n_z is conserved (Noether; on the torus n_z = sin v
// gives m rho^2 u' + L sin v, on the sphere the z-component of m x x v + (L/R) x),
// also with gravity along z. Checked on every surface of revolution with curvature,
// from random starts: J and the energy to 1e-9 of their scale, the path on the surface.
TEST(SurfaceIntegrator, AxialInvariantOnSurfacesOfRevolution) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const std::string spec : {"sphere", "sphere:R=2.5", "torus", "torus:a=3,b=0.5", "catenoid",
                                 "catenoid:c=0.5,h=2", "cylinder", "cone"}) {
    const auto s = parse_surface(spec);
    for (int trial = 0; trial < 4; ++trial) {
      SCOPED_TRACE(::testing::Message() << spec << " trial " << trial);
      const ParameterDomain d = s->domain();
      const double u = d.u_min + (d.u_max - d.u_min) * (0.5 + 0.5 * U(rng));
      const double v = d.v_min + (d.v_max - d.v_min) * (0.5 + 0.3 * U(rng));
      const Vec3 x0 = s->point(u, v);
      const Vec3 vel = 0.5 * normalized(U(rng) * s->point_du(u, v) + U(rng) * s->point_dv(u, v));
      SmoothDiskOptions o;
      o.mass = 0.5 + std::abs(U(rng));
      o.spin_momentum = 2 * U(rng);
      o.gravity = trial % 2 ? Vec3{0, 0, -0.3} : Vec3{};
      o.sample_dt = 0.5;
      const double T = spec.rfind("cone", 0) == 0 ? 1.0 : 5.0;  // stay away from the apex
      const SmoothTrajectory tr = integrate_smooth_disk(*s, x0, vel, T, o);
      auto invariant = [&](const SmoothSample& q) {
        return o.mass * (q.position.x * q.velocity.y - q.position.y * q.velocity.x) +
               o.spin_momentum * s->normal(q.position).z;
      };
      auto energy = [&](const SmoothSample& q) { return 0.5 * norm2(q.velocity) - dot(o.gravity, q.position); };
      const double J0 = invariant(tr.samples.front()), E0 = energy(tr.samples.front());
      double size = s->scale();
      for (const auto& q : tr.samples) size = std::max(size, norm(q.position));
      const double scale_j = o.mass * size * 2 + std::abs(o.spin_momentum);
      const double scale_e = 0.125 + 0.3 * size;
      for (const auto& q : tr.samples) {
        EXPECT_NEAR(invariant(q), J0, 1e-9 * scale_j) << "t = " << q.t;
        EXPECT_NEAR(energy(q), E0, 1e-12 * scale_e) << "t = " << q.t;  // enforced by projection
        EXPECT_LT(std::abs(s->distance(q.position)), 1e-12 * size);
      }
    }
  }
}

// Surfaces without rotational symmetry (ellipsoid, saddle): with projection switched
// off, the drift off the surface and of the energy measure the stepper alone.
TEST(SurfaceIntegrator, UnprojectedDriftIsSmallOnEverySurface) {
  for (const std::string spec : {"ellipsoid", "ellipsoid:a=3,b=1,c=0.5", "saddle", "torus", "catenoid"}) {
    SCOPED_TRACE(spec);
    const auto s = parse_surface(spec);
    const ParameterDomain d = s->domain();
    const double u = d.u_min + 0.4 * (d.u_max - d.u_min), v = d.v_min + 0.55 * (d.v_max - d.v_min);
    SmoothDiskOptions o;
    o.spin_momentum = 0.7;
    o.project = false;
    o.sample_dt = 0.5;
    const Vec3 vel = 0.5 * normalized(s->point_du(u, v) + 0.5 * s->point_dv(u, v));
    const SmoothTrajectory tr = integrate_smooth_disk(*s, s->point(u, v), vel, 2.0, o);
    for (const auto& q : tr.samples) {
      // Local error 1e-12 per step, a few hundred steps: 1e-9.
      EXPECT_LT(std::abs(s->distance(q.position)), 1e-9 * s->scale()) << q.t;
      EXPECT_NEAR(norm(q.velocity), 0.5, 1e-9) << q.t;
    }
  }
}

TEST(SurfaceIntegrator, BadInputsThrow) {
  Sphere sphere(1);
  SmoothDiskOptions o;
  EXPECT_THROW(integrate_smooth_disk(sphere, {1, 0, 0}, {0, 0, 0}, 1, o), InputError);
  EXPECT_THROW(integrate_smooth_disk(sphere, {1, 0, 0}, {1, 0, 0}, 1, o), InputError);  // normal only
  EXPECT_THROW(integrate_smooth_disk(sphere, {1, 0, 0}, {0, 1, 0}, -1, o), InputError);
  EXPECT_THROW(integrate_smooth_disk(sphere, {1, 0, 0}, {0, 1, 0}, NAN, o), InputError);
  o.mass = 0;
  EXPECT_THROW(integrate_smooth_disk(sphere, {1, 0, 0}, {0, 1, 0}, 1, o), InputError);
}

}  // namespace
}  // namespace gg
