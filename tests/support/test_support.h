// Shared helpers for the test suite: where the meshes are, and running the CLI.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gg::test {

// ../shared/meshes next to the checkout; empty if this clone has none (tests then
// GTEST_SKIP, saying so).
std::filesystem::path shared_meshes_dir();
// Every mesh file in ../shared/meshes (README.md excluded), sorted by name.
std::vector<std::filesystem::path> shared_mesh_files();
// meshes/ of this repository.
std::filesystem::path bundled_meshes_dir();
// A fresh empty directory for one test's files.
std::filesystem::path scratch_dir(const std::string& name);

struct CliResult {
  int exit_code = -1;   // -1 if killed by a signal
  int signal = 0;       // the signal, if any
  std::string out, err;
};
// Runs the built gyrogauss with these arguments (no shell), capturing both streams.
CliResult run_cli(const std::vector<std::string>& args);

}  // namespace gg::test

#define GG_REQUIRE_SHARED_MESHES()                                                    \
  do {                                                                               \
    if (::gg::test::shared_meshes_dir().empty())                                     \
      GTEST_SKIP() << "no ../shared/meshes beside this clone; third-party mesh tests skipped"; \
  } while (0)
