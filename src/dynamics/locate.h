// Where a walk starts (CLI.md, simulate): the closest point of the mesh to a 3D point,
// and the start state there with the velocity projected onto the face's plane, its
// length kept. The reference answer is the scan of every face (closest_point_on_mesh over
// FaceFrames: the exact closest point of each triangle in its own 2D frame, the first
// minimum kept, so the lowest face index on ties). For one start the scan is what runs
// (O(F), cheaper than building an index); for many starts MeshLocator answers the same
// question through a BVH over the faces (geometry/triangle_bvh.h), ~3 us a query on 1.3M
// faces, with the scan's answer:
//   - the BVH finds the closest face f by exact 3D distance (its own bit-exact
//     brute-force equivalent, lowest index on ties);
//   - then, unless f's closest point is clearly inside f (farther from f's edges than a
//     tie could reach: locate.cpp), f and every face around f's three corners (the faces
//     that can share f's closest point: in a manifold mesh a point of f's edges or
//     corners lies only in those) are scored with the scan's own 2D formula,
//     closest_point_on_face, the least distance and then the lowest index kept, exactly
//     as the scan ranks them.
// So the face and the bits of the point are the scan's whenever the scan's winner is f or
// touches f, i.e. always except when two faces that share no vertex are within rounding
// (~1e-15 relative) of the same distance, a tie no exact query can decide (the two
// formulas round differently); then the face is the BVH's and the distance agrees to
// rounding. tests/test_simulate_many.cpp checks this on many random points of several
// meshes.
#pragma once

#include "core/vec.h"
#include "dynamics/walk.h"
#include "geometry/face_frames.h"
#include "geometry/triangle_bvh.h"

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
// a non-finite point or a mesh without faces. Faces that cannot be strictly closer than
// the best so far (their bounding box farther by more than the distances' rounding; never
// a face of zero area) are skipped, with the answer of computing every face, bit for bit
// (locate.cpp; tests/test_simulate_many.cpp checks it).
MeshPoint closest_point_on_mesh(const FaceFrames& frames, const Vec3& p);

// The spatial index for many queries (see the top of this file). Keeps a reference to the
// mesh (it must outlive the locator, as for WalkSurface); owns its BVH (~44 bytes a face).
// Queries are const and thread-safe.
class MeshLocator {
 public:
  MeshLocator() = default;  // empty: every query throws InputError
  // Throws InputError for a mesh without faces or with a non-finite corner.
  static MeshLocator build(const HalfedgeMesh& mesh);

  // closest_point_on_mesh(frames, p), through the BVH. frames must be the mesh's
  // (FaceFrames::build(mesh), e.g. WalkSurface::frames()); a different face count throws
  // InputError. Throws InputError for a non-finite p or an empty locator.
  MeshPoint closest_point(const FaceFrames& frames, const Vec3& p) const;

  Index num_faces() const { return bvh_.num_faces(); }
  const TriangleBvh& bvh() const { return bvh_; }
  bool built_from(const HalfedgeMesh& mesh) const { return mesh_ == &mesh; }

 private:
  const HalfedgeMesh* mesh_ = nullptr;
  TriangleBvh bvh_;
};
// The same as a free function.
MeshPoint closest_point_on_mesh(const MeshLocator& locator, const FaceFrames& frames, const Vec3& p);

// The start state at the closest point to `position`, velocity projected onto that
// face's plane and rescaled to |velocity|. Throws InputError for a non-finite input, a
// zero velocity, or a velocity normal to the face (nothing left after projection).
WalkState start_state(const WalkSurface& surface, const Vec3& position, const Vec3& velocity, double psi0 = 0.0);
// The same, located through `locator` (built from surface.mesh()): the same state.
WalkState start_state(const WalkSurface& surface, const MeshLocator& locator, const Vec3& position,
                      const Vec3& velocity, double psi0 = 0.0);

}  // namespace gg
