#include "view/top_path.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/smooth_walk.h"
#include "reconstruction/surface_fields.h"
#include "surfaces/surface.h"

namespace gg::view {
namespace {

class KeepAll final : public WalkSampleSink {
 public:
  KeepAll(const WalkSurface& s, std::vector<PathSample>& out) : s_(s), out_(out) {}
  void on_sample(const WalkSample& sample) override {
    const WalkState& st = sample.state;
    out_.push_back({st.t, s_.position_3d(st), st.face, s_.velocity_3d(st), st.psi, s_.energy(st)});
  }

 private:
  const WalkSurface& s_;
  std::vector<PathSample>& out_;
};

}  // namespace

TopMeshPath top_mesh_path(const TopStudyOptions& o, const TopStudyResult& r) {
  // As run_top_study (studies/top_study.cpp): the icosphere of radius R, the start.
  char spec[64];
  std::snprintf(spec, sizeof spec, "sphere:R=%.17g", r.disk.radius);
  const auto surface = parse_surface(spec);
  GenerateOptions g;
  g.resolution = o.resolution;
  TopMeshPath out{load_soup(generate_mesh(*surface, g), {}, spec), {}};
  const HalfedgeMesh& mesh = out.mesh.mesh;
  Vec3 v0 = r.disk.velocity;
  if (!(norm(v0) > 0.0)) {
    const double st = std::sin(o.top.theta0), ct = std::cos(o.top.theta0);
    v0 = r.start_speed_offset * Vec3{ct * std::cos(o.top.phi0), ct * std::sin(o.top.phi0), -st};
  }
  Vec3 final_position;
  if (o.smooth_geometry) {
    const ReconstructedSurface S = ReconstructedSurface::build(mesh, o.jets);
    SmoothWalkOptions so;
    so.mass = r.disk.mass;
    so.spin_momentum = r.disk.spin_momentum;
    so.axial_inertia = r.disk.axial_inertia;
    so.gravity = Vec3{0, 0, -o.top.gravity};
    so.time = o.time;
    so.sample_dt = r.sample_dt;
    so.control_psi_error = false;
    const SmoothWalkResult w = walk_smooth(S, r.disk.position, v0, so);
    for (const SmoothWalkSample& s : w.samples)
      out.samples.push_back({s.t, s.position, s.face, s.velocity, s.psi, s.energy});
    final_position = w.samples.back().position;
  } else {
    const FieldModel field =
        build_field_model(mesh, o.field, {.reconstruction = nullptr, .jets = o.jets, .reference = surface.get()});
    const DiskParameters disk{r.disk.mass, r.disk.spin_momentum, r.disk.axial_inertia};
    const WalkSurface ws = WalkSurface::build(mesh, field, disk, Vec3{0, 0, -o.top.gravity});
    const WalkState start = start_state(ws, r.disk.position, v0);
    WalkLimits limits;
    limits.max_time = o.time;
    WalkOptions options;
    options.sample_dt = r.sample_dt;
    KeepAll sink(ws, out.samples);
    const WalkResult w = walk(ws, start, limits, options, &sink);
    final_position = ws.position_3d(w.final);
  }
  if (!(norm(final_position - r.mesh_final_position) <= 1e-9 * r.disk.radius))
    throw std::runtime_error("top --html: the walk rerun for the page ended elsewhere than the study's walk");
  return out;
}

}  // namespace gg::view
