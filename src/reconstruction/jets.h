// Osculating jets at the vertices of a mesh (docs/model.md section 10): at each vertex, a
// polynomial height function of degree d (2, 3 or 4; default 4) fitted by least squares
// to the vertex and a ring neighbourhood of it (Cazals & Pouget 2005). Two fitters give
// the same kind of jet:
//   - ours (default, reconstruction/jet_fit.h): the frame of the vertex and its mesh
//     normal, constant and linear terms in the polynomial, Householder QR; ten times faster over a whole mesh;
//   - CGAL's Monge_via_jet_fitting (`--jet-fitter cgal`): the PCA frame, re-expressed in
//     the Monge frame (no constant or linear terms); the cross-check.
// Either way the jet is a frame (origin o, unit d1, d2, axis a, right-handed) and
//     o + u d1 + v d2 + h(u, v) a,   h = sum_{i+j <= d} c_ij u^i v^j,
// plus what it says at the vertex: the fitted point, the unit normal there (oriented
// like the mesh), principal curvatures and directions, K, H.
//
// Sign convention of the curvatures, the same as Surface::shape_operator (S w = D_w n):
// a sphere with outward normal has principal curvatures +1/R, H = +1/R, K = 1/R^2.
//
// The neighbourhood: the k-ring of the vertex from k = min_rings (default 1), grown one
// ring at a time up to kMaxJetRings until the fit is well posed: at least 5/4 as many
// points as the jet has coefficients (19 for degree 4: the 2-ring of a valence-6 vertex,
// the 3-ring at valence 5; 13 for degree 3: the 2-ring), a condition number of the
// (preconditioned) least-squares matrix at most kMaxJetCondition, and a fitted normal
// within 60 degrees of the mesh's vertex normal (a neighbourhood that wraps round a thin
// part fails that). Where no well-posed fit of degree d exists, the next lower degree is
// tried (down to 2) and the vertex is counted as a fallback. Last resort, where the mesh
// folds back on itself (a region too coarse for its curvature, where the vertex normal
// means little): degree 2 without the normal test, flagged unchecked_normal. Where not
// even that exists (too few points, or all of them nearly on a line), fit_vertex_jets
// throws InputError naming the vertex. Boundary vertices use their one-sided rings and
// are flagged. Isolated vertices (no face) get no jet (valid = false).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

inline constexpr int kMaxJetRings = 6;
// Bound on the condition number of the preconditioned Vandermonde matrix (ours: kappa_F,
// which is at most 15 times CGAL's kappa_2). On clean meshes the fits measure 10 to 1e3;
// a near-degenerate neighbourhood (all points on a line, a needle fan) gives 1e8 and more.
inline constexpr double kMaxJetCondition = 1e6;

enum class JetFitter { own, cgal };

struct JetOptions {
  int degree = 4;     // 2, 3 or 4
  int min_rings = 1;  // the neighbourhood starts at this many rings (1..kMaxJetRings); more smooths noise
  JetFitter fitter = JetFitter::own;
};

// "own" | "cgal"; anything else is a UsageError.
JetFitter parse_jet_fitter(const std::string& name);

struct VertexJet {
  bool valid = false;     // false only for isolated vertices
  bool boundary = false;  // fitted on a one-sided neighbourhood
  bool fallback = false;  // fitted at a lower degree than asked, or unchecked_normal
  bool unchecked_normal = false;  // the last resort below: degree 2, normal test skipped
  std::uint8_t degree = 0, rings = 0;
  std::uint16_t points = 0;
  double condition = 0;
  // The frame of the height function.
  Vec3 origin, d1, d2, axis;
  // c_ij of h(u, v), in the order c00 c10 c01 c20 c11 c02 c30 c21 c12 c03 c40 c31 c22 c13
  // c04 (zero above the degree).
  std::array<double, 15> c{};
  // At the vertex: the fitted point (h above the origin), the unit normal there (oriented
  // like the mesh), principal curvatures k1 >= k2 (the sign convention above), their
  // directions, K = k1 k2 and H = (k1 + k2) / 2.
  Vec3 point, normal;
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
