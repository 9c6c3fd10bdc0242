#include "cli/common.h"

#include <cmath>
#include <iostream>
#include <sstream>

#include "core/error.h"

namespace gg::cli {

void add_mesh_args(CLI::App* sub, MeshArgs& args) {
  sub->add_option("MESH", args.path, "Triangle mesh file (OBJ, STL, PLY, OFF, glTF/GLB)")->required();
  sub->add_flag("--repair", args.repair,
                "Repair a broken mesh (drop degenerate, duplicate and unreferenced elements, split "
                "non-manifold edges and vertices, orient consistently and outward) instead of refusing it");
  sub->add_option("--weld-tolerance", args.weld_tolerance,
                  "Merge vertices closer than EPS (default 0: only bit-identical positions)")
      ->check(CLI::NonNegativeNumber);
}

LoadedMesh load_mesh_args(const MeshArgs& args) {
  LoadOptions opt;
  opt.repair = args.repair;
  opt.weld_tolerance = args.weld_tolerance;
  LoadedMesh m = load_mesh(args.path, opt);
  for (const auto& w : m.report.warnings) std::cerr << "warning: " << args.path << ": " << w << "\n";
  for (const auto& c : m.report.repair.changes) std::cerr << "repair: " << args.path << ": " << c << "\n";
  return m;
}

Vec3 parse_vec3(const std::string& text, const std::string& option) {
  Vec3 v;
  std::istringstream in(text);
  std::string part;
  int k = 0;
  while (std::getline(in, part, ',')) {
    if (k == 3) throw UsageError(option + " expects X,Y,Z (three numbers), got '" + text + "'");
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < part.size() && std::isspace(static_cast<unsigned char>(part[used]))) ++used;
    if (part.empty() || used != part.size())
      throw UsageError(option + " expects X,Y,Z (three numbers), got '" + text + "'");
    if (!std::isfinite(x)) throw UsageError(option + " has a non-finite component in '" + text + "'");
    v[k++] = x;
  }
  if (k != 3) throw UsageError(option + " expects X,Y,Z (three numbers), got '" + text + "'");
  return v;
}

nlohmann::json to_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace gg::cli
