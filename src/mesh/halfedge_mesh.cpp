#include "mesh/halfedge_mesh.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "io/huge_pages.h"
#include "mesh/edge_table.h"

namespace gg {

namespace {
std::string edge_name(Index a, Index b) {
  return "vertices " + std::to_string(a) + "-" + std::to_string(b);
}
}  // namespace

HalfedgeMesh HalfedgeMesh::build(TriangleSoup soup) {
  // Indices must be in range before the edge table can be built.
  const Index nv = Index(soup.positions.size());
  for (Index f = 0; f < Index(soup.triangles.size()); ++f)
    for (Index v : soup.triangles[f])
      if (v >= nv) throw InputError("face " + std::to_string(f) + " has an out-of-range vertex index");
  const EdgeTable et = EdgeTable::build(soup);
  return build(std::move(soup), et);
}

HalfedgeMesh HalfedgeMesh::build(TriangleSoup soup, const EdgeTable& et) { return build_impl(std::move(soup), et, nullptr); }

HalfedgeMesh HalfedgeMesh::build(TriangleSoup soup, EdgeTable&& edges) {
  return build_impl(std::move(soup), edges, &edges);
}

// `owned` (== &et) when the edge table is the caller's to give up: its corner_edge array
// becomes edge_ (no copy, no second array), and the rest of it is freed as soon as the
// twins are known, so that the table and the mesh are not both resident at their peak.
HalfedgeMesh HalfedgeMesh::build_impl(TriangleSoup soup, const EdgeTable& et, EdgeTable* owned) {
  const Index nv = Index(soup.positions.size());
  const Index nf = Index(soup.triangles.size());
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = soup.triangles[f];
    for (Index v : t)
      if (v >= nv) throw InputError("face " + std::to_string(f) + " has an out-of-range vertex index");
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
      throw InputError("face " + std::to_string(f) + " repeats a vertex");
  }
  if (et.corner_edge.size() != std::size_t(nf) * 3)
    throw std::invalid_argument("HalfedgeMesh::build: edge table of another soup");

  auto end_names = [&](Index e) {
    const std::array<Index, 2> ends = et.ends(soup, e);
    return edge_name(ends[0], ends[1]);
  };
  HalfedgeMesh m;
  const Index ne = et.num_edges();
  Index nb = 0;
  for (Index e = 0; e < ne; ++e) {
    const Index k = et.valence(e);
    if (k > 2) throw InputError("non-manifold edge (" + std::to_string(k) + " faces) at " +
                                end_names(e));
    if (k == 1) ++nb;
  }
  const Index ni = 3 * nf;
  // The big arrays on huge pages (io/huge_pages.h): first-touching them page by page
  // was a fifth of loading a 1.31M-face mesh on the project's VM.
  reserve_huge(m.twin_, ni + nb);
  m.twin_.assign(ni + nb, kInvalidIndex);
  m.boundary_next_.assign(nb, kInvalidIndex);
  m.boundary_prev_.assign(nb, kInvalidIndex);
  // The table's edge numbering is not kept: the mesh builds it again when asked
  // (build_edge_index, the same numbers). Boundary halfedges are numbered in edge order.
  if (owned != nullptr) std::vector<Index>().swap(owned->corner_edge);

  // Twins; a boundary halfedge for each edge with one face. Its tail is the interior
  // halfedge's head.
  std::vector<Index> boundary_out(nv, kInvalidIndex);  // outgoing boundary halfedge per vertex
  m.boundary_tail_.resize(nb);                        // tail of boundary halfedge ni + i
  Index next_b = ni;
  for (Index e = 0; e < ne; ++e) {
    const Index* c = et.corners.data() + et.offsets[e];
    if (et.valence(e) == 2) {
      if (corner_tail(soup, c[0]) == corner_tail(soup, c[1]))
        throw InputError("inconsistent orientation: faces " + std::to_string(c[0] / 3) + " and " +
                         std::to_string(c[1] / 3) + " traverse " +
                         end_names(e) + " in the same direction");
      m.twin_[c[0]] = c[1];
      m.twin_[c[1]] = c[0];
    } else {
      const Index b = next_b++;
      m.twin_[c[0]] = b;
      m.twin_[b] = c[0];
      const Index tail = m.boundary_tail_[b - ni] = corner_head(soup, c[0]);
      Index& slot = boundary_out[tail];
      if (slot != kInvalidIndex)
        throw InputError("non-manifold vertex " + std::to_string(tail) +
                         " (several boundary fans meet there)");
      slot = b;
    }
  }
  if (owned != nullptr) {  // the table is done with: corners, offsets (num_edges() is 0 now)
    std::vector<Index>().swap(owned->corners);
    std::vector<Index>().swap(owned->offsets);
  }
  // Boundary loops: the boundary halfedge b = (u -> w) continues with the boundary
  // halfedge leaving w.
  for (Index b = ni; b < ni + nb; ++b) {
    const Index w = corner_tail(soup, m.twin_[b]);  // head of b is the interior twin's tail
    const Index n = boundary_out[w];
    m.boundary_next_[b - ni] = n;
    m.boundary_prev_[n - ni] = b;
  }

  // From here on the accessors (next, prev, is_boundary_halfedge) need the face count.
  m.triangles_ = std::move(soup.triangles);

  // One outgoing halfedge per vertex: the clockwise-most for boundary vertices.
  m.vertex_halfedge_.assign(nv, kInvalidIndex);
  for (Index h = 0; h < ni; ++h) {
    const Index v = m.tail(h);
    if (m.vertex_halfedge_[v] == kInvalidIndex) m.vertex_halfedge_[v] = h;
  }
  for (Index v = 0; v < nv; ++v) {
    if (boundary_out[v] != kInvalidIndex) {
      // The interior halfedge leaving v whose twin is boundary is the twin of the
      // boundary halfedge arriving at v.
      m.vertex_halfedge_[v] = m.twin_[m.boundary_prev_[boundary_out[v] - ni]];
    }
  }
  // Every vertex must have a single fan: walking around it must meet all its corners.
  std::vector<Index> corner_count(nv, 0);
  for (Index h = 0; h < ni; ++h) ++corner_count[m.tail(h)];
  for (Index v = 0; v < nv; ++v) {
    if (m.vertex_halfedge_[v] == kInvalidIndex) continue;
    Index seen = 0;
    m.for_each_outgoing(v, [&](Index) { ++seen; });
    if (seen != corner_count[v])
      throw InputError("non-manifold vertex " + std::to_string(v) + " (" + std::to_string(corner_count[v]) +
                       " faces in more than one fan)");
  }
  m.positions_ = std::move(soup.positions);
  return m;
}

// The numbering EdgeTable::build gives (edges by (smaller end, larger end); an edge's
// halfedge its lowest interior one), from the mesh alone: each edge once through its
// lowest interior halfedge (twin above it), counting-sorted by its smaller end, each
// vertex's few edges then ordered by the larger end. No two edges share both ends (the
// table would have made them one non-manifold edge, which build() refuses).
EdgeIndex HalfedgeMesh::build_edge_index() const {
  const Index nv = num_vertices(), ne = num_edges();
  EdgeIndex x;
  std::vector<Index> start(std::size_t(nv) + 1, 0);
  auto ends = [&](Index h) {
    const Triangle& t = triangles_[h / 3];
    const Index a = t[h % 3], b = t[(h % 3 + 1) % 3];  // tail and head
    return a < b ? std::pair<Index, Index>{a, b} : std::pair<Index, Index>{b, a};
  };
  for_each_edge_halfedge([&](Index h) { ++start[ends(h).first + 1]; });
  for (Index v = 0; v < nv; ++v) start[v + 1] += start[v];
  x.edge_halfedge.resize(ne);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for_each_edge_halfedge([&](Index h) { x.edge_halfedge[fill[ends(h).first]++] = h; });
  }
  for (Index v = 0; v < nv; ++v) {
    Index* const b = x.edge_halfedge.data() + start[v];
    Index* const e = x.edge_halfedge.data() + start[v + 1];
    // Insertion sort by the larger end (a vertex has a handful of edges starting at it).
    for (Index* i = b + (b != e); i < e; ++i)
      for (Index* j = i; j > b && ends(*(j - 1)).second > ends(*j).second; --j) std::swap(*(j - 1), *j);
  }
  x.edge_of_halfedge.resize(num_halfedges());
  for (Index e = 0; e < ne; ++e) {
    const Index h = x.edge_halfedge[e];
    x.edge_of_halfedge[h] = e;
    x.edge_of_halfedge[twin_[h]] = e;
  }
  return x;
}

LazyEdgeIndex::LazyEdgeIndex(const LazyEdgeIndex& other) {
  if (const EdgeIndex* p = other.get()) index_.store(new EdgeIndex(*p));
}

LazyEdgeIndex& LazyEdgeIndex::operator=(const LazyEdgeIndex& other) {
  if (this != &other) {
    const EdgeIndex* p = other.get();
    delete index_.exchange(p ? new EdgeIndex(*p) : nullptr);
  }
  return *this;
}

LazyEdgeIndex& LazyEdgeIndex::operator=(LazyEdgeIndex&& other) noexcept {
  if (this != &other) delete index_.exchange(other.index_.exchange(nullptr));
  return *this;
}

}  // namespace gg
