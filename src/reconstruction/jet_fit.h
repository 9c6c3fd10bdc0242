// One osculating jet, fitted to a point set: a pure function (no mesh, no CGAL, no heap
// allocation at all), meant to replace CGAL's Monge_via_jet_fitting in jets.cpp: ~2 us
// per degree-4 fit on 37 points against CGAL's ~75 us (tools/bench/bench_jet_fit.cpp).
//
// The surface near a vertex is modelled as a polynomial height function over a frame
// chosen from the vertex and a given normal (not the Monge frame, not a PCA frame):
//     x(u, v) = origin + u d1 + v d2 + h(u, v) n,   h = sum_{i+j <= degree} c_ij u^i v^j,
// constant and linear terms included. h is the linear least-squares fit to all points.
//
// The frame. origin = points[0] (the vertex); n = frame_normal normalised; d1 is the first
// vector of the orthonormal basis of Duff et al., "Building an orthonormal basis,
// revisited" (JCGT 2017), for n = (x, y, z):
//     s = copysign(1, z), a = -1 / (s + z), d1 = (1 + s x^2 a, s x y a, -s x),
// which is deterministic, continuous except across z = 0 and exact to rounding (no
// normalisation); d2 = n x d1. (d1, d2, n) is orthonormal and right-handed.
//
// The least-squares problem. With (u_k, v_k, w_k) the coordinates of points[k] - origin
// in the frame and the scale p = sum_k (|u_k| + |v_k|) / (2 N) (CGAL's preconditioning),
// the matrix M has one row per point, columns x^i y^j / (i! j!) with x = u / p, y = v / p,
// in the order of c below, and the right-hand side is w / p; so M, and its condition
// number, are exactly CGAL's matrix for the same frame. M z = w / p is solved by
// Householder QR (unpivoted, on a fixed-capacity workspace of 64 rows on the stack; more
// points are folded in 64 rows at a time by re-triangularising [R; next rows], the same
// orthogonal reduction), then back substitution; c_ij = z_ij p^(1 - i - j) / (i! j!).
// The normal equations are not used: they square the condition number.
//
// The condition estimate. condition = kappa_F(M) = ||M||_F ||M^+||_F = ||R||_F ||R^-1||_F
// (R the triangular factor, R^-1 formed explicitly): sqrt(sum sigma_i^2 * sum 1/sigma_i^2)
// over the singular values of M. It is exact (not a probabilistic estimate), invariant
// under row permutations and row rotations, and brackets CGAL's 2-norm condition number
// sigma_max / sigma_min of the same matrix:  kappa_2 <= kappa_F <= (number of coefficients)
// * kappa_2 (6, 10 or 15). Jittered hexagonal 2- and 3-rings measure up to ~200 at
// degree 4 (CGAL's kappa_2 in its PCA frame: up to ~80); 20 to 60 random points in a disk
// up to ~1e4.
//
// Curvature at the surface point above the origin (u = v = 0), with gradient
// g = (c10, c01), Hessian Hs = [[2 c20, c11], [c11, 2 c02]], first fundamental form
// I = Id + g g^T and second fundamental form II = Hs / sqrt(1 + |g|^2) with respect to the
// graph's upward unit normal N = (n - c10 d1 - c01 d2) / sqrt(1 + |g|^2): the shape
// operator, in the basis (x_u, x_v) = (d1 + c10 n, d2 + c01 n), is S = -I^-1 II. The sign
// convention is that of Surface::shape_operator, S w = D_w N: a sphere with outward normal
// has k1 = k2 = +1/R (the graph h = -(u^2 + v^2) / (2R) with n outward has k = +1/R).
// k1 >= k2 are the eigenvalues of S (computed as those of the symmetric L^-1 (-II) L^-T,
// I = L L^T), dir1 the eigenvector of k1 as a unit 3D tangent vector at `point`, and
// dir2 = normal x dir1 (the eigenvector of k2), so (dir1, dir2, normal) is orthonormal and
// right-handed. At an umbilic (k1 == k2 to the last bit) dir1 is the unit x_u direction.
//
// Failure: ok = false, never NaN, never an exception, when the degree is outside 2..4,
// there are fewer points than coefficients (6, 10, 15), a point or the normal is not
// finite, the normal is zero, all points project onto the origin (p <= 1e-10 times the
// largest |points[k] - origin|: they lie on the normal line, to rounding), the matrix is
// numerically singular (a zero pivot, or condition > kJetFitMaxCondition: e.g. all points
// on a line, or on a conic through the origin for degree 2), or any result is not finite. A failed fit keeps
// degree and points, and condition where it got that far (+infinity for a singular
// matrix); every other field stays zero.
#pragma once

#include <array>
#include <span>

#include "core/vec.h"

namespace gg {

// Beyond this condition (kappa_F above) the coefficients have fewer than ~4 correct
// digits left: treated as a singular system. Callers apply their own, tighter bound
// (jets.h: kMaxJetCondition).
inline constexpr double kJetFitMaxCondition = 1e12;
// Rows of the fixed-capacity QR workspace (points beyond it are folded in by blocks).
inline constexpr int kJetFitBlockRows = 64;

// Number of coefficients of a jet of degree d: (d + 1)(d + 2) / 2.
constexpr int jet_coefficient_count(int degree) { return (degree + 1) * (degree + 2) / 2; }

// A polynomial height function over a frame: the surface near the frame's origin is
//   origin + u d1 + v d2 + h(u, v) n,  h = sum_{i+j <= degree} c_ij u^i v^j
// (constant and linear terms included: the frame is not the Monge frame).
struct JetFit {
  bool ok = false;
  int degree = 0, points = 0;
  double condition = 0;    // kappa_F of the preconditioned least-squares matrix (above)
  Vec3 origin, d1, d2, n;  // orthonormal, (d1, d2, n) right-handed; n = the given normal
  // c_ij in the order c00 c10 c01 c20 c11 c02 c30 c21 c12 c03 c40 c31 c22 c13 c04 (zeros above the degree)
  std::array<double, 15> c{};
  // At the surface point above the origin (u = v = 0): the unit normal of the graph (oriented along +n),
  // the principal curvatures k1 >= k2 and unit directions, with the sign convention S w = D_w N
  // (a sphere whose normal points outward has k1 = k2 = +1/R).
  Vec3 point, normal, dir1, dir2;
  double k1 = 0, k2 = 0;
  double gaussian_curvature() const { return k1 * k2; }
  double mean_curvature() const { return 0.5 * (k1 + k2); }
  // h(u, v) (the polynomial; all 15 terms, those above the degree being zero).
  double height(double u, double v) const;
};

// points[0] is the vertex itself (the frame's origin); frame_normal a unit vector (the
// mesh's vertex normal; it is normalised again). See the top of this file.
JetFit fit_jet(std::span<const Vec3> points, int degree, const Vec3& frame_normal);

namespace detail {
// For the tests: fit_jet is compiled twice, with 2-double vectors (SSE2) and, on x86-64
// CPUs that have it, with 4-double vectors (AVX2, no FMA), chosen at run time. Both apply
// the same IEEE operations in the same order, so they agree to the last bit.
JetFit fit_jet_portable(std::span<const Vec3> points, int degree, const Vec3& frame_normal);
bool fit_jet_uses_avx2();
}  // namespace detail

}  // namespace gg
