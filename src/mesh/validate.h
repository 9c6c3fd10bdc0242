// Validation of a triangle soup against what the engine needs (docs/model.md section 2): a
// manifold, consistently oriented triangle mesh with finite coordinates (outward on
// closed components preferred: inward ones are a warning).
// Every defect is counted and its first occurrence named. Linear time (flat arrays on
// mesh/edge_table.h, union-find on corners and faces).
//
// Conventions of the messages: vertex and face indices are 0-based (a 1-based OBJ index
// n is vertex n-1 here). "First" is in file order: the lowest vertex or face index; for
// an edge, the first one met walking the faces in file order and each face's corners in
// order, named by its endpoints, smaller first ("vertices 17-42").
//
// Definitions (what each Defect counts):
//   NonFiniteCoordinate  vertices with a NaN or infinite coordinate.
//   CoordinateOutOfRange vertices with a finite coordinate of magnitude above
//                        kMaxCoordinate (1e150): edge products would overflow double
//                        precision (areas and curvature of inf), so refused like NaN.
//   IndexOutOfRange      faces with a vertex index >= the number of vertices. When there
//                        is one, the topological checks below are skipped (they would be
//                        meaningless) and only the per-vertex/per-face findings are given.
//   RepeatedVertex       faces (a, a, b) or (a, a, a). These faces take no part in the
//                        checks below except UnreferencedVertex.
//   ZeroAreaFace         faces with three distinct vertices whose positions are exactly
//                        collinear (coincident positions included), decided by the exact
//                        predicate CGAL::collinear (Epick: filtered, exact), so no
//                        tolerance is involved; and faces whose squared doubled area
//                        |(b-a) x (c-a)|^2 is 0 in double precision from any corner
//                        (underflow: area below about 1e-154; or cancellation); see
//                        is_zero_area. Faces with a non-finite corner are skipped.
//   DuplicateFace        faces with the same vertex set as an earlier face (any order or
//                        orientation); the earliest of each set is not counted.
//   UnreferencedVertex   vertices used by no face. A warning (fatal = false).
//   NonManifoldEdge      undirected edges with 3 or more incident faces (duplicates and
//                        zero-area faces count: they are faces of the soup).
//   NonManifoldVertex    vertices whose incident faces fall into more than one fan, two
//                        faces being in one fan when they are joined by a chain of faces
//                        around the vertex sharing edges at it (edges of any valence >= 2).
//                        Each vertex counted once. Vertices that are only on a non-manifold
//                        edge are reported through NonManifoldEdge.
//   InconsistentOrientation  manifold edges (exactly 2 faces) that both faces traverse in
//                        the same direction.
//   InwardOrientation    closed components (faces joined across shared edges; closed: each
//                        of its edges has exactly two faces, consistently oriented) whose
//                        signed volume sum (p0 x p1) . p2 / 6 is negative. A warning
//                        (fatal = false): flipping the orientation flips n and L together,
//                        so paths do not change (docs/model.md section 1); repair() flips it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/soup.h"

namespace gg {

// Largest coordinate magnitude the engine accepts: squared lengths and cross products of
// edges then stay below about 1e301 (see CoordinateOutOfRange).
inline constexpr double kMaxCoordinate = 1e150;

enum class Defect {
  NonFiniteCoordinate,      // always refused, even with --repair
  CoordinateOutOfRange,     // |coordinate| > kMaxCoordinate: always refused
  IndexOutOfRange,          // always refused
  RepeatedVertex,           // face (a, a, b)
  ZeroAreaFace,             // collinear corners
  DuplicateFace,            // same vertex set as an earlier face
  UnreferencedVertex,       // harmless: a warning
  NonManifoldEdge,          // 3+ faces on one edge
  NonManifoldVertex,        // bow-tie: more than one fan of faces
  InconsistentOrientation,  // two faces traverse their shared edge in the same direction
  InwardOrientation,        // a closed component whose normals point inward (a warning)
};

struct Finding {
  Defect defect;
  std::size_t count = 0;
  std::string first;     // the first offending element, e.g. "vertices 17-42", "face 12"
  bool fatal = true;     // false: a warning (the mesh stays usable)
  bool repairable = true;
  // e.g. "3 non-manifold edges (first: vertices 17-42)"
  std::string describe() const;
};

struct ValidationReport {
  std::vector<Finding> findings;  // only defects that occur, in the order of `Defect`
  bool usable() const;            // no fatal finding
  const Finding* find(Defect d) const;
  // The message for refusing the mesh: "3 non-manifold edges (first: vertices 17-42);
  // rerun with --repair" (or without the hint when the defect is not repairable).
  std::string refusal() const;
};

// If `edges` is given and the soup has no face with a repeated vertex, the edge table
// validation built is moved into it, so that HalfedgeMesh::build need not build it
// again (the load pipeline does this).
struct EdgeTable;
ValidationReport validate(const TriangleSoup& soup, EdgeTable* edges = nullptr);

// Stable snake_case name of a defect for JSON ("non_manifold_edge", ...).
const char* defect_key(Defect d);

// Exact test (CGAL's filtered exact predicate): are the three points collinear
// (coincident points included)? The zero-area criterion of validate() and repair().
bool is_exactly_collinear(const Vec3& a, const Vec3& b, const Vec3& c);

// The ZeroAreaFace criterion, shared by validate() and repair() (which must remove
// exactly the faces validate() counts): exactly collinear corners, or a squared doubled
// area |(b-a) x (c-a)|^2 that is 0 in double precision when computed from any of the
// three corners (underflow, or cancellation on a needle far from the origin), so that
// the verdict does not depend on the order of the corners. Corners must be finite.
bool is_zero_area(const Vec3& a, const Vec3& b, const Vec3& c);

// Connected components of the faces of a soup (joined across edges with two or more
// faces), with the closed-and-oriented test and signed volume used by validate() and
// repair(). Requires indices in range; faces with a repeated vertex must be absent.
struct SoupComponents {
  std::vector<Index> face_component;  // component of each face, numbered by first face
  std::vector<Index> first_face;      // lowest face index of each component
  std::vector<Index> num_faces;       // faces per component
  std::vector<char> closed;           // every edge: two faces, consistently oriented
  std::vector<double> signed_volume;  // sum over faces of (p0-r) . ((p1-r) x (p2-r)) / 6
  Index num_components() const { return Index(first_face.size()); }
};
SoupComponents soup_components(const TriangleSoup& soup);

}  // namespace gg
