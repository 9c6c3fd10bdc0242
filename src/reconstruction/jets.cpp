// Vertex jets, by our fitter or CGAL's Monge_via_jet_fitting: see jets.h. The only file
// of the reconstruction that includes CGAL.
#include "reconstruction/jets.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"
#include "reconstruction/jet_fit.h"

namespace gg {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
using Fitting = CGAL::Monge_via_jet_fitting<Kernel>;

int coefficient_count(int d) { return (d + 1) * (d + 2) / 2; }
int needed_points(int d) { return coefficient_count(d) + (coefficient_count(d) + 3) / 4; }
constexpr double kMinNormalAgreement = 0.5;  // cos 60 degrees

Vec3 to_vec(const Kernel::Vector_3& v) { return {v.x(), v.y(), v.z()}; }

// Area-weighted vertex normal (sum of the incident faces' cross products).
Vec3 vertex_normal(const HalfedgeMesh& mesh, Index v) {
  Vec3 n{};
  mesh.for_each_outgoing(v, [&](Index h) {
    const Vec3 p = mesh.position(v), a = mesh.position(mesh.head(h)), b = mesh.position(mesh.tail(mesh.prev(h)));
    n += cross(a - p, b - p);
  });
  return normalized(n);
}

// Breadth-first rings around a vertex, reusing its buffers between vertices.
class RingCollector {
 public:
  explicit RingCollector(const HalfedgeMesh& mesh) : mesh_(mesh), stamp_(mesh.num_vertices(), 0) {}
  // Starts at v: ring 0 is {v}.
  void start(Index v) {
    ++epoch_;
    order_.clear();
    order_.push_back(v);
    stamp_[v] = epoch_;
    ring_end_.assign(1, 1);
  }
  // Adds the next ring; returns false if it is empty (the component is exhausted).
  bool grow() {
    const std::size_t begin = ring_end_.size() >= 2 ? ring_end_[ring_end_.size() - 2] : 0;
    const std::size_t end = ring_end_.back();
    for (std::size_t i = begin; i < end; ++i)
      mesh_.for_each_outgoing(order_[i], [&](Index h) {
        // Both the head and the far corner of the face: a boundary vertex's last
        // neighbour is reached only as a far corner.
        for (const Index w : {mesh_.head(h), mesh_.tail(mesh_.prev(h))})
          if (stamp_[w] != epoch_) {
            stamp_[w] = epoch_;
            order_.push_back(w);
          }
      });
    ring_end_.push_back(order_.size());
    return ring_end_.back() > end;
  }
  int rings() const { return int(ring_end_.size()) - 1; }
  const std::vector<Index>& vertices() const { return order_; }

 private:
  const HalfedgeMesh& mesh_;
  std::vector<unsigned> stamp_;
  unsigned epoch_ = 0;
  std::vector<Index> order_;
  std::vector<std::size_t> ring_end_;
};

struct FitAttempt {
  bool ok = false;
  double condition = 0, normal_agreement = 0;
  int points = 0;
};

// Fills the vertex-side fields of a jet (k1 >= k2 and their directions).
void set_curvatures(double k1, double k2, const Vec3& e1, const Vec3& e2, VertexJet& jet) {
  if (k1 >= k2) {
    jet.k1 = k1, jet.k2 = k2, jet.dir1 = e1, jet.dir2 = e2;
  } else {
    jet.k1 = k2, jet.k2 = k1, jet.dir1 = e2, jet.dir2 = e1;
  }
}

// One fit of degree d by CGAL on the given points (first = the vertex).
FitAttempt try_fit_cgal(const std::vector<Vec3>& pts, int d, const Vec3& mesh_normal, double min_agreement,
                        VertexJet& jet) {
  FitAttempt at;
  at.points = int(pts.size());
  if (at.points < needed_points(d)) return at;
  std::vector<Point3> points;
  points.reserve(pts.size());
  for (const Vec3& p : pts) points.emplace_back(p.x, p.y, p.z);
  Fitting fitting;
  Fitting::Monge_form monge = fitting(points.begin(), points.end(), std::size_t(d), std::size_t(d));
  at.condition = fitting.condition_number();
  if (!(at.condition <= kMaxJetCondition)) return at;  // also rejects NaN
  const Kernel::Vector_3 given(mesh_normal.x, mesh_normal.y, mesh_normal.z);
  monge.comply_wrt_given_normal(given);
  const Vec3 n = to_vec(monge.normal_direction());
  at.normal_agreement = dot(n, mesh_normal);
  if (!(at.normal_agreement >= min_agreement)) return at;
  const std::vector<double> c = monge.coefficients();
  // c: k1 k2 | b0 b1 b2 b3 | c0 c1 c2 c3 c4 (CGAL's Monge form
  // z = (k1 x^2 + k2 y^2)/2 + (b0 x^3 + 3 b1 x^2 y + 3 b2 x y^2 + b3 y^3)/6
  //   + (c0 x^4 + 4 c1 x^3 y + 6 c2 x^2 y^2 + 4 c3 x y^3 + c4 y^4)/24).
  for (const double x : c)
    if (!std::isfinite(x)) return at;
  const Kernel::Point_3 o = monge.origin();
  jet.origin = jet.point = {o.x(), o.y(), o.z()};
  jet.d1 = to_vec(monge.maximal_principal_direction());
  jet.d2 = to_vec(monge.minimal_principal_direction());
  jet.axis = jet.normal = n;
  if (!is_finite(jet.origin) || !is_finite(jet.d1) || !is_finite(jet.d2) || !is_finite(jet.axis)) return at;
  jet.c.fill(0.0);
  jet.c[3] = c[0] / 2;
  jet.c[5] = c[1] / 2;
  if (d >= 3) {
    jet.c[6] = c[2] / 6;
    jet.c[7] = c[3] / 2;
    jet.c[8] = c[4] / 2;
    jet.c[9] = c[5] / 6;
  }
  if (d >= 4) {
    jet.c[10] = c[6] / 24;
    jet.c[11] = c[7] / 6;
    jet.c[12] = c[8] / 4;
    jet.c[13] = c[9] / 6;
    jet.c[14] = c[10] / 24;
  }
  // Our principal curvatures are minus CGAL's (S w = D_w n; see jets.h).
  set_curvatures(-c[0], -c[1], jet.d1, jet.d2, jet);
  jet.degree = std::uint8_t(d);
  jet.points = std::uint16_t(std::min(at.points, 65535));
  jet.condition = at.condition;
  at.ok = true;
  return at;
}

// One fit of degree d by our fitter (reconstruction/jet_fit.h).
FitAttempt try_fit_own(const std::vector<Vec3>& pts, int d, const Vec3& mesh_normal, double min_agreement,
                       VertexJet& jet) {
  FitAttempt at;
  at.points = int(pts.size());
  if (at.points < needed_points(d)) return at;
  const JetFit f = fit_jet(pts, d, mesh_normal);
  at.condition = f.ok ? f.condition : std::numeric_limits<double>::infinity();
  if (!f.ok || !(at.condition <= kMaxJetCondition)) return at;
  at.normal_agreement = dot(f.normal, mesh_normal);
  if (!(at.normal_agreement >= min_agreement)) return at;
  jet.origin = f.origin;
  jet.d1 = f.d1;
  jet.d2 = f.d2;
  jet.axis = f.n;
  jet.c = f.c;
  jet.point = f.point;
  jet.normal = f.normal;
  set_curvatures(f.k1, f.k2, f.dir1, f.dir2, jet);
  jet.degree = std::uint8_t(d);
  jet.points = std::uint16_t(std::min(at.points, 65535));
  jet.condition = at.condition;
  at.ok = true;
  return at;
}

}  // namespace

VertexJet::Height VertexJet::height(double u, double v) const {
  // c00 c10 c01 | c20 c11 c02 | c30 c21 c12 c03 | c40 c31 c22 c13 c04
  const double uu = u * u, vv = v * v, uv = u * v;
  Height r;
  r.h = c[0] + c[1] * u + c[2] * v + c[3] * uu + c[4] * uv + c[5] * vv + c[6] * uu * u + c[7] * uu * v +
        c[8] * u * vv + c[9] * vv * v + c[10] * uu * uu + c[11] * uu * uv + c[12] * uu * vv + c[13] * uv * vv +
        c[14] * vv * vv;
  r.hu = c[1] + 2 * c[3] * u + c[4] * v + 3 * c[6] * uu + 2 * c[7] * uv + c[8] * vv + 4 * c[10] * uu * u +
         3 * c[11] * uu * v + 2 * c[12] * u * vv + c[13] * vv * v;
  r.hv = c[2] + c[4] * u + 2 * c[5] * v + c[7] * uu + 2 * c[8] * uv + 3 * c[9] * vv + c[11] * uu * u +
         2 * c[12] * uu * v + 3 * c[13] * u * vv + 4 * c[14] * vv * v;
  r.huu = 2 * c[3] + 6 * c[6] * u + 2 * c[7] * v + 12 * c[10] * uu + 6 * c[11] * uv + 2 * c[12] * vv;
  r.huv = c[4] + 2 * c[7] * u + 2 * c[8] * v + 3 * c[11] * uu + 4 * c[12] * uv + 3 * c[13] * vv;
  r.hvv = 2 * c[5] + 2 * c[8] * u + 6 * c[9] * v + 2 * c[12] * uu + 6 * c[13] * uv + 12 * c[14] * vv;
  return r;
}

JetFitter parse_jet_fitter(const std::string& name) {
  if (name == "own") return JetFitter::own;
  if (name == "cgal") return JetFitter::cgal;
  throw UsageError("unknown --jet-fitter '" + name + "' (expected own or cgal)");
}

int parse_jet_degree(const std::string& text) {
  if (text == "2") return 2;
  if (text == "3") return 3;
  if (text == "4") return 4;
  throw UsageError("--jet-degree must be 2, 3 or 4, not '" + text + "'");
}

Jets fit_vertex_jets(const HalfedgeMesh& mesh, const JetOptions& options) {
  if (options.degree < 2 || options.degree > 4)
    throw UsageError("jet degree must be 2, 3 or 4, not " + std::to_string(options.degree));
  if (options.min_rings < 1 || options.min_rings > kMaxJetRings)
    throw UsageError("--jet-rings must be in 1.." + std::to_string(kMaxJetRings) + ", not " +
                     std::to_string(options.min_rings));
  Jets jets;
  jets.degree = options.degree;
  jets.vertex.resize(mesh.num_vertices());
  RingCollector rings(mesh);
  std::vector<Vec3> points;
  const auto try_fit = options.fitter == JetFitter::cgal ? try_fit_cgal : try_fit_own;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.is_isolated_vertex(v)) continue;
    VertexJet& jet = jets.vertex[v];
    const Vec3 n = vertex_normal(mesh, v);
    if (!(norm(n) > 0)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "vertex %u: no jet: its faces have no normal (zero total area)", unsigned(v));
      throw InputError(buf);
    }
    FitAttempt last;
    int last_rings = 0;
    bool fitted = false;
    // Rings grown from options.min_rings until a fit of degree d is well posed.
    auto attempt = [&](int d, double min_agreement) {
      rings.start(v);
      bool more = true;
      while (rings.rings() < options.min_rings && more) more = rings.grow();
      for (;;) {
        points.clear();
        for (const Index w : rings.vertices()) points.push_back(mesh.position(w));
        last = try_fit(points, d, n, min_agreement, jet);
        last_rings = rings.rings();
        if (last.ok) return true;
        // A fit that turned away from the mesh normal only gets worse on larger rings.
        if (last.points >= needed_points(d) && last.condition <= kMaxJetCondition) return false;
        if (rings.rings() >= kMaxJetRings || !more) return false;
        more = rings.grow();
      }
    };
    for (int d = options.degree; d >= 2 && !fitted; --d) fitted = attempt(d, kMinNormalAgreement);
    // Last resort where the mesh folds (its vertex normal means little there): degree 2
    // without the normal test, flagged.
    if (!fitted && (fitted = attempt(2, -2.0))) jet.unchecked_normal = true;
    if (!fitted) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "vertex %u: no well-posed jet of degree 2 to %d within %d rings (%d points, %d needed for "
                    "degree 2; condition %.3g, bound %.0e): the neighbourhood is too small or degenerate",
                    unsigned(v), options.degree, last_rings, last.points, needed_points(2), last.condition,
                    kMaxJetCondition);
      throw InputError(buf);
    }
    jet.valid = true;
    jet.boundary = mesh.is_boundary_vertex(v);
    jet.fallback = jet.degree < options.degree || jet.unchecked_normal;
    jets.unchecked_normals += jet.unchecked_normal ? 1 : 0;
    jet.rings = std::uint8_t(last_rings);
    jets.fallbacks += jet.fallback ? 1 : 0;
    jets.boundary_vertices += jet.boundary ? 1 : 0;
    jets.max_rings = std::max(jets.max_rings, last_rings);
    jets.max_condition = std::max(jets.max_condition, jet.condition);
  }
  return jets;
}

}  // namespace gg
