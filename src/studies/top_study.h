// Lagrange's top from a mesh (docs/model.md section 1, "Lagrange's top"): the heavy symmetric top mapped
// to the spinning disk on an icosphere of radius R = I1 / (M l), walked with gravity on
// the mesh, its nutation and precession read off the sampled path (turning points of
// theta = angle of the disk centre from +z), beside the rigid-body integration and the
// classical quadrature of the smooth top (src/smooth/top.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"
#include "geometry/field_model.h"
#include "io/path_export.h"
#include "reconstruction/jets.h"
#include "smooth/top.h"

namespace gg {

struct TopStudyOptions {
  LagrangeTop top;
  double time = 0.0;        // simulated time T (> 0)
  int resolution = 5;       // icosphere level
  FieldModelKind field = FieldModelKind::face;
  // false: the exact walk on the icosphere mesh; true: the smooth disk on the mesh's
  // reconstructed surface (reconstruction/smooth_walk.h, jets of `jets`). The "mesh"
  // summary and track then describe that smooth walk.
  bool smooth_geometry = false;
  JetOptions jets;
  double samples_per_period = 400.0;  // sample_dt = nutation period (quadrature) / this
  // true: TopStudyResult::path keeps every sample of the walk (face crossings too), with
  // face, velocity, psi and energy: the path `top --html` draws.
  bool keep_path = false;
};

// theta(t), phi(t) of one of the three descriptions; phi unwrapped.
struct TopTrack {
  std::vector<double> t, theta, phi;
};

struct TopStudyResult {
  TopDisk disk;              // the disk the top maps to
  TopQuadrature quadrature;
  TopMotionSummary rigid_body, mesh;
  TopTrack rigid_body_track, mesh_track, quadrature_track;
  Vec3 mesh_final_position;  // the disk centre at the end of the walk
  std::uint64_t faces = 0, crossings = 0, vertex_events = 0;
  long long smooth_steps = 0;  // --geometry smooth: accepted integrator steps
  std::string stop_reason;
  double sample_dt = 0.0;
  double start_speed_offset = 0.0;  // > 0: the speed given to a start at rest (see .cpp)
  double max_relative_energy_error = 0.0;  // of the mesh walk, at the samples
  std::vector<PathSample> path;  // with options.keep_path: every sample of the walk
};

// Throws InputError for an invalid top (LagrangeTop::validate), a non-positive time, a
// steady precession, or a walk too short for two theta maxima; UsageError for a
// resolution outside the icosphere levels.
TopStudyResult run_top_study(const TopStudyOptions& options);

}  // namespace gg
