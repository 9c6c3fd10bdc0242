// Osculating jets at the vertices of a mesh (docs/model.md, "The reconstructed surface"):
// at each vertex, a polynomial height function of degree d (2, 3 or 4; default 4) fitted by
// least squares to the vertex and a ring neighbourhood of it (Cazals & Pouget 2005, CGAL's
// Monge_via_jet_fitting), expressed in its Monge frame: origin o (the fitted point, near the
// vertex), unit normal n oriented like the mesh, principal directions d1, d2 with
// (d1, d2, n) direct, and the surface near the vertex is
//     o + u d1 + v d2 + h(u, v) n,   h = sum_{2 <= i+j <= d} a_ij u^i v^j.
//
// Sign convention of the curvatures, the same as Surface::shape_operator (S w = D_w n):
// a sphere with outward normal has principal curvatures +1/R, H = +1/R, K = 1/R^2. In the
// Monge form h = -(k1 u^2 + k2 v^2) / 2 + ..., i.e. a_20 = -k(d1) / 2, a_02 = -k(d2) / 2.
//
// The neighbourhood: the k-ring of the vertex from k = min_rings (default 1), grown one
// ring at a time up to kMaxJetRings until the fit is well posed: at least 5/4 as many
// points as the jet has coefficients (19 for degree 4: the 2-ring of a valence-6 vertex,
// the 3-ring at valence 5; 13 for degree 3: the 2-ring), and a condition number of the (preconditioned) least-squares matrix at most
// kMaxJetCondition. A fit whose normal turns more than 60 degrees from the mesh's vertex
// normal (a neighbourhood that wraps round a thin part) is not well posed either. Where no
// well-posed fit of degree d exists, the next lower degree is tried (down to 2) and the
// vertex is counted as a fallback. Last resort, where the mesh folds back on itself (a
// region too coarse for its curvature, where the vertex normal means little): degree 2
// without the normal test, flagged unchecked_normal. Where not even that exists (too few
// points, or all of them nearly on a line), fit_vertex_jets throws InputError naming the
// vertex. Boundary vertices use their one-sided rings and are
// flagged. Isolated vertices (no face) get no jet (valid = false).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

inline constexpr int kMaxJetRings = 6;
// Bound on the condition number of the preconditioned Vandermonde matrix. On clean meshes
// (icospheres, tori, the shared scans) the fits measure 3 to 300; a near-degenerate
// neighbourhood (all points on a line, a needle fan) gives 1e8 and more.
inline constexpr double kMaxJetCondition = 1e6;

struct JetOptions {
  int degree = 4;     // 2, 3 or 4
  int min_rings = 1;  // the neighbourhood starts at this many rings (1..kMaxJetRings); more smooths noise
};

struct VertexJet {
  bool valid = false;     // false only for isolated vertices
  bool boundary = false;  // fitted on a one-sided neighbourhood
  bool fallback = false;  // fitted at a lower degree than asked, or unchecked_normal
  bool unchecked_normal = false;  // the last resort below: degree 2, normal test skipped
  std::uint8_t degree = 0, rings = 0;
  std::uint16_t points = 0;
  double condition = 0;
  Vec3 origin, d1, d2, normal;
  // a_ij of h(u, v) for 2 <= i + j <= 4 (zero above the degree), in the order
  // a20 a11 a02  a30 a21 a12 a03  a40 a31 a22 a13 a04.
  std::array<double, 12> a{};
  // Principal curvatures at the origin, k1 >= k2 (the sign convention above), their
  // directions, K = k1 k2 and H = (k1 + k2) / 2.
  double k1 = 0, k2 = 0;
  Vec3 dir1, dir2;
  double gaussian_curvature() const { return k1 * k2; }
  double mean_curvature() const { return 0.5 * (k1 + k2); }

  // h and its derivatives up to second order at (u, v).
  struct Height {
    double h, hu, hv, huu, huv, hvv;
  };
  Height height(double u, double v) const;
};

struct Jets {
  int degree = 4;  // asked
  std::vector<VertexJet> vertex;
  Index fallbacks = 0, boundary_vertices = 0, unchecked_normals = 0;
  int max_rings = 0;
  double max_condition = 0;
};

// Throws UsageError for a degree outside 2..4, InputError naming the vertex where no
// well-posed jet of degree >= 2 exists (see above).
Jets fit_vertex_jets(const HalfedgeMesh& mesh, const JetOptions& options = {});

// "2" | "3" | "4" -> degree; anything else is a UsageError.
int parse_jet_degree(const std::string& text);

}  // namespace gg
