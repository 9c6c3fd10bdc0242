// The vertex-based discrete connection (docs/model.md section 5, second view, for data on
// vertices). Each vertex v gets a tangent space in which the angles of its corners are
// rescaled to fill a full turn: angle_scale(v) = 2 pi / (sum of its corner angles) for
// an interior vertex, pi / sum for a boundary vertex (its fan fills a half-plane). The
// reference direction (angle 0) is its vertex_halfedge; every outgoing halfedge h of v
// has the angle halfedge_angle(h) counter-clockwise from it (a boundary halfedge leaving
// a boundary vertex sits at angle pi). Transport along halfedge h from i = tail to
// j = head keeps the angle to the edge:
//     transport_angle(h) = halfedge_angle(twin h) + pi - halfedge_angle(h)   (mod 2 pi),
// so a vector at angle a in i's tangent space arrives at angle a + transport_angle(h).
//
// Holonomy around face f (corners c, counter-clockwise) is the sum of the three
// transport angles; modulo 2 pi it equals the face's share of curvature under this
// connection,
//     face_curvature(f) = sum_c angle_scale(c) * theta_c^f - pi,
// which is the unwrapped value (each face's is small on fine meshes). Summed over all
// faces it is 2 pi V_interior + pi V_boundary - pi F = 2 pi chi exactly (using
// 3F = 2E - E_boundary and E_boundary = V_boundary), with or without boundary. Summing
// the unwrapped per-face values (never the wrapped holonomies) keeps that identity to
// rounding: a plain sum of F terms each exact to a few ulps (checked on every shared
// mesh: residual about 1e-12 at most, up to 270k faces).
#pragma once

#include <complex>
#include <span>
#include <vector>

#include "mesh/halfedge_mesh.h"

namespace gg {

class VertexConnection {
 public:
  VertexConnection() = default;

  // A vertex whose corner angles sum to 0 (only degenerate faces) gets scale 1.
  static VertexConnection build(const HalfedgeMesh& mesh);

  double angle_scale(Index v) const { return angle_scale_[v]; }
  // Angle of halfedge h (any, interior or boundary) in the tangent space of tail(h), in
  // [0, 2 pi).
  double halfedge_angle(Index h) const { return halfedge_angle_[h]; }
  // Transport angle from tail(h)'s tangent space to head(h)'s, in (-pi, pi].
  double transport_angle(Index h) const { return transport_angle_[h]; }
  std::complex<double> transport_rotation(Index h) const { return transport_rotation_[h]; }
  // A tangent vector at tail(h) (complex, in tail's rescaled coordinates) carried to head(h).
  std::complex<double> transport(Index h, std::complex<double> w) const { return transport_rotation_[h] * w; }

  // Composed rotation around face f (its three halfedges in order) and its angle in
  // (-pi, pi].
  std::complex<double> face_rotation(Index f) const;
  double face_holonomy(Index f) const;
  // The face's share of curvature, unwrapped: sum_c angle_scale(c) theta_c^f - pi.
  double face_curvature(Index f) const { return face_curvature_[f]; }
  std::span<const double> face_curvatures() const { return face_curvature_; }

 private:
  std::vector<double> angle_scale_;
  std::vector<double> halfedge_angle_;
  std::vector<double> transport_angle_;
  std::vector<std::complex<double>> transport_rotation_;
  std::vector<double> face_curvature_;
};

}  // namespace gg
