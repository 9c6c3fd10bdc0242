// PLY reader (ASCII, binary little- and big-endian), our own: assimp 5.2 segfaults on a
// truncated binary PLY, reads past the vertex array on an index out of range, and turns
// igea.ply's `element tristrips` (one strip with -1 restarts) into 1 triangle instead of
// 268,686. Reads `vertex` (x, y, z of any numeric type), `face` (`vertex_indices` or
// `vertex_index`, polygons triangulated as fans) and `tristrips` (`vertex_indices`,
// decoded with alternating winding, -1 restarts, degenerate strip triangles dropped).
// Other elements and properties are skipped. Every read is bounds-checked, every index
// range-checked.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/huge_pages.h"
#include "io/readers.h"

namespace gg::io_detail {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view s, Type& t) {
  if (s == "char" || s == "int8") t = Type::Int8;
  else if (s == "uchar" || s == "uint8") t = Type::UInt8;
  else if (s == "short" || s == "int16") t = Type::Int16;
  else if (s == "ushort" || s == "uint16") t = Type::UInt16;
  else if (s == "int" || s == "int32") t = Type::Int32;
  else if (s == "uint" || s == "uint32") t = Type::UInt32;
  else if (s == "float" || s == "float32") t = Type::Float32;
  else if (s == "double" || s == "float64") t = Type::Float64;
  else return false;
  return true;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool is_list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

template <class T>
T load(const char* p, bool swap) {
  using U = std::conditional_t<sizeof(T) == 1, std::uint8_t,
            std::conditional_t<sizeof(T) == 2, std::uint16_t,
            std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U bits;
  std::memcpy(&bits, p, sizeof(T));
  if (swap) {
    if constexpr (sizeof(T) == 2) bits = __builtin_bswap16(bits);
    if constexpr (sizeof(T) == 4) bits = __builtin_bswap32(bits);
    if constexpr (sizeof(T) == 8) bits = __builtin_bswap64(bits);
  }
  T value;
  std::memcpy(&value, &bits, sizeof(T));
  return value;
}

// A value of any PLY type, as a double (exact for every integer type PLY has).
double load_as_double(const char* p, Type t, bool swap) {
  switch (t) {
    case Type::Int8: return load<std::int8_t>(p, swap);
    case Type::UInt8: return load<std::uint8_t>(p, swap);
    case Type::Int16: return load<std::int16_t>(p, swap);
    case Type::UInt16: return load<std::uint16_t>(p, swap);
    case Type::Int32: return load<std::int32_t>(p, swap);
    case Type::UInt32: return load<std::uint32_t>(p, swap);
    case Type::Float32: return load<float>(p, swap);
    case Type::Float64: return load<double>(p, swap);
  }
  return 0;
}

// Where the data of one element item goes.
enum class Role { Skip, X, Y, Z, Indices };

// Reads the element data sequentially, in either encoding, with every read checked.
class DataCursor {
 public:
  DataCursor(std::string_view data, Format format) : data_(data), format_(format) {}
  // False when the data ends before the value.
  bool scalar(Type t, double& value) {
    if (format_ == Format::Ascii) {
      const std::string_view token = next_token(data_);
      if (token.empty()) return false;
      if (!parse_double(token, value)) throw InputError("bad number " + quoted(token) + " in the PLY data");
      return true;
    }
    const std::size_t n = type_size(t);
    if (data_.size() < n) return false;
    value = load_as_double(data_.data(), t, format_ == Format::BinaryBig);
    data_.remove_prefix(n);
    return true;
  }
  // Skips `count` values of type t; false when the data ends first.
  bool skip(Type t, std::uint64_t count) {
    if (format_ == Format::Ascii) {
      double ignored;
      for (std::uint64_t i = 0; i < count; ++i)
        if (!scalar(t, ignored)) return false;
      return true;
    }
    const std::uint64_t n = type_size(t) * count;
    if (count > data_.size() || data_.size() < n) return false;
    data_.remove_prefix(std::size_t(n));
    return true;
  }
  std::size_t remaining() const { return data_.size(); }
  // Binary fast paths (read_ply): the bytes ahead, and stepping over n of them (n <=
  // remaining(), checked by the caller).
  const char* peek() const { return data_.data(); }
  void advance(std::size_t n) { data_.remove_prefix(n); }

 private:
  std::string_view data_;
  Format format_;
};

bool is_integer_type(Type t) { return t != Type::Float32 && t != Type::Float64; }

// An index value read as a double, for a message: the integer when it is one (within
// the range of long long), else the number as read ("2.5", "nan", "1e+300"). A plain
// (long long) cast of NaN or 1e300 is undefined behaviour (UBSan, fuzz_ply).
std::string index_text(double v) {
  if (v == std::floor(v) && std::abs(v) < 9.2e18) return std::to_string(static_cast<long long>(v));
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

}  // namespace

void read_ply(std::string_view data, ImportResult& out) {
  out.format = "ply";
  LineReader lines(data);
  std::string_view line;
  if (!lines.next(line) || line != "ply") throw InputError("not a PLY file: it does not start with 'ply'");
  Format format = Format::Ascii;
  bool have_format = false, have_end = false;
  std::vector<Element> elements;
  std::size_t header_end = 0;  // byte offset of the data
  while (lines.next(line)) {
    std::string_view rest = line;
    const std::string_view keyword = next_token(rest);
    const std::string where = "header line " + std::to_string(lines.line_number()) + ": ";
    if (keyword == "format") {
      const std::string_view f = next_token(rest);
      if (f == "ascii") format = Format::Ascii;
      else if (f == "binary_little_endian") format = Format::BinaryLittle;
      else if (f == "binary_big_endian") format = Format::BinaryBig;
      else throw InputError(where + "unknown PLY format " + quoted(f));
      have_format = true;
    } else if (keyword == "element") {
      Element e;
      e.name = std::string(next_token(rest));
      long long count = -1;
      if (e.name.empty() || !parse_int(next_token(rest), count) || count < 0)
        throw InputError(where + "bad element line " + quoted(line));
      e.count = std::uint64_t(count);
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(where + "property before any element");
      Property p;
      std::string_view type = next_token(rest);
      if (type == "list") {
        p.is_list = true;
        if (!parse_type(next_token(rest), p.count_type) || !is_integer_type(p.count_type))
          throw InputError(where + "bad list count type in " + quoted(line));
        type = next_token(rest);
      }
      if (!parse_type(type, p.type)) throw InputError(where + "unknown property type " + quoted(type));
      p.name = std::string(next_token(rest));
      if (p.name.empty()) throw InputError(where + "property without a name");
      elements.back().properties.push_back(std::move(p));
    } else if (keyword == "end_header") {
      have_end = true;
      // The data starts after this line's '\n'.
      const std::size_t at = static_cast<std::size_t>(line.data() - data.data()) + line.size();
      const std::size_t nl = data.find('\n', at);
      header_end = nl == std::string_view::npos ? data.size() : nl + 1;
      break;
    } else if (keyword == "comment" || keyword == "obj_info" || keyword.empty()) {
      // nothing
    } else {
      throw InputError(where + "unexpected " + quoted(keyword) + " in the PLY header");
    }
  }
  if (!have_end) throw InputError("truncated: the PLY header has no 'end_header'");
  if (!have_format) throw InputError("the PLY header has no 'format' line");

  // The vertex count bounds every index; find it first (vertex may follow face).
  std::uint64_t vertex_count = 0;
  bool have_vertices = false;
  for (const Element& e : elements)
    if (e.name == "vertex") vertex_count = e.count, have_vertices = true;
  if (!have_vertices) throw InputError("the PLY file has no 'vertex' element");
  if (vertex_count >= kInvalidIndex) throw InputError("too many vertices: " + std::to_string(vertex_count));

  DataCursor cursor(data.substr(header_end), format);
  auto& positions = out.soup.positions;
  auto& triangles = out.soup.triangles;
  // The smallest encoded item is one byte (ASCII: two characters): no reservation can
  // exceed what the file could hold.
  const std::uint64_t max_items = cursor.remaining() + 1;
  std::vector<Index> polygon;
  std::uint64_t strip_triangles_degenerate = 0;
  bool have_faces = false;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    const bool is_strip = e.name == "tristrips";
    std::vector<Role> roles(e.properties.size(), Role::Skip);
    int xyz_found = 0;
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (is_vertex && !p.is_list) {
        if (p.name == "x") roles[i] = Role::X, ++xyz_found;
        if (p.name == "y") roles[i] = Role::Y, ++xyz_found;
        if (p.name == "z") roles[i] = Role::Z, ++xyz_found;
      }
      if ((is_face || is_strip) && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        roles[i] = Role::Indices;
    }
    if (is_vertex && xyz_found != 3) throw InputError("the PLY vertex element lacks x, y or z");
    if ((is_face || is_strip) && std::find(roles.begin(), roles.end(), Role::Indices) == roles.end())
      throw InputError("the PLY " + e.name + " element has no vertex_indices list");
    if (is_vertex) reserve_huge(positions, std::size_t(std::min(e.count, max_items)));
    if (is_face) reserve_huge(triangles, std::size_t(std::min(e.count, max_items)));
    have_faces = have_faces || ((is_face || is_strip) && e.count > 0);

    // Binary fast paths for the common layouts, with the same results as the general
    // loop below: a vertex element of scalars only (fixed-size records: x, y, z read at
    // their offsets, in property order as below), and a face element whose only
    // property is a list of 1-byte count and 32-bit indices (a triangle whose indices
    // are in range is taken at once). Anything else -- a short record at the end, a
    // polygon, an index out of range -- goes through the general loop for that item,
    // which reads it again from the same place and says what is wrong.
    const bool binary = format != Format::Ascii;
    const bool swap = format == Format::BinaryBig;
    std::size_t record = 0;
    std::vector<std::size_t> offset(e.properties.size(), 0);
    bool fixed_vertex = binary && is_vertex;
    for (std::size_t i = 0; i < e.properties.size() && fixed_vertex; ++i) {
      if (e.properties[i].is_list) fixed_vertex = false;
      offset[i] = record;
      record += type_size(e.properties[i].type);
    }
    const bool fast_face = binary && is_face && e.properties.size() == 1 && e.properties[0].is_list &&
                           roles[0] == Role::Indices && type_size(e.properties[0].count_type) == 1 &&
                           (e.properties[0].type == Type::Int32 || e.properties[0].type == Type::UInt32);
    const bool signed_indices = fast_face && e.properties[0].type == Type::Int32;

    for (std::uint64_t item = 0; item < e.count; ++item) {
      if (fixed_vertex && cursor.remaining() >= record) {
        const char* at = cursor.peek();
        Vec3 p;
        for (std::size_t i = 0; i < e.properties.size(); ++i)
          if (roles[i] != Role::Skip)
            p[roles[i] == Role::X ? 0 : (roles[i] == Role::Y ? 1 : 2)] =
                load_as_double(at + offset[i], e.properties[i].type, swap);
        positions.push_back(p);
        cursor.advance(record);
        continue;
      }
      if (fast_face && cursor.remaining() >= 13 && static_cast<unsigned char>(*cursor.peek()) == 3) {
        const char* at = cursor.peek() + 1;
        std::int64_t v[3];
        for (int k = 0; k < 3; ++k)
          v[k] = signed_indices ? std::int64_t(load<std::int32_t>(at + 4 * k, swap))
                                : std::int64_t(load<std::uint32_t>(at + 4 * k, swap));
        const std::int64_t n = std::int64_t(vertex_count);
        if (v[0] >= 0 && v[0] < n && v[1] >= 0 && v[1] < n && v[2] >= 0 && v[2] < n) {
          triangles.push_back({Index(v[0]), Index(v[1]), Index(v[2])});
          cursor.advance(13);
          continue;
        }
      }
      auto truncated = [&] {
        return InputError("truncated: the data ends in " + e.name + " " + std::to_string(item) + " of " +
                          std::to_string(e.count));
      };
      Vec3 p;
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Property& prop = e.properties[i];
        if (!prop.is_list) {
          if (roles[i] == Role::Skip) {
            if (!cursor.skip(prop.type, 1)) throw truncated();
            continue;
          }
          double value;
          if (!cursor.scalar(prop.type, value)) throw truncated();
          p[roles[i] == Role::X ? 0 : (roles[i] == Role::Y ? 1 : 2)] = value;
          continue;
        }
        double count_value;
        if (!cursor.scalar(prop.count_type, count_value)) throw truncated();
        if (!(count_value >= 0) || count_value != std::floor(count_value) || count_value > 4294967295.0)
          throw InputError(e.name + " " + std::to_string(item) + ": bad list length " + std::to_string(count_value));
        const std::uint64_t count = std::uint64_t(count_value);
        if (roles[i] == Role::Skip) {
          if (!cursor.skip(prop.type, count)) throw truncated();
          continue;
        }
        if (format != Format::Ascii && count * type_size(prop.type) > cursor.remaining()) throw truncated();
        polygon.clear();
        for (std::uint64_t k = 0; k < count; ++k) {
          double v;
          if (!cursor.scalar(prop.type, v)) throw truncated();
          const bool restart = is_strip && v == -1;
          if (!restart && (!(v >= 0) || v != std::floor(v) || v >= double(vertex_count)))
            throw InputError(e.name + " " + std::to_string(item) + ": vertex index " + index_text(v) +
                             " out of range (the file has " + std::to_string(vertex_count) + " vertices)");
          polygon.push_back(restart ? kInvalidIndex : Index(v));
        }
        if (is_face) {
          if (polygon.size() < 3)
            throw InputError("face " + std::to_string(item) + " has " + std::to_string(polygon.size()) +
                             " corners (at least 3 needed)");
          if (polygon.size() > 3) ++out.polygons_triangulated;
          for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
            triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
        } else {
          // Triangle strip: triangle j of a run is (s_j, s_j+1, s_j+2), every second one
          // reversed to keep the orientation; -1 starts a new run.
          std::size_t run_start = 0;
          for (std::size_t k = 0; k <= polygon.size(); ++k) {
            if (k < polygon.size() && polygon[k] != kInvalidIndex) continue;
            for (std::size_t j = run_start; j + 2 < k; ++j) {
              const Index a = polygon[j], b = polygon[j + 1], c = polygon[j + 2];
              if (a == b || b == c || a == c) {
                ++strip_triangles_degenerate;
                continue;
              }
              if ((j - run_start) % 2 == 0) triangles.push_back({a, b, c});
              else triangles.push_back({b, a, c});
            }
            run_start = k + 1;
          }
        }
      }
      if (is_vertex) positions.push_back(p);
    }
  }
  (void)have_faces;
  (void)strip_triangles_degenerate;  // strips join runs through degenerate triangles: normal
}

}  // namespace gg::io_detail
