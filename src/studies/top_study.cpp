// Lagrange's top from a mesh (docs/model.md section 1, "Lagrange's top").
#include "studies/top_study.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>

#include "core/error.h"
#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "mesh/load.h"
#include "reconstruction/smooth_walk.h"
#include "reconstruction/surface_fields.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

// Most samples per track run_top_study accepts.
constexpr double kMaxTopSamples = 1e6;

// A lower bound for a message: the shortest of %.6g .. %.17g that is not below x, so that
// giving the printed value passes the check it names.
std::string message_bound(double x) {
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (std::strtod(buf, nullptr) >= x) break;
  }
  return buf;
}


// Collects theta, phi of the disk centre at the walk's regular samples (start and every
// multiple of sample_dt; crossing samples are left out so the spacing stays uniform).
class TopTrackSink final : public WalkSampleSink {
 public:
  // path: null, or where every sample goes (TopStudyOptions::keep_path).
  TopTrackSink(const WalkSurface& surface, TopTrack& track, std::vector<PathSample>* path)
      : surface_(surface), track_(track), path_(path) {}
  void on_sample(const WalkSample& sample) override {
    const double e = surface_.energy(sample);
    if (path_) {
      const WalkState& st = sample.state;
      path_->push_back({st.t, surface_.position_3d(st), st.face, surface_.velocity_3d(st), st.psi, e});
    }
    if (sample.kind == SampleKind::start) {
      energy0_ = e;
      scale_ = std::max(std::abs(e), 0.5 * surface_.disk().mass * std::norm(sample.state.velocity));
    }
    max_error_ = std::max(max_error_, std::abs(e - energy0_) / scale_);
    if (sample.kind != SampleKind::start && sample.kind != SampleKind::interval) return;
    const Vec3 x = surface_.position_3d(sample.state);
    track_.t.push_back(sample.state.t);
    track_.theta.push_back(angle_between(x, Vec3{0, 0, 1}));  // from +z
    track_.phi.push_back(std::atan2(x.y, x.x));
    last_position_ = x;
  }
  double max_relative_energy_error() const { return max_error_; }

 private:
  const WalkSurface& surface_;
  TopTrack& track_;
  std::vector<PathSample>* path_;
  double energy0_ = 0.0, scale_ = 1.0, max_error_ = 0.0;
  Vec3 last_position_;
};

void unwrap(std::vector<double>& phi) {
  for (std::size_t i = 1; i < phi.size(); ++i) {
    double d = phi[i] - phi[i - 1];
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    phi[i] = phi[i - 1] + d;
  }
}

}  // namespace

TopStudyResult run_top_study(const TopStudyOptions& o) {
  o.top.validate();
  if (!std::isfinite(o.time) || o.time <= 0.0) throw InputError("top: --time must be positive and finite");
  if (!std::isfinite(o.samples_per_period) || o.samples_per_period < 8.0)
    throw InputError("top: --samples-per-period must be a finite number >= 8 (at least 8 samples per nutation "
                     "period), got " + message_number(o.samples_per_period));
  TopStudyResult r;
  r.quadrature = top_quadrature(o.top);  // throws for a steady precession
  const double T = r.quadrature.summary.nutation_period;
  r.sample_dt = T / o.samples_per_period;
  // The three tracks keep every sample (about 150 bytes each): refuse more than
  // kMaxTopSamples (about 150 MB, seconds of work), which --time 1e300 or
  // --samples-per-period 1e12 would otherwise turn into an endless run.
  if (!(o.time / r.sample_dt <= kMaxTopSamples))
    throw InputError("top: --time " + message_number(o.time) + " at " + message_number(o.samples_per_period) +
                     " samples per nutation period (period " + message_number(T) + ") asks for " +
                     message_number(o.time / r.sample_dt) + " samples, more than 1e6; choose a shorter --time or "
                     "fewer --samples-per-period");
  // Two theta maxima (a period and a precession) need two nutation periods of time.
  if (o.time < 2.0 * T)
    throw InputError("top: --time " + message_number(o.time) + " is shorter than two nutation periods (period " +
                     message_number(T) + " from the quadrature); give --time >= " + message_bound(2.0 * T));

  // Rigid body and the quadrature's own theta(t), phi(t).
  const TopEulerResult rigid = integrate_top_euler(o.top, o.time, {1e-13, r.sample_dt});
  r.rigid_body = rigid.summary;
  for (const auto& s : rigid.samples) {
    r.rigid_body_track.t.push_back(s.t);
    r.rigid_body_track.theta.push_back(s.theta);
    r.rigid_body_track.phi.push_back(s.phi);
  }
  for (const auto& s : top_quadrature_track(o.top, o.time, static_cast<int>(std::ceil(o.samples_per_period)))) {
    if (s.t > o.time) break;
    r.quadrature_track.t.push_back(s.t);
    r.quadrature_track.theta.push_back(s.theta);
    r.quadrature_track.phi.push_back(s.phi);
  }

  // The disk on the icosphere of radius R (docs/model.md section 1), outward normal, L = I3 w3.
  r.disk = top_as_disk(o.top);
  char spec[64];
  std::snprintf(spec, sizeof spec, "sphere:R=%.17g", r.disk.radius);
  const auto surface = parse_surface(spec);
  GenerateOptions g;
  g.resolution = o.resolution;
  const LoadedMesh m = load_soup(generate_mesh(*surface, g), {}, spec);
  r.faces = m.mesh.num_faces();
  Vec3 v0 = r.disk.velocity;
  if (!(norm(v0) > 0.0)) {
    // A top released at rest (cusps) gives the disk zero velocity, which the walk refuses.
    // Start it instead with a speed 1e-9 sqrt(g R) downhill (along +e_theta): the energy
    // changes by a relative ~1e-18, far below the mesh's O(h^2) effects.
    const double st = std::sin(o.top.theta0), ct = std::cos(o.top.theta0);
    const Vec3 e_theta{ct * std::cos(o.top.phi0), ct * std::sin(o.top.phi0), -st};
    r.start_speed_offset = 1e-9 * std::sqrt(std::max(o.top.gravity, 1e-300) * r.disk.radius);
    v0 = r.start_speed_offset * e_theta;
  }
  if (o.smooth_geometry) {
    const ReconstructedSurface S = ReconstructedSurface::build(m.mesh, o.jets);
    SmoothWalkOptions so;
    so.mass = r.disk.mass;
    so.spin_momentum = r.disk.spin_momentum;
    so.axial_inertia = r.disk.axial_inertia;
    so.gravity = Vec3{0, 0, -o.top.gravity};
    so.time = o.time;
    so.sample_dt = r.sample_dt;
    so.control_psi_error = false;  // psi is not reported; the speed of a cusped top passes through 0
    const SmoothWalkResult w = walk_smooth(S, r.disk.position, v0, so);
    for (const SmoothWalkSample& s : w.samples) {
      if (o.keep_path) r.path.push_back({s.t, s.position, s.face, s.velocity, s.psi, s.energy});
      r.mesh_track.t.push_back(s.t);
      r.mesh_track.theta.push_back(angle_between(s.position, Vec3{0, 0, 1}));
      r.mesh_track.phi.push_back(std::atan2(s.position.y, s.position.x));
    }
    r.crossings = w.crossings;
    r.smooth_steps = w.steps;
    r.stop_reason = w.stop_reason;
    r.mesh_final_position = w.samples.back().position;
    r.max_relative_energy_error = w.max_relative_energy_error;
    r.mesh = top_motion_from_samples(r.mesh_track.t, r.mesh_track.theta, r.mesh_track.phi).summary;
    unwrap(r.mesh_track.phi);
    return r;
  }
  const FieldModel field = build_field_model(m.mesh, o.field, {.reconstruction = nullptr, .jets = o.jets,
                                                               .reference = surface.get()});
  const DiskParameters disk{r.disk.mass, r.disk.spin_momentum, r.disk.axial_inertia};
  const WalkSurface walk_surface = WalkSurface::build(m.mesh, field, disk, Vec3{0, 0, -o.top.gravity});
  const WalkState start = start_state(walk_surface, r.disk.position, v0);
  WalkLimits limits;
  limits.max_time = o.time;
  WalkOptions options;
  options.sample_dt = r.sample_dt;
  TopTrackSink sink(walk_surface, r.mesh_track, o.keep_path ? &r.path : nullptr);
  const WalkResult w = walk(walk_surface, start, limits, options, &sink);
  r.crossings = w.crossings;
  r.vertex_events = w.vertex_events;
  r.stop_reason = to_string(w.stop_reason);
  r.mesh_final_position = walk_surface.position_3d(w.final);
  r.max_relative_energy_error = sink.max_relative_energy_error();
  if (w.stop_reason != StopReason::time_limit)
    throw InputError(std::string("top: the mesh walk stopped early (") + r.stop_reason + ") at t = " +
                     std::to_string(w.final.t));
  r.mesh = top_motion_from_samples(r.mesh_track.t, r.mesh_track.theta, r.mesh_track.phi).summary;
  unwrap(r.mesh_track.phi);
  return r;
}

}  // namespace gg
