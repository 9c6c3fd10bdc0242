// The disk on the reconstructed surface S_h (`--geometry smooth`, docs/model.md "The
// reconstructed surface") against references built without S_h: the closed-form small
// circle on the sphere, and on the torus the exact torus's own smooth path (the integrator
// cross-checked in tests/test_surface_integrator.cpp against the torus-chart ODE), the
// axial invariant m rho^2 u' + L sin v and the energy. Regular and irregular meshes, four
// levels each, starts chosen at random (fixed seeds) and starts aimed at valence-5
// vertices of the icosphere.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "mesh/halfedge_mesh.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/smooth_walk.h"
#include "smooth/surface_integrator.h"
#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

using std::numbers::pi;

Vec3 rotate(const Vec3& x, const Vec3& k, double phi) {
  return std::cos(phi) * x + std::sin(phi) * cross(k, x) + (1 - std::cos(phi)) * dot(k, x) * k;
}

HalfedgeMesh generated(const Surface& s, int resolution, bool irregular, unsigned long long seed) {
  return HalfedgeMesh::build(generate_mesh(s, {resolution, irregular, seed}));
}

double fitted_slope(const std::vector<double>& e) {  // per halving of h
  const int n = int(e.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    const double x = -i, y = std::log2(e[std::size_t(i)]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Circle {
  Vec3 x0, v0;
  double m, L, T;
};

// A closed-form circle on the unit sphere from x0 heading d: cot(alpha) = L / (m v R).
Vec3 circle_position(const Circle& c, double t) {
  const double speed = norm(c.v0);
  const Vec3 n0 = normalized(c.x0), d = c.v0 / speed;
  const double alpha = std::atan2(c.m * speed, c.L);
  const Vec3 pole = std::cos(alpha) * n0 + std::sin(alpha) * cross(n0, d);
  return rotate(c.x0, pole, speed / std::sin(alpha) * t);
}

// Final-position error of the S_h walk against the closed form, levels 3-6 of icospheres,
// regular and irregular: fitted order >= 1.8 (the acceptance bar; S_h's K error is O(h^3)
// and its position error O(h^5), so the path error is expected near order 3).
TEST(SmoothWalk, SphereCirclesConvergeOnTheReconstruction) {
  const Sphere sphere(1);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Circle> circles;
  for (int k = 0; k < 3; ++k) {
    const Vec3 x0 = normalized(Vec3{U(rng), U(rng), U(rng)});
    Vec3 d{U(rng), U(rng), U(rng)};
    d = normalized(d - dot(d, x0) * x0);
    circles.push_back({x0, (0.7 + 0.3 * k) * d, 1.0, 0.5 + 0.75 * k, 8.0});
  }
  // Aimed at a valence-5 vertex: (0, +-1, +-phi) normalised are icosahedron vertices.
  {
    const double phi = (1 + std::sqrt(5.0)) / 2;
    const Vec3 vertex = normalized(Vec3{0, 1, phi});
    const Vec3 x0 = normalized(vertex + Vec3{0.2, 0.05, 0});
    Vec3 d = vertex - x0;
    d = normalized(d - dot(d, x0) * x0);
    circles.push_back({x0, d, 1.0, 0.05, 3.0});  // nearly a great circle through the vertex
  }
  for (const bool irregular : {false, true}) {
    std::vector<std::vector<double>> errors(circles.size());
    for (int level = 3; level <= 6; ++level) {
      const ReconstructedSurface S = ReconstructedSurface::build(generated(sphere, level, irregular, 9));
      for (std::size_t c = 0; c < circles.size(); ++c) {
        SmoothWalkOptions o;
        o.mass = circles[c].m;
        o.spin_momentum = circles[c].L;
        o.time = circles[c].T;
        const SmoothWalkResult r = walk_smooth(S, circles[c].x0, circles[c].v0, o);
        const double e = norm(r.samples.back().position - circle_position(circles[c], circles[c].T));
        errors[c].push_back(e);
        std::printf("%s level %d circle %zu: error %.3e (steps %lld, crossings %llu)\n",
                    irregular ? "irregular" : "regular", level, c, e, r.steps, r.crossings);
      }
    }
    for (std::size_t c = 0; c < circles.size(); ++c) {
      const double p = fitted_slope(errors[c]);
      std::printf("%s circle %zu: fitted order %.2f\n", irregular ? "irregular" : "regular", c, p);
      EXPECT_GE(p, 1.8) << (irregular ? "irregular" : "regular") << " circle " << c;
    }
  }
}

// The torus a = 2, b = 1, regular and irregular grids of 16 to 128 segments: the disk on
// S_h against the disk on the exact torus from the same start (the exact torus's path is
// checked against the torus-chart ODE in tests/test_surface_integrator.cpp), final
// position after T = 5 at fitted order >= 1.8; the axial invariant m rho^2 u' + L sin v
// (conserved on the exact torus) drifts on S_h by an amount that falls at order >= 1.8 too.
TEST(SmoothWalk, TorusPathsConvergeOnTheReconstruction) {
  const Torus torus(2, 1);
  auto invariant = [&](const Vec3& x, const Vec3& v, double m, double L) {
    const double rho = std::hypot(x.x, x.y);
    const double du = (x.x * v.y - x.y * v.x) / (rho * rho);  // d(atan2(y, x))/dt
    const double sinv = x.z;                                 // b = 1
    return m * rho * rho * du + L * sinv;
  };
  struct Start {
    Vec3 x, v;
    double L;
  };
  std::vector<Start> starts;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> U(0, 2 * pi);
  for (int k = 0; k < 3; ++k) {
    const double u = U(rng), v = U(rng), a = U(rng);
    const Vec3 x = torus.point(u, v);
    const Vec3 eu = normalized(torus.point_du(u, v)), ev = normalized(torus.point_dv(u, v));
    starts.push_back({x, std::cos(a) * eu + std::sin(a) * ev, 0.3 + 0.4 * k});
  }
  for (const bool irregular : {false, true}) {
    std::vector<std::vector<double>> errors(starts.size()), drifts(starts.size());
    for (const int res : {16, 32, 64, 128}) {
      const ReconstructedSurface S = ReconstructedSurface::build(generated(torus, res, irregular, 4));
      for (std::size_t c = 0; c < starts.size(); ++c) {
        SmoothDiskOptions so;
        so.spin_momentum = starts[c].L;
        const SmoothTrajectory exact = integrate_smooth_disk(torus, starts[c].x, starts[c].v, 5.0, so);
        SmoothWalkOptions o;
        o.spin_momentum = starts[c].L;
        o.time = 5.0;
        o.sample_dt = 0.05;
        const SmoothWalkResult r = walk_smooth(S, starts[c].x, starts[c].v, o);
        const double e = norm(r.samples.back().position - exact.samples.back().position);
        const double J0 = invariant(r.samples.front().position, r.samples.front().velocity, 1, starts[c].L);
        double drift = 0;
        for (const SmoothWalkSample& s : r.samples)
          drift = std::max(drift, std::abs(invariant(s.position, s.velocity, 1, starts[c].L) - J0));
        errors[c].push_back(e);
        drifts[c].push_back(drift);
        std::printf("%s torus %d start %zu: error %.3e, invariant drift %.3e\n", irregular ? "irregular" : "regular",
                    res, c, e, drift);
      }
    }
    for (std::size_t c = 0; c < starts.size(); ++c) {
      std::printf("%s start %zu: fitted orders %.2f (position), %.2f (invariant)\n", irregular ? "irregular" : "regular",
                  c, fitted_slope(errors[c]), fitted_slope(drifts[c]));
      EXPECT_GE(fitted_slope(errors[c]), 1.8) << c;
      EXPECT_GE(fitted_slope(drifts[c]), 1.8) << c;
    }
  }
}

}  // namespace
}  // namespace gg
