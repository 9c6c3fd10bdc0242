// Reading triangle meshes from files: OBJ, STL (ASCII/binary), PLY (ASCII/binary, faces
// or triangle strips), OFF, glTF 2 (.gltf/.glb). OBJ, STL, PLY and OFF are read by strict
// readers of ours (io/read_*.cpp): assimp 5.2 clamps bad OFF indices, aborts on a
// truncated OFF, segfaults on a truncated binary PLY, reads past the vertices on a bad PLY
// index, decodes igea.ply's triangle strip as 1 triangle and names no line for a bad OBJ
// index. glTF 2 goes through assimp (aiProcess_Triangulate | ValidateDataStructure, node
// transforms applied). Several meshes in one file are merged; polygons triangulated as
// fans; points and lines dropped with a warning. No welding here (mesh/weld.h), no
// validation beyond what is needed to hand back a soup whose indices are in range and
// whose coordinates are what the file says (mesh/validate.h judges them).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/soup.h"

namespace gg {

struct ImportResult {
  TriangleSoup soup;
  std::string format;                    // "obj", "stl-binary", "stl-ascii", "ply", "off", "gltf", ...
  std::size_t meshes_merged = 1;         // number of meshes in the file that were merged
  std::size_t polygons_triangulated = 0; // input faces with more than 3 corners
  std::vector<std::string> warnings;     // things dropped (points, lines), and similar
};

// Throws InputError with a message naming the file and the problem: missing path,
// directory, empty file, unknown extension, unparsable content, zero faces, truncated
// or inconsistent binary data, indices out of range. Coordinates are returned as read
// (non-finite ones included: validation refuses them with a count).
// glTF and GLB files are imported in a child process (io/contained.h): if assimp
// crashes on the file, this throws InputError "the importer crashed on PATH (signal N:
// NAME)" (without a second "PATH: " prefix).
ImportResult import_mesh(const std::filesystem::path& path);

// For the load pipeline (mesh/load.cpp): import_mesh, with the exact weld of
// mesh/weld.h (tolerance 0) done while reading where the reader can do it: a binary STL's
// corners are welded from the file's bytes (weld_float32_triangles), so its soup of 3
// vertices per face is never made. `vertices_read` is set to the number of vertices the
// file stores (the weld's vertices_before): 3 per face for a binary STL; for every other
// format nothing is welded and it is soup.positions.size(). Same messages as import_mesh.
ImportResult import_mesh_welding(const std::filesystem::path& path, std::size_t& vertices_read);

// The same from the file's bytes in memory; `extension` names the format ("ply" or
// ".ply", any case). Runs in this process (nothing contained: callers that want that
// wrap it in run_contained). Messages are the problem alone, without a file name. A .gltf
// here can use only embedded (data URI) buffers: references to other files are refused.
// import_mesh reads the file and calls the same code.
ImportResult import_mesh_bytes(std::string_view bytes, std::string_view extension);

// The file extensions import_mesh accepts (lower case, with dot).
const std::vector<std::string>& supported_extensions();

}  // namespace gg
