// Small helpers shared by the surface implementations (not part of the public API).
#pragma once

#include <charconv>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/vec.h"

namespace gg::detail {

// Shortest text that reads back as the same double ("1", "1.5", "0.1").
inline std::string format_number(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// Surface parameters must be finite and positive: UsageError naming surface and key.
inline void require_positive(const char* surface, const char* key, double value) {
  if (!std::isfinite(value) || !(value > 0))
    throw UsageError(std::string(surface) + ": " + key + "=" + format_number(value) +
                     " must be a positive finite number");
}

// Tangent part of w at a point with unit normal n: P w = w - (w . n) n.
inline Vec3 tangent_part(const Vec3& n, const Vec3& w) { return w - dot(w, n) * n; }

}  // namespace gg::detail
