// Strict OFF reader (Geomview Object File Format, ASCII). assimp 5.2 clamps out-of-range
// face indices silently and aborts on truncated files, hence our own. Accepted:
// a header line `OFF` (also COFF, NOFF, CNOFF, STOFF: the extra per-vertex values are
// ignored), optionally followed by the counts on the same line; `#` comments; blank
// lines; one vertex per line (first three numbers = position) and one face per line
// (`n i_1 ... i_n`, optional colour after). Polygons are triangulated as fans. Every
// index is checked and a file with fewer vertices or faces than its header says is
// refused as truncated. Binary OFF and 4D OFF are refused.
#include <algorithm>
#include <string>
#include <vector>

#include "io/huge_pages.h"
#include "io/readers.h"

namespace gg::io_detail {
namespace {

// The next non-blank line with its comment stripped; false at the end.
bool next_content_line(LineReader& lines, std::string_view& line) {
  while (lines.next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    std::string_view probe = line;
    if (!next_token(probe).empty()) return true;
  }
  return false;
}

std::string at_line(const LineReader& lines) { return "line " + std::to_string(lines.line_number()) + ": "; }

}  // namespace

void read_off(std::string_view data, ImportResult& out) {
  out.format = "off";
  LineReader lines(data);
  std::string_view line;
  if (!next_content_line(lines, line)) throw InputError("not an OFF file: no header line");
  std::string_view rest = line;
  const std::string_view header = next_token(rest);
  static const char* const kHeaders[] = {"OFF", "COFF", "NOFF", "CNOFF", "STOFF", "STCOFF", "STNOFF", "STCNOFF"};
  if (std::find(std::begin(kHeaders), std::end(kHeaders), header) == std::end(kHeaders)) {
    if (header.size() >= 3 && header.substr(header.size() - 3) == "OFF")
      throw InputError("unsupported OFF variant " + quoted(header) + " (only 3D ASCII OFF, COFF, NOFF, STOFF)");
    throw InputError("not an OFF file: the first line is " + quoted(header) + ", expected 'OFF'");
  }
  std::string_view counts = rest;
  if (next_token(counts).empty()) {  // counts on the next line
    if (!next_content_line(lines, line)) throw InputError("truncated: no vertex/face counts after the header");
    rest = line;
  } else if (std::string_view probe = rest; next_token(probe) == "BINARY") {
    throw InputError("binary OFF is not supported");
  }
  long long nv = -1, nf = -1, ne = 0;
  {
    const std::string_view a = next_token(rest), b = next_token(rest), c = next_token(rest);
    if (!parse_int(a, nv) || !parse_int(b, nf) || (!c.empty() && !parse_int(c, ne)))
      throw InputError(at_line(lines) + "bad counts " + quoted(line) + ", expected 'vertices faces edges'");
    if (nv < 0 || nf < 0 || nv >= static_cast<long long>(kInvalidIndex))
      throw InputError(at_line(lines) + "impossible counts " + quoted(line));
  }
  // Each vertex line needs at least 6 bytes ("0 0 0\n"), each face 8: the header cannot
  // make us reserve more than the file could hold.
  auto& positions = out.soup.positions;
  auto& triangles = out.soup.triangles;
  reserve_huge(positions, std::size_t(std::min<long long>(nv, static_cast<long long>(data.size() / 6 + 1))));
  reserve_huge(triangles, std::size_t(std::min<long long>(nf, static_cast<long long>(data.size() / 8 + 1))));
  for (long long v = 0; v < nv; ++v) {
    if (!next_content_line(lines, line))
      throw InputError("truncated: the header says " + std::to_string(nv) + " vertices, the file ends after " +
                       std::to_string(v));
    rest = line;
    Vec3 p;
    for (int c = 0; c < 3; ++c) {
      const std::string_view token = next_token(rest);
      if (!parse_double(token, p[c]))
        throw InputError(at_line(lines) + "bad vertex coordinate " + quoted(token) + " (vertex " +
                         std::to_string(v) + ")");
    }
    positions.push_back(p);
  }
  std::vector<Index> polygon;
  for (long long f = 0; f < nf; ++f) {
    if (!next_content_line(lines, line))
      throw InputError("truncated: the header says " + std::to_string(nf) + " faces, the file ends after " +
                       std::to_string(f));
    rest = line;
    long long n = 0;
    const std::string_view count_token = next_token(rest);
    if (!parse_int(count_token, n) || n < 0)
      throw InputError(at_line(lines) + "bad corner count " + quoted(count_token) + " (face " + std::to_string(f) + ")");
    if (n < 3)
      throw InputError(at_line(lines) + "face " + std::to_string(f) + " has " + std::to_string(n) +
                       " corners (at least 3 needed)");
    polygon.clear();
    for (long long i = 0; i < n; ++i) {
      const std::string_view token = next_token(rest);
      long long index = 0;
      if (token.empty())
        throw InputError(at_line(lines) + "face " + std::to_string(f) + " lists " + std::to_string(i) +
                         " of its " + std::to_string(n) + " corners");
      if (!parse_int(token, index))
        throw InputError(at_line(lines) + "bad vertex index " + quoted(token) + " (face " + std::to_string(f) + ")");
      if (index < 0 || index >= nv)
        throw InputError(at_line(lines) + "vertex index " + std::to_string(index) + " out of range (face " +
                         std::to_string(f) + "; the file has " + std::to_string(nv) + " vertices)");
      polygon.push_back(Index(index));
    }
    if (n > 3) ++out.polygons_triangulated;
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i)
      triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
  }
}

}  // namespace gg::io_detail
