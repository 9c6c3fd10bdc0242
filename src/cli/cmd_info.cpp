// gyrogauss info MESH [--repair] [--weld-tolerance EPS] [--json]  (CLI.md)
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/common.h"
#include "mesh/mesh_info.h"

namespace gg::cli {
namespace {

struct InfoArgs {
  MeshArgs mesh;
  bool json = false;
};

nlohmann::json info_json(const LoadedMesh& m, const MeshInfo& info) {
  using nlohmann::json;
  json comps = json::array();
  for (const auto& c : info.components)
    comps.push_back({{"vertices", c.vertices}, {"edges", c.edges}, {"faces", c.faces},
                     {"boundary_loops", c.boundary_loops}, {"euler_characteristic", c.euler_characteristic},
                     {"genus", c.genus}, {"closed", c.closed}, {"area", c.area}});
  json findings = json::array();
  for (const auto& f : m.report.validation.findings)
    findings.push_back({{"defect", defect_key(f.defect)}, {"count", f.count}, {"first", f.first},
                        {"fatal", f.fatal}, {"message", f.describe()}});
  return {
      {"vertices", info.vertices},
      {"faces", info.faces},
      {"edges", info.edges},
      {"isolated_vertices", info.isolated_vertices},
      {"boundary_edges", info.boundary_edges},
      {"boundary_loops", info.boundary_loops},
      {"components", info.components.size()},
      {"euler_characteristic", info.euler_characteristic},
      {"genus", info.genus},
      {"closed", info.closed},
      // A mesh that reaches this point passed validation (or was repaired): manifold,
      // consistently oriented, outward on closed components, no degenerate faces.
      {"manifold", true},
      {"oriented", true},
      {"degenerate_faces", 0},
      {"area", info.area},
      {"min_edge_length", info.min_edge_length},
      {"mean_edge_length", info.mean_edge_length},
      {"max_edge_length", info.max_edge_length},
      {"bbox_min", to_json(info.bbox_min)},
      {"bbox_max", to_json(info.bbox_max)},
      {"format", m.report.format},
      {"meshes_merged", m.report.meshes_merged},
      {"polygons_triangulated", m.report.polygons_triangulated},
      {"welded_vertices", m.report.weld.merged()},
      {"findings", findings},
      {"repairs", m.report.repair.changes},
      {"per_component", comps},
  };
}

void print_table(const std::string& path, const LoadedMesh& m, const MeshInfo& info) {
  auto& o = std::cout;
  char buf[256];
  o << path << " (" << m.report.format << ")\n";
  o << "  vertices            " << info.vertices;
  if (info.isolated_vertices) o << " (" << info.isolated_vertices << " unreferenced)";
  if (m.report.weld.merged()) o << " after welding " << m.report.weld.merged();
  o << "\n";
  o << "  faces               " << info.faces << "\n";
  o << "  edges               " << info.edges << " (" << info.boundary_edges << " on the boundary)\n";
  o << "  components          " << info.components.size() << "\n";
  o << "  boundary loops      " << info.boundary_loops << "\n";
  o << "  Euler characteristic " << info.euler_characteristic << "\n";
  o << "  genus               " << info.genus << "\n";
  o << "  closed              " << (info.closed ? "yes" : "no") << "\n";
  std::snprintf(buf, sizeof buf, "  area                %.10g\n", info.area);
  o << buf;
  std::snprintf(buf, sizeof buf, "  edge length         min %.6g  mean %.6g  max %.6g\n", info.min_edge_length,
                info.mean_edge_length, info.max_edge_length);
  o << buf;
  std::snprintf(buf, sizeof buf, "  bounding box        (%.6g, %.6g, %.6g) - (%.6g, %.6g, %.6g)\n", info.bbox_min.x,
                info.bbox_min.y, info.bbox_min.z, info.bbox_max.x, info.bbox_max.y, info.bbox_max.z);
  o << buf;
  if (info.components.size() > 1 && info.components.size() <= 20) {
    o << "  per component: faces, chi, genus, boundary loops\n";
    for (std::size_t i = 0; i < info.components.size(); ++i) {
      const auto& c = info.components[i];
      o << "    #" << i << "  " << c.faces << "  " << c.euler_characteristic << "  " << c.genus << "  "
        << c.boundary_loops << "\n";
    }
  }
}

void add_info(CLI::App& app, Runner& run) {
  auto args = std::make_shared<InfoArgs>();
  auto* sub = app.add_subcommand("info", "Load, weld and validate a mesh; report its topology and size");
  add_mesh_args(sub, args->mesh);
  sub->add_flag("--json", args->json, "One JSON object on stdout");
  sub->callback([args, &run] {
    run = [args] {
      const LoadedMesh m = load_mesh_args(args->mesh);
      const MeshInfo info = mesh_info(m.mesh);
      if (args->json)
        print_json(info_json(m, info));
      else
        print_table(args->mesh.path, m, info);
      return 0;
    };
  });
}

}  // namespace
GG_REGISTER_COMMAND(10, add_info);
}  // namespace gg::cli
