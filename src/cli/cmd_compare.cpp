// gyrogauss compare SURFACE --resolution N [--irregular] [--seed S]
//     [--field face|linear|vertex|galerkin|all] [--mass M] [--spin-momentum L]
//     [--axial-inertia IA] [--speed V | --position X,Y,Z --velocity X,Y,Z] [--time T]
//     [--samples centroids|random] [--flux-levels K] [-o TABLE.csv] [--plot PLOT.png] [--json]
// The mesh of an analytic surface against the surface itself (docs/model.md section 8):
// force field, flux per face, and the walk against the smooth integrator.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/plot.h"
#include "core/error.h"
#include "mesh/load.h"
#include "reconstruction/reconstructed_surface.h"
#include "report/report.h"
#include "studies/compare.h"
#include "surfaces/surface.h"

namespace gg::cli {
namespace {


struct CompareArgs {
  std::string surface, field = "face", samples = "centroids", position, velocity, output, plot;
  JetArgs jet;
  MeshArgs mesh;  // path = the positional when it names an existing file
  int resolution = 0;
  bool resolution_given = false;
  bool irregular = false, json = false;
  unsigned long long seed = 1;
  double mass = 1, spin_momentum = 1, axial_inertia = 1, speed = 1, time = 5;
  int flux_levels = 2;
  bool speed_given = false;
};


void write_plot(const CompareArgs& a, const std::filesystem::path& script, const Surface& surface,
                const HalfedgeMesh& mesh, const CompareResult& r) {
  const std::string traj = a.plot + ".trajectories.csv", surf = a.plot + ".mesh.csv";
  {
    std::ofstream out(traj);
    if (!out) throw InputError("cannot write " + traj);
    out.precision(17);
    out << "field,side,t,x,y,z\n";
    for (const FieldComparison& c : r.fields) {
      for (const PathPoint& p : c.mesh_path)
        out << to_string(c.kind) << ",mesh," << p.t << "," << p.position.x << "," << p.position.y << ","
            << p.position.z << "\n";
      for (const PathPoint& p : c.smooth_path)
        out << to_string(c.kind) << ",smooth," << p.t << "," << p.position.x << "," << p.position.y << ","
            << p.position.z << "\n";
    }
  }
  {
    std::ofstream out(surf);
    if (!out) throw InputError("cannot write " + surf);
    out.precision(17);
    out << "kind,a,b,c,K\n";  // v,x,y,z,K(closest point) and f,i,j,k,
    for (Index v = 0; v < mesh.num_vertices(); ++v) {
      const Vec3& p = mesh.position(v);
      out << "v," << p.x << "," << p.y << "," << p.z << "," << surface.gaussian_curvature(surface.closest_point(p))
          << "\n";
    }
    for (Index f = 0; f < mesh.num_faces(); ++f)
      out << "f," << mesh.tail(3 * f) << "," << mesh.tail(3 * f + 1) << "," << mesh.tail(3 * f + 2) << ",\n";
  }
  const int rc = run_python({kPython, script.string(), traj, surf, a.plot, r.surface});
  if (rc != 0) throw InputError("--plot: " + script.string() + " failed (exit " + std::to_string(rc) + ")");
}

int run_compare(const CompareArgs& a) {
  // Usage first (exit 2), then values (exit 1). A positional naming an existing file is a
  // mesh: its smooth side is its reconstructed surface.
  const bool mesh_file = names_mesh_file(a.surface);
  std::unique_ptr<Surface> analytic;
  if (!mesh_file) {
    analytic = parse_surface(a.surface);
    if (!a.resolution_given) throw UsageError("compare SURFACE needs --resolution N (as for generate)");
  } else if (a.resolution_given || a.irregular) {
    throw UsageError("--resolution and --irregular are for a surface spec, not for the mesh file " + a.surface);
  }
  CompareOptions o;
  o.fields = parse_field_list(a.field, !mesh_file);
  o.jets = parse_jet_args(a.jet);
  o.samples = parse_compare_samples(a.samples);
  o.sample_seed = a.seed;
  o.explicit_start = parse_explicit_start(a.position, a.velocity, a.speed_given, o.position, o.velocity);
  o.mass = a.mass;
  o.spin_momentum = a.spin_momentum;
  o.axial_inertia = a.axial_inertia;
  o.speed = a.speed;
  o.time = a.time;
  o.flux_quadrature_levels = a.flux_levels;
  o.keep_trajectories = !a.plot.empty();
  if (!(a.mass > 0) || !std::isfinite(a.mass)) throw InputError("--mass must be positive and finite");
  if (!std::isfinite(a.spin_momentum)) throw InputError("--spin-momentum must be finite");
  if (!(a.speed > 0) || !std::isfinite(a.speed)) throw InputError("--speed must be positive and finite");
  if (!(a.time > 0) || !std::isfinite(a.time)) throw InputError("--time must be positive and finite");
  if (a.flux_levels < 0 || a.flux_levels > 6) throw InputError("--flux-levels must be in 0..6");

  std::filesystem::path script;
  check_output_path(a.output, "-o");
  check_output_path(a.plot, "--plot");
  if (!a.plot.empty()) script = require_plot_script("plot_compare.py");

  LoadedMesh m;
  std::unique_ptr<ReconstructedSurface> reconstruction;
  if (mesh_file) {
    MeshArgs ma = a.mesh;
    ma.path = a.surface;
    StageLine stage;  // on a terminal: what a big mesh is waiting for, erased after
    m = load_mesh_args(ma, &stage);
    stage.show("reconstructing the surface of " + std::to_string(m.mesh.num_faces()) + " faces...");
    reconstruction = std::make_unique<ReconstructedSurface>(ReconstructedSurface::build(m.mesh, o.jets));
    stage.clear();
    reconstruction->set_label(std::filesystem::path(a.surface).filename().string());
  } else {
    GenerateOptions g;
    g.resolution = a.resolution;
    g.irregular = a.irregular;
    g.seed = a.seed;
    m = load_soup(generate_mesh(*analytic, g), {}, analytic->spec());
  }
  const Surface& surface = analytic ? *analytic : static_cast<const Surface&>(*reconstruction);
  const CompareResult r = compare_with_surface(surface, m.mesh, o);
  if (r.folded_faces > 0)
    std::fprintf(stderr,
                 "warning: the reconstructed surface turns against the mesh at %zu face(s) (first: %u): the mesh "
                 "is too coarse there for its curvature (radius of curvature below the edge length); paths through "
                 "them are not reliable\n",
                 r.folded_faces, unsigned(r.first_folded_face));

  if (!a.plot.empty()) write_plot(a, script, surface, m.mesh, r);
  if (!a.output.empty()) {
    std::ofstream out(a.output);
    if (!out) throw InputError("cannot write " + a.output);
    out.precision(17);
    out << "field,faces,h,force_max,force_l2,flux_max,flux_density_max,flux_density_l2,end_time,"
           "distance_at_end,max_distance,holonomy_mesh,holonomy_smooth,holonomy_difference,crossings,"
           "spin_direction_error\n";
    for (const FieldComparison& c : r.fields)
      out << to_string(c.kind) << "," << r.faces << "," << r.mean_edge_length << "," << c.force_max << ","
          << c.force_l2 << "," << c.flux_max << "," << c.flux_density_max << "," << c.flux_density_l2 << ","
          << c.end_time << "," << c.distance_at_end << "," << c.max_distance << "," << c.holonomy_mesh << ","
          << c.holonomy_smooth << "," << c.holonomy_difference << "," << c.crossings << ","
          << c.spin_direction_error << "\n";
  }
  if (a.json) {
    // report/report.h: the same object as Python's compare().
    print_json(nlohmann::json::parse(
        report::compare_json(r, o, {a.surface, mesh_file, a.resolution, a.irregular, a.samples})));
    return 0;
  }
  if (mesh_file)
    std::printf("%s against its reconstructed surface (jets of degree %d)", a.surface.c_str(), o.jets.degree);
  else
    std::printf("%s resolution %d%s", r.surface.c_str(), a.resolution, a.irregular ? " irregular" : "");
  std::printf(": %u vertices, %u faces, mean edge %.4g; T = %g, L = %g, m = %g, |v| = %g\n", unsigned(r.vertices),
              unsigned(r.faces), r.mean_edge_length, o.time, o.spin_momentum, o.mass, norm(r.start_velocity));
  std::printf("%-9s %11s %11s %11s %11s %11s %11s %11s %12s %11s\n", "field", "force_max", "force_l2", "flux_max",
              "fluxdens_l2", "dist_end", "dist_max", "t_end", "turning_dif", "spin_err");
  for (const FieldComparison& c : r.fields)
    std::printf("%-9s %11.4e %11.4e %11.4e %11.4e %11.4e %11.4e %11.5g %12.4e %11.4e\n", to_string(c.kind),
                c.force_max, c.force_l2, c.flux_max, c.flux_density_l2, c.distance_at_end, c.max_distance, c.end_time,
                c.holonomy_difference, c.spin_direction_error);
  return 0;
}

void add_compare(CLI::App& app, Runner& run) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Compare a mesh with the smooth surface behind it (docs/validation.md): a generated mesh of an analytic "
      "surface against the surface, or a mesh file against its reconstructed surface. The force L|v|B of "
      "each field model against L|v|K, the flux per face against the integral of K over the face's "
      "projection, and the walk against the smooth integrator from the same start.");
  sub->add_option("SURFACE", args->surface,
                  "NAME[:key=value,...] as for generate, or a mesh file (its smooth side is its reconstruction)")
      ->required();
  auto* resolution =
      sub->add_option("--resolution", args->resolution, "as for generate (surface specs only; required there)");
  sub->add_flag("--repair", args->mesh.repair, "mesh file: repair what can be repaired (as for info)");
  sub->add_option("--weld-tolerance", args->mesh.weld_tolerance, "mesh file: weld corners closer than this");
  add_jet_options(sub, args->jet);
  sub->add_flag("--irregular", args->irregular, "jittered mesh (as for generate)");
  add_seed_option(sub, args->seed, "seed of the jitter and of --samples random (default 1)");
  sub->add_option("--field", args->field,
                  "face (default), linear, vertex, galerkin, jet, exact (surface specs only), a comma list, or all");
  sub->add_option("--mass", args->mass, "disk mass m (default 1)");
  sub->add_option("--spin-momentum", args->spin_momentum, "axial angular momentum L (default 1)");
  sub->add_option("--axial-inertia", args->axial_inertia, "axial moment of inertia (default 1)");
  auto* speed = sub->add_option("--speed", args->speed, "speed at the default start (default 1)");
  sub->add_option("--position", args->position, "start X,Y,Z (projected onto the surface)");
  sub->add_option("--velocity", args->velocity, "start velocity X,Y,Z (projected, length kept)");
  sub->add_option("--time", args->time, "duration T (default 5)");
  sub->add_option("--samples", args->samples, "force sample points: centroids (default) or random");
  sub->add_option("--flux-levels", args->flux_levels,
                  "sub-triangle levels of the exact-flux quadrature (default 2: 16 x 7 points per face)");
  sub->add_option("-o,--output", args->output, "table as CSV");
  sub->add_option("--plot", args->plot, "PNG of both trajectories over the surface coloured by K");
  sub->add_flag("--json", args->json, "one JSON object on stdout");
  sub->callback([args, speed, resolution, &run] {
    args->speed_given = speed->count() > 0;
    args->resolution_given = resolution->count() > 0;
    run = [args] { return run_compare(*args); };
  });
}

}  // namespace

GG_REGISTER_COMMAND(60, add_compare);

}  // namespace gg::cli
