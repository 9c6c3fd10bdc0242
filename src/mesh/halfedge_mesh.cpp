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
  reserve_huge(m.edge_halfedge_, ne);
  m.twin_.assign(ni + nb, kInvalidIndex);
  m.edge_halfedge_.resize(ne);
  m.boundary_next_.assign(nb, kInvalidIndex);
  m.boundary_prev_.assign(nb, kInvalidIndex);
  if (owned != nullptr) {
    m.edge_ = std::move(owned->corner_edge);  // edge of interior halfedge h = corner_edge[h]
    m.edge_.resize(ni + nb);
  } else {
    reserve_huge(m.edge_, ni + nb);
    m.edge_.resize(ni + nb);
    for (Index h = 0; h < ni; ++h) m.edge_[h] = et.corner_edge[h];
  }

  // Twins; a boundary halfedge for each edge with one face. Its tail is the interior
  // halfedge's head.
  std::vector<Index> boundary_out(nv, kInvalidIndex);  // outgoing boundary halfedge per vertex
  m.boundary_tail_.resize(nb);                        // tail of boundary halfedge ni + i
  Index next_b = ni;
  for (Index e = 0; e < ne; ++e) {
    const Index* c = et.corners.data() + et.offsets[e];
    m.edge_halfedge_[e] = c[0];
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
      m.edge_[b] = e;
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

}  // namespace gg
