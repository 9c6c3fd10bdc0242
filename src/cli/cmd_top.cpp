// gyrogauss top --I1 A --I3 B --mass M --length L --gravity G --omega3 W --theta0 T0
//     [--phidot0 P] [--thetadot0 Q] --time T --resolution N [--field F] [--geometry mesh|smooth]
//     [--jet-degree D] [--samples-per-period S] [-o THETA_PHI.csv] [--plot PLOT.png] [--html VIEW.html] [--json]
// Lagrange's top from a mesh (docs/model.md, "Lagrange's top"): the disk on an icosphere
// (or on its reconstructed surface) against the rigid-body integration and the classical
// quadrature.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <unistd.h>

#include "cli/command.h"
#include "cli/common.h"
#include "cli/plot.h"
#include "core/error.h"
#include "reconstruction/jets.h"
#include "report/report.h"
#include "studies/top_study.h"
#include "surfaces/surface.h"
#include "view/top_path.h"
#include "view/view_page.h"

namespace gg::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct TopArgs {
  double I1 = kNaN, I3 = kNaN, mass = kNaN, length = kNaN, gravity = kNaN, omega3 = kNaN, theta0 = kNaN;
  double phidot0 = 0.0, thetadot0 = 0.0, time = kNaN, samples_per_period = 400.0;
  int resolution = 5;
  std::string field = "face", output, plot, geometry = "mesh", html;
  JetArgs jet;
  bool json = false;
};

void write_csv(const std::string& path, const TopStudyResult& r) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw InputError(path + ": cannot open for writing");
  std::fprintf(f, "source,t,theta,phi\n");
  auto rows = [&](const char* name, const TopTrack& tr) {
    for (std::size_t i = 0; i < tr.t.size(); ++i)
      std::fprintf(f, "%s,%.17g,%.17g,%.17g\n", name, tr.t[i], tr.theta[i], tr.phi[i]);
  };
  rows("mesh", r.mesh_track);
  rows("rigid_body", r.rigid_body_track);
  rows("quadrature", r.quadrature_track);
  if (std::fclose(f) != 0) throw InputError(path + ": write error");
}

// The plot: tools/plot_top.py on the CSV of the three tracks (a temporary one if -o was
// not given), found and run as for compare and converge (cli/plot.h).
void make_plot(const std::filesystem::path& script, const std::string& png, const TopStudyResult& r,
               const std::string& csv_given) {
  std::string csv = csv_given;
  std::filesystem::path tmp;
  if (csv.empty()) {
    tmp = std::filesystem::temp_directory_path() / ("gyrogauss-top-" + std::to_string(::getpid()) + ".csv");
    csv = tmp.string();
    write_csv(csv, r);
  }
  const int rc = run_python({kPython, script.string(), csv, png});
  if (!tmp.empty()) std::filesystem::remove(tmp);
  if (rc != 0) throw InputError("--plot: tools/plot_top.py failed (exit " + std::to_string(rc) + ")");
}

int run_top(const TopArgs& a) {
  TopStudyOptions o;
  o.top = {a.I1, a.I3, a.mass, a.length, a.gravity, a.omega3, a.theta0, 0.0, a.phidot0, a.thetadot0};
  o.time = a.time;
  o.resolution = a.resolution;
  o.field = parse_field_model_kind(a.field);
  o.smooth_geometry = report::parse_geometry(a.geometry);
  o.jets = parse_jet_args(a.jet);
  if (o.smooth_geometry && a.field != "face")
    throw UsageError("--geometry smooth feels the reconstructed surface's own K: --field is for the mesh walk");
  o.samples_per_period = a.samples_per_period;
  // Fail before the computation if the mesh level is impossible (a usage error, as for
  // generate) or an output cannot be written or the plot cannot be made.
  if (a.resolution < 0 || a.resolution > kMaxIcosphereLevel)
    throw UsageError("--resolution " + std::to_string(a.resolution) + ": icosphere level out of range 0.." +
                     std::to_string(kMaxIcosphereLevel));
  check_output_path(a.output, "-o");
  check_output_path(a.plot, "--plot");
  check_output_path(a.html, "--html");
  if (!a.html.empty()) view::require_three();
  const std::filesystem::path script = a.plot.empty() ? std::filesystem::path{} : require_plot_script("plot_top.py");
  o.keep_path = !a.html.empty();
  const TopStudyResult r = run_top_study(o);
  if (!a.output.empty()) write_csv(a.output, r);
  if (!a.plot.empty()) make_plot(script, a.plot, r, a.output);
  if (!a.html.empty()) {  // the page (docs/view.md): the study's walk with every sample kept
    const view::TopMeshPath p = view::top_mesh_path(o, r);
    view::ViewOptions vo;
    vo.title = "Lagrange's top as the disk on an icosphere of level " + std::to_string(a.resolution);
    vo.disk_radius = 0.012;  // the nutation loops are a few hundredths of R
    view::write_view_page(a.html, p.mesh.mesh, {{"the top's disk (" + a.geometry + " walk)", p.samples}}, vo);
  }

  if (a.json) {
    // report/report.h: the same object as Python's top().
    print_json(nlohmann::json::parse(report::top_json(r, o, {a.field, a.geometry, a.resolution, a.time})));
    return 0;
  }
  std::printf("Lagrange top as a disk on a sphere: R = %.10g, m = %.10g, L = %.10g (icosphere level %d, %llu faces, "
              "field %s)\n",
              r.disk.radius, r.disk.mass, r.disk.spin_momentum, a.resolution,
              static_cast<unsigned long long>(r.faces), a.field.c_str());
  std::printf("%-22s %18s %18s %18s %12s\n", "", "mesh walk", "rigid body", "quadrature", "mesh error");
  auto row = [&](const char* name, double m, double rb, double q, bool relative) {
    const double err = relative ? std::abs(m - q) / std::abs(q) : std::abs(m - q);
    std::printf("%-22s %18.10g %18.10g %18.10g %11.3g%s\n", name, m, rb, q, err, relative ? "r" : " ");
  };
  row("theta_min [rad]", r.mesh.theta_min, r.rigid_body.theta_min, r.quadrature.summary.theta_min, false);
  row("theta_max [rad]", r.mesh.theta_max, r.rigid_body.theta_max, r.quadrature.summary.theta_max, false);
  row("nutation_period", r.mesh.nutation_period, r.rigid_body.nutation_period, r.quadrature.summary.nutation_period,
      true);
  row("mean_precession_rate", r.mesh.mean_precession_rate, r.rigid_body.mean_precession_rate,
      r.quadrature.summary.mean_precession_rate, true);
  std::printf("(mesh error: absolute for angles, relative (r) for period and rate; %llu crossings, energy error "
              "%.3g)\n",
              static_cast<unsigned long long>(r.crossings), r.max_relative_energy_error);
  return 0;
}

void add_top(CLI::App& app, Runner& run) {
  auto a = std::make_shared<TopArgs>();
  auto* sub = app.add_subcommand(
      "top",
      "Lagrange's heavy symmetric top as the spinning disk on an icosphere (docs/model.md section 1): nutation and "
      "precession from the mesh walk beside the rigid-body integration and the classical quadrature");
  sub->add_option("--I1", a->I1, "Transverse moment of inertia about the pivot (> 0)")->required();
  sub->add_option("--I3", a->I3, "Axial moment of inertia (> 0)")->required();
  sub->add_option("--mass", a->mass, "Mass M (> 0)")->required();
  sub->add_option("--length", a->length, "Pivot-to-centre-of-mass distance l (> 0)")->required();
  sub->add_option("--gravity", a->gravity, "Gravity magnitude G >= 0 (pointing down the z-axis)")->required();
  sub->add_option("--omega3", a->omega3, "Spin about the symmetry axis (conserved)")->required();
  sub->add_option("--theta0", a->theta0, "Initial angle of the axis from +z, in (0, pi)")->required();
  sub->add_option("--phidot0", a->phidot0, "Initial precession rate (default 0)");
  sub->add_option("--thetadot0", a->thetadot0, "Initial nutation rate (default 0)");
  sub->add_option("--time", a->time, "Simulated time T > 0 (at least two nutation periods)")->required();
  sub->add_option("--resolution", a->resolution, "Icosphere subdivision level")->required();
  sub->add_option("--field", a->field,
                  "Field model of the mesh walk: face (default), linear, vertex, galerkin, jet, exact (the sphere's "
                  "own flux per face)");
  sub->add_option("--geometry", a->geometry,
                  "mesh (default): the exact walk on the icosphere; smooth: the smooth disk on its reconstructed "
                  "surface (docs/model.md, \"The reconstructed surface\")");
  add_jet_options(sub, a->jet);
  sub->add_option("--samples-per-period", a->samples_per_period,
                  "Samples of the paths per nutation period (default 400, >= 8)");
  sub->add_option("-o,--output", a->output, "CSV source,t,theta,phi for mesh, rigid_body and quadrature");
  sub->add_option("--plot", a->plot, "PNG plot of theta(t), phi(t) of the three (needs python3-matplotlib)");
  sub->add_option("--html", a->html,
                  "The 3D page of the disk's walk on the icosphere (docs/view.md): K colour, path, spinning disk");
  sub->add_flag("--json", a->json, "One JSON object on stdout");
  sub->callback([a, &run] {
    run = [a] { return run_top(*a); };
  });
}

}  // namespace
GG_REGISTER_COMMAND(80, add_top);
}  // namespace gg::cli
