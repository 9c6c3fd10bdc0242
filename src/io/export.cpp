// Writing meshes with per-vertex results: OBJ, binary little-endian PLY, legacy ASCII VTK
// polydata. Each file is assembled in memory, written to a temporary file in the target
// directory and renamed over the target (rename is atomic within one file system), so a
// failed write leaves neither a half file nor a clobbered old one.
#include "io/export.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <system_error>

#include "core/error.h"

namespace gg {
namespace {

// Shortest decimal that reads back to the same double (std::to_chars): exact round trip,
// like %.17g but without the noise digits.
void append_double(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

void append_uint(std::string& s, std::uint64_t x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}

template <class T>
void append_le(std::string& s, T value) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
            std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
  U bits;
  std::memcpy(&bits, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    if constexpr (sizeof(T) == 4) bits = __builtin_bswap32(bits);
    if constexpr (sizeof(T) == 8) bits = __builtin_bswap64(bits);
  }
  char bytes[sizeof(T)];
  std::memcpy(bytes, &bits, sizeof(T));
  s.append(bytes, sizeof(T));
}

bool is_identifier(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(),
                     [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

void check_inputs(const TriangleSoup& soup, const VertexAttributes& attributes) {
  const std::size_t n = soup.positions.size();
  for (std::size_t f = 0; f < soup.triangles.size(); ++f)
    for (Index i : soup.triangles[f])
      if (i >= n)
        throw InputError("cannot write: face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
                         " of " + std::to_string(n));
  std::set<std::string> names = {"x", "y", "z", "red", "green", "blue"};
  for (const VertexScalar& s : attributes.scalars) {
    if (!is_identifier(s.name))
      throw InputError("cannot write: scalar name '" + s.name + "' is not a plain identifier");
    if (!names.insert(s.name).second)
      throw InputError("cannot write: scalar name '" + s.name + "' is used twice or reserved");
    if (s.values.size() != n)
      throw InputError("cannot write: scalar '" + s.name + "' has " + std::to_string(s.values.size()) +
                       " values for " + std::to_string(n) + " vertices");
  }
  if (!attributes.colors.empty() && attributes.colors.size() != n)
    throw InputError("cannot write: " + std::to_string(attributes.colors.size()) + " colours for " +
                     std::to_string(n) + " vertices");
}

std::string obj_text(const TriangleSoup& soup) {
  std::string s = "# written by gyrogauss\n";
  s.reserve(soup.positions.size() * 64 + soup.triangles.size() * 24);
  for (const Vec3& p : soup.positions) {
    s += "v ";
    append_double(s, p.x);
    s += ' ';
    append_double(s, p.y);
    s += ' ';
    append_double(s, p.z);
    s += '\n';
  }
  for (const Triangle& t : soup.triangles) {
    s += 'f';
    for (Index i : t) {
      s += ' ';
      append_uint(s, std::uint64_t(i) + 1);
    }
    s += '\n';
  }
  return s;
}

std::string ply_bytes(const TriangleSoup& soup, const VertexAttributes& attributes) {
  std::string s = "ply\nformat binary_little_endian 1.0\ncomment written by gyrogauss\n";
  s += "element vertex " + std::to_string(soup.positions.size()) + "\n";
  s += "property double x\nproperty double y\nproperty double z\n";
  for (const VertexScalar& sc : attributes.scalars) s += "property double " + sc.name + "\n";
  const bool colors = !attributes.colors.empty();
  if (colors) s += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  s += "element face " + std::to_string(soup.triangles.size()) + "\n";
  s += "property list uchar int vertex_indices\nend_header\n";
  s.reserve(s.size() + soup.positions.size() * (24 + 8 * attributes.scalars.size() + 3) +
            soup.triangles.size() * 13);
  for (std::size_t v = 0; v < soup.positions.size(); ++v) {
    append_le(s, soup.positions[v].x);
    append_le(s, soup.positions[v].y);
    append_le(s, soup.positions[v].z);
    for (const VertexScalar& sc : attributes.scalars) append_le(s, sc.values[v]);
    if (colors)
      for (std::uint8_t c : attributes.colors[v]) append_le(s, c);
  }
  for (const Triangle& t : soup.triangles) {
    append_le(s, std::uint8_t(3));
    for (Index i : t) append_le(s, std::int32_t(i));
  }
  return s;
}

std::string vtk_text(const TriangleSoup& soup, const VertexAttributes& attributes) {
  const std::size_t n = soup.positions.size(), nf = soup.triangles.size();
  std::string s = "# vtk DataFile Version 3.0\ngyrogauss mesh\nASCII\nDATASET POLYDATA\n";
  s += "POINTS " + std::to_string(n) + " double\n";
  for (const Vec3& p : soup.positions) {
    append_double(s, p.x);
    s += ' ';
    append_double(s, p.y);
    s += ' ';
    append_double(s, p.z);
    s += '\n';
  }
  s += "POLYGONS " + std::to_string(nf) + " " + std::to_string(4 * nf) + "\n";
  for (const Triangle& t : soup.triangles) {
    s += '3';
    for (Index i : t) {
      s += ' ';
      append_uint(s, i);
    }
    s += '\n';
  }
  if (attributes.scalars.empty() && attributes.colors.empty()) return s;
  s += "POINT_DATA " + std::to_string(n) + "\n";
  for (const VertexScalar& sc : attributes.scalars) {
    s += "SCALARS " + sc.name + " double 1\nLOOKUP_TABLE default\n";
    for (double x : sc.values) {
      append_double(s, x);
      s += '\n';
    }
  }
  if (!attributes.colors.empty()) {
    // VTK colour scalars are floats in [0, 1].
    s += "COLOR_SCALARS rgb 3\n";
    for (const auto& c : attributes.colors) {
      for (int k = 0; k < 3; ++k) {
        if (k) s += ' ';
        append_double(s, c[k] / 255.0);
      }
      s += '\n';
    }
  }
  return s;
}

void write_atomically(const std::filesystem::path& path, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw InputError(path.string() + ": cannot write: directory " + dir.string() + " does not exist");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path.string() + ": cannot write: is a directory");
  std::string temp_name = ".";
  temp_name += path.filename().string();
  temp_name += ".tmp-";
  temp_name += std::to_string(::getpid());
  temp_name += '-';
  temp_name += std::to_string(counter++);
  const std::filesystem::path temp = dir / temp_name;
  FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr)
    throw InputError(path.string() + ": cannot write: " + std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
  const bool flushed = std::fflush(file) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    const std::string reason = std::strerror(errno);
    std::filesystem::remove(temp, ec);
    throw InputError(path.string() + ": write failed: " + reason);
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw InputError(path.string() + ": cannot write: " + ec.message());
  }
}

}  // namespace

void write_mesh(const std::filesystem::path& path, const TriangleSoup& soup, const VertexAttributes& attributes) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".obj" && ext != ".ply" && ext != ".vtk")
    throw UsageError(path.string() + ": unknown output format " +
                     (ext.empty() ? std::string("(no extension)") : "'" + ext + "'") +
                     "; supported: .obj, .ply, .vtk");
  check_inputs(soup, attributes);
  if (ext == ".obj") write_atomically(path, obj_text(soup));
  else if (ext == ".ply") write_atomically(path, ply_bytes(soup, attributes));
  else write_atomically(path, vtk_text(soup, attributes));
}

void write_file_atomically(const std::filesystem::path& path, const std::string& bytes) {
  write_atomically(path, bytes);
}

void append_shortest_double(std::string& s, double x) { append_double(s, x); }

// Blue (0, 0, 255) at -range, white at 0, red (255, 0, 0) at +range, linear in between
// and clamped outside. Mirror-symmetric: the colour of -v is that of v with red and blue
// swapped. A non-finite value is grey; range <= 0 (or non-finite) gives the sign's colour.
std::array<std::uint8_t, 3> diverging_color(double value, double range) {
  if (std::isnan(value)) return {128, 128, 128};
  double t;
  if (!(range > 0) || !std::isfinite(range)) t = value > 0 ? 1.0 : (value < 0 ? -1.0 : 0.0);
  else t = std::clamp(value / range, -1.0, 1.0);
  const auto fade = static_cast<std::uint8_t>(std::lround(255.0 * (1.0 - std::abs(t))));
  if (t < 0) return {fade, fade, 255};
  return {255, fade, fade};
}

}  // namespace gg
