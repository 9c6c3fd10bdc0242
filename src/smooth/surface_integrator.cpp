// The embedded smooth-disk ODE with projection (docs/model.md sections 1, 7): see the header.
#include "smooth/surface_integrator.h"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <string>

#include "core/error.h"

namespace gg {

namespace odeint = boost::numeric::odeint;

namespace {

using State = std::array<double, 10>;  // x, v, chi, marked radius

// Odeint's error checker (the same weighting), optionally blind to chi: chi is the angle
// of the velocity, singular where the speed passes through zero (a cusped top), and
// nothing else depends on it.
class ErrorChecker : public odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations> {
  using Base = odeint::default_error_checker<double, odeint::array_algebra, odeint::default_operations>;

 public:
  ErrorChecker(double eps_abs = 1e-6, double eps_rel = 1e-6, bool control_chi = true)
      : Base(eps_abs, eps_rel, 1, 1), control_chi_(control_chi) {}
  template <class St, class Deriv, class Err, class Time>
  double error(odeint::array_algebra& algebra, const St& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    const double e = Base::error(algebra, x_old, dxdt_old, x_err, dt);
    if (control_chi_) return e;
    double m = 0;
    for (std::size_t i = 0; i < x_err.size(); ++i)
      if (i != 6) m = std::max(m, std::abs(x_err[i]));
    return m;
  }

 private:
  bool control_chi_;
};

}  // namespace

SmoothAcceleration smooth_disk_acceleration(const Surface& surface, const Vec3& x, const Vec3& v,
                                            const SmoothDiskOptions& o, const Vec3& marked) {
  const Vec3 q = surface.closest_point(x);
  const Vec3 n = surface.normal(q);
  const Vec3 vt = v - dot(v, n) * n;
  const double K = surface.gaussian_curvature(q);
  const Vec3 jv = cross(n, vt);  // J v, docs/model.md section 1
  const Vec3 g_t = o.gravity - dot(o.gravity, n) * n;
  const double lorentz = o.spin_momentum * K / o.mass;
  const Vec3 Svt = surface.shape_operator(q, vt);
  const Vec3 a = -dot(vt, Svt) * n + lorentz * jv + g_t;  // II(v, v) = v . S v
  const double v2 = norm2(vt);
  const double rate = v2 > 0 ? -lorentz - dot(g_t, jv) / v2 : 0.0;
  // D_t u = omega_a J u for the tangent u: u' = omega_a n x u - (u . S v) n.
  const Vec3 ut = marked - dot(marked, n) * n;
  const Vec3 du = o.spin_rate * cross(n, ut) - dot(ut, Svt) * n;
  return {a, rate, du};
}

SmoothTrajectory integrate_smooth_disk(const Surface& surface, const Vec3& x0_in, const Vec3& v0_in, double T,
                                       const SmoothDiskOptions& o) {
  if (!(o.mass > 0) || !std::isfinite(o.mass)) throw InputError("smooth disk: mass must be positive and finite");
  if (!std::isfinite(o.spin_momentum)) throw InputError("smooth disk: spin momentum must be finite");
  if (!is_finite(o.gravity)) throw InputError("smooth disk: gravity must be finite");
  if (!(T >= 0) || !std::isfinite(T)) throw InputError("smooth disk: time must be non-negative and finite");
  if (!(o.abs_tolerance > 0) || !(o.rel_tolerance > 0) || !(o.initial_dt > 0))
    throw InputError("smooth disk: tolerances and initial step must be positive");
  if (!(o.sample_dt >= 0) || !std::isfinite(o.sample_dt))
    throw InputError("smooth disk: sample interval must be non-negative and finite");
  if (!is_finite(x0_in) || !is_finite(v0_in)) throw InputError("smooth disk: start must be finite");

  const Vec3 x0 = surface.closest_point(x0_in);
  const Vec3 n0 = surface.normal(x0);
  const Vec3 v0 = v0_in - dot(v0_in, n0) * n0;
  if (!(norm(v0) > 0)) throw InputError("smooth disk: the start velocity has no tangent part");
  const double speed2_0 = norm2(v0);

  auto pack = [](const Vec3& x, const Vec3& v, double chi, const Vec3& u) {
    return State{x.x, x.y, x.z, v.x, v.y, v.z, chi, u.x, u.y, u.z};
  };
  auto marked_of = [](const State& s) { return Vec3{s[7], s[8], s[9]}; };
  auto rhs = [&](const State& s, State& ds, double) {
    const Vec3 x{s[0], s[1], s[2]}, v{s[3], s[4], s[5]};
    const SmoothAcceleration a = smooth_disk_acceleration(surface, x, v, o, marked_of(s));
    ds = {v.x, v.y, v.z, a.acceleration.x, a.acceleration.y, a.acceleration.z, a.holonomy_rate,
          a.marked_rate.x, a.marked_rate.y, a.marked_rate.z};
  };
  auto project = [&](State& s) {
    if (!o.project) return;
    const Vec3 x = surface.closest_point(Vec3{s[0], s[1], s[2]});
    const Vec3 n = surface.normal(x);
    Vec3 v{s[3], s[4], s[5]};
    v -= dot(v, n) * n;
    if (o.keep_energy) {
      // m |v|^2 / 2 - m g . x constant (docs/model.md section 6).
      const double target2 = speed2_0 + 2 * dot(o.gravity, x - x0);
      const double now = norm(v);
      if (target2 > 0 && now > 0) v *= std::sqrt(target2) / now;
    }
    Vec3 u = marked_of(s);
    u -= dot(u, n) * n;  // the marked radius: tangent and of unit length
    if (norm(u) > 0) u = normalized(u);
    s = pack(x, v, s[6], u);
  };

  if (!is_finite(o.marked) || !std::isfinite(o.spin_rate))
    throw InputError("smooth disk: the marked radius and the spin rate must be finite");
  Vec3 u0 = o.marked - dot(o.marked, n0) * n0;
  if (norm(u0) > 0) u0 = normalized(u0);
  SmoothTrajectory out;
  State s = pack(x0, v0, 0.0, u0);
  auto emit = [&](double t) {
    out.samples.push_back({t, Vec3{s[0], s[1], s[2]}, Vec3{s[3], s[4], s[5]}, s[6], marked_of(s)});
  };
  emit(0.0);
  if (T == 0) return out;

  odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<State>, ErrorChecker> stepper(
      ErrorChecker(o.abs_tolerance, o.rel_tolerance, o.control_holonomy_error));
  odeint::runge_kutta_dopri5<State> plain;
  double t = 0;
  double dt = std::min(o.initial_dt, T);
  const double sample_dt = o.sample_dt > 0 ? o.sample_dt : T;
  long long k = 1;
  // Guards a step size collapse (a singular point such as the cone's apex).
  constexpr long long kMaxRejectsInARow = 200;
  while (t < T) {
    double t_next = std::min(T, double(k) * sample_dt);
    if (T - t_next <= 1e-12 * T) t_next = T;  // k dt = T up to rounding: one last sample, at T
    while (t < t_next) {
      const bool landing = t + dt >= t_next;
      const State before = s;
      const double t_before = t;
      double h = landing ? t_next - t : dt;
      long long rejects = 0;
      for (;;) {
        if (stepper.try_step(rhs, s, t, h) == odeint::success) {
          // t advanced by the tried step, h is the suggested next step. A landing step that
          // was shorter than dt does not shrink the next one.
          if (landing && rejects == 0) {
            t = t_next;
            dt = std::max(dt, h);
          } else {
            dt = h;
          }
          break;
        }
        ++out.rejected_steps;
        if (++rejects > kMaxRejectsInARow || !(h > 0))
          throw InputError("smooth disk: step size collapsed at t = " + std::to_string(t) +
                           " (a singular point of the surface?)");
      }
      ++out.steps;
      if (surface.beyond_boundary(Vec3{s[0], s[1], s[2]})) {
        // Back to the start of the step, then bisect its length with plain steps.
        double lo = 0, hi = t - t_before;
        State good = before;
        for (int it = 0; it < 200 && hi - lo > 1e-12 * (t - t_before); ++it) {
          const double mid = 0.5 * (lo + hi);
          State trial = before;
          plain.do_step(rhs, trial, t_before, mid);
          if (surface.beyond_boundary(Vec3{trial[0], trial[1], trial[2]})) {
            hi = mid;
          } else {
            lo = mid;
            good = trial;
          }
        }
        s = good;
        t = t_before + lo;
        project(s);
        emit(t);
        out.stopped_at_boundary = true;
        return out;
      }
      project(s);
      if (o.on_step) o.on_step(t, Vec3{s[0], s[1], s[2]}, Vec3{s[3], s[4], s[5]});
    }
    emit(t);
    ++k;
  }
  return out;
}

}  // namespace gg
