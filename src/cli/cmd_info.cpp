// gyrogauss info MESH [--repair] [--weld-tolerance EPS] [--json]  (CLI.md)
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli/command.h"
#include "cli/common.h"
#include "mesh/mesh_info.h"
#include "report/report.h"

namespace gg::cli {
namespace {

struct InfoArgs {
  MeshArgs mesh;
  bool json = false;
};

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
      StageLine stage;  // on a terminal: what a big mesh is waiting for, erased before the report
      const LoadedMesh m = load_mesh_args(args->mesh, &stage);
      stage.show("counting the components and boundary loops of " + std::to_string(m.mesh.num_faces()) + " faces...");
      const MeshInfo info = mesh_info(m.mesh);
      stage.clear();
      if (args->json)
        print_json(nlohmann::json::parse(report::info_json(m)));  // report/report.h: the same as Python's info()
      else
        print_table(args->mesh.path, m, info);
      return 0;
    };
  });
}

}  // namespace
GG_REGISTER_COMMAND(10, add_info);
}  // namespace gg::cli
