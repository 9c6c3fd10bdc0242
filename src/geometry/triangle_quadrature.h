// Quadrature over a triangle in barycentric coordinates: the 7-point degree-5 rule
// (Radon 1948; Dunavant 1985), on 4^levels congruent sub-triangles of the reference
// triangle {b1, b2 >= 0, b1 + b2 <= 1}. Shared by the exact face flux of an analytic
// surface (surfaces/face_flux.h) and the patch integrals of the reconstructed surface.
#pragma once

#include <array>
#include <cmath>

namespace gg {

struct TriangleRule {
  std::array<std::array<double, 3>, 7> point;  // barycentric (l0, l1, l2) of the sub-triangle
  std::array<double, 7> weight;                // summing to 1
};

inline const TriangleRule& degree5_triangle_rule() {
  static const TriangleRule rule = [] {
    const double s = std::sqrt(15.0);
    const double a1 = (6 - s) / 21, b1 = (9 + 2 * s) / 21, w1 = (155 - s) / 1200;
    const double a2 = (6 + s) / 21, b2 = (9 - 2 * s) / 21, w2 = (155 + s) / 1200;
    TriangleRule r;
    r.point = {{{1.0 / 3, 1.0 / 3, 1.0 / 3},
                {a1, a1, b1}, {a1, b1, a1}, {b1, a1, a1},
                {a2, a2, b2}, {a2, b2, a2}, {b2, a2, a2}}};
    r.weight = {9.0 / 40, w1, w1, w1, w2, w2, w2};
    return r;
  }();
  return rule;
}

// Integral of fn(b1, b2) over the reference triangle (area 1/2): the rule above on
// 4^levels sub-triangles.
template <class Fn>
double integrate_reference_triangle(int levels, Fn&& fn) {
  const TriangleRule& rule = degree5_triangle_rule();
  const int n = 1 << levels;
  const double inv_n = 1.0 / n;
  double sum = 0;
  auto sub_triangle = [&](double u0, double v0, double u1, double v1, double u2, double v2) {
    double s = 0;
    for (int q = 0; q < 7; ++q) {
      const auto& l = rule.point[q];
      s += rule.weight[q] * fn(l[0] * u0 + l[1] * u1 + l[2] * u2, l[0] * v0 + l[1] * v1 + l[2] * v2);
    }
    sum += s;
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      const double u = i * inv_n, v = j * inv_n;
      sub_triangle(u, v, u + inv_n, v, u, v + inv_n);
      if (i + j < n - 1) sub_triangle(u + inv_n, v, u + inv_n, v + inv_n, u, v + inv_n);
    }
  // Each sub-triangle has area 1 / (2 n^2).
  return sum * 0.5 * inv_n * inv_n;
}

}  // namespace gg
