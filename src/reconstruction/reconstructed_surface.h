// The reconstructed surface S_h behind a mesh (docs/model.md, "The reconstructed
// surface"): the vertex jets of reconstruction/jets.h blended over each face.
//
// Chart. A point of face f is (f, b1, b2), barycentric (b0, b1, b2) = (1 - b1 - b2, b1,
// b2) of the flat triangle, x = p0 + b1 (p1 - p0) + b2 (p2 - p0). Each corner's jet m
// projects x along its frame's axis n_m onto its graph: P_m(x) = x + delta_m(x) n_m with
// the gap delta_m = h_m(u, v) - (x - o_m) . n_m, (u, v) = ((x - o_m) . d1, (x - o_m) . d2).
// S_h is
//     X(f, b) = x + sum_m w_m(b) delta_m(x) n_m,   w_m = b_m^2 / (b0^2 + b1^2 + b2^2).
// The weights are a partition of unity, w_m = 1 at corner m, and along an edge the
// weight of the opposite corner vanishes to second order, while the two edge corners'
// weights have no first-order change towards either opposite corner (b_i / b_j is
// constant along those rays). So S_h is continuous (the two faces' formulas agree on the
// shared edge), passes through each jet's projection of its vertex, and its tangent plane
// is continuous across an edge up to the product of the two jets' disagreement and the
// dihedral angle (measured in tests/test_reconstruction.cpp: far below the jets' own
// error). Inside a face everything is polynomial or rational in b: the first and second
// derivatives X_a, X_ab are exact, and so are the normal N = X_1 x X_2 / |...|, the
// second fundamental form II_ab = X_ab . N, K = det II / det G and the shape operator
// S = -X G^-1 II G^-1 X^T (S w = D_w N; a sphere with outward normal has S = P / R).
// N points like the mesh's face normals.
//
// Closest point: Newton's method on |X(f, b) - p|^2 in the chart (with the curvature
// term, Gauss-Newton where that is not positive), stepping across edges into the
// neighbouring face, from the chart of the previous answer (a hint kept in the object) when
// p lies within a quarter of that face's shortest edge of the previous answer (the next
// step of a path), else (or when that fails) from the closest point of the flat mesh (a
// BVH, geometry/triangle_bvh.h): Newton finds a local minimum, so a far start could land
// on another sheet.
// At a boundary edge the point is clamped to the edge (S_h ends there) and
// beyond_boundary() reports it.
//
// Not safe for concurrent calls on one object (the hint and the cache of the last
// evaluation are mutable); copies are independent.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mesh/halfedge_mesh.h"
#include "reconstruction/jets.h"
#include "surfaces/surface.h"

namespace gg {

class TriangleBvh;

struct ChartPoint {
  Index face = kInvalidIndex;
  double b1 = 0, b2 = 0;
};

// S_h and its derivatives at a chart point.
struct PatchPoint {
  Vec3 X;              // the point of S_h
  Vec3 X1, X2;         // dX / db1, dX / db2
  Vec3 X11, X12, X22;  // second derivatives
  Vec3 N;              // unit normal
  double K = 0, H = 0;  // Gaussian and mean curvature (H = +1/R on an outward sphere)
  double area_element = 0;  // |X1 x X2| (dA = area_element db1 db2)
};

class ReconstructedSurface final : public Surface {
 public:
  // Fits the jets (fit_vertex_jets; throws as it does) and builds the chart data.
  static ReconstructedSurface build(const HalfedgeMesh& mesh, const JetOptions& options = {});
  ReconstructedSurface(const HalfedgeMesh& mesh, Jets jets);
  ReconstructedSurface(const ReconstructedSurface&);
  ReconstructedSurface& operator=(const ReconstructedSurface&);
  ReconstructedSurface(ReconstructedSurface&&) noexcept;
  ReconstructedSurface& operator=(ReconstructedSurface&&) noexcept;
  ~ReconstructedSurface() override;

  // --- Surface ------------------------------------------------------------------------
  std::string name() const override { return "reconstruction"; }
  // "reconstruction:degree=D" plus ",source=LABEL" once a label is set.
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;  // (p - closest) . N
  bool closed() const override { return closed_; }
  double scale() const override { return scale_; }  // half the bounding-box diagonal
  bool has_parametrisation() const override { return false; }
  ParameterDomain domain() const override;  // these three throw InputError: no global chart
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;
  bool beyond_boundary(const Vec3& p) const override;

  // --- S_h itself ---------------------------------------------------------------------
  void set_label(std::string label) { label_ = std::move(label); }
  const Jets& jets() const { return jets_; }
  Index num_faces() const { return Index(triangles_.size()); }
  // S_h and its derivatives at (f, b1, b2); b may lie slightly outside the face (the
  // face's formulas extend smoothly).
  PatchPoint evaluate(Index face, double b1, double b2) const;
  Vec3 point_at(Index face, double b1, double b2) const { return evaluate(face, b1, b2).X; }
  // The chart point of the closest point of S_h to p.
  ChartPoint locate(const Vec3& p) const;
  // Integral of K over the patch of face f (the 7-point degree-5 rule on 4^levels
  // sub-triangles of the chart).
  double face_total_curvature(Index face, int levels = 1) const;
  // Faces whose patch turns against the face: the normal of S_h at the face's centroid
  // makes an angle of more than 90 degrees with the face normal (S_h folds there: the
  // mesh is too coarse for its curvature, a radius of curvature below the edge length).
  // O(F) evaluations; computed on each call.
  std::vector<Index> folded_faces() const;
  // Area of the patch of face f (same rule).
  double face_area(Index face, int levels = 1) const;
  // The point of S_h at vertex v (its jet's projection of the vertex).
  Vec3 vertex_point(Index v) const;

 private:
  struct Cache {
    bool valid = false;
    Vec3 point;  // the last answer of locate / closest_point
    ChartPoint chart;
    PatchPoint patch;
    double S[9] = {};  // shape operator, row-major
  };
  const Cache& cached_at(const Vec3& on_surface) const;
  ChartPoint newton_from(const Vec3& p, ChartPoint start, bool& ok, bool& on_boundary) const;

  std::vector<Vec3> positions_;
  std::vector<Triangle> triangles_;
  std::vector<Index> twin_;  // interior halfedge 3f+i -> twin halfedge (kInvalidIndex at the boundary)
  Jets jets_;
  mutable std::unique_ptr<TriangleBvh> bvh_;  // built on the first search without a hint
  bool closed_ = true;
  double scale_ = 1;
  std::string label_;
  mutable Cache cache_;
  mutable bool last_beyond_boundary_ = false;
  mutable Vec3 last_query_;
};

}  // namespace gg
