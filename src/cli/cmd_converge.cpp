// gyrogauss converge (SURFACE | MESH) --levels K [--start-level J] [--irregular] [--seed S]
//     [--quantity pointwise|weak|force|trajectory|integrated_turning|spin] [--field F|all] [--geometry mesh|smooth]
//     [--jet-degree D] [--time T] [--mass M] [--spin-momentum L]
//     [--speed V | --position X,Y,Z --velocity X,Y,Z] [-o TABLE.csv] [--plot PLOT.png] [--json]
// A refinement study of one error quantity (docs/validation.md; studies/converge.h).
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/plot.h"
#include "core/error.h"
#include "reconstruction/jets.h"
#include "report/report.h"
#include "studies/converge.h"
#include "surfaces/surface.h"

namespace gg::cli {
namespace {


struct ConvergeArgs {
  std::string surface, quantity = "trajectory", field = "face", output, plot, position, velocity;
  std::string geometry = "mesh";
  JetArgs jet;
  MeshArgs mesh;
  int levels = 0, start_level = -1;
  bool irregular = false, json = false;
  unsigned long long seed = 1;
  double time = 5, mass = 1, spin_momentum = 1, speed = 1;
  bool start_level_given = false, speed_given = false;
};


void write_csv(const std::string& path, const ConvergeResult& r) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write " + path);
  out.precision(17);
  out << "series,level,resolution,faces,h,error,observed_order\n";
  for (std::size_t s = 0; s < r.series.size(); ++s)
    for (std::size_t k = 0; k < r.levels.size(); ++k) {
      const ConvergeLevel& L = r.levels[k];
      out << r.series[s].name << "," << k << "," << L.resolution << "," << L.faces << "," << L.h << ","
          << L.errors[s] << ",";
      if (k > 0 && std::isfinite(r.series[s].observed_orders[k - 1])) out << r.series[s].observed_orders[k - 1];
      out << "\n";
    }
}

int run_converge(const ConvergeArgs& a) {
  // Usage errors first. A positional naming an existing file is a mesh: its levels are
  // subdivisions placed on its reconstructed surface, which is the reference.
  const bool mesh_file = names_mesh_file(a.surface);
  std::unique_ptr<Surface> surface;
  if (!mesh_file) surface = parse_surface(a.surface);
  else if (a.irregular) throw UsageError("--irregular is for a surface spec, not for the mesh file " + a.surface);
  ConvergeOptions o;
  o.quantity = parse_converge_quantity(a.quantity);
  o.fields = parse_field_list(a.field, !mesh_file);
  o.smooth_geometry = report::parse_geometry(a.geometry);
  o.jets = parse_jet_args(a.jet);
  if (o.smooth_geometry && a.field != "face")
    throw UsageError("--geometry smooth studies the reconstruction itself: --field is for the mesh geometry");
  o.levels = a.levels;
  // The library reads a negative start_level as "the default"; a negative value given on
  // the command line is a mistake, not a request for the default.
  if (a.start_level_given && a.start_level < 0)
    throw InputError("--start-level " + std::to_string(a.start_level) + " out of range (must be >= 0)");
  o.start_level = a.start_level;
  o.irregular = a.irregular;
  o.seed = a.seed;
  o.time = a.time;
  if (!(a.time > 0) || !std::isfinite(a.time)) throw InputError("--time must be positive and finite");
  o.explicit_start = parse_explicit_start(a.position, a.velocity, a.speed_given, o.position, o.velocity);
  if (!(a.mass > 0) || !std::isfinite(a.mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(a.spin_momentum)) throw InputError("--spin-momentum must be finite");
  if (!(a.speed > 0) || !std::isfinite(a.speed)) throw InputError("--speed must be positive and finite");
  o.mass = a.mass;
  o.spin_momentum = a.spin_momentum;
  o.speed = a.speed;
  if (surface) converge_resolutions(*surface, o);  // level checks before any work
  std::filesystem::path script;
  check_output_path(a.output, "-o");
  check_output_path(a.plot, "--plot");
  if (!a.plot.empty()) script = require_plot_script("plot_converge.py");
  if (isatty(STDERR_FILENO))
    o.progress = [](int k, int n, std::size_t faces) {
      std::fprintf(stderr, "\rconverge: level %d/%d (%zu faces)...   ", k + 1, n, faces);
      std::fflush(stderr);
    };
  ConvergeResult r;
  if (mesh_file) {
    MeshArgs ma = a.mesh;
    ma.path = a.surface;
    StageLine stage;  // on a terminal: "reading PATH...", erased once read
    const LoadedMesh m = load_mesh_args(ma, &stage);
    mesh_converge_subdivisions(m.mesh.num_faces(), o);
    r = run_mesh_convergence_study(m.mesh, std::filesystem::path(a.surface).filename().string(), o);
  } else {
    r = run_convergence_study(*surface, o);
  }
  if (o.progress) std::fprintf(stderr, "\rconverge: %zu levels done.                         \n", r.levels.size());

  if (!a.output.empty()) write_csv(a.output, r);
  if (!a.plot.empty()) {
    const std::string csv = a.plot + ".csv";
    write_csv(csv, r);
    const std::string title = r.surface + (mesh_file ? "" : (r.irregular ? " irregular" : " regular")) + ", " +
                              to_string(r.quantity) + (o.smooth_geometry ? ", smooth geometry" : "");
    const int rc = run_python({kPython, script.string(), csv, a.plot, title});
    if (rc != 0) throw InputError("--plot: " + script.string() + " failed (exit " + std::to_string(rc) + ")");
  }
  if (a.json) {
    // report/report.h: the same object as Python's converge().
    print_json(nlohmann::json::parse(report::converge_json(r, o, {a.surface, mesh_file, a.geometry, a.seed})));
    return 0;
  }
  std::printf("%s%s, quantity %s%s\n", r.surface.c_str(), r.irregular ? " irregular" : " regular",
              to_string(r.quantity),
              depends_on_field_model(r.quantity) ? (", T = " + std::to_string(r.time)).c_str() : "");
  for (std::size_t s = 0; s < r.series.size(); ++s) {
    std::printf("%s\n%6s %12s %10s %12s %7s\n", r.series[s].name.c_str(), "res", "h", "faces", "error", "order");
    for (std::size_t k = 0; k < r.levels.size(); ++k) {
      const ConvergeLevel& L = r.levels[k];
      std::printf("%6d %12.5e %10zu %12.5e", L.resolution, L.h, L.faces, L.errors[s]);
      if (k > 0) std::printf(" %7.3f", r.series[s].observed_orders[k - 1]);
      std::printf("\n");
    }
    std::printf("fitted order: %.3f\n", r.series[s].fitted_order);
    if (r.quantity == ConvergeQuantity::trajectory) {
      std::printf("max distance over [0, T]:");
      for (const ConvergeLevel& L : r.levels) std::printf(" %.4e", L.max_distances[s]);
      std::printf("; fitted order %.3f\n", r.series[s].max_distance_fitted_order);
    }
  }
  return 0;
}

void add_converge(CLI::App& app, Runner& run) {
  auto args = std::make_shared<ConvergeArgs>();
  CLI::App* sub = app.add_subcommand(
      "converge",
      "Convergence study on a refinement sequence (docs/validation.md): of an analytic surface, or of a mesh "
      "file subdivided with its new vertices on its reconstructed surface; error per level, observed order "
      "between levels and least-squares fitted order.");
  sub->add_option("SURFACE", args->surface,
                  "NAME[:key=value,...] as for generate, or a mesh file (levels: the mesh subdivided 1, 2, ... "
                  "times, every vertex on its reconstructed surface, which is the reference)")
      ->required();
  sub->add_flag("--repair", args->mesh.repair, "mesh file: repair what can be repaired (as for info)");
  sub->add_option("--weld-tolerance", args->mesh.weld_tolerance, "mesh file: weld corners closer than this");
  sub->add_option("--geometry", args->geometry,
                  "mesh (default): the polyhedral walk and its field models; smooth: each level's reconstructed "
                  "surface against the reference (docs/model.md, \"The reconstructed surface\")");
  add_jet_options(sub, args->jet);
  sub->add_option("--levels", args->levels, "number of refinement levels K (>= 2)")->required();
  auto* start_level = sub->add_option("--start-level", args->start_level,
                  "first resolution: icosphere level for spheres/ellipsoids (default 2), else grid segments "
                  "(default 16), for a mesh file the number of subdivisions (default 1); each level halves h");
  sub->add_flag("--irregular", args->irregular, "jittered meshes (as for generate)");
  add_seed_option(sub, args->seed, "seed of the jitter (default 1)");
  sub->add_option("--quantity", args->quantity,
                  "pointwise, weak, force, trajectory (default), integrated_turning (the angle from velocity to "
                  "marked radius; alias holonomy) or spin (the marked radius itself, carried on both sides)");
  sub->add_option("--field", args->field,
                  "face (default), linear, vertex, galerkin, jet, exact (surface specs only), a comma list, or all");
  sub->add_option("--time", args->time, "T of trajectory, integrated_turning and spin (default 5)");
  sub->add_option("--mass", args->mass, "disk mass m (default 1)");
  sub->add_option("--spin-momentum", args->spin_momentum, "axial angular momentum L (default 1)");
  auto* speed = sub->add_option("--speed", args->speed, "speed at compare's default start (default 1)");
  sub->add_option("--position", args->position, "start X,Y,Z (projected onto the surface)");
  sub->add_option("--velocity", args->velocity, "start velocity X,Y,Z (projected, length kept)");
  sub->add_option("-o,--output", args->output, "table as CSV");
  sub->add_option("--plot", args->plot, "log-log PNG of error against h");
  sub->add_flag("--json", args->json, "one JSON object on stdout");
  sub->callback([args, start_level, speed, &run] {
    args->start_level_given = start_level->count() > 0;
    args->speed_given = speed->count() > 0;
    run = [args] { return run_converge(*args); };
  });
}

}  // namespace

GG_REGISTER_COMMAND(70, add_converge);

}  // namespace gg::cli
