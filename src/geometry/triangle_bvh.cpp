#include "geometry/triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "geometry/face_geometry.h"
#include "io/huge_pages.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Closest point to p on segment a + t (b - a), t in [0, 1]; a zero-length segment is a.
// The ends are returned exactly.
struct SegmentPoint {
  Vec3 point;
  double t = 0;
  double distance2 = 0;
};
inline SegmentPoint closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = norm2(ab);
  double t = len2 > 0 ? dot(p - a, ab) / len2 : 0.0;
  SegmentPoint s;
  if (!(t > 0)) {
    t = 0, s.point = a;
  } else if (t >= 1) {
    t = 1, s.point = b;
  } else {
    s.point = a + t * ab;
  }
  s.t = t;
  s.distance2 = norm2(p - s.point);
  return s;
}

// The closest of the three edges (ab, ac, bc, the first on ties), in the barycentric
// convention of closest_point_on_triangle.
TriangleClosestPoint closest_on_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const SegmentPoint e_ab = closest_on_segment(p, a, b);
  const SegmentPoint e_ac = closest_on_segment(p, a, c);
  const SegmentPoint e_bc = closest_on_segment(p, b, c);
  TriangleClosestPoint r{e_ab.point, e_ab.t, 0.0, e_ab.distance2};
  if (e_ac.distance2 < r.distance2) r = {e_ac.point, 0.0, e_ac.t, e_ac.distance2};
  if (e_bc.distance2 < r.distance2) r = {e_bc.point, 1.0 - e_bc.t, e_bc.t, e_bc.distance2};
  return r;
}

// Squared distance from p to a node's box (0 inside).
template <class Node>
inline double box_distance2(const Node& n, const Vec3& p) {
  double d2 = 0;
  const double c[3] = {p.x, p.y, p.z};
  for (int i = 0; i < 3; ++i) {
    const double lo = n.lo[i], hi = n.hi[i];
    const double d = lo > c[i] ? lo - c[i] : (c[i] > hi ? c[i] - hi : 0.0);
    d2 += d * d;
  }
  return d2;
}

// A double bound as a float on its safe side.
inline float float_below(double x) {
  float f = float(x);
  if (double(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
inline float float_above(double x) {
  float f = float(x);
  if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// The safe answer, for the face region and whenever a region test is in doubt: the
// closest of the three edges (well conditioned whatever the triangle's shape) and, if
// the foot of p on the triangle's plane is inside, that foot. The plane comes from the
// normal of the exact corners (cross_accurate: a few ulps per component, so its direction
// is good to a few ulps even for needles and slivers, where a plain cross product of
// rounded edges, or Ericson's va, vb, vc, lose digits as 1/sin, 1/sin^2 of the smallest
// angle). The inside test's rounding (signed areas of the foot against each edge line) is
// equivalent to moving the foot by ~eps |p - a|, so a wrong call costs no more than that.
// A triangle whose normal is not above the cross product's own error (corners collinear
// to ~1e-16 of its size, repeated corners) is its edges.
TriangleClosestPoint interior_or_edges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  TriangleClosestPoint r = closest_on_edges(p, a, b, c);
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = cross_accurate(a, b, c);
  const double n2 = norm2(n);
  if (!(n2 > 1e-32 * (norm2(ab) * norm2(ac)))) return r;
  const double len = std::sqrt(n2);
  const Vec3 u = n / len;
  const Vec3 ap = p - a, bp = p - b;
  // Barycentrics of the foot: signed areas of (a, b, foot), (a, foot, c), (b, c, foot)
  // over the triangle's (the component of p - a along n drops out).
  const double t = dot(u, cross(ab, ap)) / len;
  const double s = dot(u, cross(ap, ac)) / len;
  const double w0 = dot(u, cross(c - b, bp)) / len;
  if (!(s >= 0 && t >= 0 && w0 >= 0)) return r;
  const Vec3 q = p - dot(u, ap) * u;
  const double dq = norm2(p - q);
  if (r.distance2 < dq) return r;
  const double st = s + t;
  return st > 1 ? TriangleClosestPoint{q, s / st, t / st, dq} : TriangleClosestPoint{q, s, t, dq};
}

// Is the sign of x = y z - u w certain, for y, z, u, w dot products of rounded difference
// vectors whose squared lengths multiply to s1 * s2? Each term is at most sqrt(s1 s2) and
// x is computed to within ~25 eps sqrt(s1 s2) (~5.5e-15 of it); the test asks for 1e-13.
// Written as x (x / s1) > k^2 s2 so that nothing beyond the fourth power of a length is
// formed (no overflow below |coordinates| ~ 1e75). False when s1 is 0 (x is then 0 too).
inline bool sign_is_certain(double x, double s1, double s2) {
  constexpr double k2 = 1e-26;
  return x * (x / s1) > k2 * s2;
}

}  // namespace

TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson's regions, in his notation: d1..d6 are the edge vectors ab, ac dotted with
  // p - a, p - b, p - c; va, vb, vc are (up to the factor |n|^2) the barycentric
  // coordinates of p's projection onto the plane. The vertex tests hold for any
  // triangle, degenerate or not (p is behind the vertex along both edges leaving it). An
  // edge region is taken only when the sign of its va, vb or vc is certain despite
  // rounding (false for a zero-length edge, or for p whose projection is near the edge
  // line of a sliver); otherwise, and in the face region, interior_or_edges answers.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, 0.0, 0.0, norm2(ap)};

  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, 1.0, 0.0, norm2(bp)};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;  // |ab|^2 up to rounding
    if (!(den > 0) || !sign_is_certain(vc, norm2(ab) * norm2(ac), norm2(ap) * norm2(bp)))
      return interior_or_edges(p, a, b, c);
    const double v = d1 / den;  // in [0, 1]: d1 <= d1 - d3
    const Vec3 q = a + v * ab;
    return {q, v, 0.0, norm2(p - q)};
  }

  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, 0.0, 1.0, norm2(cp)};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    if (!(den > 0) || !sign_is_certain(vb, norm2(ab) * norm2(ac), norm2(ap) * norm2(cp)))
      return interior_or_edges(p, a, b, c);
    const double w = d2 / den;
    const Vec3 q = a + w * ac;
    return {q, 0.0, w, norm2(p - q)};
  }

  const double va = d3 * d6 - d5 * d4;
  const double e43 = d4 - d3, e56 = d5 - d6;
  if (va <= 0 && e43 >= 0 && e56 >= 0) {
    const double den = e43 + e56;
    if (!(den > 0) || !sign_is_certain(va, norm2(ab) * norm2(ac), norm2(bp) * norm2(cp)))
      return interior_or_edges(p, a, b, c);
    const double w = e43 / den;
    const Vec3 q = b + w * (c - b);
    return {q, 1.0 - w, w, norm2(p - q)};
  }

  // Face region: rare in a query (only faces whose normal prism holds p get here), so it
  // can afford the safe answer.
  return interior_or_edges(p, a, b, c);
}

TriangleBvh TriangleBvh::build(const HalfedgeMesh& mesh) { return build(mesh.positions(), mesh.triangles()); }

TriangleBvh TriangleBvh::build(std::span<const Vec3> positions, std::span<const Triangle> triangles) {
  if (triangles.empty()) throw InputError("triangle BVH: the mesh has no faces");
  if (triangles.size() >= std::size_t(kInvalidIndex) || positions.size() >= std::size_t(kInvalidIndex))
    throw InputError("triangle BVH: too many faces or vertices for 32-bit indices (" +
                     std::to_string(triangles.size()) + " faces, " + std::to_string(positions.size()) + " vertices)");
  const Index F = Index(triangles.size());

  TriangleBvh bvh;
  double max_abs = 0;
  struct Item {
    float c[3];  // centroid: only steers the splits, so float is enough
    Index f;
  };
  std::vector<Item> items;
  reserve_huge(items, F);
  items.resize(F);
  for (Index f = 0; f < F; ++f) {
    const Triangle& t = triangles[f];
    Vec3 sum;
    for (int i = 0; i < 3; ++i) {
      if (t[i] >= positions.size())
        throw InputError("triangle BVH: face " + std::to_string(f) + " has vertex index " + std::to_string(t[i]) +
                         " out of range (" + std::to_string(positions.size()) + " vertices)");
      const Vec3& x = positions[t[i]];
      if (!is_finite(x))
        throw InputError("triangle BVH: vertex " + std::to_string(t[i]) + " (of face " + std::to_string(f) +
                         ") has a non-finite position");
      max_abs = std::max({max_abs, std::abs(x.x), std::abs(x.y), std::abs(x.z)});
      sum += x;
    }
    items[f] = {{float(sum.x / 3), float(sum.y / 3), float(sum.z / 3)}, f};
  }
  bvh.max_abs_coordinate_ = max_abs;
  bvh.num_faces_ = F;
  // A full tree has ceil(F / 4) leaves, so ceil(F / 4) - 1 sibling pairs and the root's.
  reserve_huge(bvh.pairs_, std::size_t((F + kLeafSize - 1) / kLeafSize));
  bvh.pairs_.emplace_back();

  // Top-down; each level costs O(n) (bounds + nth_element), and the tree is balanced.
  auto build_node = [&](auto&& self, Index node, Index begin, Index end, int depth) -> void {
    bvh.depth_ = std::max(bvh.depth_, depth);
    if (depth > kMaxDepth) throw std::logic_error("triangle BVH: tree deeper than the query stack");
    const Index n = end - begin;
    if (n <= kLeafSize) {
      Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
      for (Index i = begin; i < end; ++i)
        for (Index v : triangles[items[i].f])
          for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], positions[v][k]);
            hi[k] = std::max(hi[k], positions[v][k]);
          }
      Node& nd = bvh.node(node);
      for (int k = 0; k < 3; ++k) nd.lo[k] = float_below(lo[k]), nd.hi[k] = float_above(hi[k]);
      nd.first = begin / kLeafSize;  // begin is a multiple of 4: see below
      nd.count = n;
      return;
    }
    float clo[3] = {items[begin].c[0], items[begin].c[1], items[begin].c[2]};
    float chi[3] = {clo[0], clo[1], clo[2]};
    for (Index i = begin + 1; i < end; ++i)
      for (int k = 0; k < 3; ++k) clo[k] = std::min(clo[k], items[i].c[k]), chi[k] = std::max(chi[k], items[i].c[k]);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    // The median rounded to a multiple of the leaf size, 4 <= k < n: every range starts
    // at a multiple of 4, so leaf i is faces 4i .. 4i + 3 and only the last is not full.
    const Index k = std::max<Index>(kLeafSize, (n / 2 + kLeafSize / 2) / kLeafSize * kLeafSize);
    // One comparator per axis (a constant offset, no index arithmetic in the hot loop).
    // Centroid ties fall wherever nth_element puts them: the tree's shape does not
    // affect any answer.
    const auto first = items.begin() + begin, mid = first + k, last = items.begin() + end;
    if (axis == 0)
      std::nth_element(first, mid, last, [](const Item& x, const Item& y) { return x.c[0] < y.c[0]; });
    else if (axis == 1)
      std::nth_element(first, mid, last, [](const Item& x, const Item& y) { return x.c[1] < y.c[1]; });
    else
      std::nth_element(first, mid, last, [](const Item& x, const Item& y) { return x.c[2] < y.c[2]; });
    const Index left = 2 * Index(bvh.pairs_.size());
    bvh.pairs_.emplace_back();
    bvh.node(node).first = left;
    bvh.node(node).count = 0;
    self(self, left, begin, begin + k, depth + 1);
    self(self, left + 1, begin + k, end, depth + 1);
    Node& nd = bvh.node(node);
    const Node &l = bvh.node(left), &r = bvh.node(left + 1);
    for (int a = 0; a < 3; ++a) nd.lo[a] = std::min(l.lo[a], r.lo[a]), nd.hi[a] = std::max(l.hi[a], r.hi[a]);
  };
  build_node(build_node, 0, 0, F, 1);

  // The triangles in leaf order, and the vertices they use renumbered in the order the
  // leaves first touch them: a leaf's corners are then a few consecutive cache lines, not
  // 12 lines scattered over the mesh's vertex array (what dominates a query's cost on
  // big meshes). Same coordinates, so the same results.
  reserve_huge(bvh.leaves_, std::size_t((F + kLeafSize - 1) / kLeafSize));
  bvh.leaves_.resize((F + kLeafSize - 1) / kLeafSize);
  std::vector<Index> renumber(positions.size(), kInvalidIndex);
  Index used = 0;
  for (Index i = 0; i < F; ++i)
    for (Index v : triangles[items[i].f])
      if (renumber[v] == kInvalidIndex) renumber[v] = used++;
  reserve_huge(bvh.positions_, used);
  bvh.positions_.resize(used);
  for (Index v = 0; v < positions.size(); ++v)
    if (renumber[v] != kInvalidIndex) bvh.positions_[renumber[v]] = positions[v];
  for (Index i = 0; i < F; ++i) {
    const Triangle& t = triangles[items[i].f];
    LeafBlock& leaf = bvh.leaves_[i / kLeafSize];
    leaf.face[i % kLeafSize] = items[i].f;
    leaf.tri[i % kLeafSize] = {renumber[t[0]], renumber[t[1]], renumber[t[2]]};
  }
  return bvh;
}

std::size_t TriangleBvh::memory_bytes() const {
  return pairs_.capacity() * sizeof(NodePair) + leaves_.capacity() * sizeof(LeafBlock) +
         positions_.capacity() * sizeof(Vec3);
}

TriangleBvh::Hit TriangleBvh::closest_point(const Vec3& p) const { return query(p, kInf); }

TriangleBvh::Hit TriangleBvh::closest_point(const Vec3& p, double max_distance) const {
  if (!(max_distance >= 0)) throw InputError("triangle BVH: max_distance must be >= 0 (and not NaN)");
  return query(p, max_distance);
}

TriangleBvh::Hit TriangleBvh::query(const Vec3& p, double max_distance) const {
  if (pairs_.empty()) throw InputError("triangle BVH: the mesh has no faces");
  if (!is_finite(p)) throw InputError("triangle BVH: the query point must be finite");

  // Pruning margin: a box is skipped only when even its computed distance, less this,
  // exceeds the best distance so far (or max_distance). It bounds the rounding of a
  // computed point-triangle distance (a few ulps of |p| + |corners|) and of the box
  // distance, with a wide safety factor, so a skipped face could never have beaten or
  // tied the best: the answer is the brute-force scan's, bit for bit.
  const double margin = 1e-12 * (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + max_abs_coordinate_);
  const auto bound2_of = [margin](double d) {
    const double b = d + margin;
    return b * b;
  };

  double best_d2 = kInf;
  Index best_face = kInvalidIndex;
  TriangleClosestPoint best{};
  double bound2 = bound2_of(max_distance);

  struct Entry {
    Index node;
    double d2;
  };
  Entry stack[kMaxDepth];
  int top = 0;

  Index n = 0;
  bool have = box_distance2(node(0), p) <= bound2;
  while (have) {
    const Node& nd = node(n);
    have = false;
    if (nd.count > 0) {
      const LeafBlock& leaf = leaves_[nd.first];
      for (Index i = 0; i < nd.count; ++i) {
        const Triangle& t = leaf.tri[i];
        const TriangleClosestPoint cp =
            closest_point_on_triangle(p, positions_[t[0]], positions_[t[1]], positions_[t[2]]);
        if (cp.distance2 < best_d2 || (cp.distance2 == best_d2 && leaf.face[i] < best_face)) {
          best_d2 = cp.distance2;
          best_face = leaf.face[i];
          best = cp;
          bound2 = bound2_of(std::min(max_distance, std::sqrt(best_d2)));
        }
      }
    } else {
      Index near = nd.first, far = nd.first + 1;
      double dn = box_distance2(node(near), p), df = box_distance2(node(far), p);
      if (df < dn) std::swap(near, far), std::swap(dn, df);
      if (dn <= bound2) {
        if (df <= bound2) stack[top++] = {far, df};
        n = near;
        have = true;
        continue;
      }
    }
    while (top > 0) {
      const Entry& e = stack[--top];
      if (e.d2 <= bound2) {
        n = e.node;
        have = true;
        break;
      }
    }
  }

  Hit hit;
  if (best_face == kInvalidIndex) return hit;
  const double distance = std::sqrt(best_d2);
  if (!(distance <= max_distance)) return hit;
  hit.face = best_face;
  hit.point = best.point;
  hit.b1 = best.b1;
  hit.b2 = best.b2;
  hit.distance = distance;
  return hit;
}

}  // namespace gg
