#include "view/path_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

#include "core/error.h"

namespace gg {
namespace {

constexpr const char* kHeader = "t,x,y,z,face,vx,vy,vz,psi,energy";
constexpr const char* kColumns[10] = {"t", "x", "y", "z", "face", "vx", "vy", "vz", "psi", "energy"};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

}  // namespace

std::vector<PathSample> parse_path_csv(const std::string& text, const std::string& name, std::uint64_t num_faces) {
  std::vector<PathSample> out;
  std::size_t pos = 0, line_no = 0;
  bool header_seen = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line = trim(std::string_view(text).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (!header_seen) {
      if (line != kHeader)
        throw InputError(name + ": line 1: header '" + std::string(line.substr(0, 120)) +
                         "' has the wrong columns for a path (expected " + kHeader + ", as simulate -o writes)");
      header_seen = true;
      continue;
    }
    if (line.empty()) continue;
    const std::string where = name + ": line " + std::to_string(line_no) + ": ";
    double v[10];
    std::size_t col = 0, start = 0;
    while (true) {
      std::size_t comma = line.find(',', start);
      const std::string_view field = trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos
                                                                                               : comma - start));
      if (col >= 10) throw InputError(where + "more than 10 columns (wrong columns for a path)");
      if (col == 4) {
        std::uint64_t f = 0;
        const auto r = std::from_chars(field.data(), field.data() + field.size(), f);
        if (r.ec != std::errc() || r.ptr != field.data() + field.size())
          throw InputError(where + "column 'face' is '" + std::string(field.substr(0, 40)) +
                           "', not a non-negative integer");
        if (num_faces != 0 && f >= num_faces)
          throw InputError(where + "face " + std::to_string(f) + " out of range: the mesh has " +
                           std::to_string(num_faces) + " faces (is the path from another mesh?)");
        v[col] = double(f);
      } else {
        double x = 0;
        const auto r = std::from_chars(field.data(), field.data() + field.size(), x);
        if (r.ec != std::errc() || r.ptr != field.data() + field.size() || field.empty()) {
          throw InputError(where + "column '" + kColumns[col] + "' is '" + std::string(field.substr(0, 40)) +
                           "', not a number");
        }
        if (std::isnan(x)) throw InputError(where + "column '" + kColumns[col] + "' is NaN");
        if (!std::isfinite(x)) throw InputError(where + "column '" + kColumns[col] + "' is infinite");
        v[col] = x;
      }
      ++col;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (col != 10)
      throw InputError(where + std::to_string(col) + " columns, expected 10 (wrong columns for a path)");
    PathSample s;
    s.t = v[0];
    s.position = {v[1], v[2], v[3]};
    s.face = Index(v[4]);
    s.velocity = {v[5], v[6], v[7]};
    s.psi = v[8];
    s.energy = v[9];
    if (!out.empty() && s.t < out.back().t)
      throw InputError(where + "t " + std::to_string(s.t) + " is before the previous row's " +
                       std::to_string(out.back().t) + " (a path's t does not decrease)");
    out.push_back(s);
  }
  if (!header_seen) throw InputError(name + ": empty file (expected a path CSV with the header " + std::string(kHeader) + ")");
  if (out.empty()) throw InputError(name + ": no samples after the header");
  return out;
}

std::vector<PathSample> read_path_csv(const std::filesystem::path& path, std::uint64_t num_faces) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": read error");
  return parse_path_csv(ss.str(), path.string(), num_faces);
}

}  // namespace gg
