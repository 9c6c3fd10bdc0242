// fit_jet (reconstruction/jet_fit.h), each test a property over many seeded inputs:
//  1. exactness on polynomial height functions of degree <= d in their own (random) frame:
//     K, H, k1, k2, principal directions, the normal and every sample reproduced;
//  2. convergence on a sphere, a torus and an ellipsoid with a tilted frame normal:
//     |K_fit - K| falls like s^(d-1), principal directions converge on the torus;
//  3. agreement with CGAL's Monge_via_jet_fitting on the same point sets;
//  4. degenerate input: too few points, collinear points, NaN, never NaN out;
// plus the block folding beyond kJetFitBlockRows points, the two vector code paths agreeing
// to the last bit, and no allocation per call.
//
// CGAL's fitter is used as jets.cpp builds it, with its Eigen support (CGAL_EIGEN3_ENABLED
// and Eigen's include path, set for this target in tests/CMakeLists.txt): Eigen_svd for the
// least squares and Eigen's eigen-solver for the PCA. Without that support CGAL falls back
// to its own Jacobi iteration with a 1e-5 tolerance, whose PCA normal is off by ~1e-6 rad.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <vector>

// CGAL with its Eigen support (CGAL_EIGEN3_ENABLED, Eigen's include path: see the
// CMakeLists.txt), as src/reconstruction/jets.cpp is built.
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include "reconstruction/jet_fit.h"
#include "surfaces/analytic_surfaces.h"

// --- allocation counter (replaces the global operator new of this executable) ------------
namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpragmas"
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // our new is malloc
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace gg {
namespace {

constexpr double kPi = 3.14159265358979323846;

// --- CGAL's fitter ------------------------------------------------------------------------
using Kernel = CGAL::Simple_cartesian<double>;
using Monge = CGAL::Monge_via_jet_fitting<Kernel>;  // CGAL::Eigen_svd

Vec3 to_vec(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

struct CgalFit {
  double k1 = 0, k2 = 0;  // in OUR sign convention, k1 >= k2
  Vec3 dir1, dir2, normal, pca_normal;
  double condition = 0;
};

// CGAL's jet of degree d (Monge degree d), oriented along `given`; curvatures converted
// to our sign: ours = -CGAL's, so our k1 is minus CGAL's k2 (and its minimal direction).
CgalFit cgal_fit(const std::vector<Vec3>& pts, int d, const Vec3& given) {
  std::vector<Kernel::Point_3> P;
  P.reserve(pts.size());
  for (const Vec3& p : pts) P.emplace_back(p.x, p.y, p.z);
  Monge fitting;
  Monge::Monge_form m = fitting(P.begin(), P.end(), std::size_t(d), std::size_t(d));
  m.comply_wrt_given_normal(Kernel::Vector_3(given.x, given.y, given.z));
  CgalFit r;
  r.k1 = -m.coefficients()[1];
  r.k2 = -m.coefficients()[0];
  r.dir1 = to_vec(m.minimal_principal_direction());
  r.dir2 = to_vec(m.maximal_principal_direction());
  r.normal = to_vec(m.normal_direction());
  r.pca_normal = to_vec(fitting.pca_basis(2).second);
  r.condition = fitting.condition_number();
  return r;
}

// --- random frames and polynomials ----------------------------------------------------------
struct Frame {
  Vec3 e1, e2, e3;
};

Vec3 gaussian_vec(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  return {N(rng), N(rng), N(rng)};
}

Frame random_frame(std::mt19937_64& rng) {
  Frame f;
  f.e3 = normalized(gaussian_vec(rng));
  const Vec3 b = gaussian_vec(rng);
  f.e1 = normalized(b - dot(b, f.e3) * f.e3);
  f.e2 = cross(f.e3, f.e1);
  return f;
}

double uniform(std::mt19937_64& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

// h(u, v) = sum a_ij u^i v^j, coefficient order as JetFit::c.
struct Poly {
  std::array<double, 15> a{};
  int degree = 0;
  double operator()(double u, double v) const {
    double s = 0;
    int idx = 0;
    for (int k = 0; k <= degree; ++k)
      for (int j = 0; j <= k; ++j, ++idx) {
        double m = 1;
        for (int t = 0; t < k - j; ++t) m *= u;
        for (int t = 0; t < j; ++t) m *= v;
        s += a[idx] * m;
      }
    return s;
  }
};

// Closed form at (0, 0) in the polynomial's own frame, normal +e3 (sign = +1) or -e3
// (sign = -1): H = -((1 + g2^2) huu - 2 g1 g2 huv + (1 + g1^2) hvv) / (2 W^(3/2)),
// K = (huu hvv - huv^2) / W^2, W = 1 + |g|^2, and the principal direction of k1 as the
// null vector of II + k1 I (II = Hs / sqrt W): (S - k) a = 0 <=> (II + k I) a = 0.
struct Exact {
  double K, H, k1, k2;
  Vec3 normal, dir1;
};

Exact exact_curvature(const Poly& P, const Frame& f, double sign) {
  const double g1 = P.a[1], g2 = P.a[2], huu = 2 * P.a[3], huv = P.a[4], hvv = 2 * P.a[5];
  const double W = 1 + g1 * g1 + g2 * g2;
  Exact e;
  e.K = (huu * hvv - huv * huv) / (W * W);
  e.H = -sign * ((1 + g2 * g2) * huu - 2 * g1 * g2 * huv + (1 + g1 * g1) * hvv) / (2 * W * std::sqrt(W));
  const double disc = std::sqrt(std::max(0.0, e.H * e.H - e.K));
  e.k1 = e.H + disc;
  e.k2 = e.H - disc;
  e.normal = sign * normalized(f.e3 - g1 * f.e1 - g2 * f.e2);
  // II w.r.t. the normal sign * N: sign * Hs / sqrt W; I = Id + g g^T.
  const double s = sign / std::sqrt(W);
  const double q00 = s * huu + e.k1 * (1 + g1 * g1), q01 = s * huv + e.k1 * g1 * g2,
               q11 = s * hvv + e.k1 * (1 + g2 * g2);
  double a0, a1;
  if (std::hypot(q00, q01) >= std::hypot(q01, q11)) {
    a0 = -q01;
    a1 = q00;
  } else {
    a0 = q11;
    a1 = -q01;
  }
  e.dir1 = normalized(a0 * (f.e1 + g1 * f.e3) + a1 * (f.e2 + g2 * f.e3));
  return e;
}

// A random polynomial of degree d at scale r: constant ~ r, linear terms up to 0.7 (tilts
// up to 45 degrees), degree-k terms ~ 1 / r^(k-1) (curvatures ~ 1 / r).
Poly random_poly(std::mt19937_64& rng, int d, double r, bool even_only = false) {
  Poly P;
  P.degree = d;
  int idx = 0;
  for (int k = 0; k <= d; ++k)
    for (int j = 0; j <= k; ++j, ++idx) {
      double x = k == 0 ? uniform(rng, -1, 1) * r : k == 1 ? uniform(rng, -0.7, 0.7)
                                                             : uniform(rng, -1, 1) / std::pow(r, k - 1);
      if (even_only && k % 2 == 1) x = 0;
      P.a[idx] = x;
    }
  return P;
}

// The vertex (u = v = 0) first, then n points uniform in the disk of radius r.
std::vector<Vec3> sample_poly(std::mt19937_64& rng, const Poly& P, const Frame& f, const Vec3& o, double r, int n) {
  std::vector<Vec3> pts;
  pts.push_back(o + P(0, 0) * f.e3);
  for (int i = 0; i < n; ++i) {
    const double rho = r * std::sqrt(uniform(rng, 0, 1)), th = uniform(rng, 0, 2 * kPi);
    const double u = rho * std::cos(th), v = rho * std::sin(th);
    pts.push_back(o + u * f.e1 + v * f.e2 + P(u, v) * f.e3);
  }
  return pts;
}

// The vertex, then n centrally symmetric pairs +-(u, v) (for an even polynomial the
// covariance then has e3 as an eigenvector: CGAL's PCA frame is the polynomial's own).
std::vector<Vec3> sample_poly_symmetric(std::mt19937_64& rng, const Poly& P, const Frame& f, const Vec3& o, double r,
                                        int pairs) {
  std::vector<Vec3> pts;
  pts.push_back(o + P(0, 0) * f.e3);
  for (int i = 0; i < pairs; ++i) {
    const double rho = r * std::sqrt(uniform(rng, 0.05, 1)), th = uniform(rng, 0, 2 * kPi);
    const double u = rho * std::cos(th), v = rho * std::sin(th);
    pts.push_back(o + u * f.e1 + v * f.e2 + P(u, v) * f.e3);
    pts.push_back(o - u * f.e1 - v * f.e2 + P(-u, -v) * f.e3);
  }
  return pts;
}

bool all_finite(const JetFit& j) {
  for (const double x : j.c)
    if (!std::isfinite(x)) return false;
  return !std::isnan(j.condition) && std::isfinite(j.k1) && std::isfinite(j.k2) && is_finite(j.origin) &&
         is_finite(j.d1) && is_finite(j.d2) && is_finite(j.n) && is_finite(j.point) && is_finite(j.normal) &&
         is_finite(j.dir1) && is_finite(j.dir2);
}

void expect_frames_orthonormal(const JetFit& j) {
  const double tol = 1e-12;
  EXPECT_NEAR(norm(j.d1), 1, tol);
  EXPECT_NEAR(norm(j.d2), 1, tol);
  EXPECT_NEAR(norm(j.n), 1, tol);
  EXPECT_NEAR(dot(j.d1, j.d2), 0, tol);
  EXPECT_NEAR(dot(cross(j.d1, j.d2), j.n), 1, tol);  // right-handed
  EXPECT_NEAR(norm(j.dir1), 1, tol);
  EXPECT_NEAR(norm(j.dir2), 1, tol);
  EXPECT_NEAR(norm(j.normal), 1, tol);
  EXPECT_NEAR(dot(j.dir1, j.dir2), 0, tol);
  EXPECT_NEAR(dot(j.dir1, j.normal), 0, tol);
  EXPECT_NEAR(dot(cross(j.dir1, j.dir2), j.normal), 1, tol);
  EXPECT_GT(dot(j.normal, j.n), 0);
  EXPECT_GE(j.k1, j.k2);
}

// ================================ 1. exactness =============================================

TEST(JetFit, ReproducesPolynomialsOfItsDegreeExactly) {
  std::mt19937_64 rng(20240611);
  double worst_K = 0, worst_H = 0, worst_k = 0, worst_dir = 0, worst_res = 0, worst_cond = 0;
  int directions_checked = 0;
  for (int d = 2; d <= 4; ++d)
    for (int trial = 0; trial < 400; ++trial) {
      const double r = std::pow(10.0, uniform(rng, -2, 0.3));
      const Frame f = random_frame(rng);
      const Vec3 o{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
      const int pd = 2 + trial % (d - 1);  // polynomials of every degree 2..d
      const Poly P = random_poly(rng, pd, r);
      const int n = 20 + int(rng() % 41);
      const std::vector<Vec3> pts = sample_poly(rng, P, f, o, r, n);
      const double sign = trial % 3 == 2 ? -1.0 : 1.0;  // frame normal +e3 or -e3
      const JetFit j = fit_jet(pts, d, sign * f.e3);
      ASSERT_TRUE(j.ok) << "d " << d << " trial " << trial << " condition " << j.condition;
      ASSERT_TRUE(all_finite(j));
      EXPECT_EQ(j.degree, d);
      EXPECT_EQ(j.points, n + 1);
      expect_frames_orthonormal(j);
      EXPECT_EQ(j.origin, pts[0]);
      worst_cond = std::max(worst_cond, j.condition);

      const Exact e = exact_curvature(P, f, sign);
      const double kappa = std::max(std::abs(e.k1), std::abs(e.k2));
      const double eK = std::abs(j.gaussian_curvature() - e.K) / (kappa * kappa);
      const double eH = std::abs(j.mean_curvature() - e.H) / kappa;
      const double ek = std::max(std::abs(j.k1 - e.k1), std::abs(j.k2 - e.k2)) / kappa;
      EXPECT_LT(eK, 1e-9) << "d " << d << " trial " << trial;
      EXPECT_LT(eH, 1e-9) << "d " << d << " trial " << trial;
      EXPECT_LT(ek, 1e-9) << "d " << d << " trial " << trial;
      worst_K = std::max(worst_K, eK);
      worst_H = std::max(worst_H, eH);
      worst_k = std::max(worst_k, ek);
      EXPECT_LT(norm(j.normal - e.normal), 1e-10);
      EXPECT_LT(norm(j.point - pts[0]), 1e-10 * r);
      if (e.k1 - e.k2 > 1e-3 * kappa) {
        const double de = norm(cross(j.dir1, e.dir1));  // sin of the angle
        EXPECT_LT(de * (e.k1 - e.k2) / kappa, 1e-10) << "d " << d << " trial " << trial;
        worst_dir = std::max(worst_dir, de * (e.k1 - e.k2) / kappa);
        ++directions_checked;
      }
      // Every sample lies on the fitted graph.
      for (const Vec3& q : pts) {
        const Vec3 rel = q - j.origin;
        const double res = std::abs(j.height(dot(rel, j.d1), dot(rel, j.d2)) - dot(rel, j.n)) / r;
        worst_res = std::max(worst_res, res);
        EXPECT_LT(res, 1e-10);
      }
    }
  EXPECT_GT(directions_checked, 1000);
  std::printf("exactness, 1200 fits: max relative error K %.2e, H %.2e, k %.2e; direction (x gap) %.2e; "
              "residual/r %.2e; max condition %.3g\n",
              worst_K, worst_H, worst_k, worst_dir, worst_res, worst_cond);
}

// The sign convention, stated: points on the unit sphere round the vertex (0, 0, 1) with the
// outward frame normal give k1 = k2 = +1; inward, -1. The graph h = -(u^2 + v^2) / (2R)
// with n = +e3 has k = +1/R exactly.
TEST(JetFit, SignConventionOnTheUnitSphere) {
  std::mt19937_64 rng(7);
  for (int d = 2; d <= 4; ++d) {
    std::vector<Vec3> pts = {{0, 0, 1}};
    for (int i = 0; i < 40; ++i) {
      const double th = uniform(rng, 0, 2 * kPi), phi = uniform(rng, 0.001, 0.02);
      pts.push_back({std::sin(phi) * std::cos(th), std::sin(phi) * std::sin(th), std::cos(phi)});
    }
    const JetFit out = fit_jet(pts, d, {0, 0, 1});
    ASSERT_TRUE(out.ok);
    EXPECT_NEAR(out.k1, 1.0, d == 4 ? 1e-6 : 5e-3);
    EXPECT_NEAR(out.k2, 1.0, d == 4 ? 1e-6 : 5e-3);
    EXPECT_GT(out.normal.z, 0.99999);
    const JetFit in = fit_jet(pts, d, {0, 0, -1});
    ASSERT_TRUE(in.ok);
    EXPECT_NEAR(in.k1, -1.0, d == 4 ? 1e-6 : 5e-3);
    EXPECT_NEAR(in.k2, -1.0, d == 4 ? 1e-6 : 5e-3);
    EXPECT_LT(in.normal.z, -0.99999);
    EXPECT_NEAR(in.k1, -out.k2, 1e-12);
    EXPECT_NEAR(in.k2, -out.k1, 1e-12);

    const double R = 2.5;
    std::vector<Vec3> graph = {{0, 0, 0}};
    for (int i = 0; i < 40; ++i) {
      const double u = uniform(rng, -0.3, 0.3), v = uniform(rng, -0.3, 0.3);
      graph.push_back({u, v, -(u * u + v * v) / (2 * R)});
    }
    const JetFit g = fit_jet(graph, d, {0, 0, 1});
    ASSERT_TRUE(g.ok);
    EXPECT_NEAR(g.k1, 1 / R, 1e-12);
    EXPECT_NEAR(g.k2, 1 / R, 1e-12);
  }
}

// ================================ 2. convergence ===========================================

struct SurfaceSample {
  std::vector<Vec3> pts;
  Vec3 normal, tilted, dir1;  // exact normal, the tilted frame normal, exact k1 direction
  double K = 0, H = 0, k1 = 0, k2 = 0;
};

// Exact curvature from Surface::shape_operator on an orthonormal tangent basis.
void exact_from_surface(const Surface& S, const Vec3& p, SurfaceSample& out) {
  const Vec3 n = S.normal(p);
  const Vec3 t1 = normalized(std::abs(n.x) < 0.9 ? cross(n, Vec3{1, 0, 0}) : cross(n, Vec3{0, 1, 0}));
  const Vec3 t2 = cross(n, t1);
  const double s11 = dot(t1, S.shape_operator(p, t1)), s12 = dot(t1, S.shape_operator(p, t2)),
               s22 = dot(t2, S.shape_operator(p, t2));
  const double m = 0.5 * (s11 + s22), r = std::hypot(0.5 * (s11 - s22), s12);
  out.k1 = m + r;
  out.k2 = m - r;
  out.H = m;
  out.K = S.gaussian_curvature(p);
  const double y0 = s11 - s22 >= 0 ? 0.5 * (s11 - s22) + r : s12, y1 = s11 - s22 >= 0 ? s12 : r - 0.5 * (s11 - s22);
  out.dir1 = normalized(y0 * t1 + y1 * t2);
  out.normal = n;
}

// Vertex p = S.point(u, v); neighbours on the grid s (i + xi, j + eta), |i|, |j| <= 3, of
// the tangent plane, projected onto S. The jitter (xi, eta) in [-0.3, 0.3] is fixed by
// `jitter_seed` (the same pattern at every spacing). The frame normal is the true normal
// turned by `tilt_deg` about the tangent axis `axis_angle`.
SurfaceSample surface_sample(const Surface& S, double u, double v, double s, unsigned jitter_seed, double axis_angle,
                             double tilt_deg) {
  SurfaceSample out;
  const Vec3 p = S.point(u, v);
  exact_from_surface(S, p, out);
  const Vec3 n = out.normal;
  const Vec3 t1 = normalized(S.point_du(u, v) - dot(S.point_du(u, v), n) * n), t2 = cross(n, t1);
  std::mt19937_64 rng(jitter_seed);
  out.pts.push_back(p);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const double xi = uniform(rng, -0.3, 0.3), eta = uniform(rng, -0.3, 0.3);
      if (i == 0 && j == 0) continue;
      out.pts.push_back(S.closest_point(p + s * ((i + xi) * t1 + (j + eta) * t2)));
    }
  const Vec3 axis = std::cos(axis_angle) * t1 + std::sin(axis_angle) * t2;
  const double t = tilt_deg * kPi / 180;
  out.tilted = std::cos(t) * n + std::sin(t) * cross(axis, n);
  return out;
}

// Least-squares slope of log(err) against log(s).
double fitted_order(const std::vector<double>& s, const std::vector<double>& err) {
  const int n = int(s.size());
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) {
    mx += std::log(s[i]) / n;
    my += std::log(err[i]) / n;
  }
  double sxy = 0, sxx = 0;
  for (int i = 0; i < n; ++i) {
    sxy += (std::log(s[i]) - mx) * (std::log(err[i]) - my);
    sxx += (std::log(s[i]) - mx) * (std::log(s[i]) - mx);
  }
  return sxy / sxx;
}

struct ConvergenceCase {
  const char* name;
  const Surface* surface;
  double v_lo, v_hi;  // parameter v range of the vertices (away from poles)
  bool directions;    // k1 - k2 bounded away from 0: check principal directions
};

struct Errors {
  std::vector<double> K, H, dir, cgalK;
};

Errors convergence_errors(const ConvergenceCase& c, int d, const std::vector<double>& spacings, bool with_cgal) {
  const int vertices = 16;
  Errors e;
  for (const double s : spacings) {
    double sK = 0, sH = 0, sD = 0, sC = 0;
    std::mt19937_64 rng(99);  // the same vertices at every spacing
    for (int k = 0; k < vertices; ++k) {
      const ParameterDomain dom = c.surface->domain();
      const double u = uniform(rng, dom.u_min, dom.u_max), v = uniform(rng, c.v_lo, c.v_hi);
      const double axis = uniform(rng, 0, 2 * kPi);
      const SurfaceSample smp = surface_sample(*c.surface, u, v, s, unsigned(1000 + k), axis, 10.0);
      const JetFit j = fit_jet(smp.pts, d, smp.tilted);
      EXPECT_TRUE(j.ok) << c.name << " d " << d << " s " << s;
      if (!j.ok) continue;
      EXPECT_TRUE(all_finite(j));
      sK += std::pow(j.gaussian_curvature() - smp.K, 2) / vertices;
      sH += std::pow(j.mean_curvature() - smp.H, 2) / vertices;
      sD += norm2(cross(j.dir1, smp.dir1)) / vertices;  // sin^2 of the angle
      if (with_cgal) {
        const CgalFit cg = cgal_fit(smp.pts, d, smp.tilted);
        sC += std::pow(cg.k1 * cg.k2 - smp.K, 2) / vertices;
      }
    }
    e.K.push_back(std::sqrt(sK));
    e.H.push_back(std::sqrt(sH));
    e.dir.push_back(std::sqrt(sD));
    e.cgalK.push_back(std::sqrt(sC));
  }
  return e;
}

TEST(JetFit, ConvergesOnSphereTorusEllipsoidWithTiltedFrame) {
  const Sphere sphere(1.0);
  const Torus torus(2.0, 1.0);
  const Ellipsoid ellipsoid(1.5, 1.0, 0.75);
  const std::vector<ConvergenceCase> cases = {
      {"sphere", &sphere, -1.2, 1.2, false},
      {"torus", &torus, -kPi, kPi, true},
      {"ellipsoid", &ellipsoid, -1.2, 1.2, false},
  };
  std::vector<double> s;
  for (int k = 0; k <= 4; ++k) s.push_back(0.08 / std::pow(2.0, k));
  for (const ConvergenceCase& c : cases)
    for (int d = 3; d <= 4; ++d) {
      const Errors e = convergence_errors(c, d, s, false);
      const double oK = fitted_order(s, e.K), oH = fitted_order(s, e.H);
      std::printf("%-9s d %d: rms |dK| %.2e -> %.2e (order %.2f), |dH| %.2e -> %.2e (order %.2f)", c.name, d,
                  e.K.front(), e.K.back(), oK, e.H.front(), e.H.back(), oH);
      EXPECT_GE(oK, d - 1.3) << c.name << " d " << d;
      EXPECT_GE(oH, d - 1.3) << c.name << " d " << d;
      if (c.directions) {
        const double oD = fitted_order(s, e.dir);
        std::printf(", direction angle %.2e -> %.2e (order %.2f)", e.dir.front(), e.dir.back(), oD);
        EXPECT_GE(oD, d - 1.3) << c.name << " d " << d;
        EXPECT_LT(e.dir.back(), 1e-4) << c.name << " d " << d;
      }
      std::printf("\n");
    }
}

// ================================ 3. against CGAL ===========================================

// Exact data in both frames: an even polynomial (degree 2, or 2 and 4) on a centrally
// symmetric point set, so CGAL's PCA normal is the polynomial's own axis e3; ours is given
// e3. Both fits are exact, and agree.
TEST(JetFit, AgreesWithCgalOnExactPolynomialData) {
  std::mt19937_64 rng(31337);
  double worst = 0, cond_lo = 1e300, cond_hi = 0;
  int compared = 0;
  for (int d = 2; d <= 4; ++d)
    for (int trial = 0; trial < 200; ++trial) {
      const double r = std::pow(10.0, uniform(rng, -1.5, 0.3));
      const Frame f = random_frame(rng);
      const Vec3 o{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
      Poly P = random_poly(rng, d == 3 ? 2 : d, r, true);
      for (int i = 3; i < 15; ++i) P.a[i] *= 0.5;  // flat enough for e3 to be the least-variance axis
      const std::vector<Vec3> pts = sample_poly_symmetric(rng, P, f, o, r, 10 + int(rng() % 20));
      const Vec3 given = trial % 2 ? f.e3 : -f.e3;
      const CgalFit cg = cgal_fit(pts, d, given);
      ASSERT_GT(std::abs(dot(cg.pca_normal, f.e3)), 1 - 1e-12) << "CGAL's PCA frame is not the polynomial's";
      const JetFit j = fit_jet(pts, d, given);
      ASSERT_TRUE(j.ok);
      const double kappa = std::max({std::abs(j.k1), std::abs(j.k2), 1e-300});
      const double err = std::max(std::abs(j.k1 - cg.k1), std::abs(j.k2 - cg.k2)) / kappa;
      EXPECT_LT(err, 1e-8) << "d " << d << " trial " << trial;
      worst = std::max(worst, err);
      EXPECT_LT(norm(j.normal - cg.normal), 1e-8);
      const double ratio = j.condition / cg.condition;
      cond_lo = std::min(cond_lo, ratio);
      cond_hi = std::max(cond_hi, ratio);
      ++compared;
    }
  std::printf("CGAL, exact even polynomials (%d fits): max relative |dk| %.2e; condition ours / CGAL's in [%.3g, %.3g]\n",
              compared, worst, cond_lo, cond_hi);
}

// Any data: given CGAL's own PCA normal as the frame normal, ours solves the same
// least-squares problem (the degree-d polynomials of the plane are closed under its
// rotations; the scaling changes nothing in exact arithmetic), so k1, k2, the
// directions and the normal agree with CGAL's on general polynomials in tilted frames,
// on noisy data, and on 150 points (block folding).
TEST(JetFit, AgreesWithCgalInCgalsFrameOnAnyData) {
  std::mt19937_64 rng(4242);
  double worst = 0, worst_dir = 0;
  for (int d = 2; d <= 4; ++d)
    for (int trial = 0; trial < 300; ++trial) {
      const double r = std::pow(10.0, uniform(rng, -1.5, 0.3));
      const Frame f = random_frame(rng);
      const Vec3 o{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
      const Poly P = random_poly(rng, 4, r);  // degree 4 whatever d: not exact for d < 4
      const int n = trial % 10 == 0 ? 150 : 20 + int(rng() % 41);
      std::vector<Vec3> pts = sample_poly(rng, P, f, o, r, n);
      if (trial % 3 == 1)  // noise of 1% of r
        for (std::size_t i = 1; i < pts.size(); ++i) pts[i] += 0.01 * r * gaussian_vec(rng);
      const CgalFit first = cgal_fit(pts, d, f.e3);
      const Vec3 given = dot(first.pca_normal, f.e3) > 0 ? first.pca_normal : -first.pca_normal;
      const CgalFit cg = cgal_fit(pts, d, given);
      const JetFit j = fit_jet(pts, d, given);
      ASSERT_TRUE(j.ok);
      const double kappa = std::max(std::abs(cg.k1), std::abs(cg.k2));
      const double err = std::max(std::abs(j.k1 - cg.k1), std::abs(j.k2 - cg.k2)) / kappa;
      EXPECT_LT(err, 1e-8) << "d " << d << " trial " << trial;
      worst = std::max(worst, err);
      EXPECT_LT(norm(j.normal - cg.normal), 1e-8);
      if (cg.k1 - cg.k2 > 1e-2 * kappa) {
        const double de = std::max(norm(cross(j.dir1, cg.dir1)), norm(cross(j.dir2, cg.dir2)));
        EXPECT_LT(de * (cg.k1 - cg.k2) / kappa, 1e-9) << "d " << d << " trial " << trial;
        worst_dir = std::max(worst_dir, de * (cg.k1 - cg.k2) / kappa);
      }
    }
  std::printf("CGAL in CGAL's frame, 900 fits (noisy, 150-point): max relative |dk| %.2e, direction (x gap) %.2e\n", worst,
              worst_dir);
}

// Both converge on the unit sphere: ours with the tilted frame, CGAL in its PCA frame.
TEST(JetFit, BothConvergeOnTheSphereLikeCgal) {
  const Sphere sphere(1.0);
  const ConvergenceCase c{"sphere", &sphere, -1.2, 1.2, false};
  std::vector<double> s;
  for (int k = 0; k <= 4; ++k) s.push_back(0.08 / std::pow(2.0, k));
  for (int d = 3; d <= 4; ++d) {
    const Errors e = convergence_errors(c, d, s, true);
    const double ours = fitted_order(s, e.K), cgal = fitted_order(s, e.cgalK);
    std::printf("sphere d %d: rms |dK| ours %.2e -> %.2e (order %.2f), CGAL %.2e -> %.2e (order %.2f)\n", d,
                e.K.front(), e.K.back(), ours, e.cgalK.front(), e.cgalK.back(), cgal);
    EXPECT_GE(ours, d - 1.3);
    EXPECT_GE(cgal, d - 1.3);
  }
}

// ================================ 4. degenerate input =======================================

TEST(JetFit, RefusesTooFewPoints) {
  std::mt19937_64 rng(5);
  for (int d = 2; d <= 4; ++d) {
    const int nc = jet_coefficient_count(d);
    for (int trial = 0; trial < 50; ++trial) {
      const Frame f = random_frame(rng);
      const Poly P = random_poly(rng, d, 0.5);
      const std::vector<Vec3> pts = sample_poly(rng, P, f, {}, 0.5, nc - 1);  // nc points in all
      const JetFit enough = fit_jet(pts, d, f.e3);
      EXPECT_TRUE(enough.ok) << "d " << d << ": interpolation of " << nc << " points";
      for (int m = 0; m < nc; ++m) {
        const JetFit j = fit_jet(std::span<const Vec3>(pts.data(), std::size_t(m)), d, f.e3);
        EXPECT_FALSE(j.ok);
        EXPECT_TRUE(all_finite(j));
        EXPECT_EQ(j.points, m);
      }
    }
  }
}

TEST(JetFit, RefusesCollinearAndCoincidentPoints) {
  std::mt19937_64 rng(6);
  for (int d = 2; d <= 4; ++d)
    for (int trial = 0; trial < 200; ++trial) {
      const Vec3 p0{uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2)};
      const Vec3 n = normalized(gaussian_vec(rng));
      const Vec3 t = normalized(cross(n, gaussian_vec(rng)));
      // The line's direction: generic, in the tangent plane, along the normal; or the
      // points in a plane containing n (collinear in projection only); or all equal.
      const int kind = trial % 5;
      const Vec3 dir = kind == 0 ? normalized(gaussian_vec(rng)) : kind == 1 ? t : n;
      std::vector<Vec3> pts = {p0};
      for (int i = 0; i < 30; ++i) {
        const double a = uniform(rng, -1, 1);
        if (kind == 3)
          pts.push_back(p0 + a * t + uniform(rng, -1, 1) * n);
        else if (kind == 4)
          pts.push_back(p0);
        else
          pts.push_back(p0 + a * dir);
      }
      const JetFit j = fit_jet(pts, d, n);
      EXPECT_FALSE(j.ok) << "kind " << kind << " d " << d << " condition " << j.condition;
      EXPECT_TRUE(all_finite(j));
    }
}

TEST(JetFit, RefusesNonFiniteInputAndBadArguments) {
  std::mt19937_64 rng(8);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (int d = 2; d <= 4; ++d)
    for (int trial = 0; trial < 100; ++trial) {
      const Frame f = random_frame(rng);
      const Poly P = random_poly(rng, d, 0.3);
      std::vector<Vec3> pts = sample_poly(rng, P, f, {}, 0.3, 30);
      ASSERT_TRUE(fit_jet(pts, d, f.e3).ok);
      std::vector<Vec3> broken = pts;
      broken[rng() % broken.size()][int(rng() % 3)] = bad[trial % 3];
      const JetFit j = fit_jet(broken, d, f.e3);
      EXPECT_FALSE(j.ok);
      EXPECT_TRUE(all_finite(j));
      Vec3 nn = f.e3;
      nn[int(rng() % 3)] = bad[trial % 3];
      EXPECT_FALSE(fit_jet(pts, d, nn).ok);
      EXPECT_FALSE(fit_jet(pts, d, Vec3{}).ok);
      // A non-unit normal is normalised.
      const JetFit scaled = fit_jet(pts, d, 3.0 * f.e3), unit = fit_jet(pts, d, f.e3);
      ASSERT_TRUE(scaled.ok);
      EXPECT_NEAR(scaled.k1, unit.k1, 1e-9 * (std::abs(unit.k1) + std::abs(unit.k2)));
    }
  std::mt19937_64 r2(9);
  const Frame f = random_frame(r2);
  const std::vector<Vec3> pts = sample_poly(r2, random_poly(r2, 4, 0.3), f, {}, 0.3, 40);
  for (const int d : {-1, 0, 1, 5, 6}) EXPECT_FALSE(fit_jet(pts, d, f.e3).ok) << d;
}

// Random garbage (any count, scales from 1e-8 to 1e8, duplicates, clusters, flat and
// needle-like sets): never NaN, and when ok the frames are orthonormal.
TEST(JetFit, NeverNaNOnRandomInput) {
  std::mt19937_64 rng(10);
  int oks = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int d = 2 + int(rng() % 3);
    const int n = int(rng() % 80);
    const double scale = std::pow(10.0, uniform(rng, -8, 8));
    const Vec3 stretch{std::pow(10.0, uniform(rng, -9, 0)), std::pow(10.0, uniform(rng, -9, 0)),
                       std::pow(10.0, uniform(rng, -9, 0))};
    const Vec3 centre = std::pow(10.0, uniform(rng, -3, 3)) * scale * gaussian_vec(rng);
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i) {
      if (i > 0 && rng() % 4 == 0) {
        pts.push_back(pts[rng() % pts.size()]);  // duplicate
        continue;
      }
      const Vec3 g = gaussian_vec(rng);
      pts.push_back(centre + scale * Vec3{g.x * stretch.x, g.y * stretch.y, g.z * stretch.z});
    }
    const Vec3 normal = rng() % 8 == 0 ? gaussian_vec(rng) * 1e-200 : normalized(gaussian_vec(rng));
    const JetFit j = fit_jet(pts, d, normal);
    ASSERT_TRUE(all_finite(j)) << "trial " << trial;
    if (j.ok) {
      ++oks;
      expect_frames_orthonormal(j);
      EXPECT_LE(j.condition, kJetFitMaxCondition);
    }
  }
  EXPECT_GT(oks, 1000);
  std::printf("random input: %d of 20000 fits ok, none NaN\n", oks);
}

// ================================ block folding, allocation =================================

// Beyond kJetFitBlockRows points the rows are folded in by blocks: the result does not
// depend on the order of the points after the first, and is still exact.
TEST(JetFit, ManyPointsAreFoldedInBlocks) {
  std::mt19937_64 rng(11);
  for (int d = 2; d <= 4; ++d)
    for (int trial = 0; trial < 40; ++trial) {
      const double r = 0.3;
      const Frame f = random_frame(rng);
      const Poly P = random_poly(rng, 4, r);
      const int n = 65 + int(rng() % 300);
      std::vector<Vec3> pts = sample_poly(rng, P, f, {}, r, n);
      for (std::size_t i = 1; i < pts.size(); ++i) pts[i] += 0.003 * gaussian_vec(rng);
      const JetFit a = fit_jet(pts, d, f.e3);
      std::shuffle(pts.begin() + 1, pts.end(), rng);
      const JetFit b = fit_jet(pts, d, f.e3);
      ASSERT_TRUE(a.ok && b.ok);
      const double kappa = std::max(std::abs(a.k1), std::abs(a.k2));
      EXPECT_NEAR(a.k1, b.k1, 1e-10 * kappa);
      EXPECT_NEAR(a.k2, b.k2, 1e-10 * kappa);
      EXPECT_NEAR(a.condition, b.condition, 1e-9 * a.condition);
      for (int i = 0; i < 15; ++i) EXPECT_NEAR(a.c[i], b.c[i], 1e-9 * (1 + std::abs(a.c[i]))) << i;
      // Exact data of degree d, many points.
      const Poly Q = random_poly(rng, d, r);
      const std::vector<Vec3> q = sample_poly(rng, Q, f, {}, r, n);
      const JetFit e = fit_jet(q, d, f.e3);
      ASSERT_TRUE(e.ok);
      const Exact ex = exact_curvature(Q, f, 1.0);
      const double kq = std::max(std::abs(ex.k1), std::abs(ex.k2));
      EXPECT_NEAR(e.k1, ex.k1, 1e-9 * kq);
      EXPECT_NEAR(e.k2, ex.k2, 1e-9 * kq);
    }
}

// The AVX2 path (where the CPU has it) and the portable SSE2 path agree to the last bit,
// on fits that succeed and fits that fail, with and without block folding.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }
bool same_bits(const JetFit& a, const JetFit& b) {
  bool same = a.ok == b.ok && a.degree == b.degree && a.points == b.points && same_bits(a.condition, b.condition) &&
              same_bits(a.origin, b.origin) && same_bits(a.d1, b.d1) && same_bits(a.d2, b.d2) && same_bits(a.n, b.n) &&
              same_bits(a.point, b.point) && same_bits(a.normal, b.normal) && same_bits(a.dir1, b.dir1) &&
              same_bits(a.dir2, b.dir2) && same_bits(a.k1, b.k1) && same_bits(a.k2, b.k2);
  for (int i = 0; i < 15; ++i) same = same && same_bits(a.c[i], b.c[i]);
  return same;
}

TEST(JetFit, VectorPathsAgreeToTheLastBit) {
  std::printf("fit_jet uses the %s path on this CPU\n", detail::fit_jet_uses_avx2() ? "AVX2" : "portable (SSE2)");
  std::mt19937_64 rng(13);
  int compared = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int d = 2 + trial % 3;
    const double r = std::pow(10.0, uniform(rng, -2, 0.3));
    const Frame f = random_frame(rng);
    const Vec3 o{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const int n = trial % 7 == 0 ? 64 + int(rng() % 200) : int(rng() % 60);
    std::vector<Vec3> pts = sample_poly(rng, random_poly(rng, 4, r), f, o, r, n);
    if (trial % 2)
      for (std::size_t i = 1; i < pts.size(); ++i) pts[i] += 0.01 * r * gaussian_vec(rng);
    if (trial % 11 == 0 && pts.size() > 3) pts[rng() % pts.size()] = pts[1] + (pts[2] - pts[1]) * 0.5;
    const Vec3 given = normalized(f.e3 + 0.3 * gaussian_vec(rng));
    const JetFit a = fit_jet(pts, d, given), b = detail::fit_jet_portable(pts, d, given);
    EXPECT_TRUE(same_bits(a, b)) << "trial " << trial;
    compared += a.ok;
  }
  EXPECT_GT(compared, 2000);
}

TEST(JetFit, NoAllocationPerCall) {
  std::mt19937_64 rng(12);
  const Frame f = random_frame(rng);
  const std::vector<Vec3> small = sample_poly(rng, random_poly(rng, 4, 0.3), f, {}, 0.3, 36);
  const std::vector<Vec3> large = sample_poly(rng, random_poly(rng, 4, 0.3), f, {}, 0.3, 200);
  double sink = 0;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 100; ++i)
    for (int d = 2; d <= 4; ++d) sink += fit_jet(small, d, f.e3).k1 + fit_jet(large, d, f.e3).k2;
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace gg
