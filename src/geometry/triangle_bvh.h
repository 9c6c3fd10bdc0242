// A static bounding-volume hierarchy over the triangles of a mesh, for exact closest-point
// queries: where on a mesh of up to ~1e7 faces a 3D point is, without scanning every face.
// Design:
//   - binary tree on flat arrays: 32-byte nodes (a float AABB rounded outward, so it
//     contains the exact double box, and two 32-bit words), the two children of a node
//     side by side in one 64-byte cache line; leaves of 1..4 faces, each leaf's corner
//     indices and original face indices in one cache line of their own. The BVH owns
//     its copy of the positions (the vertices renumbered in leaf order, for locality),
//     so it does not refer back to the mesh it was built from;
//   - built top-down in O(F log F): split at the median (rounded to a multiple of 4, so
//     that leaves are full) of the face centroids along the longest axis of their bounds,
//     by std::nth_element;
//   - query: branch and bound, depth first with a fixed-size stack (no allocation), the
//     nearer child box first, boxes pruned by squared distance against the best distance
//     so far plus a rounding margin (so no face whose computed distance could equal or
//     beat the best is ever pruned);
//   - the point-triangle distance is closest_point_on_triangle below (Ericson's region
//     method made safe: right to a few ulps on any triangle, no NaN on degenerate ones).
//     A query returns the same face and the same bits as a scan of all faces with that
//     function that keeps the first minimum: ties go to the lowest face index.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "core/soup.h"
#include "core/vec.h"

namespace gg {

class HalfedgeMesh;

// The closest point of triangle (a, b, c) to p: point = a + b1 (b - a) + b2 (c - a) up to
// rounding, with b1, b2 >= 0 and b1 + b2 <= 1 (b1 = 1 - b2 exactly on edge bc, b1 = b2 = 0
// at a, ...); a vertex is returned exactly, a point on an edge interpolated from that
// edge's first end. distance2 = norm2(p - point). Ericson's region method (Real-Time
// Collision Detection, 5.1.5) in 3D, made safe: an edge region is taken only when its
// sign test is certain despite rounding; otherwise (a zero-length edge, a needle or
// sliver, p projecting near an edge line) and in the face region the answer is the
// closest of the three edges and of the foot of p on the plane if that is inside, the
// plane from an error-free normal of the exact corners. So: every answer is a point of
// the triangle, the distance is right to a few ulps of the coordinates on any triangle,
// needles and slivers included, and a degenerate (zero-area) triangle is its edges, no
// NaN. The barycentrics of a needle are as ill-conditioned as its shape (1 / sin of its
// smallest angle); the point is not.
struct TriangleClosestPoint {
  Vec3 point;
  double b1 = 0, b2 = 0;
  double distance2 = 0;
};
TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

class TriangleBvh {
 public:
  // Leaves hold at most this many faces.
  static constexpr Index kLeafSize = 4;

  TriangleBvh() = default;  // empty: every query throws InputError

  // Throws InputError for no triangles, a corner index out of range, or a non-finite
  // position at a corner of some triangle (unused vertices are not looked at).
  static TriangleBvh build(std::span<const Vec3> positions, std::span<const Triangle> triangles);
  static TriangleBvh build(const HalfedgeMesh& mesh);
  static TriangleBvh build(const TriangleSoup& soup) { return build(soup.positions, soup.triangles); }

  struct Hit {
    Index face = kInvalidIndex;
    Vec3 point;
    // Barycentric coordinates of point with respect to corners 1 and 2 of triangle(face):
    // point = P0 + b1 (P1 - P0) + b2 (P2 - P0) (see closest_point_on_triangle).
    double b1 = 0, b2 = 0;
    double distance = std::numeric_limits<double>::infinity();
  };

  // The closest point on the union of the triangles; the lowest face index on ties.
  // Throws InputError for a non-finite p or an empty BVH.
  Hit closest_point(const Vec3& p) const;
  // The same if its distance is <= max_distance, else a Hit with face = kInvalidIndex
  // (and distance infinity); faster for small radii (whole subtrees beyond the radius
  // are never visited). Throws InputError also for a negative or NaN max_distance
  // (infinity is allowed).
  Hit closest_point(const Vec3& p, double max_distance) const;

  Index num_faces() const { return num_faces_; }
  std::size_t num_nodes() const { return pairs_.empty() ? 0 : 2 * pairs_.size() - 1; }
  int depth() const { return depth_; }  // levels of nodes, 1 for a single leaf
  // Bytes of the arrays the BVH owns (node pairs, leaf blocks, positions): ~44 per face
  // on a closed triangle mesh (16 nodes, 16 leaves, 12 positions).
  std::size_t memory_bytes() const;

 private:
  // A leaf when count > 0: the first `count` faces of leaves_[first]. Otherwise an
  // internal node whose children are nodes first and first + 1 (first even).
  struct Node {
    float lo[3], hi[3];
    Index first = 0, count = 0;
  };
  static_assert(sizeof(Node) == 32);
  // Siblings share one 64-byte cache line: a visit to a node reads both children's
  // boxes with one miss. Node i is pairs_[i / 2].node[i % 2]; the root is node 0, node 1
  // is unused.
  struct alignas(64) NodePair {
    Node node[2];
  };
  // One leaf's faces, in one cache line: corners (indices into positions_) and original
  // face indices. Every leaf but the last is full (the splits are multiples of 4).
  struct alignas(64) LeafBlock {
    Triangle tri[kLeafSize];
    Index face[kLeafSize];
  };
  static_assert(sizeof(LeafBlock) == 64);
  static constexpr int kMaxDepth = 64;  // stack size; a 32-bit face count needs < 33

  const Node& node(Index i) const { return pairs_[i >> 1].node[i & 1]; }
  Node& node(Index i) { return pairs_[i >> 1].node[i & 1]; }
  Hit query(const Vec3& p, double max_distance) const;

  std::vector<NodePair> pairs_;
  std::vector<LeafBlock> leaves_;
  std::vector<Vec3> positions_;
  Index num_faces_ = 0;
  double max_abs_coordinate_ = 0;  // over the corners: scales the pruning margin
  int depth_ = 0;
};

}  // namespace gg
