// fit_jet: see jet_fit.h. Householder QR on a fixed-capacity row-major workspace on the
// stack, specialised by degree (the column count is a compile-time constant) and by
// vector width (2 doubles everywhere, 4 doubles where the CPU has AVX2; bit-identical).
#include "reconstruction/jet_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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

// An AVX2 code path, chosen at run time, where the compiler can target it (x86-64).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define GG_JET_AVX2 1
#else
#define GG_JET_AVX2 0
#endif

// Everything below the entry points is forced inline, so that the AVX2 entry points
// (target attribute) compile all of it for AVX2.
#define GG_JET_INLINE __attribute__((always_inline)) inline

// Vectors of doubles operated on element-wise (the GCC/Clang vector extension): each
// element sees the IEEE multiplications and additions of the scalar formula in the same
// order whatever the vector width, and no reduction is ever split across lanes, so the
// results do not depend on the width.
typedef double v2d __attribute__((vector_size(16)));
typedef double v4d __attribute__((vector_size(32)));
template <class V>
constexpr int kLanes = int(sizeof(V) / sizeof(double));
// x in every lane: x - (+0) is x exactly (also for -0, infinities and NaN).
#define GG_SPLAT(V, x) ((x) - V{})

// Row-major: columns 0..NC-1 the monomials, column NC the right-hand side, zero padding to
// a whole number of vectors. Row-major so that applying a reflector is, per row, a
// fixed-length run of vector operations across the columns.
template <int D, class V>
struct Workspace {
  static constexpr int NC = jet_coefficient_count(D);
  static constexpr int L = kLanes<V>;
  static constexpr int WV = (NC + 1 + L - 1) / L;  // vectors per row
  static constexpr int WT = (NC + L - 1) / L;      // vectors per row of R^-1
  alignas(64) V a[kCap][WV];
  double v[kCap];  // the current reflector
  GG_JET_INLINE double get(int i, int j) const { return a[i][j / L][j % L]; }
  GG_JET_INLINE void set(int i, int j, double x) { a[i][j / L][j % L] = x; }
};

// Row `r` of the matrix: x^i y^j / (i! j!) = (x^i / i!) (y^j / j!) by products (no pow),
// then w, then zero padding.
template <int D, class V>
GG_JET_INLINE void fill_row(Workspace<D, V>& ws, int r, double x, double y, double w) {
  constexpr int NC = Workspace<D, V>::NC, WV = Workspace<D, V>::WV, L = Workspace<D, V>::L;
  double m[WV * L];
  const double x2 = x * x * 0.5, y2 = y * y * 0.5;
  m[0] = 1;
  m[1] = x;
  m[2] = y;
  m[3] = x2;
  m[4] = x * y;
  m[5] = y2;
  if constexpr (D >= 3) {
    const double x3 = x2 * x * (1.0 / 3), y3 = y2 * y * (1.0 / 3);
    m[6] = x3;
    m[7] = x2 * y;
    m[8] = x * y2;
    m[9] = y3;
    if constexpr (D >= 4) {
      m[10] = x3 * x * 0.25;
      m[11] = x3 * y;
      m[12] = x2 * y2;
      m[13] = x * y3;
      m[14] = y3 * y * 0.25;
    }
  }
  m[NC] = w;
  for (int j = NC + 1; j < WV * L; ++j) m[j] = 0;
  for (int k = 0; k < WV; ++k)
    for (int l = 0; l < L; ++l) ws.a[r][k][l] = m[k * L + l];
}

// The reflector of column J over rows {J} and [lo, m), applied to the columns from the
// vector holding column J (a column below J holds only entries under the diagonal, never
// read again) to the right-hand side.
template <int D, class V, int J>
GG_JET_INLINE void reflect(Workspace<D, V>& ws, int lo, int m) {
  constexpr int K0 = J / Workspace<D, V>::L, NV = Workspace<D, V>::WV - K0;
  const double alpha = ws.get(J, J);
  double sigma = 0;
  for (int i = lo; i < m; ++i) {
    const double x = ws.get(i, J);
    sigma += x * x;
  }
  if (sigma == 0) return;  // already triangular in this column (tau = 0)
  const double beta = -std::copysign(std::sqrt(alpha * alpha + sigma), alpha);
  const double scale = 1.0 / (alpha - beta);
  const double tau = (beta - alpha) / beta;
  V w[NV];  // v^T A over the columns, v_J = 1
  for (int k = 0; k < NV; ++k) w[k] = ws.a[J][K0 + k];
  for (int i = lo; i < m; ++i) {
    const double vi = ws.get(i, J) * scale;
    ws.v[i] = vi;
    const V vv = GG_SPLAT(V, vi);
    for (int k = 0; k < NV; ++k) w[k] += vv * ws.a[i][K0 + k];
  }
  const V tt = GG_SPLAT(V, tau);
  for (int k = 0; k < NV; ++k) {
    w[k] *= tt;
    ws.a[J][K0 + k] -= w[k];
  }
  for (int i = lo; i < m; ++i) {
    const V vv = GG_SPLAT(V, ws.v[i]);
    for (int k = 0; k < NV; ++k) ws.a[i][K0 + k] -= vv * w[k];
  }
  ws.set(J, J, beta);
}

// Householder triangularisation of rows [0, m). In the first block column j's reflector
// covers rows j..m-1; in later blocks rows 0..NC-1 hold the previous R (upper triangular),
// so the reflector of column j covers row j and rows NC..m-1 only. Applied to the
// right-hand side too. R ends up in the upper triangle of rows 0..NC-1.
template <int D, class V, int... J>
GG_JET_INLINE void triangularise(Workspace<D, V>& ws, int m, bool first, std::integer_sequence<int, J...>) {
  constexpr int NC = Workspace<D, V>::NC;
  (reflect<D, V, J>(ws, first ? J + 1 : NC, m), ...);
}

// Row I of T = R^-1, rows I+1.. being done: T_I. = -(1 / R_II) sum_{k > I} R_Ik T_k. and
// T_II = 1 / R_II, axpys along the rows from the vector holding column I + 1 on (T_kj = 0
// for j < k). Adds the squares of the row, in column order, to t2.
template <int D, class V, int I>
GG_JET_INLINE void inverse_row(const Workspace<D, V>& ws, const double* dinv, V (*T)[Workspace<D, V>::WT], double& t2) {
  constexpr int NC = Workspace<D, V>::NC, L = Workspace<D, V>::L, WT = Workspace<D, V>::WT;
  constexpr int J0 = (I + 1) / L, NV = WT - J0;
  V acc[NV > 0 ? NV : 1] = {};
  for (int k = I + 1; k < NC; ++k) {
    const V rr = GG_SPLAT(V, ws.get(I, k));
    for (int j = 0; j < NV; ++j) acc[j] += rr * T[k][J0 + j];
  }
  const V scale = GG_SPLAT(V, -dinv[I]);
  for (int j = 0; j < J0; ++j) T[I][j] = V{};
  for (int j = 0; j < NV; ++j) T[I][J0 + j] = acc[j] * scale;
  T[I][I / L][I % L] = dinv[I];
  for (int j = I; j < NC; ++j) t2 += T[I][j / L][j % L] * T[I][j / L][j % L];
}

// Duff et al. 2017: d1 of the orthonormal basis (d1, d2, n), see jet_fit.h.
GG_JET_INLINE Vec3 first_tangent(const Vec3& n) {
  const double s = std::copysign(1.0, n.z);
  const double a = -1.0 / (s + n.z);
  return {1.0 + s * n.x * n.x * a, s * n.x * n.y * a, -s * n.x};
}

template <int D, class V, int... I>
GG_JET_INLINE void inverse_rows(const Workspace<D, V>& ws, const double* dinv, V (*T)[Workspace<D, V>::WT], double& t2,
                                std::integer_sequence<int, I...>) {
  (inverse_row<D, V, Workspace<D, V>::NC - 1 - I>(ws, dinv, T, t2), ...);
}

template <int D, class V>
GG_JET_INLINE void fit(std::span<const Vec3> points, JetFit& out) {
  using WS = Workspace<D, V>;
  constexpr int NC = WS::NC;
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
  WS ws;
  int next = 0;
  bool first = true;
  while (next < N) {
    const int row0 = first ? 0 : NC;
    const int m = std::min(kCap, row0 + (N - next));
    for (int r = row0; r < m; ++r, ++next) {
      const Vec3 q = points[next] - o;
      fill_row<D, V>(ws, r, dot(q, d1) * ip, dot(q, d2) * ip, dot(q, n) * ip);
    }
    triangularise<D, V>(ws, m, first, std::make_integer_sequence<int, NC>{});
    first = false;
  }

  // R, its Frobenius norm and that of its inverse.
  auto R = [&](int i, int j) __attribute__((always_inline)) { return ws.get(i, j); };
  double normR2 = 0;
  for (int j = 0; j < NC; ++j) {
    if (!(R(j, j) != 0)) {
      out.condition = std::numeric_limits<double>::infinity();
      return;
    }
    for (int i = 0; i <= j; ++i) normR2 += R(i, j) * R(i, j);
  }
  // R^-1 =: T row by row from the bottom (inverse_row), no division in the loops.
  double dinv[NC];
  for (int i = 0; i < NC; ++i) dinv[i] = 1.0 / R(i, i);
  V T[NC][WS::WT];
  double normT2 = 0;
  inverse_rows<D, V>(ws, dinv, T, normT2, std::make_integer_sequence<int, NC>{});
  const double condition = std::sqrt(normR2) * std::sqrt(normT2);
  out.condition = std::isfinite(condition) ? condition : std::numeric_limits<double>::infinity();
  if (!(condition <= kJetFitMaxCondition)) return;

  // Back substitution, then undo the preconditioning.
  double z[NC];
  for (int i = NC - 1; i >= 0; --i) {
    double s = ws.get(i, NC);
    for (int k = i + 1; k < NC; ++k) s -= R(i, k) * z[k];
    z[i] = s * dinv[i];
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
  const double rad = std::sqrt(delta * delta + b01 * b01);
  double y0, y1;  // eigenvector of B for k1 = mean + rad
  if (delta >= 0) {
    y0 = delta + rad;
    y1 = b01;
  } else {
    y0 = b01;
    y1 = rad - delta;
  }
  const double ny = std::sqrt(y0 * y0 + y1 * y1);
  if (ny > 0) {
    y0 /= ny;
    y1 /= ny;
  } else {
    y0 = 1;
    y1 = 0;
  }
  const Vec3 xu = d1 + g1 * n, xv = d2 + g2 * n;
  // Tangent vector of unit B-eigenvector y: [x_u x_v] L^-T y (an isometry onto the plane).
  auto tangent = [&](double a, double b) __attribute__((always_inline)) {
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

namespace {

// The entry points: the fit of each degree with 2-double vectors (SSE2, any x86-64) and,
// where the compiler can target it, with 4-double vectors for AVX2 (no FMA: the same
// IEEE operations in the same order, hence the same results to the last bit; see v2d).
using FitFn = void (*)(std::span<const Vec3>, JetFit&);
void fit2_v2(std::span<const Vec3> p, JetFit& o) { fit<2, v2d>(p, o); }
void fit3_v2(std::span<const Vec3> p, JetFit& o) { fit<3, v2d>(p, o); }
void fit4_v2(std::span<const Vec3> p, JetFit& o) { fit<4, v2d>(p, o); }
constexpr FitFn kPortable[3] = {fit2_v2, fit3_v2, fit4_v2};
#if GG_JET_AVX2
__attribute__((target("avx2"))) void fit2_v4(std::span<const Vec3> p, JetFit& o) { fit<2, v4d>(p, o); }
__attribute__((target("avx2"))) void fit3_v4(std::span<const Vec3> p, JetFit& o) { fit<3, v4d>(p, o); }
__attribute__((target("avx2"))) void fit4_v4(std::span<const Vec3> p, JetFit& o) { fit<4, v4d>(p, o); }
constexpr FitFn kAvx2[3] = {fit2_v4, fit3_v4, fit4_v4};
bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
#endif

const FitFn* best_kernels() {
#if GG_JET_AVX2
  static const FitFn* const k = cpu_has_avx2() ? kAvx2 : kPortable;
  return k;
#else
  return kPortable;
#endif
}

JetFit fit_with(const FitFn* kernels, std::span<const Vec3> points, int degree, const Vec3& frame_normal) {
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
  kernels[degree - 2](points, fitted);
  if (fitted.ok) return fitted;
  out.condition = fitted.condition;
  return out;
}

}  // namespace

JetFit fit_jet(std::span<const Vec3> points, int degree, const Vec3& frame_normal) {
  return fit_with(best_kernels(), points, degree, frame_normal);
}

namespace detail {
JetFit fit_jet_portable(std::span<const Vec3> points, int degree, const Vec3& frame_normal) {
  return fit_with(kPortable, points, degree, frame_normal);
}
bool fit_jet_uses_avx2() { return best_kernels() != kPortable; }
}  // namespace detail

}  // namespace gg
