// The whole road from a file to a mesh the algorithms can use: import -> weld ->
// validate -> (repair -> validate again) -> halfedge connectivity. Every command that
// takes a MESH goes through here, so they all refuse the same inputs the same way.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mesh/halfedge_mesh.h"
#include "mesh/repair.h"
#include "mesh/validate.h"
#include "mesh/weld.h"

namespace gg {

struct LoadOptions {
  bool repair = false;
  double weld_tolerance = 0.0;  // 0: exact-position welding
};

struct LoadReport {
  std::string format;
  std::size_t meshes_merged = 1;
  std::size_t polygons_triangulated = 0;
  WeldResult weld;
  ValidationReport validation;       // of the welded soup, before any repair
  RepairReport repair;               // empty unless options.repair and something was wrong
  std::vector<std::string> warnings; // importer warnings and harmless findings
};

struct LoadedMesh {
  HalfedgeMesh mesh;
  LoadReport report;
};

// Throws InputError "PATH: <reason>" when the file cannot be read or the mesh is
// refused (with "; rerun with --repair" when repair would help).
LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options = {});

// The same from a soup already in memory (generated meshes, tests).
LoadedMesh load_soup(TriangleSoup soup, const LoadOptions& options = {}, const std::string& name = "mesh");

}  // namespace gg
