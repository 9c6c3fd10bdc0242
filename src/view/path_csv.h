// Reading the disk's path back: the CSV of `simulate -o` (header
// t,x,y,z,face,vx,vy,vz,psi,energy), strictly: the header exactly, ten numeric columns per
// row, every value finite, the face an integer below the mesh's face count (a path written
// on another mesh is refused rather than drawn in the wrong place), t non-decreasing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/path_export.h"

namespace gg {

// Throws InputError "PATH: line L: <what>" (wrong columns, a NaN or infinite value naming
// its column, a face out of range, t decreasing, no rows). num_faces = 0: no face check.
std::vector<PathSample> read_path_csv(const std::filesystem::path& path, std::uint64_t num_faces);

// The same on text already in memory; `name` stands for the path in messages.
std::vector<PathSample> parse_path_csv(const std::string& text, const std::string& name, std::uint64_t num_faces);

}  // namespace gg
