// The spinning disk on the reconstructed surface S_h of a mesh (`--geometry smooth`,
// docs/model.md "The reconstructed surface"): the smooth integrator of
// smooth/surface_integrator.h run on S_h, reported in the walk's terms so that simulate and
// top give the same fields for both geometries:
//   - face: the face of the chart point under the disk (S_h is blended face by face);
//   - crossings: how often that face changed between accepted steps (a step is much
//     shorter than a face at the integrator's tolerance, so this counts the crossings of
//     the path up to a pair skipped within one step);
//   - psi: the marked radius's angle in the current face's frame (its first edge,
//     projected onto S_h's tangent plane), as on the mesh: psi0 + omega_a t plus the
//     parallel transport, i.e. psi0 + omega_a t + chi(t) + arg_f(v(t)) - arg_f0(v0), chi the
//     integrator's angle from the velocity to the transported radius;
//   - stop_reason: "time_limit" at T, "boundary" where the path reaches the edge of S_h (a mesh
//     with boundary; the only boundary policy of the smooth walk is stop).
#pragma once

#include <string>
#include <vector>

#include "core/vec.h"
#include "reconstruction/reconstructed_surface.h"

namespace gg {

struct SmoothWalkOptions {
  double mass = 1, spin_momentum = 0, axial_inertia = 1;
  Vec3 gravity{};
  double time = 0;       // T > 0
  double sample_dt = 0;  // > 0: a sample at every multiple; else only start and end
  double psi0 = 0;
  // false: psi is not error-controlled (SmoothDiskOptions::control_holonomy_error); for
  // paths whose speed passes through zero (cusped tops).
  bool control_psi_error = true;
};

struct SmoothWalkSample {
  double t = 0;
  Vec3 position, velocity;
  Index face = kInvalidIndex;
  double psi = 0, energy = 0;
};

struct SmoothWalkResult {
  std::vector<SmoothWalkSample> samples;  // start first, end last
  std::string stop_reason;                // "time_limit" | "boundary" (as the mesh walk)
  unsigned long long crossings = 0, boundary_events = 0;
  long long steps = 0, rejected_steps = 0;
  double energy_initial = 0, energy_final = 0, max_relative_energy_error = 0;
  double holonomy = 0;  // chi(T): transport rotation relative to the velocity's turning
};

// Throws InputError for bad parameters (as integrate_smooth_disk) or a start velocity
// with no part tangent to S_h.
SmoothWalkResult walk_smooth(const ReconstructedSurface& surface, const Vec3& position, const Vec3& velocity,
                             const SmoothWalkOptions& options);

}  // namespace gg
