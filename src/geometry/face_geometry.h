// Per-face corner geometry shared by the curvature kernels (docs/model.md section 3): the
// squared edge lengths, each corner's dot product and the face's |n_f| = 2 A_f. A corner
// angle is atan2(2 A_f, dot_i): the sine part is the same for the three corners and is
// taken from the best-conditioned corner (the one opposite the longest edge), with an
// error-free cross product when even that corner is far from a right angle (needles),
// so angles near 0 and near pi keep their relative precision.
#pragma once

#include <cmath>

#include "core/vec.h"

namespace gg {

struct FaceGeometry {
  double len2[3];     // |edge k|^2, edge k from corner k to corner k+1
  double dot[3];      // a . b at corner i, a, b the edges leaving corner i
  double twice_area;  // |(p1 - p0) x (p2 - p0)| = 2 A_f
};

// a * b - c * d with one rounding (Kahan's difference of products, via fma).
inline double difference_of_products(double a, double b, double c, double d) {
  const double w = c * d;
  const double e = std::fma(-c, d, w);
  const double f = std::fma(a, b, -w);
  return f + e;
}

// Error of the rounded difference a - b (Knuth's TwoSum): a - b = fl(a - b) + error.
inline double difference_error(double a, double b, double d) {
  const double mb = -b;
  const double z = d - a;  // TwoSum of a + mb = d
  return (a - (d - z)) + (mb - z);
}

// (q - p) x (r - p) of exact positions, to a few ulps of each component: the edge vectors
// as double-doubles u + du (TwoSum), the main term by difference_of_products, the
// first-order terms in du, dv plainly (they are ~eps |u||v|). For needles, where the
// rounding of a difference q - p alone (a direction error of ~eps radians) would be a
// relative error of eps / angle in |n|.
inline Vec3 cross_accurate(const Vec3& p, const Vec3& q, const Vec3& r) {
  const Vec3 u = q - p, v = r - p;
  const Vec3 du{difference_error(q.x, p.x, u.x), difference_error(q.y, p.y, u.y), difference_error(q.z, p.z, u.z)};
  const Vec3 dv{difference_error(r.x, p.x, v.x), difference_error(r.y, p.y, v.y), difference_error(r.z, p.z, v.z)};
  const Vec3 first = cross(du, v) + cross(u, dv);
  return {difference_of_products(u.y, v.z, u.z, v.y) + first.x,
          difference_of_products(u.z, v.x, u.x, v.z) + first.y,
          difference_of_products(u.x, v.y, u.y, v.x) + first.z};
}

// The needle case of face_geometry: |n|^2 from the exact positions. Out of line and cold
// so that the common path stays small enough to inline.
[[gnu::noinline, gnu::cold]] inline double twice_area_squared_accurate(const Vec3& p0, const Vec3& p1,
                                                                       const Vec3& p2) {
  return norm2(cross_accurate(p0, p1, p2));
}

[[gnu::always_inline]] inline void face_geometry(const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                                 FaceGeometry& g) {
  const Vec3 e[3] = {p1 - p0, p2 - p1, p0 - p2};
  const double l[3] = {norm2(e[0]), norm2(e[1]), norm2(e[2])};
  g.len2[0] = l[0];
  g.len2[1] = l[1];
  g.len2[2] = l[2];
  g.dot[0] = -dot(e[0], e[2]);
  g.dot[1] = -dot(e[1], e[0]);
  g.dot[2] = -dot(e[2], e[1]);
  // n = e2 x e0 = e0 x e1 = e1 x e2: use the two edges next to the longest one, u x v
  // with u = e[k+1], v = e[k+2] (the corner opposite the longest edge has the largest
  // sine, so the cross product's rounding matters least). Index arithmetic, no branch.
  const int k = (l[1] >= l[0] && l[1] >= l[2]) ? 1 : (l[2] >= l[0] ? 2 : 0);
  const int iu = k == 2 ? 0 : k + 1, iv = k == 0 ? 2 : k - 1;  // (k + 1) % 3, (k + 2) % 3
  const Vec3& u = e[iu];
  const Vec3& v = e[iv];
  double c2 = norm2(cross(u, v));
  // sin^2 < 1/2 at the best corner (largest angle > 135 degrees, a needle): the plain
  // cross product of rounded edge vectors loses digits in proportion to 1/sin; take it
  // from the exact positions instead (rare: costs ~4x a plain face).
  if (c2 < 0.5 * l[iu] * l[iv]) [[unlikely]]
    c2 = twice_area_squared_accurate(p0, p1, p2);
  g.twice_area = std::sqrt(c2);
}

}  // namespace gg
