// The 3D view (docs/view.md): one self-contained HTML file, readable offline from file://,
// with three.js embedded (view/three_embed.h). It shows the mesh coloured by K (a
// diverging map, blue < 0 < red, symmetric range at the 98th percentile of |K| as for
// `curvature -o`) with a legend, the paths as ribbons on the surface, and on the first
// path an animated disk in the tangent plane whose marked radius turns with psi; play,
// pause, a time slider; orbit, zoom and pan. Geometry and paths go as base64 typed arrays
// (float32 positions, uint32 indices, uint8 colours).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/path_export.h"
#include "mesh/halfedge_mesh.h"
#include "reconstruction/jets.h"

namespace gg::view {

struct ViewPath {
  std::string name;
  std::vector<PathSample> samples;
};

enum class ViewColor { curvature, none };

struct ViewOptions {
  std::string title;                 // shown top left and as the page title
  ViewColor color = ViewColor::curvature;
  bool jet_method = false;           // K of the vertex jets instead of the angle defect
  JetOptions jets;
  // A path longer than this is thinned to every k-th sample (first and last kept) for the
  // page only: the ribbon and the disk need no more.
  std::size_t max_path_samples = 200000;
  double disk_radius = 0.03;  // the disk's radius on the page, in bounding-box diagonals
};

// Throws InputError when three.js was not embedded at build time (run tools/setup.sh and
// rebuild), before any work. Call first.
void require_three();

// Writes the page atomically (a temporary file in the same folder, then rename): an
// unwritable path or a path sample whose face is out of range is an InputError and leaves
// no file. Returns the number of bytes written.
std::size_t write_view_page(const std::filesystem::path& out, const HalfedgeMesh& mesh,
                            const std::vector<ViewPath>& paths, const ViewOptions& options);

// The same page as a string (what write_view_page writes).
std::string view_page_html(const HalfedgeMesh& mesh, const std::vector<ViewPath>& paths, const ViewOptions& options);

// Per-vertex K as the page colours it (angle defect / vertex area, or the jets' K; 0 at
// isolated vertices) and the symmetric colour range (98th percentile of |K|).
std::vector<double> view_vertex_curvature(const HalfedgeMesh& mesh, const ViewOptions& options);
double view_colour_range(const HalfedgeMesh& mesh, const std::vector<double>& k);

std::string base64_encode(const void* data, std::size_t bytes);

}  // namespace gg::view
