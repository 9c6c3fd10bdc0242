// fit_jet: see jet_fit.h. Householder QR on a fixed-capacity column-major workspace on
// the stack, specialised by degree (the column count is a compile-time constant).
#include "reconstruction/jet_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gg {

namespace {

constexpr int kCap = kJetFitBlockRows;
// p below this fraction of the points' extent: all points on the normal line (jet_fit.h).
constexpr double kMinSpread = 1e-10;

// 1 / (i! j!) for the coefficients in the order c00 c10 c01 c20 c11 c02 ...
constexpr std::array<double, 15> kInvFactorials = {
    1.0,                                                   // c00
    1.0,        1.0,                                       // c10 c01
    1.0 / 2,    1.0,        1.0 / 2,                       // c20 c11 c02
    1.0 / 6,    1.0 / 2,    1.0 / 2,    1.0 / 6,           // c30 c21 c12 c03
    1.0 / 24,   1.0 / 6,    1.0 / 4,    1.0 / 6, 1.0 / 24  // c40 c31 c22 c13 c04
};

// Columns 0..NC-1: the monomials; column NC: the right-hand side.
template <int D>
struct Workspace {
  static constexpr int NC = jet_coefficient_count(D);
  alignas(64) double a[NC + 1][kCap];
};

// Row `r` of the matrix: x^i y^j / (i! j!) by incremental products (no pow), and w.
template <int D>
inline void fill_row(Workspace<D>& ws, int r, double x, double y, double w) {
  double m[15];
  m[0] = 1;
  for (int k = 1; k <= D; ++k) {
    const int base = k * (k + 1) / 2, prev = (k - 1) * k / 2;
    for (int j = 0; j < k; ++j) m[base + j] = m[prev + j] * x * (1.0 / double(k - j));
    m[base + k] = m[prev + k - 1] * y * (1.0 / double(k));
  }
  for (int j = 0; j < Workspace<D>::NC; ++j) ws.a[j][r] = m[j];
  ws.a[Workspace<D>::NC][r] = w;
}

// Householder triangularisation of rows [0, m). In the first block column j's reflector
// covers rows j..m-1; in later blocks rows 0..NC-1 hold the previous R (upper triangular),
// so the reflector of column j covers row j and rows NC..m-1 only. Applied to the
// right-hand side too. R ends up in the upper triangle of rows 0..NC-1.
template <int D>
void triangularise(Workspace<D>& ws, int m, bool first) {
  constexpr int NC = Workspace<D>::NC;
  for (int j = 0; j < NC; ++j) {
    const int lo = first ? j + 1 : NC;
    double* col = ws.a[j];
    const double alpha = col[j];
    double sigma = 0;
    for (int i = lo; i < m; ++i) sigma += col[i] * col[i];
    if (sigma == 0) continue;  // already triangular in this column (tau = 0)
    const double beta = -std::copysign(std::sqrt(alpha * alpha + sigma), alpha);
    const double scale = 1.0 / (alpha - beta);
    for (int i = lo; i < m; ++i) col[i] *= scale;  // the reflector v (v_j = 1)
    const double tau = (beta - alpha) / beta;
    col[j] = beta;
    for (int k = j + 1; k <= NC; ++k) {
      double* ck = ws.a[k];
      double s = ck[j];
      for (int i = lo; i < m; ++i) s += col[i] * ck[i];
      s *= tau;
      ck[j] -= s;
      for (int i = lo; i < m; ++i) ck[i] -= s * col[i];
    }
  }
}

// Duff et al. 2017: d1 of the orthonormal basis (d1, d2, n), see jet_fit.h.
Vec3 first_tangent(const Vec3& n) {
  const double s = std::copysign(1.0, n.z);
  const double a = -1.0 / (s + n.z);
  return {1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x};
}

template <int D>
void fit(std::span<const Vec3> points, JetFit& out) {
  constexpr int NC = Workspace<D>::NC;
  const int N = int(points.size());
  const Vec3 o = out.origin, d1 = out.d1, d2 = out.d2, n = out.n;

  // Pass 1: the scale p, the extent of the points, and finiteness of every coordinate.
  double sum_uv = 0, sum_w = 0, extent2 = 0;
  for (const Vec3& q : points) {
    const Vec3 r = q - o;
    sum_uv += std::abs(dot(r, d1)) + std::abs(dot(r, d2));
    sum_w += std::abs(dot(r, n));
    extent2 = std::max(extent2, norm2(r));
  }
  if (!std::isfinite(sum_uv) || !std::isfinite(sum_w) || !std::isfinite(extent2)) return;
  const double p = sum_uv / (2.0 * N);
  // Points on the normal line through the origin, to rounding: (u, v) would be noise.
  if (!(p > kMinSpread * std::sqrt(extent2)) || !std::isfinite(1.0 / p)) return;
  const double ip = 1.0 / p;

  // Pass 2: rows in blocks of kCap, each block triangularised onto the previous R.
  Workspace<D> ws;
  int next = 0;
  bool first = true;
  while (next < N) {
    const int row0 = first ? 0 : NC;
    const int m = std::min(kCap, row0 + (N - next));
    for (int r = row0; r < m; ++r, ++next) {
      const Vec3 q = points[next] - o;
      fill_row<D>(ws, r, dot(q, d1) * ip, dot(q, d2) * ip, dot(q, n) * ip);
    }
    triangularise<D>(ws, m, first);
    first = false;
  }

  // R, its Frobenius norm and that of its inverse (formed column by column).
  auto R = [&](int i, int j) { return ws.a[j][i]; };
  double normR2 = 0;
  for (int j = 0; j < NC; ++j) {
    if (!(R(j, j) != 0)) {
      out.condition = std::numeric_limits<double>::infinity();
      return;
    }
    for (int i = 0; i <= j; ++i) normR2 += R(i, j) * R(i, j);
  }
  double normT2 = 0;
  double t[NC];
  for (int j = 0; j < NC; ++j) {  // column j of R^-1: solve R t = e_j (t_i = 0 for i > j)
    t[j] = 1.0 / R(j, j);
    normT2 += t[j] * t[j];
    for (int i = j - 1; i >= 0; --i) {
      double s = 0;
      for (int k = i + 1; k <= j; ++k) s += R(i, k) * t[k];
      t[i] = -s / R(i, i);
      normT2 += t[i] * t[i];
    }
  }
  const double condition = std::sqrt(normR2) * std::sqrt(normT2);
  out.condition = std::isfinite(condition) ? condition : std::numeric_limits<double>::infinity();
  if (!(condition <= kJetFitMaxCondition)) return;

  // Back substitution, then undo the preconditioning.
  double z[NC];
  for (int i = NC - 1; i >= 0; --i) {
    double s = ws.a[NC][i];
    for (int k = i + 1; k < NC; ++k) s -= R(i, k) * z[k];
    z[i] = s / R(i, i);
  }
  std::array<double, 15> c{};
  {
    double pk = p;  // p^(1 - k)
    for (int k = 0; k <= D; ++k, pk *= ip)
      for (int j = k * (k + 1) / 2; j <= k * (k + 1) / 2 + k; ++j) c[j] = z[j] * kInvFactorials[j] * pk;
  }

  // Curvature at u = v = 0 (jet_fit.h): B = L^-1 (-II) L^-T with I = L L^T.
  const double g1 = c[1], g2 = c[2];
  const double huu = 2 * c[3], huv = c[4], hvv = 2 * c[5];
  const double W = 1 + g1 * g1 + g2 * g2, sw = std::sqrt(W);
  const double L11 = std::sqrt(1 + g1 * g1), L21 = g1 * g2 / L11, L22 = sw / L11;
  // A = L^-1 Hs, then B' = A L^-T = (L^-1 A^T)^T (symmetric).
  const double A00 = huu / L11, A01 = huv / L11;
  const double A11 = (hvv - L21 * A01) / L22;
  const double C00 = A00 / L11, C01 = ((huv - L21 * A00) / L22) / L11;
  const double C10 = (A01 - L21 * C00) / L22, C11 = (A11 - L21 * C01) / L22;
  const double b00 = -C00 / sw, b11 = -C11 / sw, b01 = -0.5 * (C01 + C10) / sw;
  const double mean = 0.5 * (b00 + b11), delta = 0.5 * (b00 - b11);
  const double rad = std::hypot(delta, b01);
  double y0, y1;  // eigenvector of B for k1 = mean + rad
  if (delta >= 0) {
    y0 = delta + rad;
    y1 = b01;
  } else {
    y0 = b01;
    y1 = rad - delta;
  }
  const double ny = std::hypot(y0, y1);
  if (ny > 0) {
    y0 /= ny;
    y1 /= ny;
  } else {
    y0 = 1;
    y1 = 0;
  }
  const Vec3 xu = d1 + g1 * n, xv = d2 + g2 * n;
  // Tangent vector of unit B-eigenvector y: [x_u x_v] L^-T y (an isometry onto the plane).
  auto tangent = [&](double a, double b) {
    const double a1 = b / L22, a0 = (a - L21 * a1) / L11;
    return normalized(a0 * xu + a1 * xv);
  };
  const Vec3 normal = (n - g1 * d1 - g2 * d2) / sw;
  // dir1, made tangent to the last bit (steep graphs cancel in x_u . N), and
  // dir2 = normal x dir1: orthonormal and right-handed to rounding, whatever the slope.
  Vec3 e1 = tangent(y0, y1);
  e1 = normalized(e1 - dot(e1, normal) * normal);
  const Vec3 e2 = cross(normal, e1);
  const Vec3 point = o + c[0] * n;
  const double k1 = mean + rad, k2 = mean - rad;

  for (const double x : c)
    if (!std::isfinite(x)) return;
  if (!std::isfinite(k1) || !std::isfinite(k2) || !is_finite(e1) || !is_finite(e2) || !is_finite(normal) ||
      !is_finite(point) || !(norm2(e1) > 0.5) || !(norm2(e2) > 0.5))
    return;
  out.c = c;
  out.point = point;
  out.normal = normal;
  out.dir1 = e1;
  out.dir2 = e2;
  out.k1 = k1;
  out.k2 = k2;
  out.ok = true;
}

}  // namespace

double JetFit::height(double u, double v) const {
  // Horner in v inside each degree, degrees by powers of u and v.
  const double uu = u * u, vv = v * v, uv = u * v;
  return c[0] + c[1] * u + c[2] * v + c[3] * uu + c[4] * uv + c[5] * vv +
         (c[6] * uu + c[7] * uv + c[8] * vv) * u + c[9] * vv * v +
         (c[10] * uu + c[11] * uv + c[12] * vv) * uu + (c[13] * u + c[14] * v) * vv * v;
}

JetFit fit_jet(std::span<const Vec3> points, int degree, const Vec3& frame_normal) {
  JetFit out;
  out.degree = degree;
  out.points = int(std::min<std::size_t>(points.size(), std::size_t(std::numeric_limits<int>::max())));
  if (degree < 2 || degree > 4) return out;
  if (points.size() < std::size_t(jet_coefficient_count(degree))) return out;
  if (points.size() > std::size_t(std::numeric_limits<int>::max())) return out;
  if (!is_finite(frame_normal)) return out;
  const double nn = norm(frame_normal);
  if (!(nn > 0) || !std::isfinite(nn)) return out;
  const Vec3 n = frame_normal / nn;
  if (!is_finite(n) || !is_finite(points[0])) return out;
  JetFit fitted = out;
  fitted.origin = points[0];
  fitted.n = n;
  fitted.d1 = first_tangent(n);
  fitted.d2 = cross(n, fitted.d1);
  switch (degree) {
    case 2: fit<2>(points, fitted); break;
    case 3: fit<3>(points, fitted); break;
    default: fit<4>(points, fitted); break;
  }
  if (fitted.ok) return fitted;
  out.condition = fitted.condition;
  return out;
}

}  // namespace gg
