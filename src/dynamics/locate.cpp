#include "dynamics/locate.h"

#include <algorithm>
#include <cmath>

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
}  // namespace

MeshPoint closest_point_on_face(const FaceFrames& frames, Index f, const Vec3& p) {
  const Complex* c = frames.corners(f);
  const Complex q = frames.to_2d(f, p);
  const double height = dot(p - frames.origin(f), frames.normal(f));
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
  m.point = frames.to_3d(f, best);
  m.distance = std::sqrt(std::norm(best - q) + height * height);
  return m;
}

MeshPoint closest_point_on_mesh(const FaceFrames& frames, const Vec3& p) {
  if (!is_finite(p)) throw InputError("the start position must be finite");
  if (frames.num_faces() == 0) throw InputError("the mesh has no faces");
  MeshPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (Index f = 0; f < frames.num_faces(); ++f) {
    const MeshPoint m = closest_point_on_face(frames, f, p);
    if (m.distance < best.distance) best = m;
  }
  return best;
}

WalkState start_state(const WalkSurface& surface, const Vec3& position, const Vec3& velocity, double psi0) {
  if (!is_finite(velocity)) throw InputError("the start velocity must be finite");
  const double speed = norm(velocity);
  if (!(speed > 0)) throw InputError("the start velocity is zero: the disk needs a speed");
  const MeshPoint m = closest_point_on_mesh(surface.frames(), position);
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
  return s;
}

}  // namespace gg
