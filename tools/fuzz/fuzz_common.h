// The body shared by the importer fuzz targets: bytes -> import_mesh_bytes -> weld ->
// validate -> (repair -> validate) -> HalfedgeMesh::build -> mesh_info, the road that
// mesh/load.cpp takes for a file, spelled out so that each contract on the way is
// checked separately. InputError from the importer, and a refusal by validation, are
// the normal outcomes. Everything else is a bug and aborts (the fuzzer keeps the input):
//   - an exception other than InputError anywhere (it escapes LLVMFuzzerTestOneInput);
//   - an imported soup with an index out of range (import.h promises in-range indices);
//   - weld changing the face count or leaving an index out of range;
//   - HalfedgeMesh::build refusing a soup that validation accepted;
//   - repair throwing on a soup whose fatal findings are all repairable, or leaving any
//     validate() finding (repair.h promises none) or a soup that does not build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/error.h"
#include "io/import.h"
#include "mesh/edge_table.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/mesh_info.h"
#include "mesh/repair.h"
#include "mesh/validate.h"
#include "mesh/weld.h"

namespace gg::fuzz {

// Aborts (the fuzzer keeps the input); with GG_FUZZ_THROW_ON_BUG defined (the regression
// test, tests/test_fuzz_regressions.cpp) throws std::logic_error instead.
[[noreturn]] inline void bug(const char* what, const char* detail = "") {
#ifdef GG_FUZZ_THROW_ON_BUG
  throw std::logic_error(std::string("FUZZ BUG: ") + what + " " + detail);
#else
  std::fprintf(stderr, "FUZZ BUG: %s %s\n", what, detail);
  std::abort();
#endif
}

inline void check_indices(const TriangleSoup& soup, const char* stage) {
  for (const Triangle& t : soup.triangles)
    for (Index i : t)
      if (i >= soup.positions.size()) bug(stage, "left a vertex index out of range");
}

inline void build_and_inspect(TriangleSoup soup, const EdgeTable& edges, const char* stage) {
  try {
    const HalfedgeMesh mesh = edges.corner_edge.size() == soup.triangles.size() * 3
                                  ? HalfedgeMesh::build(std::move(soup), edges)
                                  : HalfedgeMesh::build(std::move(soup));
    const MeshInfo info = mesh_info(mesh);
    if (info.faces != mesh.num_faces()) bug("mesh_info", "counted the faces wrong");
  } catch (const InputError& e) {
    bug(stage, e.what());
  }
}

// Soups larger than this are imported and validated but not repaired: CGAL's repair of a
// 100k-face soup takes seconds, which would turn into timeouts, not findings.
inline constexpr std::size_t kMaxRepairFaces = 20000;

inline int run_pipeline(const std::uint8_t* data, std::size_t size, std::string_view extension) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  ImportResult imported;
  try {
    imported = import_mesh_bytes(bytes, extension);
  } catch (const InputError&) {
    return 0;
  }
  TriangleSoup soup = std::move(imported.soup);
  check_indices(soup, "import");
  const std::size_t faces = soup.triangles.size();
  // Weld exactly on most inputs, with a tolerance on some (chosen by the input's size,
  // so that an input always takes the same branch).
  const double tolerance = size % 5 == 1 ? 1e-3 : (size % 5 == 3 ? 0.25 : 0.0);
  weld_vertices(soup, tolerance);
  if (soup.triangles.size() != faces) bug("weld", "changed the number of faces");
  check_indices(soup, "weld");

  EdgeTable edges;
  const ValidationReport report = validate(soup, &edges);
  if (report.usable()) {
    build_and_inspect(std::move(soup), edges, "build after validation passed:");
    return 0;
  }
  for (const Finding& f : report.findings)
    if (f.fatal && !f.repairable) return 0;  // refused, as it should be
  if (soup.triangles.size() > kMaxRepairFaces) return 0;
  try {
    repair(soup);
  } catch (const InputError& e) {
    bug("repair threw on a repairable soup:", e.what());
  }
  check_indices(soup, "repair");
  EdgeTable edges_after;
  const ValidationReport after = validate(soup, &edges_after);
  if (!after.findings.empty()) bug("repair left a finding:", after.findings.front().describe().c_str());
  build_and_inspect(std::move(soup), edges_after, "build after repair:");
  return 0;
}

}  // namespace gg::fuzz
