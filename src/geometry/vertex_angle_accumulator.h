// The per-vertex accumulator of the angle-defect kernel (geometry/curvature.cpp, and the
// variants of tools/bench/bench_curvature.cpp measured against it): one atan2 per vertex
// through the product of its corners' rotations, with the winding counted exactly
// (docs/model.md section 9).
#pragma once

#include <cmath>

namespace gg {

// 2 pi and pi as double-double (hi + lo), so that 2 pi m - a keeps its last bits.
inline constexpr double kTwoPiHi = 6.283185307179586232;   // nearest double to 2 pi
inline constexpr double kTwoPiLo = 2.4492935982947064e-16;  // 2 pi - kTwoPiHi
inline constexpr double kPiHi = 3.141592653589793116;
inline constexpr double kPiLo = 1.2246467991473532e-16;

// Packed so that a corner touches one cache line: the running product re + i im of the
// vertex's corner rotations, its winding number, and the barycentric area. The angle sum
// is 2 pi * (winding + [im < 0]) + atan2(im, re): each factor turns counter-clockwise by
// the corner angle in [0, pi], so im going from < 0 to >= 0 is a crossing of the positive
// real axis, one full turn.
struct VertexAccumulator {
  double re = 1, im = 0, area = 0;
  int winding = 0;

  // Multiplies by the corner's (d + i c), unnormalised (its argument is what counts).
  void multiply(double zr, double zi) {
    double nr = re * zr - im * zi;
    double ni = re * zi + im * zr;
    winding += int(im < 0.0) & int(ni >= 0.0);
    // Keep |product| in [2^-100, 2^100] by exact power-of-two rescaling (the argument is
    // untouched), so that a factor of any size a mesh can have (|a||b| within ~1e+-150,
    // beyond which |n_f|^2 itself over- or underflows) cannot push it out of range.
    const double mag = std::abs(nr) + std::abs(ni);
    if (!(mag >= 0x1p-100 && mag <= 0x1p100) && mag > 0 && mag < HUGE_VAL) [[unlikely]] {
      const int e = std::ilogb(mag);
      nr = std::ldexp(nr, -e);
      ni = std::ldexp(ni, -e);
    }
    re = nr;
    im = ni;
  }
};

struct VertexAngles {
  double angle_sum = 0, angle_defect = 0, boundary_turning = 0;
};

// The angle sum of a used vertex from its accumulator, and its defect (interior) or
// boundary turning (boundary); the other of the two is 0.
inline VertexAngles finish_vertex_angles(const VertexAccumulator& z, bool boundary) {
  VertexAngles r;
  // + 0.0 turns a -0 imaginary part (a corner of exactly pi, e.g. 1 * (-1 + 0i)) into +0,
  // as the winding count already treats it; atan2 would otherwise say -pi.
  const double a = std::atan2(z.im + 0.0, z.re);
  const double m = double(z.winding + int(z.im < 0.0));
  r.angle_sum = (kTwoPiHi * m + a) + kTwoPiLo * m;
  if (boundary) {
    const double k = 1.0 - 2.0 * m;  // kappa = pi - 2 pi m - a
    r.boundary_turning = (kPiHi * k - a) + kPiLo * k;
  } else {
    const double k = 1.0 - m;  // Theta = 2 pi (1 - m) - a: nearly flat, m = 1 and Theta = -a exactly
    r.angle_defect = (kTwoPiHi * k - a) + kTwoPiLo * k;
  }
  return r;
}

}  // namespace gg
