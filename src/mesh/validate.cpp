#include "mesh/validate.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "io/huge_pages.h"
#include "mesh/edge_table.h"

namespace gg {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string vertex_name(Index v) { return "vertex " + std::to_string(v); }
std::string face_name(Index f) { return "face " + std::to_string(f); }
std::string edge_name(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return "vertices " + std::to_string(a) + "-" + std::to_string(b);
}

// Union-find with path halving; the smaller index becomes the root, so each set's
// root is its lowest element.
struct DisjointSets {
  std::vector<Index> parent;
  explicit DisjointSets(std::size_t n) {
    reserve_huge(parent, n);
    parent.resize(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = Index(i);
  }
  Index find(Index x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  // True when a and b were in different sets.
  bool unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b) parent[b] = a;
    else parent[a] = b;
    return true;
  }
};

// Corner (interior halfedge 3f+i) of face f at vertex x, for a corner h of f on an edge
// with x as one end.
inline Index corner_at(const TriangleSoup& s, Index h, Index x) {
  return corner_tail(s, h) == x ? h : 3 * (h / 3) + (h % 3 + 1) % 3;
}

inline bool edge_consistent(const TriangleSoup& s, const EdgeTable& et, Index e) {
  const Index* c = et.corners.data() + et.offsets[e];
  return corner_tail(s, c[0]) != corner_tail(s, c[1]);
}

SoupComponents components_of(const TriangleSoup& soup, const EdgeTable& et) {
  const Index nf = Index(soup.triangles.size());
  DisjointSets ds(nf);
  const Index ne = et.num_edges();
  for (Index e = 0; e < ne; ++e) {
    const Index* c = et.corners.data() + et.offsets[e];
    const Index k = et.valence(e);
    for (Index j = 1; j < k; ++j) ds.unite(c[0] / 3, c[j] / 3);
  }
  SoupComponents out;
  out.face_component.resize(nf);
  for (Index f = 0; f < nf; ++f) {
    const Index r = ds.find(f);
    if (r == f) {
      out.face_component[f] = out.num_components();
      out.first_face.push_back(f);
      out.num_faces.push_back(0);
    } else {
      out.face_component[f] = out.face_component[r];  // r < f: already numbered
    }
    ++out.num_faces[out.face_component[f]];
  }
  const Index nc = out.num_components();
  out.closed.assign(nc, 1);
  for (Index e = 0; e < ne; ++e) {
    if (et.valence(e) == 2 && edge_consistent(soup, et, e)) continue;
    out.closed[out.face_component[et.corners[et.offsets[e]] / 3]] = 0;
  }
  // Signed volume relative to the first vertex of the component's first face (less
  // cancellation than relative to the origin for a mesh far from it).
  out.signed_volume.assign(nc, 0.0);
  for (Index f = 0; f < nf; ++f) {
    const Index c = out.face_component[f];
    const Vec3& r = soup.positions[soup.triangles[out.first_face[c]][0]];
    const Triangle& t = soup.triangles[f];
    const Vec3 a = soup.positions[t[0]] - r, b = soup.positions[t[1]] - r, d = soup.positions[t[2]] - r;
    out.signed_volume[c] += dot(a, cross(b, d));
  }
  for (double& v : out.signed_volume) v /= 6.0;
  return out;
}

struct DefectWords {
  const char* singular;
  const char* plural;
};

DefectWords words(Defect d) {
  switch (d) {
    case Defect::NonFiniteCoordinate: return {"vertex with non-finite coordinates", "vertices with non-finite coordinates"};
    case Defect::CoordinateOutOfRange:
      return {"vertex with a coordinate beyond 1e150 (too large for double-precision geometry)",
              "vertices with a coordinate beyond 1e150 (too large for double-precision geometry)"};
    case Defect::IndexOutOfRange: return {"face with an out-of-range vertex index", "faces with out-of-range vertex indices"};
    case Defect::RepeatedVertex: return {"face with a repeated vertex", "faces with a repeated vertex"};
    case Defect::ZeroAreaFace: return {"zero-area face", "zero-area faces"};
    case Defect::DuplicateFace: return {"duplicate face", "duplicate faces"};
    case Defect::UnreferencedVertex: return {"unreferenced vertex", "unreferenced vertices"};
    case Defect::NonManifoldEdge: return {"non-manifold edge", "non-manifold edges"};
    case Defect::NonManifoldVertex: return {"non-manifold vertex", "non-manifold vertices"};
    case Defect::InconsistentOrientation: return {"inconsistently oriented edge", "inconsistently oriented edges"};
    case Defect::InwardOrientation: return {"inward-oriented closed component", "inward-oriented closed components"};
  }
  return {"defect", "defects"};
}

Finding make_finding(Defect d, std::size_t count, std::string first) {
  Finding f;
  f.defect = d;
  f.count = count;
  f.first = std::move(first);
  // Warnings: an unreferenced vertex is harmless; so is an inward closed component, as
  // reversing the orientation reverses n and L together and leaves every path as it is
  // (docs/model.md section 1). Both are still listed, and repair() fixes them.
  f.fatal = d != Defect::UnreferencedVertex && d != Defect::InwardOrientation;
  f.repairable = d != Defect::NonFiniteCoordinate && d != Defect::CoordinateOutOfRange &&
                 d != Defect::IndexOutOfRange;
  return f;
}

}  // namespace

namespace {

// True when the orientation of the triangle projected on axes (i, j) is certainly not
// zero: Shewchuk's static error bound for orient2d (|det - exact| <= (3 + 16 eps) eps
// (|l| + |r|), here rounded up to 4 eps), valid when no product underflows into the
// subnormals by more than the bound can absorb (hence bound >= 1e-280) and nothing
// overflows (then the bound is inf or NaN and the test fails). A false answer decides
// nothing: CGAL's exact predicate does.
inline bool surely_not_flat_2d(const Vec3& a, const Vec3& b, const Vec3& c, int i, int j) {
  const double l = (a[i] - c[i]) * (b[j] - c[j]);
  const double r = (a[j] - c[j]) * (b[i] - c[i]);
  const double det = l - r;
  const double bound = 4.440892098500626e-16 * (std::abs(l) + std::abs(r));  // 4 * 2^-53
  return bound >= 1e-280 && std::abs(det) > bound;
}

}  // namespace

bool is_exactly_collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  // Three points are collinear exactly when all three axis projections of the triangle
  // have orientation zero; a projection that is certainly not flat settles it without
  // CGAL's interval arithmetic (which switches the rounding mode: it was most of the
  // cost of validating a clean mesh's faces). Same answers: the filter only proves.
  if (surely_not_flat_2d(a, b, c, 0, 1) || surely_not_flat_2d(a, b, c, 1, 2) || surely_not_flat_2d(a, b, c, 2, 0))
    return false;
  return CGAL::collinear(Kernel::Point_3(a.x, a.y, a.z), Kernel::Point_3(b.x, b.y, b.z),
                         Kernel::Point_3(c.x, c.y, c.z));
}

bool is_zero_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  // The doubled area from each of the three corners: rounding makes them differ, and a
  // face must not change its verdict when it is rotated or flipped (repair does both;
  // fuzz_ply found a needle 1 wide at 1e31 whose area is 0 from one corner only). Any
  // zero is zero: some computation on the face would divide by it. The cheap tests
  // first; the exact predicate decides the rest.
  return norm2(cross(b - a, c - a)) == 0.0 || norm2(cross(c - b, a - b)) == 0.0 ||
         norm2(cross(a - c, b - c)) == 0.0 || is_exactly_collinear(a, b, c);
}

SoupComponents soup_components(const TriangleSoup& soup) {
  return components_of(soup, EdgeTable::build(soup));
}

std::string Finding::describe() const {
  const DefectWords w = words(defect);
  std::string s = std::to_string(count) + " " + (count == 1 ? w.singular : w.plural);
  if (!first.empty()) s += " (first: " + first + ")";
  return s;
}

bool ValidationReport::usable() const {
  for (const Finding& f : findings)
    if (f.fatal) return false;
  return true;
}

const Finding* ValidationReport::find(Defect d) const {
  for (const Finding& f : findings)
    if (f.defect == d) return &f;
  return nullptr;
}

std::string ValidationReport::refusal() const {
  std::string s;
  bool all_repairable = true;
  for (const Finding& f : findings) {
    if (!f.fatal) continue;
    if (!s.empty()) s += "; ";
    s += f.describe();
    all_repairable = all_repairable && f.repairable;
  }
  if (!s.empty() && all_repairable) s += "; rerun with --repair";
  return s;
}

const char* defect_key(Defect d) {
  switch (d) {
    case Defect::NonFiniteCoordinate: return "non_finite_coordinate";
    case Defect::CoordinateOutOfRange: return "coordinate_out_of_range";
    case Defect::IndexOutOfRange: return "index_out_of_range";
    case Defect::RepeatedVertex: return "repeated_vertex";
    case Defect::ZeroAreaFace: return "zero_area_face";
    case Defect::DuplicateFace: return "duplicate_face";
    case Defect::UnreferencedVertex: return "unreferenced_vertex";
    case Defect::NonManifoldEdge: return "non_manifold_edge";
    case Defect::NonManifoldVertex: return "non_manifold_vertex";
    case Defect::InconsistentOrientation: return "inconsistent_orientation";
    case Defect::InwardOrientation: return "inward_orientation";
  }
  return "unknown";
}

ValidationReport validate(const TriangleSoup& soup, EdgeTable* edges_out) {
  ValidationReport report;
  auto& out = report.findings;
  const std::size_t nv = soup.positions.size();
  const std::size_t nf = soup.triangles.size();

  // --- per vertex and per face --------------------------------------------------------
  {
    std::size_t count = 0, first = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (!is_finite(soup.positions[v]) && count++ == 0) first = v;
    if (count) out.push_back(make_finding(Defect::NonFiniteCoordinate, count, vertex_name(Index(first))));
  }
  {
    std::size_t count = 0, first = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      const Vec3& p = soup.positions[v];
      if (is_finite(p) && (std::abs(p.x) > kMaxCoordinate || std::abs(p.y) > kMaxCoordinate ||
                           std::abs(p.z) > kMaxCoordinate) &&
          count++ == 0)
        first = v;
    }
    if (count) out.push_back(make_finding(Defect::CoordinateOutOfRange, count, vertex_name(Index(first))));
  }
  {
    std::size_t count = 0, first = 0;
    for (std::size_t f = 0; f < nf; ++f) {
      const Triangle& t = soup.triangles[f];
      if ((t[0] >= nv || t[1] >= nv || t[2] >= nv) && count++ == 0) first = f;
    }
    if (count) {
      const Triangle& t = soup.triangles[first];
      const Index bad = t[0] >= nv ? t[0] : (t[1] >= nv ? t[1] : t[2]);
      out.push_back(make_finding(Defect::IndexOutOfRange, count,
                                 face_name(Index(first)) + ", index " + std::to_string(bad) + " of " +
                                     std::to_string(nv) + " vertices"));
      return report;  // the topology of such a soup is undefined
    }
  }
  std::size_t repeated = 0;
  {
    std::size_t first = 0;
    for (std::size_t f = 0; f < nf; ++f) {
      const Triangle& t = soup.triangles[f];
      if ((t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) && repeated++ == 0) first = f;
    }
    if (repeated) out.push_back(make_finding(Defect::RepeatedVertex, repeated, face_name(Index(first))));
  }
  {
    std::size_t count = 0, first = 0;
    for (std::size_t f = 0; f < nf; ++f) {
      const Triangle& t = soup.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
      const Vec3 &a = soup.positions[t[0]], &b = soup.positions[t[1]], &c = soup.positions[t[2]];
      if (!is_finite(a) || !is_finite(b) || !is_finite(c)) continue;
      if (is_zero_area(a, b, c) && count++ == 0) first = f;
    }
    if (count) out.push_back(make_finding(Defect::ZeroAreaFace, count, face_name(Index(first))));
  }

  // The topological checks run on the faces without a repeated vertex; `work_face`
  // maps their index back to the soup's (identity when there is none).
  TriangleSoup filtered;
  std::vector<Index> work_face;
  if (repeated) {
    filtered.positions = soup.positions;
    filtered.triangles.reserve(nf - repeated);
    work_face.reserve(nf - repeated);
    for (std::size_t f = 0; f < nf; ++f) {
      const Triangle& t = soup.triangles[f];
      if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
      filtered.triangles.push_back(t);
      work_face.push_back(Index(f));
    }
  }
  const TriangleSoup& ws = repeated ? filtered : soup;
  auto orig_face = [&](Index f) { return repeated ? work_face[f] : f; };
  const Index wf = Index(ws.triangles.size());
  EdgeTable et = EdgeTable::build(ws);
  const Index ne = et.num_edges();
  auto third = [&](Index h) { return ws.triangles[h / 3][(h % 3 + 2) % 3]; };

  // --- duplicate faces: faces with the same vertex set share every edge, and on each
  // of them have the same third vertex. Per edge, group the corners by third vertex.
  {
    std::vector<char> duplicate(wf, 0);
    std::vector<std::pair<Index, Index>> group;  // (third vertex, face), for valence > 2
    for (Index e = 0; e < ne; ++e) {
      const Index* c = et.corners.data() + et.offsets[e];
      const Index k = et.valence(e);
      if (k < 2) continue;
      if (k == 2) {
        if (third(c[0]) == third(c[1])) duplicate[std::max(c[0], c[1]) / 3] = 1;
        continue;
      }
      group.clear();
      for (Index j = 0; j < k; ++j) group.emplace_back(third(c[j]), c[j] / 3);
      std::sort(group.begin(), group.end());
      for (std::size_t j = 1; j < group.size(); ++j)
        if (group[j].first == group[j - 1].first) duplicate[group[j].second] = 1;
    }
    std::size_t count = 0;
    Index first = 0;
    for (Index f = 0; f < wf; ++f)
      if (duplicate[f] && count++ == 0) first = f;
    if (count) {
      // Name the earlier face with the same vertex set.
      const Index* c = et.corners.data() + et.offsets[et.corner_edge[3 * first]];
      const Index k = et.valence(et.corner_edge[3 * first]);
      Index earlier = first;
      auto vertex_set = [&](Index f) {
        Triangle t = ws.triangles[f];
        std::sort(t.begin(), t.end());
        return t;
      };
      for (Index j = 0; j < k; ++j)
        if (c[j] / 3 < earlier && vertex_set(c[j] / 3) == vertex_set(first)) earlier = c[j] / 3;
      out.push_back(make_finding(Defect::DuplicateFace, count,
                                 face_name(orig_face(first)) + ", same vertices as face " +
                                     std::to_string(orig_face(earlier))));
    }
  }

  // --- unreferenced vertices (all faces count, repeated-vertex ones included) ---------
  {
    std::vector<char> used(nv, 0);
    for (const Triangle& t : soup.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
    std::size_t count = 0, first = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (!used[v] && count++ == 0) first = v;
    if (count) out.push_back(make_finding(Defect::UnreferencedVertex, count, vertex_name(Index(first))));
  }

  // --- non-manifold edges -------------------------------------------------------------
  {
    std::size_t count = 0;
    for (Index e = 0; e < ne; ++e)
      if (et.valence(e) > 2) ++count;
    if (count) {
      Index h = 0;
      while (et.valence(et.corner_edge[h]) <= 2) ++h;
      out.push_back(make_finding(Defect::NonManifoldEdge, count,
                                 edge_name(corner_tail(ws, h), corner_head(ws, h)) + ", " +
                                     std::to_string(et.valence(et.corner_edge[h])) + " faces"));
    }
  }

  // --- non-manifold vertices: fans are the classes of corners at a vertex joined
  // across the edges at that vertex (union-find over all corners; a walk around each
  // vertex measured no faster).
  {
    // Every union joins two corners at the same vertex x, so the fans at x are its
    // corners less the unions that merged two classes there (no find per corner).
    std::vector<Index> fans(nv, 0);
    for (const Triangle& t : ws.triangles) ++fans[t[0]], ++fans[t[1]], ++fans[t[2]];
    DisjointSets corners(std::size_t(wf) * 3);
    for (Index e = 0; e < ne; ++e) {
      const Index* c = et.corners.data() + et.offsets[e];
      const Index k = et.valence(e);
      if (k < 2) continue;
      const std::array<Index, 2> ends = et.ends(ws, e);
      for (Index end = 0; end < 2; ++end) {
        const Index x = ends[end];
        const Index c0 = corner_at(ws, c[0], x);
        for (Index j = 1; j < k; ++j)
          if (corners.unite(c0, corner_at(ws, c[j], x))) --fans[x];
      }
    }
    std::size_t count = 0, first = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (fans[v] > 1 && count++ == 0) first = v;
    if (count)
      out.push_back(make_finding(Defect::NonManifoldVertex, count,
                                 vertex_name(Index(first)) + ", " + std::to_string(fans[first]) + " fans"));
  }

  // --- inconsistent orientation across manifold edges ---------------------------------
  {
    std::size_t count = 0;
    for (Index e = 0; e < ne; ++e)
      if (et.valence(e) == 2 && !edge_consistent(ws, et, e)) ++count;
    if (count) {
      Index h = 0;
      for (;; ++h) {
        const Index e = et.corner_edge[h];
        if (et.valence(e) == 2 && !edge_consistent(ws, et, e)) break;
      }
      const Index* c = et.corners.data() + et.offsets[et.corner_edge[h]];
      out.push_back(make_finding(Defect::InconsistentOrientation, count,
                                 edge_name(corner_tail(ws, h), corner_head(ws, h)) + ", faces " +
                                     std::to_string(orig_face(c[0] / 3)) + " and " +
                                     std::to_string(orig_face(c[1] / 3))));
    }
  }

  // --- inward closed components -------------------------------------------------------
  {
    const SoupComponents comps = components_of(ws, et);
    std::size_t count = 0;
    Index first = 0;
    for (Index c = 0; c < comps.num_components(); ++c)
      if (comps.closed[c] && std::isfinite(comps.signed_volume[c]) && comps.signed_volume[c] < 0 && count++ == 0) first = c;
    if (count)
      out.push_back(make_finding(Defect::InwardOrientation, count,
                                 "the component of face " + std::to_string(orig_face(comps.first_face[first])) +
                                     ", " + std::to_string(comps.num_faces[first]) + " faces"));
  }
  if (edges_out && !repeated) *edges_out = std::move(et);
  return report;
}

}  // namespace gg
