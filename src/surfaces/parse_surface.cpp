// Surface specs "NAME:key=value,..." (CLI.md "Surfaces") -> analytic surfaces.
#include <charconv>
#include <cmath>
#include <map>
#include <vector>

#include "core/error.h"
#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface_detail.h"

namespace gg {

namespace {

struct SurfaceKind {
  const char* name;
  std::vector<std::pair<const char*, double>> defaults;  // keys in spec order
};

const std::vector<SurfaceKind>& surface_kinds() {
  static const std::vector<SurfaceKind> kinds = {
      {"plane", {{"size", 1}}},
      {"sphere", {{"R", 1}}},
      {"ellipsoid", {{"a", 1}, {"b", 1.5}, {"c", 2}}},
      {"torus", {{"a", 2}, {"b", 1}}},
      {"cylinder", {{"r", 1}, {"h", 2}}},
      {"cone", {{"r", 1}, {"h", 2}}},
      {"saddle", {{"c", 1}, {"size", 1}}},
      {"catenoid", {{"c", 1}, {"h", 1}}},
  };
  return kinds;
}

std::string known_names() {
  std::string s;
  for (const auto& k : surface_kinds()) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

std::string known_keys(const SurfaceKind& kind) {
  std::string s;
  for (const auto& [key, value] : kind.defaults) s += (s.empty() ? "" : ", ") + std::string(key);
  return s;
}

double parse_value(const std::string& spec, const std::string& key, const std::string& text) {
  double value = 0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto r = std::from_chars(first, last, value);
  if (text.empty() || r.ec != std::errc() || r.ptr != last)
    throw UsageError("surface '" + spec + "': value of " + key + " is not a number: '" + text + "'");
  if (!std::isfinite(value))
    throw UsageError("surface '" + spec + "': value of " + key + " must be finite, got '" + text + "'");
  return value;
}

}  // namespace

std::unique_ptr<Surface> parse_surface(const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string name = spec.substr(0, colon);
  const SurfaceKind* kind = nullptr;
  for (const auto& k : surface_kinds())
    if (name == k.name) kind = &k;
  if (!kind)
    throw UsageError("unknown surface '" + name + "' in '" + spec + "' (known: " + known_names() + ")");

  std::map<std::string, double> values;
  for (const auto& [key, value] : kind->defaults) values[key] = value;
  if (colon != std::string::npos) {
    const std::string params = spec.substr(colon + 1);
    if (params.empty())
      throw UsageError("surface '" + spec + "': expected key=value after ':' (keys of " + name +
                       ": " + known_keys(*kind) + ")");
    std::map<std::string, bool> seen;
    std::size_t start = 0;
    while (start <= params.size()) {
      const auto comma = params.find(',', start);
      const std::string item =
          params.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto eq = item.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("surface '" + spec + "': expected key=value, got '" + item + "'");
      const std::string key = item.substr(0, eq);
      if (!values.count(key))
        throw UsageError("surface '" + spec + "': unknown key '" + key + "' for " + name +
                         " (keys: " + known_keys(*kind) + ")");
      if (seen[key]) throw UsageError("surface '" + spec + "': key '" + key + "' given twice");
      seen[key] = true;
      values[key] = parse_value(spec, key, item.substr(eq + 1));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }

  // Constructors check the values (positive, finite, b < a for the torus, ...).
  const std::string n = name;
  if (n == "plane") return std::make_unique<Plane>(values["size"]);
  if (n == "sphere") return std::make_unique<Sphere>(values["R"]);
  if (n == "ellipsoid") return std::make_unique<Ellipsoid>(values["a"], values["b"], values["c"]);
  if (n == "torus") return std::make_unique<Torus>(values["a"], values["b"]);
  if (n == "cylinder") return std::make_unique<Cylinder>(values["r"], values["h"]);
  if (n == "cone") return std::make_unique<Cone>(values["r"], values["h"]);
  if (n == "saddle") return std::make_unique<Saddle>(values["c"], values["size"]);
  return std::make_unique<Catenoid>(values["c"], values["h"]);
}

}  // namespace gg
