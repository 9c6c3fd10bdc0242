// gyrogauss curvature MESH [--area barycentric|voronoi] [--reference SURFACE]
//                          [-o OUT.csv|OUT.ply|OUT.vtk] [--json]            (CLI.md)
// Discrete Gaussian curvature and the Gauss-Bonnet balance (MODEL.md section 3).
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
#include "io/export.h"
#include "surfaces/surface.h"

namespace gg::cli {
namespace {

struct CurvatureArgs {
  MeshArgs mesh;
  std::string area = "barycentric";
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

// Symmetric colour range of the PLY colour map: the 98th percentile of |K| over
// non-isolated vertices, so that a few spikes (sharp CAD corners, scan noise) do not
// wash the rest out to white; the largest |K| if that percentile is 0.
double colour_range(const HalfedgeMesh& mesh, const std::vector<double>& k) {
  std::vector<double> a;
  a.reserve(k.size());
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (!mesh.is_isolated_vertex(v)) a.push_back(std::abs(k[v]));
  if (a.empty()) return 0;
  const std::size_t i = std::min(a.size() - 1, std::size_t(0.98 * double(a.size())));
  std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(i), a.end());
  double r = a[i];
  if (r == 0) r = *std::max_element(a.begin(), a.end());
  return r;
}

void write_csv(const std::string& path, const HalfedgeMesh& mesh, const Curvature& c) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open for writing");
  out << "vertex,x,y,z,boundary,angle_defect,area,K\n";
  char buf[256];
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3& p = mesh.position(v);
    // For a boundary vertex the angle_defect column holds 0 (its turning is not curvature).
    std::snprintf(buf, sizeof buf, "%u,%.17g,%.17g,%.17g,%d,%.17g,%.17g,%.17g\n", v, p.x, p.y, p.z,
                  int(c.boundary[v]), c.angle_defect[v], c.vertex_area[v], c.curvature_density[v]);
    out << buf;
  }
  out.flush();
  if (!out) throw InputError(path + ": write failed");
}

void write_mesh_output(const std::string& path, const HalfedgeMesh& mesh, const Curvature& c, double range) {
  VertexAttributes attr;
  attr.scalars.push_back({"K", c.curvature_density});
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
  std::unique_ptr<Surface> reference;
  if (!args.reference.empty()) reference = parse_surface(args.reference);
  const OutputKind out_kind = output_kind(args.output);
  check_output_path(args.output, "-o");  // before reading a mesh that may be large

  const LoadedMesh m = load_mesh_args(args.mesh);
  const HalfedgeMesh& mesh = m.mesh;
  const Curvature c = compute_curvature(mesh, {area});
  double k_min = 0, k_max = 0, total_area = 0;
  bool any = false;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.is_isolated_vertex(v)) continue;
    const double k = c.curvature_density[v];
    k_min = any ? std::min(k_min, k) : k;
    k_max = any ? std::max(k_max, k) : k;
    any = true;
  }
  for (double a : c.face_area) total_area += a;
  std::optional<CurvatureError> err;
  if (reference) err = compare_with_surface(mesh, c, *reference);
  const double range = colour_range(mesh, c.curvature_density);

  if (out_kind == OutputKind::csv) write_csv(args.output, mesh, c);
  if (out_kind == OutputKind::mesh) write_mesh_output(args.output, mesh, c, range);

  if (args.json) {
    nlohmann::json j = {{"vertices", mesh.num_vertices()},
                        {"faces", mesh.num_faces()},
                        {"area_kind", to_string(area)},
                        {"gauss_bonnet", gauss_bonnet_json(c.total)},
                        {"K_min", k_min},
                        {"K_max", k_max},
                        {"area", total_area},
                        {"color_range", range}};
    nlohmann::json comps = nlohmann::json::array();
    for (const auto& gb : c.components) comps.push_back(gauss_bonnet_json(gb));
    j["components"] = comps;
    if (err) j["error"] = {{"max", err->max}, {"l2", err->l2}, {"reference", reference->spec()}};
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
  std::snprintf(buf, sizeof buf, "  K              min %.6g  max %.6g  (colour range +-%.6g)\n", k_min, k_max, range);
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
