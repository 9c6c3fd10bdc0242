// The engine's hot data structure: a compact halfedge mesh on flat 32-bit index arrays
// (docs/model.md section 2). The walk hops faces through twin() millions of times a second,
// so the layout is implicit where it can be:
//   - interior halfedge h = 3f + i belongs to face f = h / 3 and runs from corner i of
//     the face to corner (i+1) % 3; next and prev are arithmetic;
//   - boundary halfedges (no face) are numbered from 3F on, one per boundary edge,
//     running opposite to their interior twin, and linked along their boundary loop.
// Built only from a soup that is manifold (every edge has one or two faces, every
// vertex one fan), consistently oriented, with in-range indices and no face with a
// repeated vertex. mesh/validate.h reports what breaks those; build() refuses them.
#pragma once

#include <span>
#include <vector>

#include "core/soup.h"

namespace gg {

struct EdgeTable;

class HalfedgeMesh {
 public:
  HalfedgeMesh() = default;

  // Throws InputError naming the first defect if the soup is not a manifold, oriented
  // triangle mesh. Vertices referenced by no face are kept (isolated; no halfedge).
  static HalfedgeMesh build(TriangleSoup soup);
  // The same with the soup's edge table already built (EdgeTable::build(soup)).
  static HalfedgeMesh build(TriangleSoup soup, const EdgeTable& edges);
  // The same, consuming the edge table (left empty): its arrays are reused or freed as
  // the build goes, which lowers the peak memory of a load (mesh/load.cpp).
  static HalfedgeMesh build(TriangleSoup soup, EdgeTable&& edges);

  Index num_vertices() const { return Index(positions_.size()); }
  Index num_faces() const { return Index(triangles_.size()); }
  Index num_edges() const { return Index(edge_halfedge_.size()); }
  Index num_halfedges() const { return Index(twin_.size()); }  // interior + boundary
  Index num_interior_halfedges() const { return 3 * num_faces(); }
  Index num_boundary_halfedges() const { return num_halfedges() - num_interior_halfedges(); }

  // --- halfedges -------------------------------------------------------------------
  bool is_boundary_halfedge(Index h) const { return h >= 3 * num_faces(); }
  Index face(Index h) const { return is_boundary_halfedge(h) ? kInvalidIndex : h / 3; }
  Index twin(Index h) const { return twin_[h]; }
  Index next(Index h) const {
    return is_boundary_halfedge(h) ? boundary_next_[h - 3 * num_faces()] : (h % 3 == 2 ? h - 2 : h + 1);
  }
  Index prev(Index h) const {
    return is_boundary_halfedge(h) ? boundary_prev_[h - 3 * num_faces()] : (h % 3 == 0 ? h + 2 : h - 1);
  }
  // An interior halfedge's tail is its face's corner (the triangle array is read, not a
  // copy of it: 12 bytes per face less); a boundary halfedge's is stored.
  Index tail(Index h) const {
    return is_boundary_halfedge(h) ? boundary_tail_[h - 3 * num_faces()] : triangles_[h / 3][h % 3];
  }
  Index head(Index h) const { return tail(twin_[h]); }
  Index edge(Index h) const { return edge_[h]; }
  // Corner i of face f: the halfedge leaving that corner.
  static Index halfedge(Index f, int i) { return 3 * f + Index(i); }

  // --- edges -----------------------------------------------------------------------
  // An interior halfedge on edge e (the only one if e is a boundary edge).
  Index edge_halfedge(Index e) const { return edge_halfedge_[e]; }
  bool is_boundary_edge(Index e) const { return is_boundary_halfedge(twin_[edge_halfedge_[e]]); }

  // --- vertices --------------------------------------------------------------------
  // An outgoing interior halfedge of v, kInvalidIndex if v is isolated. For a boundary
  // vertex it is the clockwise-most one (its twin is a boundary halfedge), so turning
  // counter-clockwise with ccw_next_outgoing() visits every face of the fan once.
  Index vertex_halfedge(Index v) const { return vertex_halfedge_[v]; }
  Index ccw_next_outgoing(Index h) const { return twin_[prev(h)]; }
  bool is_boundary_vertex(Index v) const {
    const Index h = vertex_halfedge_[v];
    return h != kInvalidIndex && is_boundary_halfedge(twin_[h]);
  }
  bool is_isolated_vertex(Index v) const { return vertex_halfedge_[v] == kInvalidIndex; }

  // Calls fn(h) for each outgoing interior halfedge of v, counter-clockwise.
  template <class Fn>
  void for_each_outgoing(Index v, Fn&& fn) const {
    const Index h0 = vertex_halfedge_[v];
    if (h0 == kInvalidIndex) return;
    Index h = h0;
    do {
      fn(h);
      h = ccw_next_outgoing(h);
    } while (h != h0 && !is_boundary_halfedge(h));
  }

  // --- geometry and raw arrays --------------------------------------------------------
  const Vec3& position(Index v) const { return positions_[v]; }
  std::span<const Vec3> positions() const { return positions_; }
  std::span<Vec3> mutable_positions() { return positions_; }
  std::span<const Triangle> triangles() const { return triangles_; }
  const Triangle& triangle(Index f) const { return triangles_[f]; }
  std::span<const Index> twins() const { return twin_; }
  // The soup this mesh was built from (positions as now, triangles as given).
  TriangleSoup soup() const { return {positions_, triangles_}; }

 private:
  static HalfedgeMesh build_impl(TriangleSoup soup, const EdgeTable& edges, EdgeTable* owned);
  std::vector<Vec3> positions_;
  std::vector<Triangle> triangles_;
  std::vector<Index> twin_;
  std::vector<Index> boundary_tail_;  // indexed by h - 3F
  std::vector<Index> edge_;
  std::vector<Index> boundary_next_, boundary_prev_;  // indexed by h - 3F
  std::vector<Index> edge_halfedge_;
  std::vector<Index> vertex_halfedge_;
};

}  // namespace gg
