// gyrogauss curvature MESH [--method defect|jet] [--jet-degree D] [--area barycentric|voronoi]
//                          [--reference SURFACE] [-o OUT.csv|OUT.ply|OUT.vtk] [--json]
// Discrete Gaussian curvature and the Gauss-Bonnet balance (docs/model.md, "Discrete
// Gaussian curvature"), or the vertex jets' K, H, k1, k2 (docs/model.md, "The
// reconstructed surface").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/command.h"
#include "cli/common.h"
#include "core/error.h"
#include "geometry/curvature.h"
#include "geometry/curvature_summary.h"
#include "io/export.h"
#include "reconstruction/jet_curvature.h"
#include "reconstruction/jets.h"
#include "surfaces/surface.h"

namespace gg::cli {
namespace {

struct CurvatureArgs {
  MeshArgs mesh;
  std::string area = "barycentric";
  std::string method = "defect";
  JetArgs jet;
  std::string reference;
  std::string output;
  bool json = false;
};

enum class OutputKind { none, csv, mesh };

OutputKind output_kind(const std::string& path) {
  if (path.empty()) return OutputKind::none;
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".csv") return OutputKind::csv;
  if (ext == ".ply" || ext == ".vtk") return OutputKind::mesh;
  throw UsageError("-o " + path + ": unknown output format (expected .csv, .ply or .vtk)");
}

using JetColumns = JetCurvatureColumns;

void write_csv(const std::string& path, const HalfedgeMesh& mesh, const Curvature& c, const JetColumns* jet) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open for writing");
  out << (jet ? "vertex,x,y,z,boundary,angle_defect,area,K,H,k1,k2\n" : "vertex,x,y,z,boundary,angle_defect,area,K\n");
  char buf[384];
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3& p = mesh.position(v);
    // For a boundary vertex the angle_defect column holds 0 (its turning is not curvature).
    int n = std::snprintf(buf, sizeof buf, "%u,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g", v, p.x, p.y, p.z,
                          int(c.boundary[v]), c.angle_defect[v], c.vertex_area[v], c.curvature_density[v]);
    if (jet) std::snprintf(buf + n, sizeof buf - std::size_t(n), ",%.17g,%.17g,%.17g", jet->H[v], jet->k1[v], jet->k2[v]);
    out << buf << '\n';
  }
  out.flush();
  if (!out) throw InputError(path + ": write failed");
}

void write_mesh_output(const std::string& path, const HalfedgeMesh& mesh, const Curvature& c, double range,
                       const JetColumns* jet) {
  VertexAttributes attr;
  attr.scalars.push_back({"K", c.curvature_density});
  if (jet) {
    attr.scalars.push_back({"H", jet->H});
    attr.scalars.push_back({"k1", jet->k1});
    attr.scalars.push_back({"k2", jet->k2});
  }
  attr.scalars.push_back({"angle_defect", c.angle_defect});
  attr.scalars.push_back({"boundary_turning", c.boundary_turning});
  attr.scalars.push_back({"area", c.vertex_area});
  attr.colors.reserve(mesh.num_vertices());
  for (double k : c.curvature_density) attr.colors.push_back(diverging_color(k, range));
  write_mesh(path, mesh.soup(), attr);
}

nlohmann::json gauss_bonnet_json(const GaussBonnet& gb) {
  return {{"sum_angle_defect", gb.sum_angle_defect},
          {"sum_boundary_turning", gb.sum_boundary_turning},
          {"euler_characteristic", gb.euler_characteristic},
          {"two_pi_chi", gb.two_pi_chi},
          {"residual", gb.residual}};
}

int run_curvature(const CurvatureArgs& args) {
  // Usage first (exit 2), then input (exit 1).
  const VertexAreaKind area = parse_vertex_area_kind(args.area);
  if (args.method != "defect" && args.method != "jet")
    throw UsageError("unknown --method '" + args.method + "' (expected defect or jet)");
  const bool jet_method = args.method == "jet";
  const JetOptions jet_options = parse_jet_args(args.jet);
  std::unique_ptr<Surface> reference;
  if (!args.reference.empty()) reference = parse_surface(args.reference);
  const OutputKind out_kind = output_kind(args.output);
  check_output_path(args.output, "-o");  // before reading a mesh that may be large

  // On a terminal: one transient line naming the stage a big mesh is waiting for, erased
  // before the report (and by its destructor before an error message).
  StageLine stage;
  const LoadedMesh m = load_mesh_args(args.mesh, &stage);
  const HalfedgeMesh& mesh = m.mesh;
  stage.show("computing the curvature of " + std::to_string(mesh.num_faces()) + " faces...");
  Curvature c = compute_curvature(mesh, {area});
  // --method jet: the K column (and the error, the colours) become the jets' K; the
  // Gauss-Bonnet balance stays the angle defect's (exact), beside sum K_jet A_v - 2 pi chi.
  std::optional<Jets> jets;
  JetColumns jet_columns;
  if (jet_method) {
    stage.show("fitting the vertex jets of " + std::to_string(mesh.num_vertices()) + " vertices...");
    jets = fit_vertex_jets(mesh, jet_options);
    jet_columns = apply_jet_curvature(*jets, c);
  }
  const double jet_total = jet_columns.sum_K_area;
  const JetColumns* jet_out = jet_method ? &jet_columns : nullptr;
  const CurvatureSummary summary = summarize_curvature(mesh, c);
  const double k_min = summary.K_min, k_max = summary.K_max, total_area = summary.total_area;
  std::optional<CurvatureError> err;
  if (reference) err = compare_with_surface(mesh, c, *reference);
  const double range = symmetric_colour_range(mesh, c.curvature_density);

  if (out_kind != OutputKind::none) stage.show("writing " + args.output + "...");
  if (out_kind == OutputKind::csv) write_csv(args.output, mesh, c, jet_out);
  if (out_kind == OutputKind::mesh) write_mesh_output(args.output, mesh, c, range, jet_out);
  stage.clear();

  if (args.json) {
    nlohmann::json j = {{"vertices", mesh.num_vertices()},
                        {"faces", mesh.num_faces()},
                        {"area_kind", to_string(area)},
                        {"method", args.method},
                        {"gauss_bonnet", gauss_bonnet_json(c.total)},
                        {"K_min", k_min},
                        {"K_max", k_max},
                        {"area", total_area},
                        {"color_range", range}};
    nlohmann::json comps = nlohmann::json::array();
    for (const auto& gb : c.components) comps.push_back(gauss_bonnet_json(gb));
    j["components"] = comps;
    if (err) j["error"] = {{"max", err->max}, {"l2", err->l2}, {"reference", reference->spec()}};
    if (jets)
      j["jet"] = {{"degree", jets->degree},
                  {"fallbacks", jets->fallbacks},
                  {"boundary_vertices", jets->boundary_vertices},
                  {"max_rings", jets->max_rings},
                  {"max_condition", jets->max_condition},
                  {"sum_K_area", jet_total},
                  {"sum_K_area_minus_two_pi_chi", jet_total - c.total.two_pi_chi}};
    if (!args.output.empty()) j["output"] = args.output;
    print_json(j);
    return 0;
  }
  char buf[512];
  auto& o = std::cout;
  o << args.mesh.path << ": " << mesh.num_vertices() << " vertices, " << mesh.num_faces() << " faces, "
    << c.components.size() << " component(s), " << to_string(area) << " vertex areas\n";
  std::snprintf(buf, sizeof buf,
                "  Gauss-Bonnet   sum Theta %.15g + sum kappa %.15g - 2 pi chi %.15g (chi %ld) = %.3g\n",
                c.total.sum_angle_defect, c.total.sum_boundary_turning, c.total.two_pi_chi,
                c.total.euler_characteristic, c.total.residual);
  o << buf;
  if (jets) {
    std::snprintf(buf, sizeof buf,
                  "  jets           degree %d, %u fallback(s) to a lower degree, up to %d rings, condition <= %.3g\n"
                  "                 sum K_jet A_v - 2 pi chi = %.3g\n",
                  jets->degree, unsigned(jets->fallbacks), jets->max_rings, jets->max_condition,
                  jet_total - c.total.two_pi_chi);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "  K (%s)%s min %.6g  max %.6g  (colour range +-%.6g)\n", args.method.c_str(),
                jet_method ? "       " : "    ", k_min, k_max, range);
  o << buf;
  std::snprintf(buf, sizeof buf, "  area           %.10g\n", total_area);
  o << buf;
  if (err) {
    std::snprintf(buf, sizeof buf, "  error vs %s   max %.6g  l2 (area-weighted RMS) %.6g\n",
                  reference->spec().c_str(), err->max, err->l2);
    o << buf;
  }
  if (!args.output.empty()) o << "  written        " << args.output << "\n";
  return 0;
}

void add_curvature(CLI::App& app, Runner& run) {
  auto args = std::make_shared<CurvatureArgs>();
  auto* sub = app.add_subcommand(
      "curvature", "Discrete Gaussian curvature (angle defect / vertex area) and the Gauss-Bonnet balance");
  add_mesh_args(sub, args->mesh);
  sub->add_option("--method", args->method,
                  "defect (default): angle defect / vertex area; jet: K of the osculating jet fitted at each vertex "
                  "(docs/model.md, \"The reconstructed surface\"), with H, k1, k2 columns");
  add_jet_options(sub, args->jet);
  sub->add_option("--area", args->area, "Vertex area: barycentric (default) or voronoi (mixed, Meyer et al.)");
  sub->add_option("--reference", args->reference,
                  "Analytic surface (e.g. torus:a=2,b=1): compare K_v with its exact K at the closest point");
  sub->add_option("-o,--output", args->output,
                  "Per-vertex results: .csv (vertex,x,y,z,boundary,angle_defect,area,K), or .ply / .vtk with "
                  "K, angle_defect scalars (PLY also coloured, blue < 0 < red)");
  sub->add_flag("--json", args->json, "One JSON object on stdout");
  sub->callback([args, &run] {
    run = [args] { return run_curvature(*args); };
  });
}

}  // namespace
GG_REGISTER_COMMAND(30, add_curvature);
}  // namespace gg::cli
