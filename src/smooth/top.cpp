// Heavy symmetric top: quadrature, rigid-body integration, and the disk on a sphere
// (docs/model.md sections 1 and 7; paper section 2.3).
#include "smooth/top.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/tools/roots.hpp>
// GCC 12 reports a false -Wmaybe-uninitialized inside Odeint's stepper copy constructor
// (its scratch arrays are written before they are read); silenced for this file only.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/numeric/odeint.hpp>

#include "core/error.h"
#include "geometry/compensated_sum.h"

namespace gg {
namespace {

namespace odeint = boost::numeric::odeint;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// theta from u = cos(theta) without acos (accurate near the poles too).
double theta_of_u(double u) { return std::atan2(std::sqrt((1.0 - u) * (1.0 + u)), u); }

void require_finite_positive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InputError(std::string("top: ") + name + " must be a finite positive number, got " + message_number(value));
}

// The Goldstein constants of a top (a, b, beta) and the initial A = alpha - beta u0,
// B = b - a u0 (computed directly: they fix f(u0) and f'(u0) to full precision).
struct GoldsteinConstants {
  double a, b, beta, u0, s2, A, B;
};
GoldsteinConstants goldstein(const LagrangeTop& top) {
  GoldsteinConstants c;
  c.a = top.I3 * top.omega3 / top.I1;
  c.beta = 2.0 * top.mass * top.gravity * top.length / top.I1;
  c.u0 = std::cos(top.theta0);
  const double s = std::sin(top.theta0);
  c.s2 = s * s;
  c.B = top.phidot0 * c.s2;
  c.b = c.B + c.a * c.u0;
  c.A = top.thetadot0 * top.thetadot0 + top.phidot0 * top.phidot0 * c.s2;
  return c;
}

// Fixed-output driver for an Odeint controlled stepper: steps (clamped to the next output
// time), calls after_step(t_prev, y_prev, t, y) for every accepted step (it may project y),
// and on_sample(t, y) at t = 0, every multiple of sample_dt and t_end.
template <class State, class System, class AfterStep, class OnSample>
void drive(System system, State y, double t_end, double sample_dt, double rtol, AfterStep after_step,
           OnSample on_sample) {
  auto stepper = odeint::make_controlled<odeint::runge_kutta_fehlberg78<State>>(rtol, rtol);
  double t = 0.0;
  on_sample(t, y);
  if (!(t_end > 0.0)) return;
  double dt = std::min(t_end, sample_dt > 0.0 ? sample_dt : t_end) * 1e-3;
  std::uint64_t next_sample = 1;
  while (t < t_end) {
    double t_next = t_end;
    // the next multiple of sample_dt; one within rounding of t_end is t_end (no near-duplicate)
    if (sample_dt > 0.0 && t_end - static_cast<double>(next_sample) * sample_dt > 1e-9 * sample_dt)
      t_next = static_cast<double>(next_sample) * sample_dt;
    bool hits_output = false;
    double step = dt;
    if (t + step >= t_next) {
      step = t_next - t;
      hits_output = true;
    }
    const State y_prev = y;
    const double t_prev = t;
    double tried = step;
    const auto result = stepper.try_step(system, y, t, tried);
    if (result == odeint::fail) {
      dt = tried;
      continue;
    }
    // try_step advanced t by the old step and put the proposed next step into `tried`.
    if (hits_output) t = t_next;  // exact output time (no rounding drift)
    after_step(t_prev, y_prev, t, y);
    if (hits_output) {
      on_sample(t, y);
      ++next_sample;
      // keep the controller's proposal, but not one shrunk only by the clamp
      dt = std::max(dt, tried);
    } else {
      dt = tried;
    }
  }
}

// The Euler-angle ODE of the top: y = (theta, phi, theta').
struct EulerTopSystem {
  double I1, I3w3, Mgl, p_phi;
  double phidot(double theta) const {
    const double s = std::sin(theta);
    return (p_phi - I3w3 * std::cos(theta)) / (I1 * s * s);
  }
  void operator()(const std::array<double, 3>& y, std::array<double, 3>& dy, double) const {
    const double s = std::sin(y[0]), c = std::cos(y[0]);
    const double w = phidot(y[0]);
    dy[0] = y[2];
    dy[1] = w;
    dy[2] = w * w * s * c - (I3w3 / I1) * w * s + (Mgl / I1) * s;
  }
};

}  // namespace

double LagrangeTop::p_phi() const {
  const double s = std::sin(theta0);
  return I1 * phidot0 * s * s + I3 * omega3 * std::cos(theta0);
}

double LagrangeTop::energy() const {
  const double s = std::sin(theta0);
  return 0.5 * I1 * (thetadot0 * thetadot0 + phidot0 * phidot0 * s * s) + mass * gravity * length * std::cos(theta0);
}

void LagrangeTop::validate() const {
  require_finite_positive(I1, "I1 (transverse moment)");
  require_finite_positive(I3, "I3 (axial moment)");
  require_finite_positive(mass, "mass");
  require_finite_positive(length, "length (pivot to centre of mass)");
  if (!std::isfinite(gravity) || gravity < 0.0)
    throw InputError("top: gravity must be finite and >= 0, got " + message_number(gravity));
  for (auto [v, n] : {std::pair{omega3, "omega3"}, {phi0, "phi0"}, {phidot0, "phidot0"}, {thetadot0, "thetadot0"}})
    if (!std::isfinite(v)) throw InputError(std::string("top: ") + n + " must be finite");
  if (!std::isfinite(theta0) || theta0 <= 0.0 || theta0 >= std::numbers::pi)
    throw InputError("top: theta0 must lie strictly between 0 and pi (the axis not vertical), got " +
                     message_number(theta0));
  // theta reaches 0 (pi) iff f(1) = -(b - a)^2 (f(-1) = -(b + a)^2) vanishes: there the
  // Euler angles are singular and the nutation bounds degenerate.
  const GoldsteinConstants c = goldstein(*this);
  const double scale = c.a * c.a + c.b * c.b + c.A + c.beta + 1e-300;
  if ((c.b - c.a) * (c.b - c.a) <= 1e-14 * scale)
    throw InputError("top: this top passes through the upward vertical theta = 0 (p_phi = I3 omega3); "
                     "the Euler-angle description is singular there");
  if ((c.b + c.a) * (c.b + c.a) <= 1e-14 * scale)
    throw InputError("top: this top passes through the downward vertical theta = pi (p_phi = -I3 omega3); "
                     "the Euler-angle description is singular there");
}

namespace {

// The roots of f about u0 and what the quadrature integrands need.
struct QuadratureCore {
  double u0, w1, w2, c2, beta, a, B;
  // dt/ds and phi'(u(s)) along u = u1 + (u2 - u1) sin^2 s (s = 0 at u1, increasing with t)
  double dt_ds(double s) const {
    const double sn = std::sin(s);
    const double w = w1 + (w2 - w1) * sn * sn;
    return 2.0 / std::sqrt(-(c2 + beta * (w1 + w2 + w)));
  }
  double u_of(double s) const {
    const double sn = std::sin(s);
    return u0 + (w1 + (w2 - w1) * sn * sn);
  }
  double phidot(double s) const {
    const double sn = std::sin(s);
    const double w = w1 + (w2 - w1) * sn * sn;
    const double u = u0 + w;
    return (B - a * w) / ((1.0 - u) * (1.0 + u));
  }
};

QuadratureCore quadrature_core(const LagrangeTop& top) {
  top.validate();
  const GoldsteinConstants c = goldstein(top);
  // f(u0 + w) = c0 + c1 w + c2 w^2 + beta w^3, expanded about the initial u0 so that roots
  // close to u0 (a fast top nutates little) keep their relative precision.
  const double c0 = top.thetadot0 * top.thetadot0 * c.s2;
  const double c1 = -2.0 * c.u0 * c.A - c.beta * c.s2 + 2.0 * c.a * c.B;
  const double c2 = -c.A - c.a * c.a + 2.0 * c.beta * c.u0;
  const double beta = c.beta;
  auto g = [&](double w) { return c0 + w * (c1 + w * (c2 + beta * w)); };
  auto h = [&](double w) { return c1 + w * (c2 + beta * w); };  // g / w when c0 = 0
  const double w_lo = -1.0 - c.u0, w_hi = 1.0 - c.u0;
  const double g_lo = -(c.b + c.a) * (c.b + c.a);  // f(-1), exact
  const double g_hi = -(c.b - c.a) * (c.b - c.a);  // f(+1), exact
  boost::math::tools::eps_tolerance<double> tol(std::numeric_limits<double>::digits - 1);
  auto solve = [&](auto fn, double lo, double hi, double f_lo, double f_hi) {
    std::uintmax_t iterations = 200;
    auto [r_lo, r_hi] = boost::math::tools::toms748_solve(fn, lo, hi, f_lo, f_hi, tol, iterations);
    double r = 0.5 * (r_lo + r_hi);
    // Newton polish on the cubic; kept only if it lowers |g|.
    for (int k = 0; k < 3; ++k) {
      const double d = c1 + r * (2.0 * c2 + 3.0 * beta * r);
      if (d == 0.0) break;
      const double r_new = r - g(r) / d;
      if (!(std::abs(g(r_new)) < std::abs(g(r)))) break;
      r = r_new;
    }
    return r;
  };
  double w1, w2;
  if (c0 > 0.0) {
    w1 = solve(g, w_lo, 0.0, g_lo, c0);
    w2 = solve(g, 0.0, w_hi, c0, g_hi);
  } else if (c1 > 0.0) {  // theta' = 0 at the start and u grows: u0 = u1 (theta0 = theta_max)
    w1 = 0.0;
    w2 = solve(h, 0.0, w_hi, c1, g_hi / w_hi);
  } else if (c1 < 0.0) {  // theta' = 0 at the start and u falls: u0 = u2 (theta0 = theta_min)
    w1 = solve(h, w_lo, 0.0, g_lo / w_lo, c1);
    w2 = 0.0;
  } else {
    throw InputError("top: this is a steady precession (theta' = 0 and f'(cos theta0) = 0): there is no nutation");
  }
  // Bounds closer than a few ulps are rounding: a steady precession, no nutation period.
  if (!(w2 - w1 > 64.0 * std::numeric_limits<double>::epsilon()))
    throw InputError("top: the nutation bounds coincide (steady precession): no nutation period");

  return QuadratureCore{c.u0, w1, w2, c2, beta, c.a, c.B};
}

}  // namespace

TopQuadrature top_quadrature(const LagrangeTop& top) {
  const QuadratureCore k = quadrature_core(top);
  const double w1 = k.w1, w2 = k.w2, c2 = k.c2, beta = k.beta;
  struct { double u0, a, B; } c{k.u0, k.a, k.B};
  TopQuadrature q;
  q.u1 = c.u0 + w1;
  q.u2 = c.u0 + w2;
  const double w3 = beta > 0.0 ? -c2 / beta - w1 - w2 : std::numeric_limits<double>::infinity();
  q.u3 = c.u0 + w3;
  // f(u) = (u - u1)(u2 - u) q(w) with q(w) = beta (w3 - w) = -(c2 + beta (w1 + w2 + w)) > 0.
  // u = u1 + (u2 - u1) sin^2 s removes the inverse-square-root endpoint singularities:
  // du / sqrt(f) = 2 ds / sqrt(q). The integrand is smooth, even and pi-periodic in s, so
  // the trapezoidal rule on [0, pi/2] converges exponentially; doubled until it settles.
  auto integrands = [&](double s) {
    const double sn = std::sin(s);
    const double w = w1 + (w2 - w1) * sn * sn;
    const double qw = -(c2 + beta * (w1 + w2 + w));
    const double F = 2.0 / std::sqrt(qw);
    const double u = c.u0 + w;
    const double phidot = (c.B - c.a * w) / ((1.0 - u) * (1.0 + u));
    return std::array<double, 3>{F, phidot * F, std::abs(phidot) * F};
  };
  const double half_pi = 0.5 * std::numbers::pi;
  // Trapezoid sums (endpoint weights 1/2) kept in compensated sums; each doubling adds
  // the new midpoints only. Settled when two successive values agree to 1e-14: the
  // convergence is exponential, so the last value is then accurate to rounding.
  std::array<CompensatedSum, 3> sum;
  for (double s0 : {0.0, half_pi}) {
    const auto v = integrands(s0);
    for (int k = 0; k < 3; ++k) sum[k].add(0.5 * v[k]);
  }
  auto values = [&](int n) {
    std::array<double, 3> out;
    for (int k = 0; k < 3; ++k) out[k] = sum[k].value() * (half_pi / n);
    return out;
  };
  int n = 1;
  std::array<double, 3> prev = values(n);
  for (n = 2; n <= (1 << 22); n *= 2) {
    for (int i = 1; i < n; i += 2) {
      const auto v = integrands(half_pi * i / n);
      for (int k = 0; k < 3; ++k) sum[k].add(v[k]);
    }
    const auto cur = values(n);
    const bool settled = n >= 16 && std::abs(cur[0] - prev[0]) <= 1e-14 * cur[0] &&
                         std::abs(cur[1] - prev[1]) <= 1e-14 * cur[2];
    prev = cur;
    if (settled) break;
  }
  const double period = 2.0 * prev[0];
  q.precession_per_period = 2.0 * prev[1];
  q.summary.theta_min = theta_of_u(q.u2);
  q.summary.theta_max = theta_of_u(q.u1);
  q.summary.nutation_period = period;
  q.summary.mean_precession_rate = q.precession_per_period / period;
  return q;
}

Vec3 top_axis(double theta, double phi) {
  const double s = std::sin(theta);
  return {s * std::cos(phi), s * std::sin(phi), std::cos(theta)};
}

TopEulerResult integrate_top_euler(const LagrangeTop& top, double t_end, const TopIntegrationOptions& options) {
  top.validate();
  if (!std::isfinite(t_end) || t_end < 0.0) throw InputError("top: the integration time must be finite and >= 0");
  using State = std::array<double, 3>;
  const EulerTopSystem system{top.I1, top.I3 * top.omega3, top.mass * top.gravity * top.length, top.p_phi()};
  const double E0 = top.energy(), p0 = top.p_phi();
  const double E_scale = std::abs(E0) + top.mass * top.gravity * top.length + 1e-300;
  const double p_scale = std::abs(p0) + std::abs(top.I3 * top.omega3) + 1e-300;
  TopEulerResult result;
  auto make_state = [&](double t, const State& y) {
    return TopEulerState{t, y[0], y[1], y[2], system.phidot(y[0])};
  };
  auto on_sample = [&](double t, const State& y) {
    const TopEulerState s = make_state(t, y);
    result.samples.push_back(s);
    const double sn = std::sin(s.theta);
    const double E = 0.5 * top.I1 * (s.thetadot * s.thetadot + s.phidot * s.phidot * sn * sn) +
                     system.Mgl * std::cos(s.theta);
    const double p = top.I1 * s.phidot * sn * sn + system.I3w3 * std::cos(s.theta);
    result.max_energy_error = std::max(result.max_energy_error, std::abs(E - E0) / E_scale);
    result.max_p_phi_error = std::max(result.max_p_phi_error, std::abs(p - p0) / p_scale);
  };
  // A sign change of theta' over an accepted step: Newton on tau (theta'(t_prev + tau) = 0,
  // d theta'/d tau = theta''), each iterate integrated afresh from the step's start.
  auto refine_stepper =
      odeint::make_controlled<odeint::runge_kutta_fehlberg78<State>>(options.rtol * 1e-1, options.rtol * 1e-1);
  auto after_step = [&](double t_prev, const State& y_prev, double t, State& y) {
    if (!(y_prev[2] != 0.0 && (y_prev[2] > 0.0) != (y[2] > 0.0))) return;
    const double h = t - t_prev;
    double tau = h * y_prev[2] / (y_prev[2] - y[2]);
    State z{};
    for (int it = 0; it < 30; ++it) {
      z = y_prev;
      if (tau > 0.0) odeint::integrate_adaptive(refine_stepper, system, z, 0.0, tau, tau);
      State dz{};
      system(z, dz, 0.0);
      if (dz[2] == 0.0) break;
      const double step = -z[2] / dz[2];
      tau = std::clamp(tau + step, 0.0, h);
      if (std::abs(step) <= 1e-15 * (t + h)) break;
    }
    z = y_prev;
    if (tau > 0.0) odeint::integrate_adaptive(refine_stepper, system, z, 0.0, tau, tau);
    const TopEulerState turning = make_state(t_prev + tau, z);
    (y_prev[2] > 0.0 ? result.theta_maxima : result.theta_minima).push_back(turning);
  };
  drive<State>(system, State{top.theta0, top.phi0, top.thetadot0}, t_end, options.sample_dt, options.rtol, after_step,
               on_sample);
  auto& s = result.summary;
  s = {kNaN, kNaN, kNaN, kNaN};
  auto mean_theta = [](const std::vector<TopEulerState>& v) {
    double sum = 0.0;
    for (const auto& x : v) sum += x.theta;
    return v.empty() ? kNaN : sum / v.size();
  };
  s.theta_min = mean_theta(result.theta_minima);
  s.theta_max = mean_theta(result.theta_maxima);
  if (result.theta_maxima.size() >= 2) {
    const auto& first = result.theta_maxima.front();
    const auto& last = result.theta_maxima.back();
    s.nutation_period = (last.t - first.t) / static_cast<double>(result.theta_maxima.size() - 1);
    s.mean_precession_rate = (last.phi - first.phi) / (last.t - first.t);
  }
  return result;
}

std::vector<TopEulerState> top_quadrature_track(const LagrangeTop& top, double t_end, int points_per_period) {
  if (!std::isfinite(t_end) || t_end < 0.0) throw InputError("top: the track time must be finite and >= 0");
  if (points_per_period < 4) throw InputError("top: the quadrature track needs >= 4 points per period");
  const QuadratureCore k = quadrature_core(top);
  // Start parameter: u0 = u1 + (u2 - u1) sin^2 s0, s0 in [0, pi/2] while u grows
  // (u' = -sin(theta) theta', so theta' <= 0), in [pi/2, pi] while it falls.
  const double ratio = std::clamp((-k.w1) / (k.w2 - k.w1), 0.0, 1.0);
  double s = std::asin(std::sqrt(ratio));
  if (top.thetadot0 > 0.0) s = std::numbers::pi - s;
  const double ds = std::numbers::pi / points_per_period;  // s advances by pi per period
  std::vector<TopEulerState> track;
  double t = 0.0, phi = top.phi0;
  auto push = [&](double s_now) {
    const double u = k.u_of(s_now);
    track.push_back({t, theta_of_u(u), phi, kNaN, k.phidot(s_now)});
  };
  push(s);
  // 20-point Gauss-Legendre per step of pi / points_per_period: the integrands are
  // analytic in s, so each step is exact to rounding for >= 4 points per period.
  using Gauss = boost::math::quadrature::gauss<double, 20>;
  while (t < t_end) {
    const double dt = Gauss::integrate([&](double x) { return k.dt_ds(x); }, s, s + ds);
    const double dphi = Gauss::integrate([&](double x) { return k.dt_ds(x) * k.phidot(x); }, s, s + ds);
    s += ds;
    t += dt;
    phi += dphi;
    push(s);
  }
  return track;
}

TopDisk top_as_disk(const LagrangeTop& top) {
  top.validate();
  TopDisk d;
  d.radius = top.I1 / (top.mass * top.length);
  d.mass = top.mass * top.mass * top.length * top.length / top.I1;
  d.spin_momentum = top.I3 * top.omega3;
  d.axial_inertia = top.I3;
  d.gravity = top.gravity;
  const double st = std::sin(top.theta0), ct = std::cos(top.theta0);
  const double sp = std::sin(top.phi0), cp = std::cos(top.phi0);
  const Vec3 e{st * cp, st * sp, ct};
  const Vec3 e_theta{ct * cp, ct * sp, -st};
  const Vec3 e_phi{-sp, cp, 0.0};
  d.position = d.radius * e;
  d.velocity = d.radius * (top.thetadot0 * e_theta + top.phidot0 * st * e_phi);
  return d;
}

std::vector<DiskSphereSample> integrate_disk_on_sphere(const TopDisk& disk, double t_end,
                                                       const TopIntegrationOptions& options) {
  require_finite_positive(disk.radius, "disk radius");
  require_finite_positive(disk.mass, "disk mass");
  if (!std::isfinite(t_end) || t_end < 0.0) throw InputError("disk on sphere: the time must be finite and >= 0");
  using State = std::array<double, 6>;
  const double R = disk.radius;
  const double cyclotron = disk.spin_momentum / (disk.mass * R * R);  // L K / m, K = 1/R^2
  const double g = disk.gravity;
  // a = -|v|^2 x / R^2 + (L / (m R^2)) n x v + g_tan, g_tan = -g (z - n n_z).
  auto system = [=](const State& y, State& dy, double) {
    const Vec3 x{y[0], y[1], y[2]}, v{y[3], y[4], y[5]};
    const Vec3 n = x / R;
    const Vec3 a = (-dot(v, v) / (R * R)) * x + cyclotron * cross(n, v) - g * (Vec3{0, 0, 1} - n.z * n);
    dy = {v.x, v.y, v.z, a.x, a.y, a.z};
  };
  std::vector<DiskSphereSample> samples;
  auto after_step = [&](double, const State&, double, State& y) {
    // projection back onto the sphere and its tangent plane
    Vec3 x{y[0], y[1], y[2]}, v{y[3], y[4], y[5]};
    x = (R / norm(x)) * x;
    const Vec3 n = x / R;
    v = v - dot(v, n) * n;
    y = {x.x, x.y, x.z, v.x, v.y, v.z};
  };
  auto on_sample = [&](double t, const State& y) {
    samples.push_back({t, {y[0], y[1], y[2]}, {y[3], y[4], y[5]}});
  };
  const Vec3& x0 = disk.position;
  const Vec3& v0 = disk.velocity;
  drive<State>(system, State{x0.x, x0.y, x0.z, v0.x, v0.y, v0.z}, t_end, options.sample_dt, options.rtol, after_step,
               on_sample);
  return samples;
}

SampledTurningPoints top_motion_from_samples(const std::vector<double>& t, const std::vector<double>& theta,
                                             const std::vector<double>& phi_wrapped) {
  const std::size_t n = t.size();
  if (theta.size() != n || phi_wrapped.size() != n)
    throw InputError("turning points: t, theta and phi must have the same number of samples");
  // unwrap phi
  std::vector<double> phi(phi_wrapped);
  for (std::size_t i = 1; i < n; ++i) {
    double d = phi_wrapped[i] - phi_wrapped[i - 1];
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    phi[i] = phi[i - 1] + d;
  }
  SampledTurningPoints r;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double a = theta[i - 1], b = theta[i], c = theta[i + 1];
    const bool is_max = b > a && b >= c;
    const bool is_min = b < a && b <= c;
    if (!is_max && !is_min) continue;
    // parabola through (t[i-1], a), (t[i], b), (t[i+1], c): vertex position and value
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    const double d0 = (b - a) / h0, d1 = (c - b) / h1;
    const double curvature = (d1 - d0) / (h0 + h1);  // half the second derivative
    double tv = t[i], thv = b, phv = phi[i];
    if (curvature != 0.0) {
      // theta(s) = b + slope (s - t_i) + curvature (s - t_i)^2, slope at t_i:
      const double slope = d0 + curvature * h0;
      double ds = -slope / (2.0 * curvature);
      ds = std::clamp(ds, -h0, h1);
      tv = t[i] + ds;
      thv = b + slope * ds + curvature * ds * ds;
      // phi at the vertex time from the parabola through the same three samples
      const double p0 = (phi[i] - phi[i - 1]) / h0, p1 = (phi[i + 1] - phi[i]) / h1;
      const double pc = (p1 - p0) / (h0 + h1);
      phv = phi[i] + (p0 + pc * h0) * ds + pc * ds * ds;
    }
    if (is_max) {
      r.t_max.push_back(tv);
      r.theta_max.push_back(thv);
      r.phi_max.push_back(phv);
    } else {
      r.t_min.push_back(tv);
      r.theta_min.push_back(thv);
    }
  }
  if (r.t_max.size() < 2 || r.t_min.empty())
    throw InputError("turning points: need at least two maxima and one minimum of theta on the samples (found " +
                     std::to_string(r.t_max.size()) + " maxima, " + std::to_string(r.t_min.size()) +
                     " minima); simulate for longer or sample more finely");
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  r.summary.theta_min = mean(r.theta_min);
  r.summary.theta_max = mean(r.theta_max);
  const double span = r.t_max.back() - r.t_max.front();
  r.summary.nutation_period = span / static_cast<double>(r.t_max.size() - 1);
  r.summary.mean_precession_rate = (r.phi_max.back() - r.phi_max.front()) / span;
  return r;
}

}  // namespace gg
