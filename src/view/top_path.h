// The path of `top --html`: the top study's own walk, every sample kept
// (TopStudyOptions::keep_path: face, position, velocity, psi, energy), on the study's
// icosphere, generated again here (a few ms; the study does not hand its mesh out).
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

// The icosphere of `options` and the study's path. Throws std::runtime_error (an internal
// error) if the study was run without options.keep_path.
TopMeshPath top_mesh_path(const TopStudyOptions& options, const TopStudyResult& study);

}  // namespace gg::view
