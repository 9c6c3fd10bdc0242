// The motion of the disk inside one flat face (docs/model.md sections 4 and 9), in the face's
// 2D frame (points and vectors as complex numbers, J = multiplication by i). With a
// constant field B (models face and vertex) and a constant in-plane acceleration a
// (gravity projected), the cyclotron frequency is omega = L B / m and
//     v(t) = e^{i omega t} v0 + a t E(omega t)
//     p(t) = p0 + v0 t E(omega t) + a t^2 F(omega t)
// with the phase integrals E(x) = (e^{ix} - 1)/(ix) and F(x) = (e^{ix} - 1 - ix)/(ix)^2.
// This is docs/model.md's v(t) = v_d + R(omega t)(v0 - v_d), v_d = J a / omega, rewritten so
// that nothing divides by omega: E and F are entire functions evaluated stably for every
// x (E through sinc, F by its series for small |x|), so omega -> 0 gives the straight line
// (a = 0) or the parabola continuously.
#pragma once

#include <cmath>
#include <complex>

namespace gg {

using Complex = std::complex<double>;

// E(x) = (e^{ix} - 1)/(ix) = sinc(x/2) e^{ix/2}: the time-average of the rotating phase.
inline Complex phase_integral(double x) {
  const double h = 0.5 * x;
  const double h2 = h * h;
  // sin(h)/h; below |h| = 1e-3 the series to h^4 is exact to rounding (next term h^6/5040).
  const double sinc = std::abs(h) < 1e-3 ? 1.0 - h2 / 6.0 * (1.0 - h2 / 20.0) : std::sin(h) / h;
  return sinc * Complex(std::cos(h), std::sin(h));
}

// F(x) = (e^{ix} - 1 - ix)/(ix)^2 = sum_k (ix)^k / (k+2)!: the double integral of the phase.
inline Complex phase_double_integral(double x) {
  if (std::abs(x) < 0.25) {
    // Horner on the series up to k = 12: the omitted term is below 0.25^13/15! ~ 1e-20.
    const Complex ix(0.0, x);
    Complex s = 1.0 / 87178291200.0;  // 1/14!
    double fact = 87178291200.0;      // (k+2)! for k = 12
    for (int k = 11; k >= 0; --k) {
      fact /= double(k + 3);
      s = s * ix + 1.0 / fact;
    }
    return s;
  }
  // |x| >= 0.25: E - 1 has magnitude >= ~0.12, so the subtraction loses under 4 bits.
  return (phase_integral(x) - 1.0) / Complex(0.0, x);
}

// The state after time t of the constant-field motion above.
struct InFaceState {
  Complex position, velocity;
};
// The displacement p(t) - p0 and the velocity v(t), without p0: its rounding is relative
// to the displacement, not to |p0| (the exit search near t = 0 needs distances far below
// eps |p0|: walk.cpp, bracketed_exit).
inline InFaceState cyclotron_displacement(Complex v0, Complex a, double omega, double t) {
  const double x = omega * t;
  const Complex e = phase_integral(x);
  const Complex rot(std::cos(x), std::sin(x));
  if (a == Complex(0.0, 0.0)) return {v0 * (t * e), v0 * rot};
  return {v0 * (t * e) + a * (t * t * phase_double_integral(x)), v0 * rot + a * (t * e)};
}
inline InFaceState cyclotron_motion(Complex p0, Complex v0, Complex a, double omega, double t) {
  const double x = omega * t;
  const Complex e = phase_integral(x);
  const Complex rot(std::cos(x), std::sin(x));
  if (a == Complex(0.0, 0.0)) return {p0 + v0 * (t * e), v0 * rot};
  return {p0 + v0 * (t * e) + a * (t * t * phase_double_integral(x)), v0 * rot + a * (t * e)};
}

}  // namespace gg
