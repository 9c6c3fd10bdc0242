// The blended jet surface S_h: see reconstructed_surface.h.
#include "reconstruction/reconstructed_surface.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "geometry/triangle_bvh.h"
#include "geometry/triangle_quadrature.h"

namespace gg {

namespace {

// d b_m / d b_a for the chart (b1, b2), b0 = 1 - b1 - b2.
constexpr double kDb[3][2] = {{-1, -1}, {1, 0}, {0, 1}};

// Closest point of the flat triangle (in barycentric coordinates) to p: the start of Newton.
ChartPoint flat_closest(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p, Index f) {
  const Vec3 e1 = p1 - p0, e2 = p2 - p0, r = p - p0;
  const double a = dot(e1, e1), b = dot(e1, e2), c = dot(e2, e2), d = dot(r, e1), e = dot(r, e2);
  const double det = a * c - b * b;
  double b1 = 1.0 / 3, b2 = 1.0 / 3;
  if (det > 0) {
    b1 = (c * d - b * e) / det;
    b2 = (a * e - b * d) / det;
  }
  // Clamp into the triangle (good enough for a start point).
  b1 = std::clamp(b1, 0.0, 1.0);
  b2 = std::clamp(b2, 0.0, 1.0);
  const double s = b1 + b2;
  if (s > 1) b1 /= s, b2 /= s;
  return {f, b1, b2};
}

}  // namespace

ReconstructedSurface ReconstructedSurface::build(const HalfedgeMesh& mesh, const JetOptions& options) {
  return ReconstructedSurface(mesh, fit_vertex_jets(mesh, options));
}

ReconstructedSurface::ReconstructedSurface(const HalfedgeMesh& mesh, Jets jets)
    : positions_(mesh.positions().begin(), mesh.positions().end()),
      triangles_(mesh.triangles().begin(), mesh.triangles().end()),
      jets_(std::move(jets)) {
  if (mesh.num_faces() == 0) throw InputError("reconstruction: the mesh has no faces");
  if (jets_.vertex.size() != mesh.num_vertices()) throw InputError("reconstruction: jets do not match the mesh");
  twin_.resize(3 * std::size_t(mesh.num_faces()));
  for (Index h = 0; h < mesh.num_interior_halfedges(); ++h) {
    const Index t = mesh.twin(h);
    twin_[h] = mesh.is_boundary_halfedge(t) ? kInvalidIndex : t;
    if (twin_[h] == kInvalidIndex) closed_ = false;
  }
  Vec3 lo = positions_[triangles_[0][0]], hi = lo;
  for (const Triangle& t : triangles_)
    for (const Index v : t) {
      const Vec3& p = positions_[v];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
  scale_ = 0.5 * norm(hi - lo);
  if (!(scale_ > 0)) scale_ = 1;
}

ReconstructedSurface::ReconstructedSurface(const ReconstructedSurface& o)
    : positions_(o.positions_),
      triangles_(o.triangles_),
      twin_(o.twin_),
      jets_(o.jets_),
      bvh_(o.bvh_ ? std::make_unique<TriangleBvh>(*o.bvh_) : nullptr),
      closed_(o.closed_),
      scale_(o.scale_),
      label_(o.label_) {}
ReconstructedSurface& ReconstructedSurface::operator=(const ReconstructedSurface& o) {
  if (this != &o) *this = ReconstructedSurface(o);
  return *this;
}
ReconstructedSurface::ReconstructedSurface(ReconstructedSurface&&) noexcept = default;
ReconstructedSurface& ReconstructedSurface::operator=(ReconstructedSurface&&) noexcept = default;
ReconstructedSurface::~ReconstructedSurface() = default;

std::string ReconstructedSurface::spec() const {
  std::string s = "reconstruction:degree=" + std::to_string(jets_.degree);
  if (!label_.empty()) s += ",source=" + label_;
  return s;
}

ParameterDomain ReconstructedSurface::domain() const {
  throw InputError("the reconstructed surface of a mesh has no global parametrisation");
}
Vec3 ReconstructedSurface::point(double, double) const { return (void)domain(), Vec3{}; }
Vec3 ReconstructedSurface::point_du(double, double) const { return (void)domain(), Vec3{}; }
Vec3 ReconstructedSurface::point_dv(double, double) const { return (void)domain(), Vec3{}; }

Vec3 ReconstructedSurface::vertex_point(Index v) const {
  const VertexJet& j = jets_.vertex[v];
  const Vec3 r = positions_[v] - j.origin;
  const double h = j.height(dot(r, j.d1), dot(r, j.d2)).h;
  return positions_[v] + (h - dot(r, j.axis)) * j.axis;
}

PatchPoint ReconstructedSurface::evaluate(Index f, double b1, double b2) const {
  const Triangle& t = triangles_[f];
  const Vec3 p0 = positions_[t[0]];
  const Vec3 E[2] = {positions_[t[1]] - p0, positions_[t[2]] - p0};
  const Vec3 x = p0 + b1 * E[0] + b2 * E[1];
  const double bb[3] = {1 - b1 - b2, b1, b2};
  double S = 0, Sa[2] = {0, 0}, Sab[2][2] = {{0, 0}, {0, 0}};
  for (int m = 0; m < 3; ++m) {
    S += bb[m] * bb[m];
    for (int a = 0; a < 2; ++a) {
      Sa[a] += 2 * bb[m] * kDb[m][a];
      for (int b = 0; b < 2; ++b) Sab[a][b] += 2 * kDb[m][a] * kDb[m][b];
    }
  }
  Vec3 D{}, Da[2]{}, Dab[2][2]{};
  for (int m = 0; m < 3; ++m) {
    const double g = bb[m] * bb[m];
    const double w = g / S;
    double wa[2], wab[2][2];
    for (int a = 0; a < 2; ++a) wa[a] = (2 * bb[m] * kDb[m][a] - w * Sa[a]) / S;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        wab[a][b] = (2 * kDb[m][a] * kDb[m][b] - wa[a] * Sa[b] - wa[b] * Sa[a] - w * Sab[a][b]) / S;
    const VertexJet& j = jets_.vertex[t[m]];
    const Vec3 r = x - j.origin;
    const VertexJet::Height h = j.height(dot(r, j.d1), dot(r, j.d2));
    double al[2], be[2], da[2];
    for (int a = 0; a < 2; ++a) {
      al[a] = dot(E[a], j.d1);
      be[a] = dot(E[a], j.d2);
      da[a] = h.hu * al[a] + h.hv * be[a] - dot(E[a], j.axis);
    }
    const double delta = h.h - dot(r, j.axis);
    D += (w * delta) * j.axis;
    for (int a = 0; a < 2; ++a) {
      Da[a] += (wa[a] * delta + w * da[a]) * j.axis;
      for (int b = a; b < 2; ++b) {
        const double dab = h.huu * al[a] * al[b] + h.huv * (al[a] * be[b] + al[b] * be[a]) + h.hvv * be[a] * be[b];
        Dab[a][b] += (wab[a][b] * delta + wa[a] * da[b] + wa[b] * da[a] + w * dab) * j.axis;
      }
    }
  }
  PatchPoint P;
  P.X = x + D;
  P.X1 = E[0] + Da[0];
  P.X2 = E[1] + Da[1];
  P.X11 = Dab[0][0];
  P.X12 = Dab[0][1];
  P.X22 = Dab[1][1];
  const Vec3 c = cross(P.X1, P.X2);
  P.area_element = norm(c);
  P.N = c / P.area_element;
  const double G11 = dot(P.X1, P.X1), G12 = dot(P.X1, P.X2), G22 = dot(P.X2, P.X2);
  const double L11 = dot(P.X11, P.N), L12 = dot(P.X12, P.N), L22 = dot(P.X22, P.N);
  const double detG = G11 * G22 - G12 * G12;
  P.K = (L11 * L22 - L12 * L12) / detG;
  P.H = -(G22 * L11 - 2 * G12 * L12 + G11 * L22) / (2 * detG);
  return P;
}

ChartPoint ReconstructedSurface::newton_from(const Vec3& p, ChartPoint start, bool& ok, bool& on_boundary) const {
  ok = false;
  on_boundary = false;
  Index f = start.face;
  double b[3] = {1 - start.b1 - start.b2, start.b1, start.b2};
  int locked = -1;            // edge index the iteration is held to, or -1
  Index entered = kInvalidIndex;  // halfedge of f through which we came in
  const double tol = 1e-14 * scale_;
  int moves = 0;
  for (int iter = 0; iter < 100; ++iter) {
    const PatchPoint P = evaluate(f, b[1], b[2]);
    const Vec3 r = p - P.X;
    const double g1 = dot(r, P.X1), g2 = dot(r, P.X2);
    double H11 = dot(P.X1, P.X1) - dot(r, P.X11), H12 = dot(P.X1, P.X2) - dot(r, P.X12),
           H22 = dot(P.X2, P.X2) - dot(r, P.X22);
    if (!(H11 > 0) || !(H11 * H22 - H12 * H12 > 0)) {
      H11 = dot(P.X1, P.X1), H12 = dot(P.X1, P.X2), H22 = dot(P.X2, P.X2);
    }
    const double det = H11 * H22 - H12 * H12;
    double d1 = (H22 * g1 - H12 * g2) / det, d2 = (H11 * g2 - H12 * g1) / det;
    auto take_edge_step = [&](int e) {
      // Newton along edge e (corner e -> e+1) only: direction in (b1, b2).
      const double c[3][2] = {{0, 0}, {1, 0}, {0, 1}};
      const int e1 = (e + 1) % 3;
      const double u1 = c[e1][0] - c[e][0], u2 = c[e1][1] - c[e][1];
      const double gd = g1 * u1 + g2 * u2, hd = H11 * u1 * u1 + 2 * H12 * u1 * u2 + H22 * u2 * u2;
      const double s = hd > 0 ? gd / hd : 0;
      d1 = s * u1;
      d2 = s * u2;
    };
    double nb[3] = {b[0] - d1 - d2, b[1] + d1, b[2] + d2};
    int exit_m = -1;
    double t_exit = 1;
    for (int m = 0; m < 3; ++m)
      if (nb[m] < 0) {
        const double tm = b[m] / (b[m] - nb[m]);
        if (tm < t_exit || exit_m < 0) t_exit = tm, exit_m = m;
      }
    if (exit_m >= 0) {
      const int e = (exit_m + 1) % 3;  // the edge opposite corner exit_m
      const Index h = 3 * f + Index(e);
      const Index tw = twin_[h];
      if (tw == kInvalidIndex || tw == entered || locked == e) {
        // S_h ends here, or we would only go back where we came from: the minimum is on
        // this edge. Newton along the edge, clamped to its ends.
        locked = e;
        take_edge_step(e);
        nb[0] = b[0] - d1 - d2, nb[1] = b[1] + d1, nb[2] = b[2] + d2;
        nb[exit_m] = 0;
        const int ea = e, eb = (e + 1) % 3;
        if (nb[ea] < 0) nb[eb] += nb[ea], nb[ea] = 0;
        if (nb[eb] < 0) nb[ea] += nb[eb], nb[eb] = 0;
        const double step3 = norm((nb[1] - b[1]) * P.X1 + (nb[2] - b[2]) * P.X2);
        std::copy(nb, nb + 3, b);
        if (step3 <= tol) {
          ok = true;
          if (tw == kInvalidIndex) {
            const double c[3][2] = {{0, 0}, {1, 0}, {0, 1}};
            const int e1 = (e + 1) % 3;
            const Vec3 along = (c[e1][0] - c[e][0]) * P.X1 + (c[e1][1] - c[e][1]) * P.X2;
            // The face lies to the left of its edge (counter-clockwise about N): outward is
            // along x N.
            on_boundary = dot(r, cross(along, P.N)) > 0;
          }
          return {f, b[1], b[2]};
        }
        continue;
      }
      // Cross into the neighbour at the exit point.
      for (int m = 0; m < 3; ++m) b[m] += t_exit * (nb[m] - b[m]);
      b[exit_m] = 0;
      const int ea = e, eb = (e + 1) % 3;
      const double s = std::clamp(b[eb] / (b[ea] + b[eb]), 0.0, 1.0);  // from corner ea to eb
      const Index g = tw / 3;
      const int j = int(tw % 3);  // g's corner j is f's corner eb, j+1 is f's ea
      double nbg[3] = {0, 0, 0};
      nbg[j] = s;
      nbg[(j + 1) % 3] = 1 - s;
      f = g;
      std::copy(nbg, nbg + 3, b);
      entered = tw;
      locked = -1;
      if (++moves > 10000) return {f, b[1], b[2]};
      continue;
    }
    const double step3 = norm(d1 * P.X1 + d2 * P.X2);
    std::copy(nb, nb + 3, b);
    locked = -1;
    if (step3 <= tol) {
      ok = true;
      return {f, b[1], b[2]};
    }
  }
  return {f, b[1], b[2]};
}

ChartPoint ReconstructedSurface::locate(const Vec3& p) const {
  if (!is_finite(p)) throw InputError("reconstruction: cannot project a non-finite point");
  if (cache_.valid && (p == last_query_ || p == cache_.point)) {
    if (p != last_query_) last_beyond_boundary_ = false, last_query_ = p;  // a point of S_h
    return cache_.chart;
  }
  bool ok = false, beyond = false;
  ChartPoint c;
  if (cache_.valid) {
    // From the last answer, if p is near it: within a quarter of the shortest edge of
    // its face (a path's next step, a projection of the point just returned). Newton
    // finds a local minimum, so a far point starts from its closest flat face instead.
    const Triangle& t = triangles_[cache_.chart.face];
    double l2 = norm2(positions_[t[1]] - positions_[t[0]]);
    l2 = std::min({l2, norm2(positions_[t[2]] - positions_[t[1]]), norm2(positions_[t[0]] - positions_[t[2]])});
    if (norm2(p - cache_.point) <= 0.0625 * l2) c = newton_from(p, cache_.chart, ok, beyond);
  }
  if (!ok) {
    if (!bvh_) bvh_ = std::make_unique<TriangleBvh>(TriangleBvh::build(positions_, triangles_));
    const TriangleBvh::Hit hit = bvh_->closest_point(p);
    const Triangle& t = triangles_[hit.face];
    c = newton_from(p, flat_closest(positions_[t[0]], positions_[t[1]], positions_[t[2]], p, hit.face), ok, beyond);
  }
  last_beyond_boundary_ = beyond;
  last_query_ = p;
  cache_.valid = true;
  cache_.chart = c;
  cache_.patch = evaluate(c.face, c.b1, c.b2);
  cache_.point = cache_.patch.X;
  // Shape operator S = -X G^-1 II G^-1 X^T (see the header).
  const PatchPoint& P = cache_.patch;
  const double G11 = dot(P.X1, P.X1), G12 = dot(P.X1, P.X2), G22 = dot(P.X2, P.X2);
  const double detG = G11 * G22 - G12 * G12;
  const double i11 = G22 / detG, i12 = -G12 / detG, i22 = G11 / detG;
  const double L11 = dot(P.X11, P.N), L12 = dot(P.X12, P.N), L22 = dot(P.X22, P.N);
  // A = G^-1 II, M = A G^-1.
  const double A11 = i11 * L11 + i12 * L12, A12 = i11 * L12 + i12 * L22, A21 = i12 * L11 + i22 * L12,
               A22 = i12 * L12 + i22 * L22;
  const double M11 = A11 * i11 + A12 * i12, M12 = A11 * i12 + A12 * i22, M21 = A21 * i11 + A22 * i12,
               M22 = A21 * i12 + A22 * i22;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      cache_.S[3 * i + k] = -(P.X1[i] * (M11 * P.X1[k] + M12 * P.X2[k]) + P.X2[i] * (M21 * P.X1[k] + M22 * P.X2[k]));
  return c;
}

const ReconstructedSurface::Cache& ReconstructedSurface::cached_at(const Vec3& q) const {
  locate(q);
  return cache_;
}

Vec3 ReconstructedSurface::closest_point(const Vec3& p) const {
  locate(p);
  return cache_.point;
}

Vec3 ReconstructedSurface::normal(const Vec3& q) const { return cached_at(q).patch.N; }

double ReconstructedSurface::gaussian_curvature(const Vec3& q) const { return cached_at(q).patch.K; }

Vec3 ReconstructedSurface::shape_operator(const Vec3& q, const Vec3& w) const {
  const Cache& c = cached_at(q);
  const Vec3 wt = w - dot(w, c.patch.N) * c.patch.N;
  return {c.S[0] * wt.x + c.S[1] * wt.y + c.S[2] * wt.z, c.S[3] * wt.x + c.S[4] * wt.y + c.S[5] * wt.z,
          c.S[6] * wt.x + c.S[7] * wt.y + c.S[8] * wt.z};
}

double ReconstructedSurface::distance(const Vec3& p) const {
  const Vec3 q = closest_point(p);
  return dot(p - q, cache_.patch.N);
}

bool ReconstructedSurface::beyond_boundary(const Vec3& p) const {
  locate(p);
  return last_beyond_boundary_;
}

double ReconstructedSurface::face_total_curvature(Index f, int levels) const {
  return integrate_reference_triangle(levels, [&](double b1, double b2) {
    const PatchPoint P = evaluate(f, b1, b2);
    return P.K * P.area_element;
  });
}

std::vector<Index> ReconstructedSurface::folded_faces() const {
  std::vector<Index> out;
  for (Index f = 0; f < num_faces(); ++f) {
    const Triangle& t = triangles_[f];
    const Vec3 n = cross(positions_[t[1]] - positions_[t[0]], positions_[t[2]] - positions_[t[0]]);
    if (!(dot(evaluate(f, 1.0 / 3, 1.0 / 3).N, n) > 0)) out.push_back(f);
  }
  return out;
}

double ReconstructedSurface::face_area(Index f, int levels) const {
  return integrate_reference_triangle(levels, [&](double b1, double b2) { return evaluate(f, b1, b2).area_element; });
}

}  // namespace gg
