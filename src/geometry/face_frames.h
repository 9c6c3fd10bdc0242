// Per-face 2D frames (docs/model.md section 2): origin at the face's first vertex, x-axis
// along its first edge p1 - p0, y-axis n_f x e_x. A point or tangent vector of the face
// is a std::complex<double> (x + i y) in this frame, so a rotation is a unit complex
// number. In-face computation (the walk, transport) is 2D; 3D comes back through
// to_3d / vector_to_3d.
#pragma once

#include <array>
#include <complex>
#include <cstddef>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/vec.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

using Complex = std::complex<double>;

// One face's frame, computed from the exact positions (what FaceFrames::build stores, and
// what the accessors that are not stored recompute, to the bit).
struct FaceFrame {
  Vec3 x_axis, y_axis, normal;
  double area;
  Complex corner[3];
};
FaceFrame face_frame(const Vec3& p0, const Vec3& p1, const Vec3& p2);

// An allocator whose value-less construct() leaves the element unwritten: a vector of it
// can be resized to n without a zero fill (the set-up's big arrays are written right
// after; on the project's VM every byte written twice costs time). For implicit-lifetime
// types (aggregates of doubles and integers), whose objects the allocation creates.
template <class T>
struct UninitAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitAllocator<U>;
  };
  using std::allocator<T>::allocator;
  template <class U>
  void construct(U*) noexcept {
    static_assert((std::is_trivially_destructible_v<U> && std::is_aggregate_v<U>) || std::is_arithmetic_v<U>);
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// Stores only the two axes per face (48 bytes), or none (without_axes, the walk's surface);
// the origin is the mesh's first vertex of the face, and the normal, area, corners (and
// axes not stored) are recomputed exactly on each call (the walk keeps its own packed
// copy of the corners: docs/performance.md, "The walk's memory").
// Keeps pointers to the mesh's position and triangle arrays: the mesh must outlive it
// and keep its geometry (moving the HalfedgeMesh object is fine, its arrays move along).
class FaceFrames {
 public:
  FaceFrames() = default;

  // A degenerate face (zero area) gets normal (0,0,0) and y-axis (0,0,0), so its
  // corners collapse onto the x-axis; a zero-length first edge also leaves the x-axis
  // (0,0,0). Loaded meshes have none (validation refuses them).
  static FaceFrames build(const HalfedgeMesh& mesh) {
    return build(mesh, [](Index, const FaceFrame&) {});
  }
  // The same, handing each face's full frame to per_face(f, frame) as it is computed.
  template <class PerFace>
  static FaceFrames build(const HalfedgeMesh& mesh, PerFace&& per_face);
  // The same with the axes stored in the order slot (slot[f]: where face f's axes go, a
  // permutation of the faces; the walk's locality order), read back through it.
  template <class PerFace>
  static FaceFrames build(const HalfedgeMesh& mesh, std::vector<Index> slot, PerFace&& per_face);

  // The walk's slot vector type (resized without a zero fill).
  using SlotVector = std::vector<Index, UninitAllocator<Index>>;
  // The frames of mesh with the order slot and no stored axes: every call recomputes the
  // face's frame with face_frame(), the values stored axes would hold, bit for bit (the
  // walk's surface: 48 bytes per face less; docs/performance.md, "The walk's memory").
  static FaceFrames without_axes(const HalfedgeMesh& mesh, SlotVector slot) {
    FaceFrames fr;
    fr.pos_ = mesh.positions().data();
    fr.tri_ = mesh.triangles().data();
    fr.nf_ = Index(slot.size());
    fr.slot_ = std::move(slot);
    return fr;
  }
  bool stores_axes() const { return !axes_.empty() || nf_ == 0; }

  Index num_faces() const { return nf_; }

  // Corner i of face f in f's frame: corner 0 at (0,0), corner 1 at (|e0|, 0), corner 2
  // at (x2, y2) with y2 >= 0 (the face is counter-clockwise seen from its normal).
  Complex corner(Index f, int i) const { return frame(f).corner[i]; }
  // The three corners of face f.
  std::array<Complex, 3> corners(Index f) const {
    const FaceFrame fr = frame(f);
    return {fr.corner[0], fr.corner[1], fr.corner[2]};
  }

  const Vec3& origin(Index f) const { return pos_[tri_[f][0]]; }
  // The mesh position of corner i of face f (corner 0 is the origin).
  const Vec3& corner_position(Index f, int i) const { return pos_[tri_[f][i]]; }
  Vec3 x_axis(Index f) const { return axes(f).x; }
  Vec3 y_axis(Index f) const { return axes(f).y; }
  Vec3 normal(Index f) const { return frame(f).normal; }
  double area(Index f) const { return frame(f).area; }
  // Everything about face f, recomputed.
  FaceFrame frame(Index f) const {
    const Triangle& t = tri_[f];
    return face_frame(pos_[t[0]], pos_[t[1]], pos_[t[2]]);
  }

  // Frame coordinates -> 3D point / vector, and back (orthogonal projection onto the
  // face's plane for a 3D point or vector not in it).
  Vec3 to_3d(Index f, Complex p) const {
    const Axes a = axes(f);
    return origin(f) + p.real() * a.x + p.imag() * a.y;
  }
  Vec3 vector_to_3d(Index f, Complex w) const {
    const Axes a = axes(f);
    return w.real() * a.x + w.imag() * a.y;
  }
  Complex to_2d(Index f, const Vec3& p) const { return vector_to_2d(f, p - origin(f)); }
  Complex vector_to_2d(Index f, const Vec3& w) const {
    const Axes a = axes(f);
    return {dot(w, a.x), dot(w, a.y)};
  }
  // The same with the face's frame at hand (computed by the caller with frame(f)).
  static Vec3 to_3d(const Vec3& origin, const FaceFrame& fr, Complex p) {
    return origin + p.real() * fr.x_axis + p.imag() * fr.y_axis;
  }
  static Complex to_2d(const Vec3& origin, const FaceFrame& fr, const Vec3& p) {
    const Vec3 w = p - origin;
    return {dot(w, fr.x_axis), dot(w, fr.y_axis)};
  }

  // The storage order (identity unless built with one): slot(f).
  Index slot(Index f) const { return at(f); }
  std::span<const Index> slots() const { return slot_; }  // slot(f) for every f; empty: identity
  std::size_t memory_bytes() const { return axes_.capacity() * sizeof(Axes) + slot_.capacity() * sizeof(Index); }

 private:
  struct Axes {
    Vec3 x, y;
  };
  Index at(Index f) const { return slot_.empty() ? f : slot_[f]; }
  Axes axes(Index f) const {
    if (!axes_.empty()) return axes_[at(f)];
    const FaceFrame fr = frame(f);
    return {fr.x_axis, fr.y_axis};
  }
  Index nf_ = 0;
  const Vec3* pos_ = nullptr;
  const Triangle* tri_ = nullptr;
  std::vector<Axes, UninitAllocator<Axes>> axes_;  // F, in slot order, or empty (without_axes)
  SlotVector slot_;                                // F, or empty (identity)
};

template <class PerFace>
FaceFrames FaceFrames::build(const HalfedgeMesh& mesh, std::vector<Index> slot, PerFace&& per_face) {
  const Index nf = mesh.num_faces();
  FaceFrames fr;
  fr.pos_ = mesh.positions().data();
  fr.tri_ = mesh.triangles().data();
  fr.nf_ = nf;
  fr.axes_.resize(nf);  // no fill: every slot is written below
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    const FaceFrame g = face_frame(pos[t[0]], pos[t[1]], pos[t[2]]);
    fr.axes_[slot[f]] = {g.x_axis, g.y_axis};
    per_face(f, g);
  }
  fr.slot_.assign(slot.begin(), slot.end());
  return fr;
}

template <class PerFace>
FaceFrames FaceFrames::build(const HalfedgeMesh& mesh, PerFace&& per_face) {
  const Index nf = mesh.num_faces();
  FaceFrames fr;
  fr.pos_ = mesh.positions().data();
  fr.tri_ = mesh.triangles().data();
  fr.nf_ = nf;
  fr.axes_.reserve(nf);
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    const FaceFrame g = face_frame(pos[t[0]], pos[t[1]], pos[t[2]]);
    fr.axes_.push_back({g.x_axis, g.y_axis});
    per_face(f, g);
  }
  return fr;
}

}  // namespace gg
