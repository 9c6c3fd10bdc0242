// Per-face 2D frames (docs/model.md section 2): origin at the face's first vertex, x-axis
// along its first edge p1 - p0, y-axis n_f x e_x. A point or tangent vector of the face
// is a std::complex<double> (x + i y) in this frame, so a rotation is a unit complex
// number. In-face computation (the walk, transport) is 2D; 3D comes back through
// to_3d / vector_to_3d. Flat arrays, built once; accessors are inline for the walk.
#pragma once

#include <complex>
#include <span>
#include <vector>

#include "core/vec.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

using Complex = std::complex<double>;

class FaceFrames {
 public:
  FaceFrames() = default;

  // A degenerate face (zero area) gets normal (0,0,0) and y-axis (0,0,0), so its
  // corners collapse onto the x-axis; a zero-length first edge also leaves the x-axis
  // (0,0,0). Loaded meshes have none (validation refuses them).
  static FaceFrames build(const HalfedgeMesh& mesh);

  Index num_faces() const { return Index(area_.size()); }

  // Corner i of face f in f's frame: corner 0 at (0,0), corner 1 at (|e0|, 0), corner 2
  // at (x2, y2) with y2 >= 0 (the face is counter-clockwise seen from its normal).
  Complex corner(Index f, int i) const { return corners_[3 * f + Index(i)]; }
  // The three corners of face f, contiguous: corners(f)[0..2].
  const Complex* corners(Index f) const { return corners_.data() + 3 * f; }
  // All corners, flat: corner i of face f at index 3f + i (= its outgoing halfedge).
  std::span<const Complex> all_corners() const { return corners_; }

  const Vec3& origin(Index f) const { return origin_[f]; }
  const Vec3& x_axis(Index f) const { return x_axis_[f]; }
  const Vec3& y_axis(Index f) const { return y_axis_[f]; }
  const Vec3& normal(Index f) const { return normal_[f]; }
  double area(Index f) const { return area_[f]; }

  // Frame coordinates -> 3D point / vector, and back (orthogonal projection onto the
  // face's plane for a 3D point or vector not in it).
  Vec3 to_3d(Index f, Complex p) const { return origin_[f] + p.real() * x_axis_[f] + p.imag() * y_axis_[f]; }
  Vec3 vector_to_3d(Index f, Complex w) const { return w.real() * x_axis_[f] + w.imag() * y_axis_[f]; }
  Complex to_2d(Index f, const Vec3& p) const { return vector_to_2d(f, p - origin_[f]); }
  Complex vector_to_2d(Index f, const Vec3& w) const { return {dot(w, x_axis_[f]), dot(w, y_axis_[f])}; }

 private:
  std::vector<Complex> corners_;  // 3F
  std::vector<Vec3> origin_, x_axis_, y_axis_, normal_;
  std::vector<double> area_;
};

}  // namespace gg
