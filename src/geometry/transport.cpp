#include "geometry/transport.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.h"

namespace gg {

FaceTransport FaceTransport::build(const HalfedgeMesh& mesh, const FaceFrames& frames) {
  const Index ni = mesh.num_interior_halfedges();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FaceTransport t;
  t.rotation_.assign(ni, Complex{nan, nan});
  t.translation_.assign(ni, Complex{nan, nan});
  t.rotation_angle_.assign(ni, nan);
  for (Index h = 0; h < ni; ++h) {
    const Index ht = mesh.twin(h);
    if (mesh.is_boundary_halfedge(ht) || ht < h) continue;  // no map, or done with the twin
    const Index f = h / 3, g = ht / 3;
    const int i = int(h % 3), j = int(ht % 3);
    // The shared edge runs from f's corner i to corner i+1, i.e. from g's corner j+1
    // to corner j.
    const FaceFrame ff = frames.frame(f), fg = frames.frame(g);
    const Complex a_f = ff.corner[i], b_f = ff.corner[(i + 1) % 3];
    const Complex a_g = fg.corner[(j + 1) % 3], b_g = fg.corner[j];
    // The rotation from the 3D edge vector (exact differences of the positions)
    // projected onto both frames, not from the corner differences: a short edge away
    // from corner 0 would inherit the rounding of the face's larger coordinates (needles
    // lose ~eps * diameter / length in direction), the projection does not.
    const Vec3 edge = mesh.position(mesh.head(h)) - mesh.position(mesh.tail(h));
    const Complex d_f = frames.vector_to_2d(f, edge), d_g = frames.vector_to_2d(g, edge);
    Complex rho = d_g * std::conj(d_f);  // direction in g over direction in f, times |d|^2
    const double r = std::abs(rho);
    rho = r > 0 ? rho / r : Complex{1.0, 0.0};  // zero-length edge: no rotation defined
    const Complex trans = 0.5 * (a_g + b_g) - rho * (0.5 * (a_f + b_f));
    t.rotation_[h] = rho;
    t.translation_[h] = trans;
    // Exact inverse for the way back: p = conj(rho) * (q - trans).
    t.rotation_[ht] = std::conj(rho);
    t.translation_[ht] = -std::conj(rho) * trans;
    t.rotation_angle_[h] = principal_angle(rho);
    t.rotation_angle_[ht] = principal_angle(t.rotation_[ht]);
  }
  return t;
}

Index crossing_halfedge(const HalfedgeMesh& mesh, Index f, Index g) {
  for (int i = 0; i < 3; ++i) {
    const Index h = HalfedgeMesh::halfedge(f, i);
    if (mesh.face(mesh.twin(h)) == g) return h;
  }
  return kInvalidIndex;
}

std::vector<Index> path_crossings(const HalfedgeMesh& mesh, std::span<const Index> faces, bool closed) {
  const std::size_t n = faces.size();
  for (std::size_t k = 0; k < n; ++k)
    if (faces[k] >= mesh.num_faces())
      throw InputError("face " + std::to_string(faces[k]) + " at position " + std::to_string(k + 1) +
                       " is out of range (the mesh has " + std::to_string(mesh.num_faces()) + " faces)");
  std::vector<Index> crossings;
  if (n == 0) return crossings;
  const std::size_t steps = closed ? n : n - 1;
  crossings.reserve(steps);
  for (std::size_t k = 0; k < steps; ++k) {
    const Index f = faces[k], g = faces[(k + 1) % n];
    if (f == g)
      throw InputError("face " + std::to_string(f) + " repeats at positions " + std::to_string(k + 1) + " and " +
                       std::to_string((k + 1) % n + 1) + " (consecutive faces must be distinct neighbours)");
    const Index h = crossing_halfedge(mesh, f, g);
    if (h == kInvalidIndex)
      throw InputError("faces " + std::to_string(f) + " (position " + std::to_string(k + 1) + ") and " +
                       std::to_string(g) + " (position " + std::to_string((k + 1) % n + 1) +
                       ") are not adjacent (they share no edge)");
    crossings.push_back(h);
  }
  return crossings;
}

Complex transport_along_path(const HalfedgeMesh& mesh, const FaceTransport& transport,
                             std::span<const Index> faces, Complex w) {
  for (Index h : path_crossings(mesh, faces, false)) w = transport.map_vector(h, w);
  return w;
}

Complex loop_rotation(const HalfedgeMesh& mesh, const FaceTransport& transport, std::span<const Index> faces) {
  Complex r{1.0, 0.0};
  for (Index h : path_crossings(mesh, faces, true)) r = transport.rotation(h) * r;
  return r / std::abs(r);
}

double principal_angle(Complex rotation) {
  const double a = std::atan2(rotation.imag(), rotation.real());
  return a <= -std::numbers::pi ? std::numbers::pi : a;
}

}  // namespace gg
