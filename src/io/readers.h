// Internal to io/: the format readers behind import_mesh (io/import.h). Each takes the
// whole file in memory and fills an ImportResult, throwing InputError with the problem
// (import_mesh prefixes the file name). Not part of the library's interface.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/error.h"
#include "io/import.h"

namespace gg::io_detail {

void read_obj(std::string_view data, ImportResult& out);
void read_off(std::string_view data, ImportResult& out);
void read_ply(std::string_view data, ImportResult& out);
// weld: a binary STL's corners are welded exactly while read (weld_float32_triangles),
// `vertices_read` set to the corners stored; otherwise (and for ASCII STL) every corner
// is its own vertex and vertices_read is left alone.
void read_stl(std::string_view data, ImportResult& out, bool weld = false, std::size_t* vertices_read = nullptr);
// glTF 2 (.gltf, or .glb when `binary`) through assimp, from memory. A .gltf's external
// buffers are read relative to `dir`; with dir null (bytes not from a file) they are
// refused.
void read_gltf_assimp(std::string_view data, bool binary, const std::filesystem::path* dir, ImportResult& out);

// A line-by-line cursor over text, counting lines (1-based) for messages.
class LineReader {
 public:
  explicit LineReader(std::string_view data) : data_(data) {}
  // The next line without its '\n' (and '\r'); false at the end.
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const std::size_t end = data_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? data_.size() : end;
    line = data_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end == std::string_view::npos ? data_.size() : end + 1;
    ++line_number_;
    return true;
  }
  std::size_t line_number() const { return line_number_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Splits off the next whitespace-separated token of `s` (empty when none is left).
inline std::string_view next_token(std::string_view& s) {
  std::size_t i = 0;
  while (i < s.size() && is_space(s[i])) ++i;
  std::size_t j = i;
  while (j < s.size() && !is_space(s[j])) ++j;
  std::string_view token = s.substr(i, j - i);
  s.remove_prefix(j);
  return token;
}

// The whole token as a double (accepts a leading '+', "nan", "inf"); false otherwise.
inline bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  // Magnitudes beyond double (1e999) or below its normal range (1e-310) are reported as
  // out of range, value untouched: strtod gives the infinity or the (sub)normal they
  // denote, so that an overflow reaches validation as a non-finite coordinate.
  if (ec == std::errc::result_out_of_range && ptr == token.data() + token.size()) {
    const std::string copy(token);
    value = std::strtod(copy.c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && ptr == token.data() + token.size();
}

// The whole token as a signed integer; false otherwise.
inline bool parse_int(std::string_view token, long long& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && ptr == token.data() + token.size();
}

inline std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string r(s.substr(0, kMax));
  for (char& c : r)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + r + (s.size() > kMax ? "...'" : "'");
}

}  // namespace gg::io_detail
