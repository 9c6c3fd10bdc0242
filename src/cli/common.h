// Pieces every subcommand shares: the MESH argument with --repair / --weld-tolerance,
// vector arguments "X,Y,Z", JSON on stdout.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "core/vec.h"
#include "mesh/load.h"

namespace gg::cli {

struct MeshArgs {
  std::string path;
  bool repair = false;
  double weld_tolerance = 0.0;
};

// Adds the positional MESH and the --repair and --weld-tolerance options.
void add_mesh_args(CLI::App* sub, MeshArgs& args);

// Loads through gg::load_mesh; prints warnings and what repair changed to stderr.
LoadedMesh load_mesh_args(const MeshArgs& args);

// "X,Y,Z" -> Vec3; throws UsageError naming the option on anything else (NaN included).
Vec3 parse_vec3(const std::string& text, const std::string& option);

nlohmann::json to_json(const Vec3& v);

// One JSON object on stdout, nothing else (CLI.md).
void print_json(const nlohmann::json& j);

}  // namespace gg::cli
