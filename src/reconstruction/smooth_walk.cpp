// The disk on S_h in the walk's terms: see smooth_walk.h.
#include "reconstruction/smooth_walk.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "smooth/surface_integrator.h"

namespace gg {

SmoothWalkResult walk_smooth(const ReconstructedSurface& surface, const Vec3& position, const Vec3& velocity,
                             const SmoothWalkOptions& o) {
  if (!(o.time > 0) || !std::isfinite(o.time)) throw InputError("--time must be positive and finite");
  if (!(o.axial_inertia > 0) || !std::isfinite(o.axial_inertia))
    throw InputError("--axial-inertia must be positive and finite");
  const ReconstructedSurface& S = surface;
  // Start on S_h, velocity projected onto its tangent plane with its length kept.
  const Vec3 x0 = S.closest_point(position);
  const Vec3 n0 = S.normal(x0);
  Vec3 v0 = velocity - dot(velocity, n0) * n0;
  if (!(norm(v0) > 0)) throw InputError("--velocity has no part tangent to the reconstructed surface at the start");
  v0 = v0 * (norm(velocity) / norm(v0));

  auto face_at = [&](const Vec3& x) { return S.locate(x).face; };
  // The face frame's x-axis at a point of S_h in face f: the first edge of f projected.
  auto edge_axis = [&](Index f, const Vec3& n) {
    const PatchPoint a = S.evaluate(f, 0, 0), b = S.evaluate(f, 1, 0);
    const Vec3 e = b.X - a.X;
    return normalized(e - dot(e, n) * n);
  };
  auto arg_in_face = [&](Index f, const Vec3& x, const Vec3& w) {
    const Vec3 n = S.normal(S.closest_point(x));
    const Vec3 ex = edge_axis(f, n), ey = cross(n, ex);
    return std::atan2(dot(w, ey), dot(w, ex));
  };
  const double omega_a = o.spin_momentum / o.axial_inertia;
  const Index f0 = face_at(x0);
  const double arg0 = arg_in_face(f0, x0, v0);
  auto energy = [&](const Vec3& x, const Vec3& v) { return 0.5 * o.mass * norm2(v) - o.mass * dot(o.gravity, x); };

  SmoothWalkResult r;
  SmoothDiskOptions so;
  so.mass = o.mass;
  so.spin_momentum = o.spin_momentum;
  so.gravity = o.gravity;
  so.sample_dt = o.sample_dt;
  so.control_holonomy_error = o.control_psi_error;
  Index current = f0;
  so.on_step = [&](double, const Vec3& x, const Vec3&) {
    const Index f = face_at(x);
    if (f != current) ++r.crossings, current = f;
  };
  const SmoothTrajectory tr = integrate_smooth_disk(S, x0, v0, o.time, so);
  r.steps = tr.steps;
  r.rejected_steps = tr.rejected_steps;
  r.stop_reason = tr.stopped_at_boundary ? "boundary" : "time_limit";
  r.boundary_events = tr.stopped_at_boundary ? 1 : 0;
  r.energy_initial = energy(x0, v0);
  const double scale = std::max(std::abs(r.energy_initial), 0.5 * o.mass * norm2(v0));
  for (const SmoothSample& s : tr.samples) {
    SmoothWalkSample w;
    w.t = s.t;
    w.position = s.position;
    w.velocity = s.velocity;
    w.face = face_at(s.position);
    w.psi = o.psi0 + omega_a * s.t + s.holonomy + arg_in_face(w.face, s.position, s.velocity) - arg0;
    w.energy = energy(s.position, s.velocity);
    r.max_relative_energy_error = std::max(r.max_relative_energy_error, std::abs(w.energy - r.energy_initial) / scale);
    r.samples.push_back(w);
  }
  r.energy_final = r.samples.back().energy;
  r.holonomy = tr.samples.back().holonomy;
  return r;
}

}  // namespace gg
