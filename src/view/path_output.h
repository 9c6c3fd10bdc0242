// The path outputs of `simulate` (-o PATH.csv|PATH.vtk|PATH.ply, --html VIEW.html): the
// walk keeps writing CSV rows to one stream; PathOutputs hands it the -o file itself when
// that is a .csv, or an anonymous temporary file otherwise, and at the end reads the rows
// back (exact: %.17g) to write the VTK / PLY (io/path_export.h) and the page
// (view/view_page.h). Both of those are written atomically.
#pragma once

#include <cstdio>
#include <string>

#include "mesh/halfedge_mesh.h"
#include "view/view_page.h"

namespace gg::view {

class PathOutputs {
 public:
  // UsageError for an -o of another extension; with html, InputError when three.js is not
  // built in (view_page.h). Call before the work.
  PathOutputs(std::string output, std::string html);
  ~PathOutputs();
  PathOutputs(const PathOutputs&) = delete;
  PathOutputs& operator=(const PathOutputs&) = delete;

  // The CSV stream with its header written, or nullptr when there is nothing to write.
  // InputError when the file cannot be opened.
  std::FILE* open();
  // Closes the stream and writes the VTK / PLY and the page. The page shows the mesh
  // coloured by K (angle defect) and the path named `path_name`.
  void finish(const HalfedgeMesh& mesh, const std::string& title, const std::string& path_name);

 private:
  std::string output_, html_;
  bool csv_file_ = false;
  std::FILE* stream_ = nullptr;
};

}  // namespace gg::view
