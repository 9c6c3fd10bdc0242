#include "mesh/repair.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>

#include <algorithm>
#include <string>

#include "core/error.h"
#include "mesh/validate.h"

namespace gg {

namespace {

std::string counted(std::size_t n, const char* singular, const char* plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

bool has_repeated_vertex(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[2] == t[0]; }

// Records what CGAL's orient_polygon_soup does. CGAL copies the visitor, so the state
// lives outside it.
struct OrientLog {
  std::vector<char> reversed;                              // per polygon: winding toggled
  std::vector<std::pair<std::size_t, std::size_t>> copies;  // (original point, new point)
};
struct OrientVisitor : CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  OrientLog* log;
  explicit OrientVisitor(OrientLog* l) : log(l) {}
  void polygon_orientation_reversed(std::size_t p) { log->reversed[p] ^= 1; }
  void duplicated_vertex(std::size_t original, std::size_t copy) { log->copies.emplace_back(original, copy); }
};

void flip(Triangle& t) { std::swap(t[1], t[2]); }

}  // namespace

// What repair decides, and why:
// - It never moves a kept vertex and never merges vertices. Welding (mesh/weld.h) is a
//   separate, earlier step of the load pipeline; CGAL's repair_polygon_soup is not used
//   because it merges points with equal coordinates, which would undo on purpose the
//   splits below and change a soup the caller welded (or chose not to weld) differently.
// - Faces with a repeated vertex, zero-area faces (is_zero_area, the criterion of
//   validate(): exactly collinear, or an area that underflows; the underflow part was
//   missing here until the PLY fuzzer found a face of area ~1e-160 that validate()
//   refused and repair() kept) and duplicate faces (same vertex set as an earlier face; the earliest is
//   kept) are removed, by our own linear passes, so that the counts are exact.
// - Non-manifold edges and vertices are split and the faces oriented consistently by
//   CGAL::Polygon_mesh_processing::orient_polygon_soup (CGAL 5.5: walks the dual graph
//   across edges with exactly two faces, reversing faces to agree, marks edges with 3+
//   faces or incompatible orientation, then gives every extra fan around a vertex a new
//   copy of the vertex, appended after the existing ones at the same position). It is
//   skipped when validate() finds no non-manifold edge or vertex and no inconsistent
//   edge (it costs seconds at 1M faces; the check costs a fraction of one).
// - Each resulting component then takes, of its two consistent orientations, the
//   outward one if it is closed, else the one agreeing with more of the input faces.
//   "reoriented" counts faces whose winding changed for consistency (the smaller side
//   of each component), "flipped inward components" the closed ones whose
//   input-majority orientation pointed inward.
// - Vertices left without a face are removed last (indices renumbered in order).
RepairReport repair(TriangleSoup& soup) {
  RepairReport report;
  const std::size_t nv = soup.positions.size();
  {
    std::size_t bad = 0, first = 0;
    for (std::size_t v = 0; v < nv; ++v)
      if (!is_finite(soup.positions[v]) && bad++ == 0) first = v;
    if (bad)
      throw InputError(counted(bad, "vertex", "vertices") + " with non-finite coordinates (first: vertex " +
                       std::to_string(first) + "); not repairable");
    for (std::size_t f = 0; f < soup.triangles.size(); ++f)
      for (Index v : soup.triangles[f])
        if (v >= nv) ++bad, first = bad == 1 ? f : first;
    if (bad)
      throw InputError(counted(bad, "out-of-range vertex index", "out-of-range vertex indices") +
                       " (first: face " + std::to_string(first) + "); not repairable");
  }

  // --- remove repeated-vertex, zero-area and duplicate faces -------------------------
  std::vector<Triangle> kept;
  kept.reserve(soup.triangles.size());
  std::size_t repeated = 0, zero_area = 0;
  for (const Triangle& t : soup.triangles) {
    if (has_repeated_vertex(t)) {
      ++repeated;
    } else if (is_zero_area(soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]])) {
      ++zero_area;
    } else {
      kept.push_back(t);
    }
  }
  std::size_t duplicates = 0;
  {
    std::vector<std::pair<Triangle, Index>> keyed(kept.size());
    for (std::size_t f = 0; f < kept.size(); ++f) {
      Triangle k = kept[f];
      std::sort(k.begin(), k.end());
      keyed[f] = {k, Index(f)};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<char> drop(kept.size(), 0);
    for (std::size_t j = 1; j < keyed.size(); ++j)
      if (keyed[j].first == keyed[j - 1].first) drop[keyed[j].second] = 1, ++duplicates;
    if (duplicates) {
      std::size_t w = 0;
      for (std::size_t f = 0; f < kept.size(); ++f)
        if (!drop[f]) kept[w++] = kept[f];
      kept.resize(w);
    }
  }
  if (repeated) report.changes.push_back("removed " + counted(repeated, "face with a repeated vertex", "faces with a repeated vertex"));
  if (zero_area) report.changes.push_back("removed " + counted(zero_area, "zero-area face", "zero-area faces"));
  if (duplicates) report.changes.push_back("removed " + counted(duplicates, "duplicate face", "duplicate faces"));
  soup.triangles = std::move(kept);

  // Anything left for CGAL? (A linear check; orient_polygon_soup costs far more.)
  std::size_t non_manifold_edges = 0;
  bool needs_orienting = false;
  {
    const ValidationReport r = validate(soup);
    if (const Finding* f = r.find(Defect::NonManifoldEdge)) non_manifold_edges = f->count;
    needs_orienting = non_manifold_edges || r.find(Defect::NonManifoldVertex) ||
                      r.find(Defect::InconsistentOrientation);
  }

  // --- split and orient consistently (CGAL) ------------------------------------------
  OrientLog log;
  log.reversed.assign(soup.triangles.size(), 0);
  if (needs_orienting)
    CGAL::Polygon_mesh_processing::orient_polygon_soup(
        soup.positions, soup.triangles, CGAL::parameters::visitor(OrientVisitor(&log)));
  if (non_manifold_edges)
    report.changes.push_back("cut " + counted(non_manifold_edges, "non-manifold edge", "non-manifold edges") + " apart");
  if (!log.copies.empty()) {
    std::vector<Index> originals;
    for (const auto& c : log.copies) originals.push_back(Index(c.first));
    std::sort(originals.begin(), originals.end());
    const std::size_t n = std::unique(originals.begin(), originals.end()) - originals.begin();
    report.changes.push_back("split " + counted(n, "non-manifold vertex", "non-manifold vertices") + " into " +
                             std::to_string(n + log.copies.size()));
  }

  // --- per component: outward if closed, else the input's majority orientation -------
  std::size_t reoriented = 0, inward = 0, inward_faces = 0;
  {
    const SoupComponents comps = soup_components(soup);
    const Index nc = comps.num_components();
    std::vector<Index> reversed(nc, 0);
    for (std::size_t f = 0; f < soup.triangles.size(); ++f)
      if (log.reversed[f]) ++reversed[comps.face_component[f]];
    std::vector<char> flip_component(nc, 0);
    for (Index c = 0; c < nc; ++c) {
      const Index n = comps.num_faces[c], r = reversed[c];
      // The consistent orientation nearest the input: the current one if r <= n - r.
      const bool nearest_is_flipped = r > n - r;
      reoriented += std::min(r, n - r);
      if (comps.closed[c]) {
        const bool inward_now = comps.signed_volume[c] < 0;
        if (inward_now != nearest_is_flipped) ++inward, inward_faces += n;  // nearest is inward
        flip_component[c] = inward_now;
      } else {
        flip_component[c] = nearest_is_flipped;
      }
    }
    for (std::size_t f = 0; f < soup.triangles.size(); ++f)
      if (flip_component[comps.face_component[f]]) flip(soup.triangles[f]);
  }
  if (reoriented) report.changes.push_back("reoriented " + counted(reoriented, "face", "faces"));
  if (inward)
    report.changes.push_back("flipped " + counted(inward, "inward component", "inward components") + " (" +
                             counted(inward_faces, "face", "faces") + ")");

  // --- remove unreferenced vertices ---------------------------------------------------
  {
    const std::size_t n = soup.positions.size();
    std::vector<Index> new_index(n, kInvalidIndex);
    for (const Triangle& t : soup.triangles)
      for (Index v : t) new_index[v] = 0;
    Index next = 0;
    for (std::size_t v = 0; v < n; ++v)
      if (new_index[v] == 0) {
        soup.positions[next] = soup.positions[v];
        new_index[v] = next++;
      }
    if (next != n) {
      report.changes.push_back("removed " + counted(n - next, "unreferenced vertex", "unreferenced vertices"));
      soup.positions.resize(next);
      for (Triangle& t : soup.triangles)
        for (Index& v : t) v = new_index[v];
    }
  }
  return report;
}

}  // namespace gg
