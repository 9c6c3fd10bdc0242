// The heavy symmetric top (docs/model.md sections 1 and 7): quadrature against rigid-body
// integration, the fast-top limit, the exact disk-on-sphere mapping, and turning points
// from samples.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "smooth/top.h"

namespace {

using gg::LagrangeTop;

struct NamedTop {
  std::string kind;
  LagrangeTop top;
};

// The three kinds of top of issue 6, each hand-picked once and then in random variants
// (fixed seed): fast (omega3 large, small nutation), looping (phi' changes sign), and
// cusps (starts at rest in theta and phi: phidot0 = thetadot0 = 0).
std::vector<NamedTop> tops() {
  std::vector<NamedTop> out;
  out.push_back({"fast", {1.0, 0.5, 1.0, 1.0, 9.81, 60.0, 0.8, 0.0, 0.2, 0.5}});
  out.push_back({"looping", {1.0, 0.8, 1.0, 0.5, 9.81, 12.0, 0.9, 0.0, -1.5, 0.0}});
  out.push_back({"cusp", {1.0, 0.6, 1.0, 1.0, 9.81, 15.0, 0.7, 0.0, 0.0, 0.0}});
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < 3; ++i) {
    LagrangeTop t{0.5 + U(rng), 0.3 + U(rng), 0.5 + U(rng), 0.5 + U(rng), 9.81, 30.0 + 40.0 * U(rng),
                  0.4 + 1.5 * U(rng), 2.0 * std::numbers::pi * U(rng), 0.0, 0.0};
    LagrangeTop fast = t;
    fast.phidot0 = 0.5 * (U(rng) - 0.5);
    fast.thetadot0 = U(rng) - 0.5;
    out.push_back({"fast-random", fast});
    LagrangeTop cusp = t;
    out.push_back({"cusp-random", cusp});
    LagrangeTop looping = t;
    looping.omega3 = 8.0 + 4.0 * U(rng);
    // phi' opposite to the gravitational precession, large enough to loop
    looping.phidot0 = -(0.8 + U(rng));
    out.push_back({"looping-random", looping});
  }
  return out;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(Top, QuadratureMatchesRigidBodyIntegration) {
  for (const auto& [kind, top] : tops()) {
    SCOPED_TRACE(kind);
    const auto q = gg::top_quadrature(top);
    ASSERT_LT(q.u1, q.u2);
    ASSERT_GE(q.u1, -1.0);
    ASSERT_LE(q.u2, 1.0);
    const double T = q.summary.nutation_period;
    const auto r = gg::integrate_top_euler(top, 6.3 * T, {1e-13, T / 50.0});
    ASSERT_GE(r.theta_maxima.size(), 5u);
    ASSERT_GE(r.theta_minima.size(), 5u);
    // rtol 1e-13 per step over ~10^3..10^4 steps: the drift stays below ~1e-10, so 1e-8
    // (the bar) has two digits of margin.
    for (const auto& m : r.theta_maxima) EXPECT_NEAR(m.theta, q.summary.theta_max, 1e-8);
    for (const auto& m : r.theta_minima) EXPECT_NEAR(m.theta, q.summary.theta_min, 1e-8);
    EXPECT_LT(rel(r.summary.nutation_period, T), 1e-8);
    EXPECT_LT(rel(r.summary.mean_precession_rate, q.summary.mean_precession_rate), 1e-8);
    EXPECT_LT(r.max_energy_error, 1e-10);
    EXPECT_LT(r.max_p_phi_error, 1e-10);
    // the looping tops do loop: phi' takes both signs
    double lo = 1e300, hi = -1e300;
    for (const auto& s : r.samples) lo = std::min(lo, s.phidot), hi = std::max(hi, s.phidot);
    if (kind.starts_with("looping")) {
      EXPECT_LT(lo, 0.0);
      EXPECT_GT(hi, 0.0);
    }
    if (kind.starts_with("cusp")) EXPECT_NEAR(q.summary.theta_min, top.theta0, 1e-14);
  }
}

TEST(Top, FastTopPrecessionTendsToMglOverI3Omega3) {
  // Starting at rest (cusps), the mean precession is M g l / (I3 w3) (1 + O(1 / w3^2)):
  // the relative deviation must fall by ~4 per doubling of w3.
  LagrangeTop top{1.0, 0.6, 1.0, 1.0, 9.81, 20.0, 0.7, 0.0, 0.0, 0.0};
  double previous = 0.0;
  for (double w : {20.0, 40.0, 80.0, 160.0, 320.0}) {
    top.omega3 = w;
    const auto q = gg::top_quadrature(top);
    const double limit = top.mass * top.gravity * top.length / (top.I3 * w);
    const double deviation = std::abs(q.summary.mean_precession_rate / limit - 1.0);
    if (previous > 0.0) {
      EXPECT_GT(previous / deviation, 3.5) << "w3 = " << w;
      EXPECT_LT(previous / deviation, 4.5) << "w3 = " << w;
    }
    previous = deviation;
  }
  EXPECT_LT(previous, 1e-3);
}

TEST(Top, DiskOnSphereReproducesTheTopAxis) {
  for (const auto& [kind, top] : tops()) {
    SCOPED_TRACE(kind);
    const auto q = gg::top_quadrature(top);
    const double T = q.summary.nutation_period;
    const gg::TopIntegrationOptions options{1e-13, T / 20.0};
    const auto rigid = gg::integrate_top_euler(top, 5.0 * T, options);
    const gg::TopDisk disk = gg::top_as_disk(top);
    EXPECT_NEAR(disk.radius, top.I1 / (top.mass * top.length), 1e-15 * disk.radius);
    const auto path = gg::integrate_disk_on_sphere(disk, 5.0 * T, options);
    ASSERT_EQ(path.size(), rigid.samples.size());
    double max_axis_error = 0.0, max_energy_error = 0.0, max_p_phi_error = 0.0;
    const double E0 = top.energy(), p0 = top.p_phi();
    for (std::size_t i = 0; i < path.size(); ++i) {
      ASSERT_DOUBLE_EQ(path[i].t, rigid.samples[i].t);
      const gg::Vec3 e = gg::top_axis(rigid.samples[i].theta, rigid.samples[i].phi);
      max_axis_error = std::max(max_axis_error, gg::norm(path[i].position / disk.radius - e));
      // disk energy m|v|^2/2 + m g z is the top's energy; m (x cross v)_z + L z / R its p_phi
      const auto& x = path[i].position;
      const auto& v = path[i].velocity;
      const double E = 0.5 * disk.mass * gg::dot(v, v) + disk.mass * disk.gravity * x.z;
      const double p = disk.mass * gg::cross(x, v).z + disk.spin_momentum * x.z / disk.radius;
      max_energy_error = std::max(max_energy_error, std::abs(E - E0) / (std::abs(E0) + top.mass * top.gravity * top.length));
      max_p_phi_error = std::max(max_p_phi_error, std::abs(p - p0) / (std::abs(p0) + top.I3 * std::abs(top.omega3)));
    }
    // The mapping is exact: only the two integrators' errors (rtol 1e-13) separate them.
    EXPECT_LT(max_axis_error, 1e-8);
    EXPECT_LT(max_energy_error, 1e-10);
    EXPECT_LT(max_p_phi_error, 1e-10);
  }
}

TEST(Top, TurningPointsFromSamplesConvergeToQuadrature) {
  for (const auto& [kind, top] : tops()) {
    SCOPED_TRACE(kind);
    const auto q = gg::top_quadrature(top);
    const double T = q.summary.nutation_period;
    double previous_error = 0.0;
    for (int per_period : {100, 400}) {
      // a sample spacing incommensurate with the period, so that the samples do not sit on
      // the turning points (t = 0 is one for the cusp and looping tops)
      const auto r = gg::integrate_top_euler(top, 6.3 * T, {1e-13, T / (per_period + 0.37)});
      std::vector<double> t, theta, phi;
      for (const auto& s : r.samples) {
        t.push_back(s.t);
        theta.push_back(s.theta);
        // wrapped into (-pi, pi] as a mesh walk would report it
        phi.push_back(std::remainder(s.phi, 2.0 * std::numbers::pi));
      }
      const auto tp = gg::top_motion_from_samples(t, theta, phi);
      const double error = std::max({std::abs(tp.summary.theta_min - q.summary.theta_min),
                                     std::abs(tp.summary.theta_max - q.summary.theta_max),
                                     rel(tp.summary.nutation_period, T),
                                     rel(tp.summary.mean_precession_rate, q.summary.mean_precession_rate)});
      // A parabola through 3 samples spacing h: observed errors theta ~h^4, period and
      // precession ~h^3 (averaged over the maxima), with a scatter from where the samples
      // fall. At 100 samples per period the worst of the four
      // errors is below 1e-5 (observed <= 1.6e-6); two halvings must gain >= 6 (observed
      // 8..600).
      if (per_period == 100) EXPECT_LT(error, 1e-5);
      if (per_period == 400) EXPECT_GT(previous_error / error, 6.0);
      if (per_period == 100) previous_error = error;
    }
  }
}

TEST(Top, QuadratureTrackMatchesRigidBody) {
  // theta(t), phi(t) from the quadrature alone against the ODE, at a few track points
  // over 3 periods: both are exact to ~1e-12 here, 1e-9 leaves margin for the ODE's drift.
  for (const auto& [kind, top] : tops()) {
    SCOPED_TRACE(kind);
    const double T = gg::top_quadrature(top).summary.nutation_period;
    const auto track = gg::top_quadrature_track(top, 3.0 * T, 64);
    ASSERT_GT(track.size(), 150u);
    EXPECT_EQ(track.front().t, 0.0);
    EXPECT_NEAR(track.front().theta, top.theta0, 1e-13);
    for (std::size_t i = 7; i < track.size(); i += 29) {
      const auto r = gg::integrate_top_euler(top, track[i].t);
      const auto& end = r.samples.back();
      EXPECT_NEAR(end.t, track[i].t, 1e-15 * track[i].t);
      EXPECT_NEAR(end.theta, track[i].theta, 1e-9) << i;
      EXPECT_NEAR(end.phi, track[i].phi, 1e-9) << i;
    }
  }
}

TEST(Top, FreeTopAndMirrorSymmetry) {
  // Without gravity the axis turns uniformly about the fixed angular momentum H at the
  // rate |H| / I1, so theta(t) has period 2 pi I1 / |H| = 2 pi / sqrt(e'^2 + a^2) (a =
  // I3 w3 / I1): the quadrature must give it to rounding (1e-12 relative).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    LagrangeTop top{0.5 + U(rng), 0.3 + U(rng), 1.0, 1.0, 0.0, 10.0 * (U(rng) - 0.5), 0.3 + 2.0 * U(rng),
                    0.0, 2.0 * (U(rng) - 0.5), 2.0 * (U(rng) - 0.5)};
    const double a = top.I3 * top.omega3 / top.I1, s = std::sin(top.theta0);
    const double edot2 = top.thetadot0 * top.thetadot0 + top.phidot0 * top.phidot0 * s * s;
    const auto q = gg::top_quadrature(top);
    EXPECT_NEAR(q.summary.nutation_period, 2.0 * std::numbers::pi / std::sqrt(edot2 + a * a),
                1e-12 * q.summary.nutation_period)
        << i;
    // Mirror (y -> -y): omega3, phidot0 -> -omega3, -phidot0 gives the same theta and the
    // opposite precession, exactly.
    top.gravity = 9.81;
    if (std::abs(top.omega3) < 1.0) continue;
    LagrangeTop mirror = top;
    mirror.omega3 = -top.omega3;
    mirror.phidot0 = -top.phidot0;
    const auto q1 = gg::top_quadrature(top), q2 = gg::top_quadrature(mirror);
    EXPECT_DOUBLE_EQ(q1.summary.theta_min, q2.summary.theta_min);
    EXPECT_DOUBLE_EQ(q1.summary.nutation_period, q2.summary.nutation_period);
    EXPECT_DOUBLE_EQ(q1.summary.mean_precession_rate, -q2.summary.mean_precession_rate);
  }
}

TEST(Top, BadInputsAreNamed) {
  auto expect_message = [](LagrangeTop top, const std::string& word) {
    try {
      (void)gg::top_quadrature(top);
      ADD_FAILURE() << "no error for " << word;
    } catch (const gg::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  const LagrangeTop good{1.0, 0.6, 1.0, 1.0, 9.81, 15.0, 0.7, 0.0, 0.0, 0.0};
  auto with = [&](auto change) { LagrangeTop t = good; change(t); return t; };
  expect_message(with([](LagrangeTop& t) { t.I1 = 0.0; }), "I1");
  expect_message(with([](LagrangeTop& t) { t.I3 = -1.0; }), "I3");
  expect_message(with([](LagrangeTop& t) { t.mass = NAN; }), "mass");
  expect_message(with([](LagrangeTop& t) { t.length = 0.0; }), "length");
  expect_message(with([](LagrangeTop& t) { t.gravity = -1.0; }), "gravity");
  expect_message(with([](LagrangeTop& t) { t.theta0 = 0.0; }), "theta0");
  expect_message(with([](LagrangeTop& t) { t.theta0 = std::numbers::pi; }), "theta0");
  expect_message(with([](LagrangeTop& t) { t.omega3 = INFINITY; }), "omega3");
  // p_phi = I3 w3: the axis reaches the upward vertical
  expect_message(with([](LagrangeTop& t) {
                   const double s = std::sin(t.theta0);
                   t.phidot0 = t.I3 * t.omega3 * (1.0 - std::cos(t.theta0)) / (t.I1 * s * s);
                 }),
                 "vertical");
  // steady precession: theta' = 0 and the slow-precession root of the cubic
  expect_message(with([](LagrangeTop& t) {
                   const double a = t.I3 * t.omega3 / t.I1, beta = 2.0 * t.mass * t.gravity * t.length / t.I1;
                   const double u0 = std::cos(t.theta0);
                   t.phidot0 = (a - std::sqrt(a * a - 2.0 * u0 * beta)) / (2.0 * u0);
                 }),
                 "steady precession");
  EXPECT_THROW((void)gg::integrate_top_euler(good, -1.0), gg::InputError);
  EXPECT_THROW((void)gg::top_motion_from_samples({0.0, 1.0}, {0.1, 0.2}, {0.0}), gg::InputError);
  EXPECT_THROW((void)gg::top_motion_from_samples({0.0, 1.0, 2.0}, {0.1, 0.2, 0.3}, {0.0, 0.0, 0.0}), gg::InputError);
}

}  // namespace
