#include "mesh/load.h"

#include "core/error.h"
#include "io/import.h"
#include "mesh/edge_table.h"

namespace gg {

namespace {

// load_soup, for a soup of which `prewelded_from` > 0 says it is already welded exactly
// (the reader did it: import_mesh_welding) from that many vertices. The exact pass of
// weld_vertices is then the identity, so only a tolerance weld is left to run.
LoadedMesh load_soup_welded(TriangleSoup soup, const LoadOptions& options, const std::string& name,
                            std::size_t prewelded_from) {
  if (!(options.weld_tolerance >= 0) || !std::isfinite(options.weld_tolerance))
    throw UsageError("--weld-tolerance must be a finite number >= 0");
  LoadReport report;
  if (prewelded_from > 0 && options.weld_tolerance == 0.0) {
    report.weld.vertices_before = prewelded_from;
    report.weld.vertices_after = soup.positions.size();
  } else {
    report.weld = weld_vertices(soup, options.weld_tolerance);
    if (prewelded_from > 0) report.weld.vertices_before = prewelded_from;
  }
  EdgeTable edges;
  report.validation = validate(soup, &edges);
  const ValidationReport* final_report = &report.validation;
  ValidationReport after;
  if (options.repair && !report.validation.findings.empty()) {
    // Not repairable (non-finite coordinates, bad indices): refuse before touching it.
    for (const Finding& f : report.validation.findings)
      if (f.fatal && !f.repairable) throw InputError(name + ": " + report.validation.refusal());
    report.repair = repair(soup);
    after = validate(soup, &edges);
    final_report = &after;
    if (!after.usable())
      throw InputError(name + ": repair left " + after.refusal() + " (please report this mesh)");
  }
  if (!final_report->usable()) throw InputError(name + ": " + final_report->refusal());
  for (const Finding& f : final_report->findings)
    if (!f.fatal) report.warnings.push_back(f.describe());
  try {
    // Validation leaves its edge table behind unless it had to filter faces, and then
    // the mesh was refused above.
    if (edges.corner_edge.size() == soup.triangles.size() * 3)
      return LoadedMesh{HalfedgeMesh::build(std::move(soup), std::move(edges)), std::move(report)};
    return LoadedMesh{HalfedgeMesh::build(std::move(soup)), std::move(report)};
  } catch (const InputError& e) {
    // Validation passed, so this is a gap between validate() and build(): say so.
    throw InputError(name + ": " + e.what());
  }
}

}  // namespace

LoadedMesh load_soup(TriangleSoup soup, const LoadOptions& options, const std::string& name) {
  return load_soup_welded(std::move(soup), options, name, 0);
}

LoadedMesh load_mesh(const std::filesystem::path& path, const LoadOptions& options) {
  std::size_t vertices_read = 0;
  ImportResult imported = import_mesh_welding(path, vertices_read);
  const std::string name = path.string();
  const bool prewelded = vertices_read != imported.soup.positions.size();
  LoadedMesh out = load_soup_welded(std::move(imported.soup), options, name, prewelded ? vertices_read : 0);
  out.report.format = imported.format;
  out.report.meshes_merged = imported.meshes_merged;
  out.report.polygons_triangulated = imported.polygons_triangulated;
  out.report.warnings.insert(out.report.warnings.begin(), imported.warnings.begin(), imported.warnings.end());
  return out;
}

}  // namespace gg
