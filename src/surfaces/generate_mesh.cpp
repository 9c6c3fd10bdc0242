// Mesh generators for the analytic surfaces (docs/model.md section 7): icospheres for sphere
// and ellipsoid, structured (u, v) grids for torus, cylinder, catenoid, plane and
// saddle, rings around the apex for the cone; and the seeded jitter of --irregular.
// Every vertex is computed from the exact parametrisation (or projected exactly onto
// the sphere), so it lies on the surface to rounding.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "surfaces/analytic_surfaces.h"

namespace gg {

namespace {

using std::numbers::pi;

// Jitter amplitude as a fraction of the local edge length (grid step).
constexpr double kJitterFraction = 0.35;
// Proposals tried per vertex before it is left where it was.
constexpr int kJitterTries = 8;

// A portable uniform double in [0, 1) from the 53 high bits of mt19937_64 (the
// standard distributions are not specified bit-for-bit across libraries).
class PortableRandom {
 public:
  explicit PortableRandom(unsigned long long seed) : engine_(seed) {}
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  // A uniform point of the unit disk, by rejection from the square.
  void disk(double& x, double& y) {
    do {
      x = 2 * uniform() - 1;
      y = 2 * uniform() - 1;
    } while (x * x + y * y > 1);
  }

 private:
  std::mt19937_64 engine_;
};

double min_corner_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  return std::min({angle_between(b - a, c - a), angle_between(c - b, a - b),
                   angle_between(a - c, b - c)});
}

// Faces around each vertex, CSR.
struct VertexFaces {
  std::vector<Index> offsets, faces;
};
VertexFaces vertex_faces(const TriangleSoup& s) {
  VertexFaces vf;
  vf.offsets.assign(s.positions.size() + 1, 0);
  for (const Triangle& t : s.triangles)
    for (Index v : t) ++vf.offsets[v + 1];
  for (std::size_t v = 0; v < s.positions.size(); ++v) vf.offsets[v + 1] += vf.offsets[v];
  vf.faces.resize(vf.offsets.back());
  std::vector<Index> fill(vf.offsets.begin(), vf.offsets.end() - 1);
  for (Index f = 0; f < Index(s.triangles.size()); ++f)
    for (Index v : s.triangles[f]) vf.faces[fill[v]++] = f;
  return vf;
}

// propose(v, x, y, out): the position of vertex v moved by the disk sample (x, y) in
// its own local units; false if v stays fixed.
using Proposal = std::function<bool(Index v, double x, double y, Vec3& out)>;

// Moves the vertices one by one in index order; a move is kept only if every face
// around the vertex still agrees with the surface normal at its centroid and keeps a
// minimum angle of min(kIrregularMinAngleDegrees, its angle in the regular mesh).
void jitter(TriangleSoup& s, const Surface& surface, unsigned long long seed,
            const Proposal& propose) {
  const VertexFaces vf = vertex_faces(s);
  const double bound = kIrregularMinAngleDegrees * pi / 180;
  std::vector<double> min_angle(s.triangles.size());
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    const Triangle& t = s.triangles[f];
    min_angle[f] = std::min(bound, min_corner_angle(s.positions[t[0]], s.positions[t[1]],
                                                    s.positions[t[2]]));
  }
  PortableRandom rng(seed);
  for (Index v = 0; v < Index(s.positions.size()); ++v) {
    const Vec3 original = s.positions[v];
    for (int attempt = 0; attempt < kJitterTries; ++attempt) {
      double x, y;
      rng.disk(x, y);
      Vec3 moved;
      if (!propose(v, x, y, moved)) break;
      s.positions[v] = moved;
      bool valid = true;
      for (Index k = vf.offsets[v]; k < vf.offsets[v + 1] && valid; ++k) {
        const Triangle& t = s.triangles[vf.faces[k]];
        const Vec3 &a = s.positions[t[0]], &b = s.positions[t[1]], &c = s.positions[t[2]];
        const Vec3 n = cross(b - a, c - a);
        const Vec3 centroid = (a + b + c) / 3;
        valid = min_corner_angle(a, b, c) >= min_angle[vf.faces[k]] &&
                dot(n, surface.normal(surface.closest_point(centroid))) > 0;
      }
      if (valid) break;
      s.positions[v] = original;
    }
  }
}

// --- icospheres ----------------------------------------------------------------------

// The unit icosphere mapped by p -> (sx x, sy y, sz z): a sphere or an ellipsoid.
TriangleSoup scaled_icosphere(const Surface& surface, const GenerateOptions& o, Vec3 scale) {
  TriangleSoup s = unit_icosphere(o.resolution);
  const std::vector<Vec3> unit = s.positions;
  auto map = [&](const Vec3& p) { return Vec3{scale.x * p.x, scale.y * p.y, scale.z * p.z}; };
  for (Vec3& p : s.positions) p = map(p);
  if (!o.irregular) return s;
  // Local length on the unit sphere: the shortest edge at each vertex.
  std::vector<double> h(unit.size(), 1e300);
  for (const Triangle& t : s.triangles)
    for (int i = 0; i < 3; ++i) {
      const double l = norm(unit[t[i]] - unit[t[(i + 1) % 3]]);
      h[t[i]] = std::min(h[t[i]], l);
      h[t[(i + 1) % 3]] = std::min(h[t[(i + 1) % 3]], l);
    }
  jitter(s, surface, o.seed, [&](Index v, double x, double y, Vec3& out) {
    const Vec3& p = unit[v];
    // Tangent frame at p: e1 orthogonal to p and to the axis least aligned with it.
    const Vec3 axis = std::abs(p.x) < 0.5 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 e1 = normalized(cross(p, axis)), e2 = cross(p, e1);
    out = map(normalized(p + kJitterFraction * h[v] * (x * e1 + y * e2)));
    return true;
  });
  return s;
}

// --- structured grids ----------------------------------------------------------------

// Vertex (i, j), i in [0, nu] (or [0, nu) if periodic in u), j likewise; position from
// map(a, b) with (a, b) in grid units, a along u and b along v of the parametrisation
// (so that the triangles are oriented along the surface normal).
struct GridSpec {
  int nu = 0, nv = 0;
  bool periodic_u = false, periodic_v = false;
  std::function<Vec3(double a, double b)> map;
};

TriangleSoup grid_mesh(const Surface& surface, const GridSpec& g, const GenerateOptions& o) {
  const int cu = g.periodic_u ? g.nu : g.nu + 1;  // vertex columns
  const int cv = g.periodic_v ? g.nv : g.nv + 1;
  auto id = [&](int i, int j) { return Index((j % cv) * cu + (i % cu)); };
  TriangleSoup s;
  s.positions.reserve(std::size_t(cu) * cv);
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) s.positions.push_back(g.map(i, j));
  s.triangles.reserve(2 * std::size_t(g.nu) * g.nv);
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      // Quad (i, j) .. (i+1, j+1), counter-clockwise in (u, v); one diagonal for all.
      const Index q00 = id(i, j), q10 = id(i + 1, j), q11 = id(i + 1, j + 1), q01 = id(i, j + 1);
      s.triangles.push_back({q00, q10, q11});
      s.triangles.push_back({q00, q11, q01});
    }
  if (o.irregular)
    jitter(s, surface, o.seed, [&](Index v, double x, double y, Vec3& out) {
      const int i = int(v) % cu, j = int(v) / cu;
      // On a boundary line (not periodic) a vertex moves only along that line.
      const bool fixed_a = !g.periodic_u && (i == 0 || i == g.nu);
      const bool fixed_b = !g.periodic_v && (j == 0 || j == g.nv);
      if (fixed_a && fixed_b) return false;
      out = g.map(i + (fixed_a ? 0 : kJitterFraction * x), j + (fixed_b ? 0 : kJitterFraction * y));
      return true;
    });
  return s;
}

// Segments (n_long, n_other) for a patch whose two directions have lengths l_u and l_v:
// `resolution` along the longer one, the other in proportion (at least `min_other`).
void split_segments(int resolution, double l_u, double l_v, int min_u, int min_v, int& nu, int& nv) {
  if (l_u >= l_v) {
    nu = resolution;
    nv = std::max(min_v, int(std::lround(resolution * l_v / l_u)));
  } else {
    nv = resolution;
    nu = std::max(min_u, int(std::lround(resolution * l_u / l_v)));
  }
}

// --- cone ----------------------------------------------------------------------------

// Rings k = 0 (base) .. nv - 1, then the apex. Ring k sits at v = k / nv and has
// m_k ~ n_base (1 - v) vertices (at least 3), staggered by half a step on odd rings;
// consecutive rings are zipped by merging their angles.
TriangleSoup cone_mesh(const Cone& cone, const GenerateOptions& o) {
  const double circumference = 2 * pi * cone.r(), slant = cone.slant_length();
  int n_base, nv;
  split_segments(o.resolution, circumference, slant, 3, 1, n_base, nv);
  std::vector<int> count(nv), first(nv + 1);
  std::vector<double> phase(nv);
  int total = 0;
  for (int k = 0; k < nv; ++k) {
    count[k] = std::max(3, int(std::lround(n_base * double(nv - k) / nv)));
    phase[k] = (k % 2) * 0.5;
    first[k] = total;
    total += count[k];
  }
  first[nv] = total;  // the apex
  auto param = [&](int k, double i, double dk) {  // ring k, fractional index i
    return cone.point(2 * pi * (i + phase[k]) / count[k], (k + dk) / nv);
  };
  TriangleSoup s;
  s.positions.reserve(total + 1);
  for (int k = 0; k < nv; ++k)
    for (int i = 0; i < count[k]; ++i) s.positions.push_back(param(k, i, 0));
  s.positions.push_back(cone.apex());
  for (int k = 0; k + 1 < nv; ++k) {
    // Outer ring B = k, inner ring A = k + 1 (towards the apex).
    const int mb = count[k], ma = count[k + 1];
    auto angle_b = [&](int j) { return (j + phase[k]) / mb; };  // in turns
    auto angle_a = [&](int i) { return (i + phase[k + 1]) / ma; };
    auto B = [&](int j) { return Index(first[k] + j % mb); };
    auto A = [&](int i) { return Index(first[k + 1] + i % ma); };
    int i = 0, j = 0;
    while (i < ma || j < mb) {
      const bool advance_b = i == ma || (j < mb && angle_b(j + 1) <= angle_a(i + 1));
      if (advance_b) {
        s.triangles.push_back({B(j), B(j + 1), A(i)});
        ++j;
      } else {
        s.triangles.push_back({B(j), A(i + 1), A(i)});
        ++i;
      }
    }
  }
  const int k = nv - 1;
  for (int j = 0; j < count[k]; ++j)
    s.triangles.push_back({Index(first[k] + j), Index(first[k] + (j + 1) % count[k]), Index(total)});
  if (o.irregular) {
    std::vector<int> ring(total);
    for (int r = 0; r < nv; ++r)
      for (int i = 0; i < count[r]; ++i) ring[first[r] + i] = r;
    jitter(s, cone, o.seed, [&](Index v, double x, double y, Vec3& out) {
      if (int(v) == total) return false;  // the apex stays
      const int r = ring[v];
      // The base ring moves only along the base circle.
      out = param(r, int(v) - first[r] + kJitterFraction * x, r == 0 ? 0 : kJitterFraction * y);
      return true;
    });
  }
  return s;
}

void check_segments(const Surface& surface, int resolution) {
  if (resolution < kMinSegments || resolution > kMaxSegments)
    throw UsageError(surface.name() + ": resolution " + std::to_string(resolution) +
                     " is out of range " + std::to_string(kMinSegments) + ".." +
                     std::to_string(kMaxSegments) + " (segments along the longest direction)");
}

}  // namespace

TriangleSoup generate_mesh(const Surface& surface, const GenerateOptions& o) {
  if (const auto* sphere = dynamic_cast<const Sphere*>(&surface)) {
    const double R = sphere->radius();
    return scaled_icosphere(surface, o, {R, R, R});
  }
  if (const auto* e = dynamic_cast<const Ellipsoid*>(&surface))
    return scaled_icosphere(surface, o, {e->a(), e->b(), e->c()});

  check_segments(surface, o.resolution);
  if (const auto* cone = dynamic_cast<const Cone*>(&surface)) return cone_mesh(*cone, o);

  GridSpec g;
  const ParameterDomain d = surface.domain();
  if (const auto* t = dynamic_cast<const Torus*>(&surface)) {
    // Isotropic on the centre circle: u-step 2 pi a / nu = v-step 2 pi b / nv.
    split_segments(o.resolution, t->a(), t->b(), 3, 3, g.nu, g.nv);
    g.periodic_u = g.periodic_v = true;
  } else if (const auto* c = dynamic_cast<const Cylinder*>(&surface)) {
    split_segments(o.resolution, 2 * pi * c->r(), c->h(), 3, 1, g.nu, g.nv);
    g.periodic_u = true;
  } else if (const auto* cat = dynamic_cast<const Catenoid*>(&surface)) {
    // Rows equally spaced in meridian arc length s = c sinh(z / c); the ring length
    // taken as the mean of waist and rim.
    const double cc = cat->c(), half_s = cc * std::sinh(cat->h() / (2 * cc));
    const double ring = pi * cc * (1 + std::cosh(cat->h() / (2 * cc)));
    split_segments(o.resolution, ring, 2 * half_s, 3, 1, g.nu, g.nv);
    g.periodic_u = true;
    const int nu = g.nu, nv = g.nv;
    g.map = [cat, cc, half_s, nu, nv](double a, double b) {
      const double s = -half_s + 2 * half_s * b / nv;
      return cat->point(2 * pi * a / nu, cc * std::asinh(s / cc));
    };
  } else if (dynamic_cast<const Plane*>(&surface) || dynamic_cast<const Saddle*>(&surface)) {
    g.nu = g.nv = o.resolution;
  } else {
    throw UsageError("no mesh generator for surface " + surface.spec());
  }
  if (!g.map) {
    const int nu = g.nu, nv = g.nv;
    g.map = [&surface, d, nu, nv](double a, double b) {
      return surface.point(d.u_min + (d.u_max - d.u_min) * a / nu,
                           d.v_min + (d.v_max - d.v_min) * b / nv);
    };
  }
  return grid_mesh(surface, g, o);
}

}  // namespace gg
