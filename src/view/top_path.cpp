#include "view/top_path.h"

#include <cstdio>
#include <stdexcept>

#include "surfaces/surface.h"

namespace gg::view {

TopMeshPath top_mesh_path(const TopStudyOptions& o, const TopStudyResult& r) {
  if (!o.keep_path || r.path.empty())
    throw std::runtime_error("top --html: the top study was run without keep_path");
  // As run_top_study (studies/top_study.cpp): the icosphere of radius R.
  char spec[64];
  std::snprintf(spec, sizeof spec, "sphere:R=%.17g", r.disk.radius);
  const auto surface = parse_surface(spec);
  GenerateOptions g;
  g.resolution = o.resolution;
  return {load_soup(generate_mesh(*surface, g), {}, spec), r.path};
}

}  // namespace gg::view
