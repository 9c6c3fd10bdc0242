// The smooth spinning disk on an analytic surface (docs/model.md sections 1 and 7): the ODE
// m D_t v = L K J v + m g_tangential as a constrained ODE embedded in R^3,
//   x' = v,
//   v' = -II(v, v) n + (L K / m) n x v + (g - (g . n) n),
// (the first term keeps the path on the surface: n . x' = 0 differentiated along the
// path gives a . n = -v . S v, Surface::second_fundamental_form), integrated by
// Boost.Odeint's controlled Dormand-Prince 5(4) stepper, each accepted step followed by
// a projection back onto the surface (x <- closest_point(x), v <- tangent part of v,
// rescaled to the speed energy conservation prescribes). n, K and S are evaluated at
// closest_point(x), so the field extends off the surface along its normals.
//
// A patch (plane, cylinder, saddle, cone, catenoid) is integrated on the whole surface
// it is cut from; leaving the patch is not an event. The cone's apex is singular. A
// surface that ends (the reconstructed surface of a mesh with boundary:
// Surface::beyond_boundary) stops the path where it reaches the edge: the step that
// crossed is bisected (fixed Dormand-Prince steps from its start) to the last time still
// on the surface, within 1e-12 of the step, and SmoothTrajectory::stopped_at_boundary is set.
//
// Spin holonomy (comparable with the walk's, see studies/compare.h): the angle chi from
// the velocity direction to the parallel-transported marked radius of the disk, minus
// its initial value. A parallel-transported vector does not turn; the velocity turns at
// the rate (D_t v . J v) / |v|^2, so chi' = -(L K / m) - (g . (n x v)) / |v|^2 (the
// geodesic curvature of the path times -|v|). It is the 7th component of the ODE.
#pragma once

#include <functional>
#include <vector>

#include "core/vec.h"
#include "surfaces/surface.h"

namespace gg {

struct SmoothDiskOptions {
  double mass = 1.0;           // m
  double spin_momentum = 0.0;  // L (docs/model.md section 1)
  Vec3 gravity{};              // g; potential -m g . x
  // Error control of the stepper per step: |err_i| <= abs + rel * |x_i| (Odeint's
  // default weighting of state and derivative). 1e-12 / 1e-12 is below the 1e-10 the
  // contract asks for and far from double rounding (~1e-16 per step).
  double abs_tolerance = 1e-12;
  double rel_tolerance = 1e-12;
  double initial_dt = 1e-3;
  // false: chi is left out of the error control (it is then only as accurate as the steps
  // the path needs). Needed where the speed passes through zero (a cusped top): the
  // velocity's direction, and so chi, turns by pi in no time there.
  bool control_holonomy_error = true;
  // > 0: a sample at every multiple of sample_dt in [0, T], and at T. The stepper lands
  // exactly on each sample time (steps clamped to it), so samples carry the full
  // accuracy of the stepper (no interpolation error of a dense-output polynomial).
  double sample_dt = 0.0;
  bool project = true;      // project onto the surface after each accepted step
  // The marked radius of the disk: a unit tangent vector at the start (projected onto the
  // tangent plane and normalised; zero: not carried), carried along the path by
  // D_t u = omega_a J u, i.e. u' = omega_a n x u - (u . S v) n (docs/model.md section 8),
  // with omega_a = spin_rate (L / I_a).
  Vec3 marked{};
  double spin_rate = 0.0;
  // Called after every accepted (and projected) step with (t, x, v); may be empty.
  std::function<void(double, const Vec3&, const Vec3&)> on_step;
  bool keep_energy = true;  // rescale |v| to sqrt(|v0|^2 + 2 g . (x - x0)) when projecting
};

struct SmoothSample {
  double t = 0;
  Vec3 position, velocity;
  double holonomy = 0;  // chi(t) - chi(0), radians, unwrapped (see above)
  Vec3 marked;          // the marked radius (zero unless SmoothDiskOptions::marked)
};

struct SmoothTrajectory {
  std::vector<SmoothSample> samples;  // t = 0 first, T (or the boundary stop) last
  bool stopped_at_boundary = false;
  long long steps = 0;                // accepted steps
  long long rejected_steps = 0;
};

// Integrates from (x0, v0) over [0, T]. x0 is first projected onto the surface and v0
// onto its tangent plane. Throws InputError for a non-finite or zero tangent velocity,
// non-positive mass, negative or non-finite T, or bad tolerances.
SmoothTrajectory integrate_smooth_disk(const Surface& surface, const Vec3& x0, const Vec3& v0, double T,
                                       const SmoothDiskOptions& options);

// The right-hand side (a, chi') at a state, for tests: a = v' of the ODE above.
struct SmoothAcceleration {
  Vec3 acceleration;
  double holonomy_rate;
  Vec3 marked_rate;  // u' for the marked radius u passed in (zero if none)
};
SmoothAcceleration smooth_disk_acceleration(const Surface& surface, const Vec3& x, const Vec3& v,
                                            const SmoothDiskOptions& options, const Vec3& marked = {});

}  // namespace gg
