// Holonomy of closed loops of faces under the discrete Levi-Civita connection
// (docs/model.md section 5): the composed rotation of the edge maps of geometry/transport.h,
// and, where the loop bounds a disk, its unwrapped value, the enclosed angle defect.
//
// Sign: counter-clockwise positive seen from the normal. A vector carried once around
// a loop comes back rotated by `holonomy`; around the counter-clockwise one-ring of an
// interior vertex v that is Theta_v = 2 pi - sum of its corner angles (mod 2 pi), so a
// positively curved vertex gives a positive angle.
//
// Enclosed region. A loop of pairwise distinct faces is traced by the curve joining the
// midpoints of its crossed edges straight through each face: a simple closed curve.
// Crossing halfedge h from face(h) to face(twin(h)), head(h) lies to the left of travel
// and tail(h) to the right. The enclosed region is the LEFT side by convention (for the
// counter-clockwise one-ring: the vertex itself; on a genus-0 closed surface both sides
// are disks and the left one is taken). Its vertices are found by flood fill from the
// left heads along edges the loop does not cross. It counts as a disk when the fill
// reaches no right tail (the loop separates), no boundary vertex, and the subcomplex
// spanned by the left vertices has Euler characteristic 1. Then, by the discrete
// Gauss-Bonnet theorem for the region,
//     sum_{v enclosed} Theta_v = 2 pi - (total turning of the midpoint curve),
// which picks the branch: `unwrapped` = holonomy + 2 pi k closest to 2 pi - turning, and
// equals `enclosed_angle_defect` to rounding (the tests check this).
#pragma once

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "geometry/face_frames.h"
#include "geometry/transport.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

struct LoopHolonomy {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  std::vector<Index> faces;      // the loop as used (first face not repeated at the end)
  std::vector<Index> crossings;  // crossings[k]: halfedge from faces[k] to faces[k+1 mod n]
  Complex rotation{1.0, 0.0};    // composed transport rotation, in faces[0]'s frame
  double holonomy = 0.0;         // principal angle of rotation, in (-pi, pi]

  // The enclosed (left) region; see the header comment. When it is not a disk,
  // enclosed_vertices is empty, the three numbers are NaN, and region_note says why.
  bool encloses_disk = false;
  std::vector<Index> enclosed_vertices;  // sorted
  double enclosed_angle_defect = kNaN;  // sum of Theta_v over enclosed_vertices
  double total_turning = kNaN;          // of the midpoint curve (any loop of distinct faces)
  double unwrapped = kNaN;              // holonomy + 2 pi k, = enclosed_angle_defect to rounding
  std::string region_note;
};

// Holonomy of the closed loop faces[0] -> ... -> faces[n-1] -> faces[0]. Throws
// InputError for fewer than 3 faces, a face index out of range, or consecutive faces
// (including last -> first) that share no edge, naming the face and its position
// (1-based). with_region = false skips the enclosed region (O(V + E + F) work).
LoopHolonomy loop_holonomy(const HalfedgeMesh& mesh, const FaceFrames& frames, const FaceTransport& transport,
                           std::span<const Index> faces, bool with_region = true);

// The faces around vertex v, counter-clockwise seen from the normal, starting with
// face(vertex_halfedge(v)). Throws InputError if v is out of range, isolated or on the
// boundary (its faces do not close into a loop).
std::vector<Index> vertex_ring_faces(const HalfedgeMesh& mesh, Index v);

// Holonomy around the counter-clockwise one-ring of interior vertex v (= Theta_v).
LoopHolonomy vertex_ring_holonomy(const HalfedgeMesh& mesh, const FaceFrames& frames,
                                  const FaceTransport& transport, Index v, bool with_region = true);

// Holonomy around the ring of faces crossed by a closed trajectory: `visited` is the
// face sequence as a walk records it; runs of a repeated face collapse to one, and the
// trajectory must return to its first face (the final repeat is dropped). Consecutive
// faces must share an edge: a passage through a vertex (faces sharing only a vertex)
// is an InputError, since transport through a vertex is not defined by the faces
// alone. The loop need not be simple (then only `holonomy` is meaningful); a ring of
// one face (never left it) or two (crossed an edge and back) has holonomy 0.
LoopHolonomy trajectory_holonomy(const HalfedgeMesh& mesh, const FaceFrames& frames,
                                 const FaceTransport& transport, std::span<const Index> visited,
                                 bool with_region = false);

}  // namespace gg
