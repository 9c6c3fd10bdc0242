// Discrete parallel transport across edges (docs/model.md section 5): the discrete
// Levi-Civita connection of a triangle mesh. Crossing the interior edge of halfedge
// h = 3f + i from face f into g = face(twin(h)) unfolds g into the plane of f about the
// shared edge; the rigid 2D map from f's frame to g's frame is
//     point  p  ->  rotation(h) * p + translation(h)
//     vector w  ->  rotation(h) * w
// with rotation(h) a unit complex number. A tangent vector keeps its angle to the edge.
// The maps are precomputed once in flat arrays indexed by the interior halfedge (3F
// each: rotation, translation, rotation angle); the walk reads them at every face
// crossing through the inline accessors.
// Interior halfedges on the boundary (twin is a boundary halfedge) have no map: their
// entries are NaN (has_map() is false), so a mistaken use poisons the result loudly.
#pragma once

#include <span>
#include <vector>

#include "geometry/face_frames.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

class FaceTransport {
 public:
  FaceTransport() = default;

  // Per interior halfedge h with an interior twin h' = 3g + j: the rotation takes the
  // edge's direction in f's frame (corner i -> i+1) to its direction in g's frame
  // (corner j+1 -> j), both from the 3D edge vector projected onto the frames (unit
  // complex arithmetic: no angles, no acos); the translation maps the edge's midpoint
  // (from the stored corners) onto the neighbour's, so both endpoints land on the
  // neighbour's corners to rounding. The twin's map is the exact inverse.
  static FaceTransport build(const HalfedgeMesh& mesh, const FaceFrames& frames);

  Index num_interior_halfedges() const { return Index(rotation_.size()); }

  // Interior halfedge h whose twin is interior: the map f -> g exists.
  bool has_map(Index h) const { return rotation_[h] == rotation_[h]; }  // not NaN
  Complex rotation(Index h) const { return rotation_[h]; }
  Complex translation(Index h) const { return translation_[h]; }
  // arg(rotation(h)) in (-pi, pi], precomputed: what a tracked angle (the disk's spin
  // angle psi of docs/model.md section 6, measured in the face frame) gains at the crossing.
  double rotation_angle(Index h) const { return rotation_angle_[h]; }
  // A point of f's frame (the unfolded plane) in g's frame.
  Complex map_point(Index h, Complex p) const { return rotation_[h] * p + translation_[h]; }
  // A tangent vector of f transported into g.
  Complex map_vector(Index h, Complex w) const { return rotation_[h] * w; }

  // The flat arrays (3F each), for code that wants raw pointers.
  std::span<const Complex> rotations() const { return rotation_; }
  std::span<const Complex> translations() const { return translation_; }
  std::span<const double> rotation_angles() const { return rotation_angle_; }

 private:
  std::vector<Complex> rotation_;
  std::vector<Complex> translation_;
  std::vector<double> rotation_angle_;
};

// The interior halfedge of face f whose twin lies in face g (the edge crossed going
// from f to g), or kInvalidIndex if f and g share no edge. If they share several
// edges (two faces on the same three vertices), the first in f's corner order.
Index crossing_halfedge(const HalfedgeMesh& mesh, Index f, Index g);

// The halfedges crossed along a path of faces: crossings[k] leads from faces[k] to
// faces[k+1] (k < n-1); for a closed loop (closed = true) also crossings[n-1] from
// faces[n-1] back to faces[0]. Throws InputError naming the position of the first face
// out of range, or the first pair of consecutive faces that share no edge.
std::vector<Index> path_crossings(const HalfedgeMesh& mesh, std::span<const Index> faces, bool closed);

// A tangent vector w of faces.front() transported along the path into faces.back()'s
// frame (one multiplication per crossing). Throws InputError as path_crossings.
Complex transport_along_path(const HalfedgeMesh& mesh, const FaceTransport& transport,
                             std::span<const Index> faces, Complex w);

// The composed rotation of a closed loop of faces (faces[0] -> ... -> faces[n-1] ->
// faces[0]), in faces[0]'s frame: a vector w comes back as rotation * w. Renormalised
// to unit length. Throws InputError as path_crossings (closed = true).
Complex loop_rotation(const HalfedgeMesh& mesh, const FaceTransport& transport, std::span<const Index> faces);

// Angle of a unit complex number in (-pi, pi] (atan2; -pi is mapped to +pi).
double principal_angle(Complex rotation);

}  // namespace gg
