// The smooth-disk ODE in the torus's (u, v) chart (docs/model.md section 7): see the header.
#include "smooth/torus_coordinates.h"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "core/error.h"

namespace gg {

namespace odeint = boost::numeric::odeint;

double torus_axial_invariant(const Torus& torus, const TorusChartState& s, double mass, double L) {
  const double rho = torus.a() + torus.b() * std::cos(s.v);
  return mass * rho * rho * s.du + L * std::sin(s.v);
}

std::vector<TorusChartState> integrate_torus_chart(const Torus& torus, const TorusChartState& start, double T,
                                                   const TorusChartOptions& o) {
  if (!(o.mass > 0) || !std::isfinite(o.mass)) throw InputError("torus chart: mass must be positive");
  if (!(T >= 0) || !std::isfinite(T)) throw InputError("torus chart: time must be non-negative and finite");
  const double a = torus.a(), b = torus.b();
  using State = std::array<double, 4>;  // u, v, u', v'
  auto rhs = [&](const State& s, State& ds, double) {
    const double u = s[0], v = s[1], du = s[2], dv = s[3];
    const double sv = std::sin(v), cv = std::cos(v);
    const double rho = a + b * cv;
    const double lorentz = o.spin_momentum * (cv / (b * rho)) / o.mass;  // L K / m
    const Vec3 xu = torus.point_du(u, v), xv = torus.point_dv(u, v);
    ds[0] = du;
    ds[1] = dv;
    ds[2] = 2 * b * sv / rho * du * dv - lorentz * (b / rho) * dv + dot(o.gravity, xu) / (rho * rho);
    ds[3] = -rho * sv / b * du * du + lorentz * (rho / b) * du + dot(o.gravity, xv) / (b * b);
  };
  std::vector<double> times;
  const double dt = o.sample_dt > 0 ? o.sample_dt : T;
  // Multiples of dt below T (one equal to T up to rounding counts as T), then T.
  for (long long k = 0; dt > 0 && double(k) * dt < T * (1 - 1e-12); ++k) times.push_back(double(k) * dt);
  times.push_back(T);
  std::vector<TorusChartState> out;
  State s{start.u, start.v, start.du, start.dv};
  if (T == 0) return {TorusChartState{0, s[0], s[1], s[2], s[3]}};
  odeint::bulirsch_stoer<State> stepper(o.abs_tolerance, o.rel_tolerance);
  odeint::integrate_times(stepper, rhs, s, times.begin(), times.end(), 1e-3,
                          [&](const State& x, double t) { out.push_back({t, x[0], x[1], x[2], x[3]}); });
  return out;
}

}  // namespace gg
