#include "dynamics/locate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace gg {

namespace {
// Closest point to q on the segment a-b (2D).
Complex closest_on_segment(Complex a, Complex b, Complex q) {
  const Complex e = b - a;
  const double len2 = std::norm(e);
  if (!(len2 > 0)) return a;
  const double s = std::clamp((std::conj(e) * (q - a)).real() / len2, 0.0, 1.0);
  return a + s * e;
}

// False only when face f cannot be strictly closer to p than `best` (a distance that
// closest_point_on_face computed): the distance from p to the face's bounding box, a lower
// bound of its distance, exceeds best by more than 1e-9 of the coordinates' scale there,
// against a rounding of the computed distances of a few ulps of that scale. So the scan
// that skips those faces keeps the first face at the smallest computed distance, the
// answer of the scan that computes them all, bit for bit; it reads the three positions
// instead of computing a frame (the skipped faces are all but a few on any mesh once the
// scan has met a face near p), and a cross product.
bool may_be_closer(const FaceFrames& frames, Index f, const Vec3& p, double best) {
  if (!(best < std::numeric_limits<double>::infinity())) return true;
  const Vec3 &a = frames.corner_position(f, 0), &b = frames.corner_position(f, 1), &c = frames.corner_position(f, 2);
  double outside2 = 0, scale = 0;
  const auto axis = [&](double q, double x, double y, double z) {
    const double lo = std::min({x, y, z}), hi = std::max({x, y, z});
    const double d = std::max({lo - q, q - hi, 0.0});
    outside2 += d * d;
    scale = std::max(scale, std::abs(q - x) + (hi - lo));
  };
  axis(p.x, a.x, b.x, c.x);
  axis(p.y, a.y, b.y, c.y);
  axis(p.z, a.z, b.z, c.z);
  const double reach = best + 1e-9 * scale;
  if (!(outside2 > reach * reach)) return true;
  // A face of zero area (loading refuses them, validate.h; a mesh built directly may have
  // them) has a frame without a normal, and closest_point_on_face's distance to it leaves
  // out the offset across its line: it can be below the box's bound. Such faces, and any
  // within 1e-10 of flat by this plain arithmetic (exactly flat ones round to far below
  // it), are never skipped.
  const Vec3 u = b - a, v = c - a;
  return norm2(cross(u, v)) <= 1e-20 * norm2(u) * norm2(v);
}
}  // namespace

MeshPoint closest_point_on_face(const FaceFrames& frames, Index f, const Vec3& p) {
  const FaceFrame fr = frames.frame(f);  // corners and normal, computed once
  const Complex* c = fr.corner;
  const Vec3& origin = frames.origin(f);
  const Complex q = FaceFrames::to_2d(origin, fr, p);  // the axes of fr: what stored axes hold
  const double height = dot(p - origin, fr.normal);
  // Inside test: left of all three counter-clockwise edges.
  bool inside = true;
  for (int i = 0; i < 3; ++i) {
    const Complex e = c[(i + 1) % 3] - c[i], r = q - c[i];
    if (e.real() * r.imag() - e.imag() * r.real() < 0) inside = false;
  }
  Complex best = q;
  if (!inside) {
    double best_d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const Complex s = closest_on_segment(c[i], c[(i + 1) % 3], q);
      const double d = std::norm(s - q);
      if (d < best_d) best_d = d, best = s;
    }
  }
  MeshPoint m;
  m.face = f;
  m.position = best;
  m.point = FaceFrames::to_3d(origin, fr, best);
  m.distance = std::sqrt(std::norm(best - q) + height * height);
  return m;
}

MeshPoint closest_point_on_mesh(const FaceFrames& frames, const Vec3& p) {
  if (!is_finite(p)) throw InputError("the start position must be finite");
  if (frames.num_faces() == 0) throw InputError("the mesh has no faces");
  MeshPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (Index f = 0; f < frames.num_faces(); ++f) {
    if (!may_be_closer(frames, f, p, best.distance)) continue;
    const MeshPoint m = closest_point_on_face(frames, f, p);
    if (m.distance < best.distance) best = m;
  }
  return best;
}

MeshLocator MeshLocator::build(const HalfedgeMesh& mesh) {
  MeshLocator l;
  l.bvh_ = TriangleBvh::build(mesh);
  l.mesh_ = &mesh;
  return l;
}

MeshPoint MeshLocator::closest_point(const FaceFrames& frames, const Vec3& p) const {
  if (!is_finite(p)) throw InputError("the start position must be finite");
  if (mesh_ == nullptr) throw InputError("the mesh has no faces");
  if (frames.num_faces() != bvh_.num_faces())
    throw InputError("mesh locator: the face frames are not the locator's mesh's (" +
                     std::to_string(frames.num_faces()) + " faces, the locator has " +
                     std::to_string(bvh_.num_faces()) + ")");
  const TriangleBvh::Hit hit = bvh_.closest_point(p);
  const Index f = hit.face;
  MeshPoint best = closest_point_on_face(frames, f, p);
  // No other face can tie f when f's closest point is clearly inside f: its distance to
  // each edge line (barycentric times height) above 1e-6 (d + longest edge) plus the
  // coordinates' rounding. A face g across an edge at distance delta from the point is
  // farther by ~delta^2 / 2d, beyond rounding (eps d) once delta > d sqrt(2 eps) = 2e-8 d.
  // That skips the re-rank (and its cache misses) for all but ~1e-5 of random starts.
  {
    const Triangle& t = mesh_->triangle(f);
    const Vec3 &P0 = mesh_->position(t[0]), &P1 = mesh_->position(t[1]), &P2 = mesh_->position(t[2]);
    const double l0 = norm(P1 - P0), l1 = norm(P2 - P1), l2 = norm(P0 - P2);
    const double twice_area = norm(cross(P1 - P0, P2 - P0));
    const double b0 = 1 - hit.b1 - hit.b2;
    const double margin = std::min({b0 * twice_area / l1, hit.b1 * twice_area / l2, hit.b2 * twice_area / l0});
    const double needed = 1e-6 * (hit.distance + std::max({l0, l1, l2})) + 1e-12 * (norm(p) + norm(P0));
    if (margin > needed) return best;  // false for NaN (a degenerate face): re-rank
  }
  // f and the faces around its corners, ranked as the scan ranks them (see locate.h).
  const auto consider = [&](Index g) {
    if (g == best.face) return;
    const MeshPoint m = closest_point_on_face(frames, g, p);
    if (m.distance < best.distance || (m.distance == best.distance && g < best.face)) best = m;
  };
  for (const Index v : mesh_->triangle(f)) mesh_->for_each_outgoing(v, [&](Index h) { consider(h / 3); });
  return best;
}

MeshPoint closest_point_on_mesh(const MeshLocator& locator, const FaceFrames& frames, const Vec3& p) {
  return locator.closest_point(frames, p);
}

namespace {

// A start on (within 1e-10 edge lengths of) an interior vertex: the user's direction is
// where the disk goes, not a straightest continuation of it. Start in the face of the
// vertex's fan whose corner contains that direction (the velocity projected onto each
// face's plane), a hair (1e-9 of the shorter corner edge) inside along it, so that the
// walk does not begin with a vertex pass whose incoming direction is arbitrary.
void start_off_vertex(const WalkSurface& surface, WalkState& s, const Vec3& velocity, double speed) {
  const HalfedgeMesh& mesh = surface.mesh();
  const WalkFace& F = surface.face(s.face);
  int corner = -1;
  for (int k = 0; k < 3; ++k) {
    const double shorter = std::min(F.edge_len[k], F.edge_len[(k + 2) % 3]);
    if (std::abs(s.position - F.corner[k]) <= 1e-10 * shorter) corner = k;
  }
  if (corner < 0) return;
  const Index v = mesh.triangle(s.face)[corner];
  if (mesh.is_boundary_vertex(v)) return;
  double best_margin = -std::numeric_limits<double>::infinity();
  WalkState chosen = s;
  mesh.for_each_outgoing(v, [&](Index h) {
    const Index g = h / 3;
    const int k = int(h % 3);
    const WalkFace& G = surface.face(g);
    Complex w = surface.frames().vector_to_2d(g, velocity);
    if (!(std::abs(w) > 0)) return;
    w *= speed / std::abs(w);
    // Angle of w from the corner's first edge (k -> k+1), counter-clockwise, against the
    // corner angle: inside the corner when 0 <= a <= angle; the margin picks the face
    // that contains it most clearly.
    const double a = std::arg(w * std::conj(G.edge_dir[k]));
    const double margin = std::min(a, surface.corner_angle(h) - a);
    if (margin > best_margin) {
      best_margin = margin;
      const double shorter = std::min(G.edge_len[k], G.edge_len[(k + 2) % 3]);
      chosen.face = g;
      chosen.velocity = w;
      chosen.position = G.corner[k] + (1e-9 * shorter / speed) * w;
    }
  });
  if (best_margin > -std::numeric_limits<double>::infinity()) s = chosen;
}

}  // namespace

namespace {

template <class Locate>
WalkState start_state_at(const WalkSurface& surface, const Vec3& position, const Vec3& velocity, double psi0,
                         Locate&& locate) {
  if (!is_finite(velocity)) throw InputError("the start velocity must be finite");
  const double speed = norm(velocity);
  if (!(speed > 0)) throw InputError("the start velocity is zero: the disk needs a speed");
  const MeshPoint m = locate(position);
  const Complex w = surface.frames().vector_to_2d(m.face, velocity);
  // Less than 1e-12 of the speed left in the plane: the direction is rounding noise.
  if (!(std::abs(w) > 1e-12 * speed))
    throw InputError("the start velocity is normal to the start face (face " + std::to_string(m.face) +
                     "): nothing is left after projecting it onto the face's plane");
  WalkState s;
  s.face = m.face;
  s.position = m.position;
  s.velocity = w * (speed / std::abs(w));
  s.psi = psi0;
  start_off_vertex(surface, s, velocity, speed);
  return s;
}

}  // namespace

WalkState start_state(const WalkSurface& surface, const Vec3& position, const Vec3& velocity, double psi0) {
  return start_state_at(surface, position, velocity, psi0,
                        [&](const Vec3& p) { return closest_point_on_mesh(surface.frames(), p); });
}

WalkState start_state(const WalkSurface& surface, const MeshLocator& locator, const Vec3& position,
                      const Vec3& velocity, double psi0) {
  return start_state_at(surface, position, velocity, psi0,
                        [&](const Vec3& p) { return locator.closest_point(surface.frames(), p); });
}

}  // namespace gg
