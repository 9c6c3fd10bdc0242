// Lagrange's top from a mesh (docs/model.md section 1; issue 7): the disk walked on icospheres
// of levels 3..6 against the quadrature, for a fast, a looping and a cusped top.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "studies/top_study.h"

namespace {

struct Case {
  const char* kind;
  gg::LagrangeTop top;
  double time;  // ~6 nutation periods
};
const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"fast", {1.0, 0.5, 1.0, 1.0, 9.81, 60.0, 0.8, 0.0, 0.2, 0.5}, 1.5},
      {"looping", {1.0, 0.8, 1.0, 0.5, 9.81, 12.0, 0.9, 0.0, -1.5, 0.0}, 4.0},
      {"cusp", {1.0, 0.6, 1.0, 1.0, 9.81, 15.0, 0.7, 0.0, 0.0, 0.0}, 5.0},
  };
  return c;
}

TEST(TopStudy, MeshApproachesQuadratureUnderRefinement) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.kind);
    double error_level3 = 0.0;
    for (int level = 3; level <= 6; ++level) {
      gg::TopStudyOptions o;
      o.top = c.top;
      o.time = c.time;
      o.resolution = level;
      const auto r = gg::run_top_study(o);
      const auto& q = r.quadrature.summary;
      // rigid body against quadrature: both exact to ~1e-12 (tests/test_top.cpp)
      EXPECT_NEAR(r.rigid_body.theta_max, q.theta_max, 1e-8);
      EXPECT_NEAR(r.rigid_body.mean_precession_rate, q.mean_precession_rate, 1e-8 * std::abs(q.mean_precession_rate));
      const double d_min = std::abs(r.mesh.theta_min - q.theta_min);
      const double d_max = std::abs(r.mesh.theta_max - q.theta_max);
      const double d_T = std::abs(r.mesh.nutation_period / q.nutation_period - 1.0);
      const double d_rate = std::abs(r.mesh.mean_precession_rate / q.mean_precession_rate - 1.0);
      std::printf("[ top %-7s level %d faces %7llu ] |dtheta_min| %.2e |dtheta_max| %.2e dT/T %.2e drate/rate %.2e\n",
                  c.kind, level, static_cast<unsigned long long>(r.faces), d_min, d_max, d_T, d_rate);
      const double worst = std::max({d_min, d_max, d_T, d_rate});
      if (level == 3) error_level3 = worst;
      if (level == 6) {
        // Issue 7 acceptance: within 1e-3 rad and 1 % at level 6 (observed <= 7.3e-4 rad,
        // <= 2.7e-4 relative); and clearly better than level 3 (observed 13x..150x).
        EXPECT_LT(d_min, 1e-3);
        EXPECT_LT(d_max, 1e-3);
        EXPECT_LT(d_T, 1e-2);
        EXPECT_LT(d_rate, 1e-2);
        EXPECT_LT(worst, error_level3 / 5.0);
      }
      // the walk conserves the energy of the disk on the mesh (docs/model.md section 6)
      EXPECT_LT(r.max_relative_energy_error, 1e-9);
      // The disk's final centre is where the rigid top's axis pierces the sphere at T: a
      // check of the whole path, position and phase (|x| ~ R alone cannot fail on an
      // icosphere). Measured: within 2e-2 R at level 3 and 2e-3 R at level 6.
      const double th = r.rigid_body_track.theta.back(), ph = r.rigid_body_track.phi.back();
      const gg::Vec3 axis{std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)};
      const double miss = gg::norm(r.mesh_final_position - r.disk.radius * axis) / r.disk.radius;
      std::printf("[ top %-7s level %d ] final centre off the rigid top's axis by %.2e R\n", c.kind, level, miss);
      EXPECT_LT(miss, level >= 6 ? 5e-3 : 5e-2);
    }
  }
}

// The top on the reconstructed surface of a level-5 icosphere (20,480 faces), --geometry
// smooth: theta_min and theta_max within 1e-5 rad of the quadrature and the precession
// rate within 1e-4 relative (the acceptance of the reconstruction), for the same three
// tops; the mesh walk at level 5 misses these by 1e-4 to 5e-3. Measured: <= 4.1e-6 rad
// and <= 3.6e-6 relative.
TEST(TopStudy, SmoothGeometryOnTheReconstructionOfALevel5Icosphere) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.kind);
    gg::TopStudyOptions o;
    o.top = c.top;
    o.time = c.time;
    o.resolution = 5;
    o.smooth_geometry = true;
    const auto r = gg::run_top_study(o);
    const auto& q = r.quadrature.summary;
    const double d_min = std::abs(r.mesh.theta_min - q.theta_min), d_max = std::abs(r.mesh.theta_max - q.theta_max);
    const double d_rate = std::abs(r.mesh.mean_precession_rate / q.mean_precession_rate - 1.0);
    const double d_T = std::abs(r.mesh.nutation_period / q.nutation_period - 1.0);
    std::printf("[ top %-7s smooth level 5 ] |dtheta_min| %.2e |dtheta_max| %.2e dT/T %.2e drate/rate %.2e (%lld steps)\n",
                c.kind, d_min, d_max, d_T, d_rate, r.smooth_steps);
    EXPECT_LT(d_min, 1e-5);
    EXPECT_LT(d_max, 1e-5);
    EXPECT_LT(d_rate, 1e-4);
    EXPECT_LT(d_T, 1e-4);
    EXPECT_EQ(r.stop_reason, "time_limit");
    // The precession's sign is the quadrature's (a flipped L would precess backwards).
    EXPECT_GT(r.mesh.mean_precession_rate * q.mean_precession_rate, 0.0);
    EXPECT_LT(r.max_relative_energy_error, 1e-9);
  }
}

TEST(TopStudy, BadInputs) {
  gg::TopStudyOptions o;
  o.top = cases()[2].top;
  o.time = 0.0;
  EXPECT_THROW(gg::run_top_study(o), gg::InputError);  // no time
  o.time = 0.5;  // less than one nutation period: not two maxima
  EXPECT_THROW(gg::run_top_study(o), gg::InputError);
  o.time = 5.0;
  o.resolution = 99;
  EXPECT_THROW(gg::run_top_study(o), gg::UsageError);
  o.resolution = 3;
  o.top.I3 = 0.0;
  EXPECT_THROW(gg::run_top_study(o), gg::InputError);
}

}  // namespace
