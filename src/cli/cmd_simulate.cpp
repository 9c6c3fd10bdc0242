// gyrogauss simulate MESH --position X,Y,Z --velocity X,Y,Z --mass M --spin-momentum L
//     [--axial-inertia IA] [--gravity X,Y,Z] [--field face|linear|vertex|galerkin|jet|exact]
//     [--reference SURFACE] [--geometry mesh|smooth] [--jet-degree D]
//     (--time T | --crossings N) [--boundary stop|reflect] [--sample-dt DT]
//     [-o PATH.csv|PATH.vtk|PATH.ply] [--html VIEW.html] [--json]
// The spinning disk walking across the mesh (docs/model.md, "The walk"), or with
// --geometry smooth on the mesh's reconstructed surface (docs/model.md, "The
// reconstructed surface").
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "cli/command.h"
#include "cli/common.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "report/report.h"
#include "view/path_output.h"

namespace gg::cli {
namespace {

struct SimulateArgs {
  MeshArgs mesh;
  report::SimulateRequest request;  // the numbers and names as given; the vectors and jets parsed in run_simulate
  std::string position, velocity, gravity, output, html;
  JetArgs jet;
  bool json = false;
};

// The walk (report::simulate) streamed to -o / --html (view/path_output.h) and, on a
// terminal, a progress line for the mesh walk.
class SimulateOutput final : public report::SimulateObserver {
 public:
  SimulateOutput(view::PathOutputs& outputs, const HalfedgeMesh& mesh, std::string title, std::string field,
                 bool wants_path, bool progress, StageLine& stage)
      : outputs_(outputs), mesh_(mesh), title_(std::move(title)), field_(std::move(field)),
        wants_path_(wants_path), progress_(progress), stage_(stage) {}

  bool wants_path() const override { return wants_path_; }
  // Rows feed the output file and the progress line, nothing else.
  bool wants_rows() const override { return wants_path_ || progress_; }

  void begin(const WalkLimits* limits) override {
    stage_.clear();  // the set-up is done: the walk's own progress line follows
    smooth_ = limits == nullptr;
    csv_ = outputs_.open();  // -o (.csv, .vtk, .ply) and --html; on a throw later, outputs closes it
    if (smooth_) return;
    t_end_ = limits->max_time;
    n_end_ = limits->max_crossings;
    started_ = last_ = std::chrono::steady_clock::now();
  }

  void row(const report::SimulateRow& r, SampleKind kind) override {
    if (csv_)
      std::fprintf(csv_, "%.17g,%.17g,%.17g,%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.t, r.position.x,
                   r.position.y, r.position.z, unsigned(r.face), r.velocity.x, r.velocity.y, r.velocity.z, r.psi,
                   r.energy);
    if (smooth_ || !progress_) return;
    if (kind == SampleKind::crossing || kind == SampleKind::vertex) ++crossings_;
    if ((++calls_ & 0xffff) == 0) show_progress(r.t);
    if (kind == SampleKind::end && shown_) std::fprintf(stderr, "\n");
  }

  void end() override {
    if (smooth_) {
      if (csv_) outputs_.finish(mesh_, title_ + ": smooth walk", "smooth walk");
    } else {
      outputs_.finish(mesh_, title_ + ": " + field_ + " field", "walk (" + field_ + ")");
    }
  }

 private:
  void show_progress(double t) {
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

  view::PathOutputs& outputs_;
  const HalfedgeMesh& mesh_;
  std::string title_, field_;
  bool wants_path_, progress_, smooth_ = false;
  StageLine& stage_;
  std::FILE* csv_ = nullptr;
  double t_end_ = 0;
  std::uint64_t n_end_ = 0;
  std::chrono::steady_clock::time_point started_, last_;
  std::uint64_t crossings_ = 0, calls_ = 0;
  bool shown_ = false;
};

int run_simulate(const SimulateArgs& a) {
  // The checks and their order (usage first, exit 2; then impossible values, exit 1; then
  // the mesh) are report::simulate's; this parses its own text between the stages.
  report::SimulateRequest q = a.request;
  report::check_simulate_run_length(q);
  q.position = parse_vec3(a.position, "--position");
  q.velocity = parse_vec3(a.velocity, "--velocity");
  if (!a.gravity.empty()) q.gravity = parse_vec3(a.gravity, "--gravity");
  q.position_text = a.position;
  report::check_simulate_names(q);
  q.jets = parse_jet_args(a.jet);
  report::check_simulate_values(q);

  check_output_path(a.output, "-o");  // before reading the mesh and walking
  check_output_path(a.html, "--html");
  view::PathOutputs outputs(a.output, a.html);  // the format of -o, three.js for --html

  // On a terminal, the set-up's stages on one transient line (seconds on a mesh of 10M
  // faces), then the walk's progress line; erased before any message (StageLine).
  StageLine stage;
  const LoadedMesh m = load_mesh_args(a.mesh, &stage);
  SimulateOutput output(outputs, m.mesh, a.mesh.path, to_string(parse_field_model_kind(q.field)),
                        !a.output.empty() || !a.html.empty(), stage.on(), stage);
  q.observer = &output;
  stage.show("setting up the walk on " + std::to_string(m.mesh.num_faces()) + " faces...");
  const report::SimulateReport r = report::simulate(m.mesh, q);
  stage.clear();
  const report::SimulateSummary& s = r.summary;
  if (a.json) {
    print_json(nlohmann::json::parse(r.json));
  } else if (s.smooth) {
    std::printf("smooth walk on the reconstructed surface (jets of degree %d): stopped: %s at t = %.10g after "
                "%lld steps, %llu face changes\n",
                s.jet_degree, s.stop_reason.c_str(), s.t, s.steps, s.crossings);
    std::printf("final position (%.10g, %.10g, %.10g) in face %u, psi %.10g\n", s.position.x, s.position.y,
                s.position.z, unsigned(s.face), s.psi);
    std::printf("energy %.12g -> %.12g, max relative error %.3g\n", s.energy_initial, s.energy_final,
                s.max_relative_energy_error);
  } else {
    std::printf("stopped: %s at t = %.10g after %llu crossings (%llu through vertices, %llu boundary events)\n",
                s.stop_reason.c_str(), s.t, s.crossings, s.vertex_events, s.boundary_events);
    std::printf("final position (%.10g, %.10g, %.10g) in face %u, psi %.10g\n", s.position.x, s.position.y,
                s.position.z, unsigned(s.face), s.psi);
    std::printf("energy %.12g -> %.12g, max relative error %.3g\n", s.energy_initial, s.energy_final,
                s.max_relative_energy_error);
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
  sub->add_option("--mass", args->request.mass, "Mass m > 0")->required();
  sub->add_option("--spin-momentum", args->request.spin_momentum, "Axial angular momentum L (the charge)")->required();
  sub->add_option("--axial-inertia", args->request.axial_inertia,
                  "Axial moment of inertia I_a > 0 (default 1): sets the spin rate L / I_a of psi only");
  sub->add_option("--gravity", args->gravity, "Gravity vector X,Y,Z (potential -m g.x; default none)");
  sub->add_option("--field", args->request.field,
                  "Field model of the mesh walk (docs/model.md, \"Field models\"): face (default), linear, vertex, "
                  "galerkin, jet (the reconstructed surface's K per face), exact (needs --reference)");
  sub->add_option("--reference", args->request.reference,
                  "Analytic surface the mesh approximates, e.g. sphere:R=1 (for --field exact)");
  sub->add_option("--geometry", args->request.geometry,
                  "mesh (default): the exact walk across the faces; smooth: the smooth disk on the mesh's "
                  "reconstructed surface (docs/model.md, \"The reconstructed surface\"; needs --time)");
  add_jet_options(sub, args->jet);
  sub->add_option("--time", args->request.time, "Walk for this time T >= 0");
  sub->add_option("--crossings", args->request.crossings, "Walk for N face crossings");
  sub->add_option("--boundary", args->request.boundary, "At a boundary: stop (default) or reflect (specular)");
  sub->add_option("--sample-dt", args->request.sample_dt, "Also sample the path every DT > 0 (closed form in the face)");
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
