// The triangle BVH (geometry/triangle_bvh.h) against a brute-force scan of every face
// with the same point-triangle function (same face on ties, same bits), on icospheres,
// irregular tori, meshes with degenerate and duplicated faces, a mesh far from the
// origin, and at vertices and on edges. The point-triangle function itself against a
// quadruple-precision reference computed here another way (exact normal and signed
// areas, plus the three edges), and against locate.h's closest_point_on_mesh (2D frames).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "dynamics/locate.h"
#include "geometry/face_frames.h"
#include "geometry/triangle_bvh.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Brute {
  Index face = kInvalidIndex;
  TriangleClosestPoint cp{{}, 0, 0, kInf};
};

// Every face, the first minimum kept: the lowest face index on ties.
Brute brute_force(const TriangleSoup& s, const Vec3& p) {
  Brute best;
  for (Index f = 0; f < s.triangles.size(); ++f) {
    const Triangle& t = s.triangles[f];
    const TriangleClosestPoint cp = closest_point_on_triangle(p, s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]);
    if (cp.distance2 < best.cp.distance2) best = {f, cp};
  }
  return best;
}

double max_abs_coordinate(const TriangleSoup& s) {
  double m = 0;
  for (const Vec3& x : s.positions) m = std::max({m, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
  return m;
}

// The hit is the brute force's, bit for bit, and lies on its face.
void expect_matches_brute_force(const TriangleBvh& bvh, const TriangleSoup& s, const Vec3& p) {
  const TriangleBvh::Hit hit = bvh.closest_point(p);
  const Brute ref = brute_force(s, p);
  ASSERT_EQ(hit.face, ref.face) << "p = " << p.x << " " << p.y << " " << p.z;
  EXPECT_EQ(hit.distance, std::sqrt(ref.cp.distance2));
  EXPECT_EQ(hit.point, ref.cp.point);
  EXPECT_EQ(hit.b1, ref.cp.b1);
  EXPECT_EQ(hit.b2, ref.cp.b2);
  // On the face: valid barycentrics that give the point back, and the distance is the
  // point's.
  EXPECT_GE(hit.b1, 0);
  EXPECT_GE(hit.b2, 0);
  EXPECT_LE(hit.b1 + hit.b2, 1 + 1e-15);
  const Triangle& t = s.triangles[hit.face];
  const Vec3 a = s.positions[t[0]], b = s.positions[t[1]], c = s.positions[t[2]];
  const Vec3 q = a + hit.b1 * (b - a) + hit.b2 * (c - a);
  EXPECT_LE(norm(q - hit.point), 1e-14 * (max_abs_coordinate(s) + 1e-300));
  EXPECT_EQ(hit.distance, norm(p - hit.point));
}

// ---- a reference for one triangle, in quadruple precision ----------------------------

// Products of doubles are exact in binary128, so the normal and the signed areas below
// are exact or nearly (no cancellation can hurt): the inside test and the plane distance
// are right for any triangle, needles and slivers included.
#ifdef __SIZEOF_FLOAT128__
using Real = __float128;
#else
using Real = long double;
#endif
struct RVec {
  Real x, y, z;
};
RVec rv(const Vec3& v) { return {v.x, v.y, v.z}; }
RVec operator-(RVec a, RVec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
RVec operator+(RVec a, RVec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
RVec operator*(Real s, RVec a) { return {s * a.x, s * a.y, s * a.z}; }
Real rdot(RVec a, RVec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
RVec rcross(RVec a, RVec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

Real segment_distance2(RVec p, RVec a, RVec b) {
  const RVec e = b - a;
  const Real l2 = rdot(e, e);
  Real t = l2 > 0 ? rdot(p - a, e) / l2 : Real(0);
  t = t < 0 ? Real(0) : (t > 1 ? Real(1) : t);
  const RVec d = p - (a + t * e);
  return rdot(d, d);
}

// The minimum over the three edges and, if the foot of p on the plane is inside (signed
// areas against the normal), the plane distance: not Ericson's regions.
double reference_distance(const Vec3& p3, const Vec3& a3, const Vec3& b3, const Vec3& c3) {
  const RVec p = rv(p3), a = rv(a3), b = rv(b3), c = rv(c3);
  Real best = segment_distance2(p, a, b);
  best = std::min(best, segment_distance2(p, a, c));
  best = std::min(best, segment_distance2(p, b, c));
  const RVec n = rcross(b - a, c - a);
  const Real n2 = rdot(n, n);
  if (n2 > 0 && rdot(n, rcross(b - a, p - a)) >= 0 && rdot(n, rcross(c - b, p - b)) >= 0 &&
      rdot(n, rcross(a - c, p - c)) >= 0) {
    const Real h = rdot(n, p - a);
    best = std::min(best, h * h / n2);
  }
  return std::sqrt(double(best));
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    if (norm(v) > 1e-3) return normalized(v);
  }
}

// Query points around a surface of size ~`scale` centred at `centre`: a quarter within
// 1e-3 of radius `scale`, a quarter within 0.3, a quarter anywhere inside, a quarter far
// (up to 100 scales).
std::vector<Vec3> query_points(std::uint64_t seed, int n, double scale, Vec3 centre = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i) {
    double r = 0;
    switch (i % 4) {
      case 0: r = 1 + 1e-3 * (2 * u(rng) - 1); break;
      case 1: r = 1 + 0.3 * (2 * u(rng) - 1); break;
      case 2: r = u(rng); break;
      default: r = 1 + 99 * u(rng); break;
    }
    out.push_back(centre + (scale * r) * random_unit(rng));
  }
  return out;
}

TriangleSoup torus_soup(bool irregular, unsigned long long seed = 1) {
  return generate_mesh(*parse_surface("torus:a=2,b=1"), {.resolution = 32, .irregular = irregular, .seed = seed});
}

// ---- closest_point_on_triangle ---------------------------------------------------------

TEST(ClosestPointOnTriangle, EachRegionOfOneTriangle) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0}, c{0, 2, 0};
  struct Case {
    Vec3 p, point;
    double b1, b2;
  };
  const Case cases[] = {
      {{-1, -1, 1}, a, 0, 0},             // vertex a
      {{3, -1, 0}, b, 1, 0},              // vertex b
      {{-0.5, 3, 2}, c, 0, 1},            // vertex c
      {{1, -1, 3}, {1, 0, 0}, 0.5, 0},    // edge ab
      {{-2, 0.5, 0}, {0, 0.5, 0}, 0, 0.25},  // edge ac
      {{2, 2, -1}, {1, 1, 0}, 0.5, 0.5},  // edge bc
      {{0.5, 0.25, -4}, {0.5, 0.25, 0}, 0.25, 0.125},  // face
      {{0.5, 0.25, 0}, {0.5, 0.25, 0}, 0.25, 0.125},   // on the face
  };
  for (const Case& k : cases) {
    const TriangleClosestPoint r = closest_point_on_triangle(k.p, a, b, c);
    EXPECT_EQ(r.point, k.point) << k.p.x << " " << k.p.y << " " << k.p.z;
    EXPECT_EQ(r.b1, k.b1);
    EXPECT_EQ(r.b2, k.b2);
    EXPECT_EQ(r.distance2, norm2(k.p - k.point));
  }
}

TEST(ClosestPointOnTriangle, MatchesReferenceOnRandomTriangles) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int i = 0; i < 100000; ++i) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    // Points near the triangle (in its plane or just off it) and far from it.
    const double s = i % 3 == 0 ? 1e-6 : (i % 3 == 1 ? 1.0 : 30.0);
    const Vec3 p = (a + b + c) / 3 + s * Vec3{u(rng), u(rng), u(rng)};
    const TriangleClosestPoint r = closest_point_on_triangle(p, a, b, c);
    const double ref = reference_distance(p, a, b, c);
    const double err = std::abs(std::sqrt(r.distance2) - ref) / (norm(p) + 2);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-15) << "triangle " << i;
    ASSERT_GE(r.b1, 0);
    ASSERT_GE(r.b2, 0);
    ASSERT_LE(r.b1 + r.b2, 1);
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

// Degenerate triangles: repeated corners, three equal corners, exactly collinear corners
// (small integers on a line), a needle and a sliver. No NaN; the distance is the
// reference's (the closest point of the segment / point the triangle collapses to).
TEST(ClosestPointOnTriangle, DegenerateTrianglesGiveTheSegmentsDistance) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-3, 3);
  const Vec3 o{0.25, -0.5, 1}, d{1, 2, -2};
  const std::vector<std::array<Vec3, 3>> tris = {
      {o, o, o},
      {o, o, o + d},
      {o, o + d, o},
      {o + d, o, o},
      {o, o + d, o + 2 * d},      // collinear, exact (small binary fractions)
      {o + 2 * d, o, o + d},
      {o + d, o + 2 * d, o},
      {o, o + 3 * d, o + 1.5 * d},
      {o, o + d, o + d + Vec3{1e-9, 0, 0}},    // needle
      {o, o + d, o + 0.5 * d + Vec3{0, 0, 1e-12}},  // sliver
  };
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const auto& t = tris[k];
    for (int i = 0; i < 10000; ++i) {
      Vec3 p{u(rng), u(rng), u(rng)};
      if (i % 2) p = o + u(rng) * d + 1e-3 * Vec3{u(rng), u(rng), u(rng)};  // near the line
      const TriangleClosestPoint r = closest_point_on_triangle(p, t[0], t[1], t[2]);
      ASSERT_TRUE(std::isfinite(r.distance2) && is_finite(r.point)) << "triangle " << k;
      const double ref = reference_distance(p, t[0], t[1], t[2]);
      ASSERT_NEAR(std::sqrt(r.distance2), ref, 1e-15 * (norm(p) + 4)) << "triangle " << k << " query " << i;
      ASSERT_GE(r.b1, 0);
      ASSERT_GE(r.b2, 0);
      ASSERT_LE(r.b1 + r.b2, 1);
      const Vec3 q = t[0] + r.b1 * (t[1] - t[0]) + r.b2 * (t[2] - t[0]);
      ASSERT_LE(norm(q - r.point), 1e-14 * 8) << "triangle " << k;
    }
  }
}

// Needles (one short edge) and slivers (a corner near the opposite edge) of widths 1e-2
// down to 1e-14 and 0, queried near the plane, where the region tests are in doubt and a
// plain computation of the plane or of the barycentrics loses digits as 1/sin or
// 1/sin^2 of the smallest angle: the distance stays within a few ulps of the corners'.
TEST(ClosestPointOnTriangle, NeedlesAndSliversToAFewUlps) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1, 1);
  for (double width : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 0.0}) {
    double worst = 0;
    for (int i = 0; i < 30000; ++i) {
      const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
      const double t = 0.5 * (u(rng) + 1);
      const Vec3 off{u(rng), u(rng), u(rng)};
      const Vec3 c = (i % 2 ? b : a + t * (b - a)) + width * off;  // needle : sliver
      const double spread = i % 3 == 0 ? 1e-9 : (i % 3 == 1 ? 1e-4 : 1.0);
      const Vec3 p = a + t * (b - a) + spread * Vec3{u(rng), u(rng), u(rng)};
      const TriangleClosestPoint r = closest_point_on_triangle(p, a, b, c);
      const double err = std::abs(std::sqrt(r.distance2) - reference_distance(p, a, b, c));
      worst = std::max(worst, err);
      ASSERT_LE(err, 2e-15) << "width " << width << " triangle " << i;
      ASSERT_GE(r.b1, 0);
      ASSERT_GE(r.b2, 0);
      ASSERT_LE(r.b1 + r.b2, 1);
    }
    RecordProperty("worst_error_width_" + std::to_string(width), std::to_string(worst));
  }
}

// The same distances as the existing brute force of locate.h (2D frames, another
// formula), to rounding.
TEST(ClosestPointOnTriangle, AgreesWithLocateOnATorus) {
  const HalfedgeMesh mesh = HalfedgeMesh::build(torus_soup(true));
  const FaceFrames frames = FaceFrames::build(mesh);
  const TriangleBvh bvh = TriangleBvh::build(mesh);
  for (const Vec3& p : query_points(13, 400, 3.0)) {
    const MeshPoint m = closest_point_on_mesh(frames, p);
    const TriangleBvh::Hit h = bvh.closest_point(p);
    EXPECT_NEAR(h.distance, m.distance, 1e-14 * (norm(p) + 3));
  }
}

// ---- the BVH against the brute force -------------------------------------------------

TEST(TriangleBvh, IcosphereMatchesBruteForce) {
  for (int level : {0, 1, 3, 5}) {
    const TriangleSoup s = unit_icosphere(level);
    const TriangleBvh bvh = TriangleBvh::build(s);
    EXPECT_EQ(bvh.num_faces(), s.triangles.size());
    const int n = level == 5 ? 1500 : 3000;
    for (const Vec3& p : query_points(100 + level, n, 1.0)) expect_matches_brute_force(bvh, s, p);
  }
}

TEST(TriangleBvh, IrregularTorusMatchesBruteForce) {
  for (unsigned long long seed : {1ull, 2ull}) {
    const TriangleSoup s = torus_soup(true, seed);
    const TriangleBvh bvh = TriangleBvh::build(HalfedgeMesh::build(s));
    for (const Vec3& p : query_points(200 + seed, 3000, 3.0)) expect_matches_brute_force(bvh, s, p);
    // Points just off the surface (the near case that matters for locating a walk start).
    std::mt19937_64 rng(300 + seed);
    std::uniform_int_distribution<Index> face(0, Index(s.triangles.size() - 1));
    std::uniform_real_distribution<double> u(0, 1), off(-1e-6, 1e-6);
    for (int i = 0; i < 3000; ++i) {
      const Triangle& t = s.triangles[face(rng)];
      double x = u(rng), y = u(rng);
      if (x + y > 1) x = 1 - x, y = 1 - y;
      const Vec3 a = s.positions[t[0]], b = s.positions[t[1]], c = s.positions[t[2]];
      const Vec3 p = a + x * (b - a) + y * (c - a) + Vec3{off(rng), off(rng), off(rng)};
      expect_matches_brute_force(bvh, s, p);
    }
  }
}

// Degenerate faces (all kinds) mixed into a regular mesh, and duplicated faces: ties
// between identical faces go to the lower index.
TEST(TriangleBvh, DegenerateAndDuplicatedFacesMatchBruteForce) {
  TriangleSoup s = unit_icosphere(2);
  const Index v0 = Index(s.positions.size());
  s.positions.push_back({0.3, 0.2, 1.5});
  s.positions.push_back({0.3, 0.2, 1.5});            // coincident with v0
  s.positions.push_back({0.3 + 0.25, 0.2 + 0.5, 1.5 - 0.5});  // collinear with v0 and the next
  s.positions.push_back({0.3 + 0.5, 0.2 + 1.0, 1.5 - 1.0});
  std::vector<Triangle> extra = {
      {v0, v0, v0}, {v0, v0 + 1, v0 + 2}, {v0, v0 + 2, v0 + 3}, {v0 + 3, v0, v0 + 2},
      {0, 0, 1}, {5, 6, 5}, {7, 8, 8},
  };
  // Duplicates of existing faces, before and after them.
  std::vector<Triangle> tris = {s.triangles[17], s.triangles[40]};
  tris.insert(tris.end(), s.triangles.begin(), s.triangles.end());
  tris.insert(tris.end(), extra.begin(), extra.end());
  tris.push_back(s.triangles[3]);
  tris.push_back(s.triangles[3]);
  s.triangles = tris;
  const TriangleBvh bvh = TriangleBvh::build(s);
  for (const Vec3& p : query_points(400, 4000, 1.2)) expect_matches_brute_force(bvh, s, p);
  std::mt19937_64 rng(401);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p = s.positions[v0 + Index(i % 4)] + Vec3{u(rng), u(rng), u(rng)};
    expect_matches_brute_force(bvh, s, p);
  }
  // Just outside the centroid of original face 17 (now face 19, and its copy face 0) and
  // of original face 3 (now face 5, copied twice at the end): the lowest copy wins.
  for (Index f : {17u, 3u}) {
    const Triangle& t = s.triangles[f + 2];
    const Vec3 c = (s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3;
    EXPECT_EQ(bvh.closest_point(c * 1.001).face, f == 17 ? 0u : f + 2) << f;
  }
}

// Exactly at every vertex: distance 0, the vertex itself, the lowest face of its fan.
// Exactly on edges (interpolated points): the brute force's face, distance ~0.
TEST(TriangleBvh, VerticesAndEdges) {
  const TriangleSoup s = torus_soup(true);
  const TriangleBvh bvh = TriangleBvh::build(s);
  std::vector<Index> lowest(s.positions.size(), kInvalidIndex);
  for (Index f = 0; f < s.triangles.size(); ++f)
    for (Index v : s.triangles[f]) lowest[v] = std::min(lowest[v], f);
  for (Index v = 0; v < s.positions.size(); ++v) {
    const TriangleBvh::Hit h = bvh.closest_point(s.positions[v]);
    ASSERT_EQ(h.distance, 0.0);
    ASSERT_EQ(h.point, s.positions[v]);
    ASSERT_EQ(h.face, lowest[v]);
    expect_matches_brute_force(bvh, s, s.positions[v]);
  }
  std::mt19937_64 rng(500);
  std::uniform_real_distribution<double> u(0, 1);
  for (Index f = 0; f < s.triangles.size(); f += 3) {
    const Triangle& t = s.triangles[f];
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = s.positions[t[i]], b = s.positions[t[(i + 1) % 3]];
      const Vec3 p = a + u(rng) * (b - a);
      const TriangleBvh::Hit h = bvh.closest_point(p);
      EXPECT_LE(h.distance, 1e-15 * 4);
      expect_matches_brute_force(bvh, s, p);
    }
  }
}

// Far from the origin (coordinates ~1e6, edges ~0.2): the pruning margin scales with the
// coordinates, the answers still match.
TEST(TriangleBvh, MeshFarFromTheOrigin) {
  TriangleSoup s = torus_soup(true, 3);
  const Vec3 shift{1e6, -2.5e6, 3e5};
  for (Vec3& x : s.positions) x += shift;
  const TriangleBvh bvh = TriangleBvh::build(s);
  for (const Vec3& p : query_points(600, 2000, 3.0, shift)) expect_matches_brute_force(bvh, s, p);
}

TEST(TriangleBvh, SingleTriangleAndOneFace) {
  const TriangleSoup one{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
  const TriangleBvh bvh = TriangleBvh::build(one);
  EXPECT_EQ(bvh.num_faces(), 1u);
  EXPECT_EQ(bvh.num_nodes(), 1u);
  EXPECT_EQ(bvh.depth(), 1);
  const TriangleBvh::Hit h = bvh.closest_point({0.25, 0.25, 2});
  EXPECT_EQ(h.face, 0u);
  EXPECT_EQ(h.point, (Vec3{0.25, 0.25, 0}));
  EXPECT_EQ(h.b1, 0.25);
  EXPECT_EQ(h.b2, 0.25);
  EXPECT_EQ(h.distance, 2.0);
  for (const Vec3& p : query_points(700, 500, 1.0)) expect_matches_brute_force(bvh, one, p);
  // One face of a larger soup (unused vertices are ignored, even non-finite ones).
  TriangleSoup big = unit_icosphere(1);
  big.positions.push_back({std::nan(""), 0, 0});
  big.triangles = {big.triangles[33]};
  const TriangleBvh b1 = TriangleBvh::build(big);
  for (const Vec3& p : query_points(701, 500, 1.0)) expect_matches_brute_force(b1, big, p);
}

TEST(TriangleBvh, MaxDistance) {
  const TriangleSoup s = torus_soup(true);
  const TriangleBvh bvh = TriangleBvh::build(s);
  std::mt19937_64 rng(800);
  std::uniform_real_distribution<double> u(0, 0.5);
  for (const Vec3& p : query_points(801, 2000, 3.0)) {
    const TriangleBvh::Hit full = bvh.closest_point(p);
    for (double r : {u(rng), full.distance, std::nextafter(full.distance, 0.0), kInf}) {
      const TriangleBvh::Hit h = bvh.closest_point(p, r);
      if (full.distance <= r) {
        EXPECT_EQ(h.face, full.face);
        EXPECT_EQ(h.distance, full.distance);
        EXPECT_EQ(h.point, full.point);
      } else {
        EXPECT_EQ(h.face, kInvalidIndex);
        EXPECT_EQ(h.distance, kInf);
      }
    }
  }
  EXPECT_THROW(bvh.closest_point({0, 0, 0}, -1.0), InputError);
  EXPECT_THROW(bvh.closest_point({0, 0, 0}, std::nan("")), InputError);
}

TEST(TriangleBvh, ShapeAndMemory) {
  const TriangleSoup s = unit_icosphere(6);  // 81920 faces
  const TriangleBvh bvh = TriangleBvh::build(s);
  const std::size_t F = s.triangles.size();
  // Full leaves: ceil(F / 4) of them, so 2 ceil(F / 4) - 1 nodes; a balanced depth.
  EXPECT_EQ(bvh.num_nodes(), 2 * ((F + 3) / 4) - 1);
  EXPECT_LE(bvh.depth(), int(std::ceil(std::log2(double(F) / 4))) + 2);
  const double per_face = double(bvh.memory_bytes()) / double(F);
  EXPECT_GT(per_face, 16 + 12 + 4);
  EXPECT_LT(per_face, 60);
  RecordProperty("memory_bytes_per_face", std::to_string(per_face));
}

TEST(TriangleBvh, RefusesBadInput) {
  EXPECT_THROW(TriangleBvh::build(TriangleSoup{}), InputError);
  EXPECT_THROW(TriangleBvh::build(TriangleSoup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {}}), InputError);
  EXPECT_THROW(TriangleBvh::build(TriangleSoup{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 3}}}), InputError);
  EXPECT_THROW(TriangleBvh::build(TriangleSoup{{{0, 0, 0}, {1, kInf, 0}, {0, 1, 0}}, {{0, 1, 2}}}), InputError);
  EXPECT_THROW(TriangleBvh{}.closest_point({0, 0, 0}), InputError);
  const TriangleBvh bvh = TriangleBvh::build(unit_icosphere(1));
  EXPECT_THROW(bvh.closest_point({std::nan(""), 0, 0}), InputError);
  EXPECT_THROW(bvh.closest_point({0, kInf, 0}), InputError);
  EXPECT_THROW(bvh.closest_point({0, 0, -kInf}, 1.0), InputError);
}

}  // namespace
}  // namespace gg
