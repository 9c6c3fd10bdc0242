// The path of `top --html`: the top study (studies/top_study.h) keeps theta and phi only,
// so the page's path is the same walk run again with every sample kept (face, position,
// psi): the same icosphere, field model, disk, start and sample_dt as run_top_study, and
// checked against the study's final position (the walk is deterministic).
#pragma once

#include <vector>

#include "io/path_export.h"
#include "mesh/load.h"
#include "studies/top_study.h"

namespace gg::view {

struct TopMeshPath {
  LoadedMesh mesh;
  std::vector<PathSample> samples;
};

// Throws std::runtime_error (an internal error) if the rerun does not end where the study's
// walk ended.
TopMeshPath top_mesh_path(const TopStudyOptions& options, const TopStudyResult& study);

}  // namespace gg::view
