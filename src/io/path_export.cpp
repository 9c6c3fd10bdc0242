// Path writers (io/path_export.h). Both viewer formats are ASCII with shortest round-trip
// decimals: a path has thousands to millions of samples, small beside a mesh, and ASCII
// is what every reader of legacy VTK and PLY accepts.
#include "io/path_export.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "core/error.h"
#include "io/export.h"

namespace gg {

PathFormat path_format(const std::string& path, const std::string& option) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".csv") return PathFormat::csv;
  if (ext == ".vtk") return PathFormat::vtk;
  if (ext == ".ply") return PathFormat::ply;
  throw UsageError(option + " " + path + ": unknown path format " +
                   (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") + " (expected .csv, .vtk or .ply)");
}

std::string path_csv_text(const std::vector<PathSample>& samples) {
  std::string s = "t,x,y,z,face,vx,vy,vz,psi,energy\n";
  char buf[512];
  for (const PathSample& p : samples) {
    const int n = std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.t,
                                p.position.x, p.position.y, p.position.z, unsigned(p.face), p.velocity.x, p.velocity.y,
                                p.velocity.z, p.psi, p.energy);
    s.append(buf, std::size_t(n));
  }
  return s;
}

namespace {
void append_vec(std::string& s, const Vec3& v) {
  append_shortest_double(s, v.x);
  s += ' ';
  append_shortest_double(s, v.y);
  s += ' ';
  append_shortest_double(s, v.z);
  s += '\n';
}
}  // namespace

std::string path_vtk_text(const std::vector<PathSample>& samples) {
  const std::size_t n = samples.size();
  std::string s = "# vtk DataFile Version 3.0\ngyrogauss path (t, psi, energy, face per point)\nASCII\nDATASET POLYDATA\n";
  s += "POINTS " + std::to_string(n) + " double\n";
  for (const PathSample& p : samples) append_vec(s, p.position);
  if (n >= 2) {
    // One polyline through every sample in order.
    s += "LINES 1 " + std::to_string(n + 1) + "\n" + std::to_string(n);
    for (std::size_t i = 0; i < n; ++i) s += ' ' + std::to_string(i);
    s += '\n';
  } else if (n == 1) {
    s += "VERTICES 1 2\n1 0\n";
  }
  if (n == 0) return s;
  s += "POINT_DATA " + std::to_string(n) + "\n";
  auto scalars = [&](const char* name, auto get) {
    s += std::string("SCALARS ") + name + " double 1\nLOOKUP_TABLE default\n";
    for (const PathSample& p : samples) {
      append_shortest_double(s, get(p));
      s += '\n';
    }
  };
  scalars("t", [](const PathSample& p) { return p.t; });
  scalars("psi", [](const PathSample& p) { return p.psi; });
  scalars("energy", [](const PathSample& p) { return p.energy; });
  s += "SCALARS face int 1\nLOOKUP_TABLE default\n";
  for (const PathSample& p : samples) s += std::to_string(p.face) + '\n';
  s += "VECTORS velocity double\n";
  for (const PathSample& p : samples) append_vec(s, p.velocity);
  return s;
}

std::string path_ply_text(const std::vector<PathSample>& samples) {
  const std::size_t n = samples.size();
  std::string s = "ply\nformat ascii 1.0\ncomment gyrogauss path: one vertex per sample, an edge between consecutive samples\n";
  s += "element vertex " + std::to_string(n) + "\n";
  s += "property double x\nproperty double y\nproperty double z\nproperty double t\nproperty double psi\n"
       "property double energy\nproperty int face\nproperty double vx\nproperty double vy\nproperty double vz\n";
  s += "element edge " + std::to_string(n >= 2 ? n - 1 : 0) + "\n";
  s += "property int vertex1\nproperty int vertex2\nend_header\n";
  for (const PathSample& p : samples) {
    for (double x : {p.position.x, p.position.y, p.position.z, p.t, p.psi, p.energy}) {
      append_shortest_double(s, x);
      s += ' ';
    }
    s += std::to_string(p.face);
    for (double x : {p.velocity.x, p.velocity.y, p.velocity.z}) {
      s += ' ';
      append_shortest_double(s, x);
    }
    s += '\n';
  }
  for (std::size_t i = 0; i + 1 < n; ++i) s += std::to_string(i) + ' ' + std::to_string(i + 1) + '\n';
  return s;
}

void write_path(const std::filesystem::path& path, const std::vector<PathSample>& samples) {
  switch (path_format(path.string(), "path")) {
    case PathFormat::csv: write_file_atomically(path, path_csv_text(samples)); break;
    case PathFormat::vtk: write_file_atomically(path, path_vtk_text(samples)); break;
    case PathFormat::ply: write_file_atomically(path, path_ply_text(samples)); break;
  }
}

}  // namespace gg
