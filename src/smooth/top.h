// The heavy symmetric top (Lagrange top) and its exact incarnation as a spinning disk on a
// sphere (docs/model.md sections 1 and 7; paper section 2.3). Independent of any mesh.
//
//   LagrangeTop            the top's parameters and initial Euler-angle state
//   top_quadrature()       the classical quadrature of u'^2 = f(u), u = cos(theta)
//   integrate_top_euler()  rigid-body integration of the Euler-angle Lagrangian
//   top_as_disk()          the disk on the sphere R = I1/(M l), m = M^2 l^2 / I1, L = I3 w3
//   integrate_disk_on_sphere()  the smooth disk ODE m D_t v = L K J v + m g_tan in 3D
//   top_motion_from_samples()   turning points of a sampled theta(t) (for the mesh walk)
//
// Conventions: theta = angle of the symmetry axis e (pivot -> centre of mass) from +z (up),
// phi its azimuth, gravity -g z. omega3 = psi' + phi' cos(theta) is the spin about e,
// conserved. The Lagrangian (Goldstein ch. 5):
//   T = I1/2 (theta'^2 + phi'^2 sin^2 theta) + I3/2 omega3^2,  V = M g l cos(theta).
#pragma once

#include <vector>

#include "core/vec.h"

namespace gg {

// A heavy symmetric top: moments about the pivot, mass, pivot-to-CoM distance, gravity,
// spin, and the initial axis state (docs/model.md section 1).
struct LagrangeTop {
  double I1 = 1.0;      // transverse moment of inertia about the pivot
  double I3 = 1.0;      // axial moment of inertia
  double mass = 1.0;    // M
  double length = 1.0;  // l, pivot to centre of mass
  double gravity = 1.0; // g (downwards, -z)
  double omega3 = 1.0;  // spin about the axis (conserved)
  double theta0 = 0.5;  // initial polar angle of the axis
  double phi0 = 0.0;    // initial azimuth
  double phidot0 = 0.0; // initial precession rate
  double thetadot0 = 0.0;

  // Conserved: p_phi = I1 phi' sin^2 theta + I3 omega3 cos theta; p_psi = I3 omega3.
  double p_phi() const;
  // Conserved energy I1/2 (theta'^2 + phi'^2 sin^2 theta) + M g l cos theta (without the
  // constant spin energy I3 omega3^2 / 2).
  double energy() const;
  // Throws InputError naming the first bad parameter (non-positive or non-finite moments,
  // mass, length; negative gravity; theta0 not in (0, pi); a state that reaches the
  // vertical theta = 0 or pi, where the Euler angles are singular).
  void validate() const;
};

// The four numbers that describe the nutation and the precession.
struct TopMotionSummary {
  double theta_min = 0.0;
  double theta_max = 0.0;
  double nutation_period = 0.0;       // time between two successive theta maxima
  double mean_precession_rate = 0.0;  // Delta phi per nutation period / period
};

// Classical quadrature (Goldstein ch. 5): f(u) = (1-u^2)(alpha - beta u) - (b - a u)^2,
// a = I3 w3 / I1, b = p_phi / I1, beta = 2 M g l / I1, alpha = 2 E / I1.
struct TopQuadrature {
  double u1 = 0.0, u2 = 0.0, u3 = 0.0;  // roots of f: -1 <= u1 <= u2 <= 1 < u3 (u3 inf if g = 0)
  double precession_per_period = 0.0;   // Delta phi over one nutation period
  TopMotionSummary summary;             // theta_min = acos(u2), theta_max = acos(u1)
};
// Throws InputError for an invalid top or a steady precession (u1 = u2: no nutation).
TopQuadrature top_quadrature(const LagrangeTop& top);

// Rigid-body state in Euler angles (psi omitted: it does not enter the axis motion).
struct TopEulerState {
  double t = 0.0;
  double theta = 0.0, phi = 0.0, thetadot = 0.0;
  double phidot = 0.0;  // from the conserved p_phi
};
// The symmetry axis unit vector of an Euler state.
Vec3 top_axis(double theta, double phi);

struct TopIntegrationOptions {
  double rtol = 1e-13;  // Boost.Odeint runge_kutta_fehlberg78, abs and rel tolerance
  double sample_dt = 0.0;  // > 0: samples at every multiple of sample_dt
};
struct TopEulerResult {
  std::vector<TopEulerState> samples;  // t = 0, multiples of sample_dt, and t_end
  // Turning points theta' = 0, located to ~1e-14 by Newton on the integrated state.
  std::vector<TopEulerState> theta_maxima, theta_minima;
  TopMotionSummary summary;  // from the turning points (needs >= 2 maxima)
  double max_energy_error = 0.0, max_p_phi_error = 0.0;  // relative drifts at the samples
};
// theta'' = phi'^2 sin cos - (I3 w3 / I1) phi' sin + (M g l / I1) sin, phi' from p_phi.
// Valid while theta stays away from 0 and pi (validate() checks the bounds).
TopEulerResult integrate_top_euler(const LagrangeTop& top, double t_end,
                                   const TopIntegrationOptions& options = {});

// theta(t), phi(t) from the quadrature alone (no ODE): along u = u1 + (u2-u1) sin^2 s,
// t(s) = integral of 2 ds / sqrt(f / ((u-u1)(u2-u))) and phi(s) likewise, by Gauss-Legendre
// per step of s; points_per_period points per nutation period (non-uniform in t), up to
// the first point past t_end. thetadot is NaN (not computed). Throws InputError as
// top_quadrature does, or for t_end < 0 or fewer than 4 points per period.
std::vector<TopEulerState> top_quadrature_track(const LagrangeTop& top, double t_end, int points_per_period);

// The disk on a sphere that is the top (docs/model.md section 1).
struct TopDisk {
  double radius = 1.0;         // R = I1 / (M l)
  double mass = 1.0;           // m = M^2 l^2 / I1
  double spin_momentum = 0.0;  // L = I3 omega3 (normal n = x / R outward)
  double axial_inertia = 1.0;  // I3
  double gravity = 1.0;        // g, potential m g z
  Vec3 position, velocity;     // x = R e, v = R e' at t = 0
};
TopDisk top_as_disk(const LagrangeTop& top);

struct DiskSphereSample {
  double t = 0.0;
  Vec3 position, velocity;
};
// m D_t v = L K J v + m g_tan on the sphere |x| = R, K = 1 / R^2, J v = n x v: the embedded
// ODE a = -|v|^2 x / R^2 + (L / (m R^2)) n x v + g_tan, projected back onto the sphere
// after every accepted step. Samples at t = 0, every multiple of sample_dt, and t_end.
std::vector<DiskSphereSample> integrate_disk_on_sphere(const TopDisk& disk, double t_end,
                                                       const TopIntegrationOptions& options = {});

// Turning points of a sampled theta(t) (samples in increasing t; phi unwrapped by the
// caller or here, see below): local extrema of theta refined by a parabola through 3
// samples; theta_min / theta_max = mean of the refined minima / maxima, period = mean
// spacing of the maxima, precession = (phi at last max - phi at first max) / time between.
// phi is unwrapped here (jumps > pi between samples removed). Throws InputError with
// fewer than 2 maxima and 1 minimum.
struct SampledTurningPoints {
  std::vector<double> t_max, theta_max, phi_max;
  std::vector<double> t_min, theta_min;
  TopMotionSummary summary;
};
SampledTurningPoints top_motion_from_samples(const std::vector<double>& t, const std::vector<double>& theta,
                                             const std::vector<double>& phi);

}  // namespace gg
