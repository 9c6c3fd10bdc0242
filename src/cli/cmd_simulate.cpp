// gyrogauss simulate MESH --position X,Y,Z --velocity X,Y,Z --mass M --spin-momentum L
//     [--axial-inertia IA] [--gravity X,Y,Z] [--field face|linear|vertex|galerkin|jet|exact]
//     [--reference SURFACE] [--geometry mesh|smooth] [--jet-degree D]
//     (--time T | --crossings N) [--boundary stop|reflect] [--sample-dt DT]
//     [-o PATH.csv|PATH.vtk|PATH.ply] [--html VIEW.html] [--json]
// The spinning disk walking across the mesh (docs/model.md, "The walk"), or with
// --geometry smooth on the mesh's reconstructed surface (docs/model.md, "The
// reconstructed surface").
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "cli/command.h"
#include "cli/common.h"
#include "core/error.h"
#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "mesh/mesh_info.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/smooth_walk.h"
#include "reconstruction/surface_fields.h"
#include "surfaces/surface.h"
#include "view/path_output.h"

namespace gg::cli {
namespace {

// A start point farther from the mesh than this many bounding-box diagonals is refused:
// its closest point is then meaningless as a "point near the mesh" (CLI.md).
constexpr double kMaxStartDistanceInDiagonals = 10.0;

struct SimulateArgs {
  MeshArgs mesh;
  std::string position, velocity, gravity, field = "face", boundary = "stop", output, html;
  std::string reference, geometry = "mesh";
  JetArgs jet;
  double mass = std::numeric_limits<double>::quiet_NaN();
  double spin_momentum = std::numeric_limits<double>::quiet_NaN();
  double axial_inertia = 1.0;
  std::optional<double> time;
  std::optional<long long> crossings;
  std::optional<double> sample_dt;
  bool json = false;
};

// Collects what the report needs from the walk's samples: energy error, CSV rows,
// progress on a terminal.
class SimulateSink final : public WalkSampleSink {
 public:
  SimulateSink(const WalkSurface& s, std::FILE* csv, bool progress, double t_end, std::uint64_t n_end)
      : surface_(s), csv_(csv), progress_(progress), t_end_(t_end), n_end_(n_end),
        started_(std::chrono::steady_clock::now()), last_(started_) {}

  void on_sample(const WalkSample& sample) override {
    const WalkState& st = sample.state;
    const double e = surface_.energy(st);
    if (sample.kind == SampleKind::start) {
      energy_initial_ = e;
      // The scale of the relative energy error: the larger of |E0| and the initial
      // kinetic energy (never zero: the speed is positive), so a potential offset that
      // makes E0 ~ 0 does not blow the ratio up.
      scale_ = std::max(std::abs(e), 0.5 * surface_.disk().mass * std::norm(st.velocity));
    }
    max_rel_error_ = std::max(max_rel_error_, std::abs(e - energy_initial_) / scale_);
    if (sample.kind == SampleKind::crossing || sample.kind == SampleKind::vertex) ++crossings_;
    if (csv_) {
      const Vec3 x = surface_.position_3d(st), v = surface_.velocity_3d(st);
      std::fprintf(csv_, "%.17g,%.17g,%.17g,%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g\n", st.t, x.x, x.y, x.z,
                   unsigned(st.face), v.x, v.y, v.z, st.psi, e);
    }
    if (progress_ && (++calls_ & 0xffff) == 0) show_progress(st.t, sample.kind == SampleKind::end);
    if (progress_ && sample.kind == SampleKind::end && shown_) std::fprintf(stderr, "\n");
  }

  double energy_initial() const { return energy_initial_; }
  double max_relative_energy_error() const { return max_rel_error_; }

 private:
  void show_progress(double t, bool) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(500) || now - started_ < std::chrono::seconds(1)) return;
    last_ = now;
    shown_ = true;
    double fraction = 0;
    if (std::isfinite(t_end_) && t_end_ > 0) fraction = t / t_end_;
    if (n_end_ != std::numeric_limits<std::uint64_t>::max()) fraction = double(crossings_) / double(n_end_);
    std::fprintf(stderr, "\rsimulate: %5.1f%%  t = %.6g  crossings = %llu", 100.0 * fraction, t,
                 static_cast<unsigned long long>(crossings_));
    std::fflush(stderr);
  }

  const WalkSurface& surface_;
  std::FILE* csv_;
  bool progress_;
  double t_end_;
  std::uint64_t n_end_;
  std::chrono::steady_clock::time_point started_, last_;
  double energy_initial_ = 0, scale_ = 1, max_rel_error_ = 0;
  std::uint64_t crossings_ = 0, calls_ = 0;
  bool shown_ = false;
};

// A number for a message: 3 significant digits.
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

// --geometry smooth: the disk on the reconstructed surface (reconstruction/smooth_walk.h),
// the same report as the mesh walk.
int run_smooth(const SimulateArgs& a, const LoadedMesh& m, const Vec3& position, const Vec3& velocity,
               const Vec3& gravity, const JetOptions& jets, view::PathOutputs& outputs) {
  const MeshInfo info = mesh_info(m.mesh);
  const double diagonal = norm(info.bbox_max - info.bbox_min);
  // A path of more than 1e5 bounding-box diagonals is refused (the smooth integrator runs
  // at ~1e4-1e5 steps per second on S_h: about a minute per 1e3 diagonals).
  const double path = *a.time * std::sqrt(norm2(velocity) + 2.0 * norm(gravity) * diagonal);
  if (!(path <= 1e5 * diagonal))
    throw InputError("--time " + short_number(*a.time) + " is a path of " + short_number(path / diagonal) +
                     " bounding-box diagonals on the smooth surface, more than 1e5; choose a shorter --time");
  if (a.sample_dt && *a.time / *a.sample_dt > 1e7)
    throw InputError("--time / --sample-dt asks for more than 1e7 samples of the smooth path");
  const ReconstructedSurface surface = ReconstructedSurface::build(m.mesh, jets);
  const Vec3 near = surface.closest_point(position);
  if (norm(near - position) > kMaxStartDistanceInDiagonals * diagonal)
    throw InputError("--position " + a.position + " is " + short_number(norm(near - position)) +
                     " from its closest point on the surface, more than " +
                     short_number(kMaxStartDistanceInDiagonals) + " bounding-box diagonals");
  SmoothWalkOptions o;
  o.mass = a.mass;
  o.spin_momentum = a.spin_momentum;
  o.axial_inertia = a.axial_inertia;
  o.gravity = gravity;
  o.time = *a.time;
  o.sample_dt = a.sample_dt ? *a.sample_dt : (a.output.empty() && a.html.empty() ? 0.0 : *a.time / 1000);
  const SmoothWalkResult r = walk_smooth(surface, position, velocity, o);
  if (std::FILE* csv = outputs.open()) {  // -o (.csv, .vtk, .ply) and --html (view/path_output.h)
    for (const SmoothWalkSample& s : r.samples)
      std::fprintf(csv, "%.17g,%.17g,%.17g,%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.t, s.position.x,
                   s.position.y, s.position.z, unsigned(s.face), s.velocity.x, s.velocity.y, s.velocity.z, s.psi,
                   s.energy);
    outputs.finish(m.mesh, a.mesh.path + ": smooth walk", "smooth walk");
  }
  const SmoothWalkSample& s0 = r.samples.front();
  const SmoothWalkSample& f = r.samples.back();
  nlohmann::json j = {
      {"final",
       {{"t", f.t}, {"position", to_json(f.position)}, {"velocity", to_json(f.velocity)}, {"face", f.face},
        {"psi", f.psi}}},
      {"crossings", r.crossings},
      {"vertex_events", 0},
      {"boundary_events", r.boundary_events},
      {"stop_reason", r.stop_reason},
      {"energy_initial", r.energy_initial},
      {"energy_final", r.energy_final},
      {"max_relative_energy_error", r.max_relative_energy_error},
      {"start", {{"face", s0.face}, {"position", to_json(s0.position)}, {"velocity", to_json(s0.velocity)},
                 {"distance_to_mesh", norm(near - position)}}},
      {"holonomy", r.holonomy},
      {"speed_initial", norm(s0.velocity)},
      {"speed_final", norm(f.velocity)},
      {"field", "reconstruction"},
      {"geometry", "smooth"},
      {"jet_degree", jets.degree},
      {"jet_fallbacks", surface.jets().fallbacks},
      {"boundary", "stop"},
      {"steps", r.steps},
  };
  if (a.json) {
    print_json(j);
  } else {
    std::printf("smooth walk on the reconstructed surface (jets of degree %d): stopped: %s at t = %.10g after "
                "%lld steps, %llu face changes\n",
                jets.degree, r.stop_reason.c_str(), f.t, r.steps, r.crossings);
    std::printf("final position (%.10g, %.10g, %.10g) in face %u, psi %.10g\n", f.position.x, f.position.y,
                f.position.z, unsigned(f.face), f.psi);
    std::printf("energy %.12g -> %.12g, max relative error %.3g\n", r.energy_initial, r.energy_final,
                r.max_relative_energy_error);
  }
  return 0;
}

// Refusal thresholds for runs nobody means (see run_simulate).
constexpr double kMaxSamples = 1e8;
constexpr double kMaxExpectedCrossings = 1e11;

int run_simulate(const SimulateArgs& a) {
  // Usage first (exit 2), then impossible values (exit 1), then the mesh.
  if (a.time.has_value() == a.crossings.has_value())
    throw UsageError("simulate needs exactly one of --time T or --crossings N");
  const Vec3 position = parse_vec3(a.position, "--position");
  const Vec3 velocity = parse_vec3(a.velocity, "--velocity");
  const Vec3 gravity = a.gravity.empty() ? Vec3{} : parse_vec3(a.gravity, "--gravity");
  const FieldModelKind kind = parse_field_model_kind(a.field);
  const BoundaryPolicy boundary = parse_boundary_policy(a.boundary);
  const bool smooth = parse_geometry(a.geometry);
  FieldSources sources;
  sources.jets = parse_jet_args(a.jet);
  std::unique_ptr<Surface> reference;
  if (!a.reference.empty()) reference = parse_surface(a.reference);
  sources.reference = reference.get();
  if (kind == FieldModelKind::exact && !reference)
    throw UsageError("--field exact needs --reference SURFACE (the analytic surface the mesh approximates)");
  if (smooth) {
    if (a.crossings) throw UsageError("--geometry smooth walks for --time T (a smooth path has no face crossings to count to)");
    if (boundary == BoundaryPolicy::reflect) throw UsageError("--geometry smooth stops at a boundary: --boundary reflect is for the mesh walk");
    if (a.field != "face") throw UsageError("--geometry smooth feels the reconstructed surface's own K: --field is for the mesh walk");
  }
  if (!(a.mass > 0) || !std::isfinite(a.mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(a.spin_momentum)) throw InputError("--spin-momentum must be finite");
  if (!(a.axial_inertia > 0) || !std::isfinite(a.axial_inertia))
    throw InputError("--axial-inertia must be positive and finite");
  if (a.time && !(*a.time >= 0 && std::isfinite(*a.time)))
    throw InputError("--time must be non-negative and finite");
  if (a.crossings && *a.crossings < 0) throw InputError("--crossings must be non-negative");
  if (a.sample_dt && !(*a.sample_dt > 0 && std::isfinite(*a.sample_dt)))
    throw InputError("--sample-dt must be positive and finite");
  if (!(norm(velocity) > 0)) throw InputError("--velocity is zero: the disk needs a speed");
  // Derived scales must be doubles too: the charge-to-mass ratio L/m sets the cyclotron
  // frequency, m|v|^2 and m|g| the energy.
  if (!std::isfinite(a.spin_momentum / a.mass) || !std::isfinite(a.mass * norm2(velocity)) ||
      !std::isfinite(a.mass * norm(gravity) * 1e3))
    throw InputError("--mass, --spin-momentum, --velocity and --gravity overflow double precision together "
                     "(L/m, m|v|^2 or m|g| is not finite)");
  // Output and run length the user could not have meant: more than kMaxSamples rows.
  if (a.sample_dt && a.time && *a.time / *a.sample_dt > kMaxSamples)
    throw InputError("--time / --sample-dt asks for " + short_number(*a.time / *a.sample_dt) +
                     " samples, more than 1e8; choose a larger --sample-dt");

  check_output_path(a.output, "-o");  // before reading the mesh and walking
  check_output_path(a.html, "--html");
  view::PathOutputs outputs(a.output, a.html);  // the format of -o, three.js for --html

  const LoadedMesh m = load_mesh_args(a.mesh);
  if (smooth) return run_smooth(a, m, position, velocity, gravity, sources.jets, outputs);
  const MeshInfo info = mesh_info(m.mesh);
  const FieldModel field = build_field_model(m.mesh, kind, sources);
  const DiskParameters disk{a.mass, a.spin_momentum, a.axial_inertia};
  const WalkSurface surface = WalkSurface::build(m.mesh, field, disk, gravity);
  const double diagonal = norm(info.bbox_max - info.bbox_min);
  const MeshPoint near = closest_point_on_mesh(surface.frames(), position);
  // The rule (docs/model.md section 6, "Start"): refuse a start whose distance to its closest point on
  // the mesh exceeds 10 bounding-box diagonals, naming the distance and the limit. Not a
  // tighter bound (such as 10% of the diagonal): CLI.md takes "any point near the mesh",
  // and callers pass points on the analytic surface or its bounding sphere, which can lie
  // a fair part of a diagonal off a coarse mesh. The vectors are finite here.
  if (near.distance > kMaxStartDistanceInDiagonals * diagonal)
    throw InputError("--position " + a.position + " is " + short_number(near.distance) +
                     " from its closest point on the mesh, more than " +
                     short_number(kMaxStartDistanceInDiagonals) + " bounding-box diagonals (" +
                     short_number(kMaxStartDistanceInDiagonals) + " x " + short_number(diagonal) + " = " +
                     short_number(kMaxStartDistanceInDiagonals * diagonal) + ")");
  const WalkState start = start_state(surface, position, velocity);

  // A run of --time T crosses about T * speed / (mean edge) faces; refuse one that would
  // take hours at millions of crossings per second (use --crossings to ask for it).
  {
    const double vmax_estimate = std::sqrt(norm2(velocity) + 2.0 * norm(gravity) * diagonal);
    const double expected = a.time ? *a.time * vmax_estimate / std::max(info.mean_edge_length, 1e-300) : 0.0;
    if (expected > kMaxExpectedCrossings)
      throw InputError("--time " + short_number(*a.time) + " would take about " + short_number(expected) +
                       " face crossings (more than 1e11); ask for them with --crossings N if you mean it");
  }
  WalkLimits limits;
  if (a.time) limits.max_time = *a.time;
  if (a.crossings) limits.max_crossings = std::uint64_t(*a.crossings);
  // Endless-loop guard: a path at the largest speed gravity allows over the mesh crosses
  // about speed / edge faces per unit time; allow 1e4 times that (orbits around a vertex
  // down to ~1e-3 of the shortest edge), plus 1e7.
  const double vmax = std::sqrt(norm2(velocity) + 2.0 * norm(gravity) * diagonal);
  limits.crossing_cap_base = 1e7;
  limits.crossing_cap_per_time = 1e4 * vmax / std::max(info.min_edge_length, 1e-300);
  WalkOptions options;
  options.boundary = boundary;
  if (a.sample_dt) options.sample_dt = *a.sample_dt;

  std::FILE* csv = outputs.open();  // -o (.csv, .vtk, .ply) and --html (view/path_output.h)
  SimulateSink sink(surface, csv, isatty(2) != 0, limits.max_time, limits.max_crossings);
  const WalkResult r = walk(surface, start, limits, options, &sink);  // on a throw, outputs closes the stream
  outputs.finish(m.mesh, a.mesh.path + ": " + to_string(kind) + " field", "walk (" + std::string(to_string(kind)) + ")");

  const WalkState& f = r.final;
  const double energy_final = surface.energy(f);
  const double speed0 = std::abs(start.velocity), speed1 = std::abs(f.velocity);
  nlohmann::json j = {
      {"final",
       {{"t", f.t},
        {"position", to_json(surface.position_3d(f))},
        {"velocity", to_json(surface.velocity_3d(f))},
        {"face", f.face},
        {"psi", f.psi}}},
      {"crossings", r.crossings},
      {"vertex_events", r.vertex_events},
      {"boundary_events", r.boundary_events},
      {"stop_reason", to_string(r.stop_reason)},
      {"energy_initial", sink.energy_initial()},
      {"energy_final", energy_final},
      {"max_relative_energy_error", sink.max_relative_energy_error()},
      {"start", {{"face", start.face}, {"position", to_json(surface.position_3d(start))},
                 {"velocity", to_json(surface.velocity_3d(start))}, {"distance_to_mesh", near.distance}}},
      {"holonomy", f.holonomy},
      {"speed_initial", speed0},
      {"speed_final", speed1},
      {"field", to_string(kind)},
      {"geometry", "mesh"},
      {"boundary", to_string(boundary)},
  };
  if (a.json) {
    print_json(j);
  } else {
    std::printf("stopped: %s at t = %.10g after %llu crossings (%llu through vertices, %llu boundary events)\n",
                to_string(r.stop_reason), f.t, static_cast<unsigned long long>(r.crossings),
                static_cast<unsigned long long>(r.vertex_events), static_cast<unsigned long long>(r.boundary_events));
    const Vec3 x = surface.position_3d(f);
    std::printf("final position (%.10g, %.10g, %.10g) in face %u, psi %.10g\n", x.x, x.y, x.z, unsigned(f.face),
                f.psi);
    std::printf("energy %.12g -> %.12g, max relative error %.3g\n", sink.energy_initial(), energy_final,
                sink.max_relative_energy_error());
  }
  return 0;
}

void add_simulate(CLI::App& app, Runner& run) {
  auto args = std::make_shared<SimulateArgs>();
  auto* sub = app.add_subcommand(
      "simulate",
      "Walk the spinning disk across the mesh (docs/model.md section 6): a charge L in the field of the chosen "
      "field model, its spin angle carried by the discrete parallel transport");
  add_mesh_args(sub, args->mesh);
  sub->add_option("--position", args->position,
                  "Start: X,Y,Z near the mesh; the walk starts at its closest point on the mesh (refused "
                  "farther than 10 bounding-box diagonals)")
      ->required();
  sub->add_option("--velocity", args->velocity,
                  "Start velocity X,Y,Z, projected onto the start face's plane, its length kept")
      ->required();
  sub->add_option("--mass", args->mass, "Mass m > 0")->required();
  sub->add_option("--spin-momentum", args->spin_momentum, "Axial angular momentum L (the charge)")->required();
  sub->add_option("--axial-inertia", args->axial_inertia,
                  "Axial moment of inertia I_a > 0 (default 1): sets the spin rate L / I_a of psi only");
  sub->add_option("--gravity", args->gravity, "Gravity vector X,Y,Z (potential -m g.x; default none)");
  sub->add_option("--field", args->field,
                  "Field model of the mesh walk (docs/model.md, \"Field models\"): face (default), linear, vertex, "
                  "galerkin, jet (the reconstructed surface's K per face), exact (needs --reference)");
  sub->add_option("--reference", args->reference,
                  "Analytic surface the mesh approximates, e.g. sphere:R=1 (for --field exact)");
  sub->add_option("--geometry", args->geometry,
                  "mesh (default): the exact walk across the faces; smooth: the smooth disk on the mesh's "
                  "reconstructed surface (docs/model.md, \"The reconstructed surface\"; needs --time)");
  add_jet_options(sub, args->jet);
  sub->add_option("--time", args->time, "Walk for this time T >= 0");
  sub->add_option("--crossings", args->crossings, "Walk for N face crossings");
  sub->add_option("--boundary", args->boundary, "At a boundary: stop (default) or reflect (specular)");
  sub->add_option("--sample-dt", args->sample_dt, "Also sample the path every DT > 0 (closed form in the face)");
  sub->add_option("-o,--output", args->output,
                  "Trajectory by extension: .csv (t,x,y,z,face,vx,vy,vz,psi,energy at the start, every crossing, "
                  "every sample and the end), .vtk (ParaView polyline, t, psi, energy, face as point data) or .ply "
                  "(MeshLab: vertices and edges)");
  sub->add_option("--html", args->html,
                  "Also write the 3D page of this run (docs/view.md): the mesh coloured by K, the path, the disk");
  sub->add_flag("--json", args->json, "One JSON object on stdout");
  sub->callback([args, &run] {
    run = [args] { return run_simulate(*args); };
  });
}

}  // namespace
GG_REGISTER_COMMAND(50, add_simulate);
}  // namespace gg::cli
