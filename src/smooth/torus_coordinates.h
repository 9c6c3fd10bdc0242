// A second, independent form of the smooth-disk ODE (docs/model.md sections 1, 7) on the
// torus ((a + b cos v) cos u, (a + b cos v) sin u, b sin v), for cross-checks of the
// embedded integrator: the ODE in the (u, v) chart with the Christoffel symbols of the
// metric rho^2 du^2 + b^2 dv^2 (rho = a + b cos v),
//   Gamma^u_uv = -b sin v / rho,  Gamma^v_uu = rho sin v / b,
// plus the magnetic term (L K / m) J v in the orthonormal frame e_u = x_u / rho,
// e_v = x_v / b, n = e_u x e_v (J e_u = e_v, J e_v = -e_u), K = cos v / (b rho):
//   u'' = (2 b sin v / rho) u' v' - (L K / m) (b / rho) v' + g . x_u / rho^2,
//   v'' = -(rho sin v / b) u'^2 + (L K / m) (rho / b) u' + g . x_v / b^2.
// Without gravity m rho^2 u' + L sin v is conserved: d(rho^2 u')/dt = -(L/m) cos v v'.
// Integrated by Boost.Odeint's Bulirsch-Stoer stepper (a different method from the
// embedded integrator's Dormand-Prince), abs / rel tolerance 1e-13 by default.
#pragma once

#include <vector>

#include "core/vec.h"
#include "surfaces/analytic_surfaces.h"

namespace gg {

struct TorusChartState {
  double t = 0, u = 0, v = 0, du = 0, dv = 0;  // angles and their time derivatives
};

struct TorusChartOptions {
  double mass = 1.0, spin_momentum = 0.0;
  Vec3 gravity{};
  double abs_tolerance = 1e-13, rel_tolerance = 1e-13;
  double sample_dt = 0.0;  // > 0: samples at its multiples and at T
};

// Samples from t = 0 to T (first the start, last T).
std::vector<TorusChartState> integrate_torus_chart(const Torus& torus, const TorusChartState& start, double T,
                                                   const TorusChartOptions& options);

// m rho^2 u' + L sin v, the conserved angular momentum about the axis (no gravity).
double torus_axial_invariant(const Torus& torus, const TorusChartState& s, double mass, double spin_momentum);

}  // namespace gg
