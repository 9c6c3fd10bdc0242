// The disk's path for viewers: legacy VTK polydata (one polyline; t, psi, energy, face as
// point data, velocity as point vectors) for ParaView, and PLY (vertices with the same
// properties, edges between consecutive samples) for MeshLab, beside the CSV that
// `simulate -o` has always written (t,x,y,z,face,vx,vy,vz,psi,energy). The format follows
// the extension, as for `curvature -o`. Written atomically (io/export.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/vec.h"

namespace gg {

// One row of the path CSV.
struct PathSample {
  double t = 0;
  Vec3 position;
  Index face = 0;
  Vec3 velocity;
  double psi = 0, energy = 0;
};

enum class PathFormat { csv, vtk, ply };

// By extension (case-insensitive): .csv, .vtk, .ply; anything else is a UsageError naming
// the option and the path.
PathFormat path_format(const std::string& path, const std::string& option);

// Writes the samples in the format of the extension; InputError if it cannot be written.
void write_path(const std::filesystem::path& path, const std::vector<PathSample>& samples);

// The CSV text (header and rows at %.17g), the ASCII VTK and the ASCII PLY as strings.
std::string path_csv_text(const std::vector<PathSample>& samples);
std::string path_vtk_text(const std::vector<PathSample>& samples);
std::string path_ply_text(const std::vector<PathSample>& samples);

}  // namespace gg
