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

#include <atomic>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "core/soup.h"

namespace gg {

struct EdgeTable;

// The edge numbering of a HalfedgeMesh (edges ordered by (smaller end, larger end), as
// EdgeTable numbers them): the edge of each halfedge, and the lowest interior halfedge
// of each edge.
struct EdgeIndex {
  std::vector<Index> edge_of_halfedge;  // interior + boundary halfedges
  std::vector<Index> edge_halfedge;     // per edge
};

// Built on first use, once, by whichever thread asks first (the others wait); kept from
// then on. A copy of the owner copies it if it is built; a move takes it.
class LazyEdgeIndex {
 public:
  LazyEdgeIndex() = default;
  LazyEdgeIndex(const LazyEdgeIndex& other);
  LazyEdgeIndex(LazyEdgeIndex&& other) noexcept : index_(other.index_.exchange(nullptr)) {}
  LazyEdgeIndex& operator=(const LazyEdgeIndex& other);
  LazyEdgeIndex& operator=(LazyEdgeIndex&& other) noexcept;
  ~LazyEdgeIndex() { delete index_.load(); }

  const EdgeIndex* get() const { return index_.load(std::memory_order_acquire); }
  template <class Build>
  const EdgeIndex& get_or_build(Build&& build) const {
    if (const EdgeIndex* p = get()) return *p;
    std::lock_guard<std::mutex> lock(mutex_);
    if (const EdgeIndex* p = index_.load(std::memory_order_relaxed)) return *p;
    auto made = std::make_unique<EdgeIndex>(build());
    index_.store(made.get(), std::memory_order_release);
    return *made.release();
  }

 private:
  mutable std::atomic<EdgeIndex*> index_{nullptr};
  mutable std::mutex mutex_;
};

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
  // Every edge has two halfedges (a boundary edge's second one is a boundary halfedge).
  Index num_edges() const { return num_halfedges() / 2; }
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
  // The edge of halfedge h. The edge numbering (edge, edge_halfedge, edge_index) is built
  // on the first call that needs it, not with the mesh: 18 bytes per face that a walk,
  // the curvature and the field models never read (docs/performance.md, "Sixth pass").
  // Thread-safe; the first call costs a pass over the halfedges and a bucket sort.
  Index edge(Index h) const { return edge_index().edge_of_halfedge[h]; }
  // Corner i of face f: the halfedge leaving that corner.
  static Index halfedge(Index f, int i) { return 3 * f + Index(i); }

  // --- edges -----------------------------------------------------------------------
  // An interior halfedge on edge e (the only one if e is a boundary edge).
  Index edge_halfedge(Index e) const { return edge_index().edge_halfedge[e]; }
  bool is_boundary_edge(Index e) const { return is_boundary_halfedge(twin_[edge_halfedge(e)]); }
  // Both arrays (for loops over every edge: one lookup of the lazy index, not one per edge).
  const EdgeIndex& edge_index() const {
    return edges_.get_or_build([this] { return build_edge_index(); });
  }
  // Whether the edge numbering has been built (for tests and memory accounting).
  bool has_edge_index() const { return edges_.get() != nullptr; }
  // Calls fn(h) for the lowest interior halfedge h of each edge, in halfedge order (not the
  // edge numbering's order; needs no edge index).
  template <class Fn>
  void for_each_edge_halfedge(Fn&& fn) const {
    for (Index h = 0, n = num_interior_halfedges(); h < n; ++h)
      if (twin_[h] > h) fn(h);
  }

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
  EdgeIndex build_edge_index() const;
  std::vector<Vec3> positions_;
  std::vector<Triangle> triangles_;
  std::vector<Index> twin_;
  std::vector<Index> boundary_tail_;  // indexed by h - 3F
  std::vector<Index> boundary_next_, boundary_prev_;  // indexed by h - 3F
  std::vector<Index> vertex_halfedge_;
  LazyEdgeIndex edges_;
};

}  // namespace gg
