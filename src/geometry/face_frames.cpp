#include "geometry/face_frames.h"

#include "geometry/face_geometry.h"  // cross_accurate

namespace gg {

// Two clones, chosen once at load by the CPU (an ifunc): on a CPU with FMA the error-free
// products' std::fma calls are single instructions instead of calls into libm (face_frame
// was 10% of the walk's set-up; with the clone WalkSurface::build takes 0.96-0.97 of the
// time: docs/performance.md, "Fourth pass").
// fma is correctly rounded either way, so both clones give the same bits; this file is
// compiled with -ffp-contract=off (src/CMakeLists.txt) so that the FMA clone contracts
// no other a * b + c. Not under AddressSanitizer: the clone's resolver runs while the
// program is relocated, before the sanitizer's runtime is set up.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__) && \
    !defined(__SANITIZE_ADDRESS__)
[[gnu::target_clones("fma", "default")]]
#endif
FaceFrame face_frame(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3 e0 = p1 - p0;
  const Vec3 e2 = p2 - p0;
  // (p1 - p0) x (p2 - p0) to a few ulps per component: for a needle the plain cross
  // product loses eps / angle in direction, which would tilt the normal off e_x and
  // the frame off orthonormal.
  const Vec3 c = cross_accurate(p0, p1, p2);
  const double len0 = norm(e0);
  const double twice_area = norm(c);
  FaceFrame fr;
  fr.x_axis = len0 > 0 ? e0 / len0 : Vec3{};
  fr.normal = twice_area > 0 ? c / twice_area : Vec3{};
  fr.y_axis = cross(fr.normal, fr.x_axis);
  fr.area = 0.5 * twice_area;
  // Corner 2 from invariants of the two edge vectors (dot and |cross|), not from the
  // rounded axes: x2 = e0.e2 / |e0|, y2 = |e0 x e2| / |e0| >= 0.
  fr.corner[0] = {0.0, 0.0};
  fr.corner[1] = {len0, 0.0};
  fr.corner[2] = len0 > 0 ? Complex{dot(e0, e2) / len0, twice_area / len0} : Complex{norm(e2), 0.0};
  return fr;
}

}  // namespace gg
