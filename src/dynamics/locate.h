// Where a walk starts (CLI.md, simulate): the closest point of the mesh to a 3D point,
// and the start state there with the velocity projected onto the face's plane, its
// length kept. First version: brute force over all faces (O(F), once per run; exact
// closest point on each triangle in its own 2D frame), no CGAL.
#pragma once

#include "core/vec.h"
#include "dynamics/walk.h"
#include "geometry/face_frames.h"

namespace gg {

struct MeshPoint {
  Index face = kInvalidIndex;
  Complex position;   // in the face's frame
  Vec3 point;         // 3D
  double distance = 0;
};

// Closest point on triangle f (its 2D frame) to the 3D point p.
MeshPoint closest_point_on_face(const FaceFrames& frames, Index f, const Vec3& p);
// Closest point on the whole mesh; the lowest face index on ties. Throws InputError for
// a non-finite point or a mesh without faces.
MeshPoint closest_point_on_mesh(const FaceFrames& frames, const Vec3& p);

// The start state at the closest point to `position`, velocity projected onto that
// face's plane and rescaled to |velocity|. Throws InputError for a non-finite input, a
// zero velocity, or a velocity normal to the face (nothing left after projection).
WalkState start_state(const WalkSurface& surface, const Vec3& position, const Vec3& velocity, double psi0 = 0.0);

}  // namespace gg
