// The two kinds of failure the program reports (CLI.md): bad input (exit 1) and bad
// usage (exit 2). Library code throws these; the CLI turns them into messages and codes.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>

namespace gg {

// Unreadable or invalid input: a mesh that cannot be used, impossible parameters. Exit 1.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A malformed request: unknown surface key, contradictory options. Exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number for a message: %.6g, so that 1e-9 does not read "0.000000" (std::to_string).
inline std::string message_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace gg
