// PNG plots for the commands that make them (compare, converge): a tools/plot_*.py
// script run with Debian's /usr/bin/python3 and its python3-matplotlib.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gg::cli {

inline constexpr const char* kPython = "/usr/bin/python3";

// Checks, before any computation, that the plot can be made: python3 and matplotlib
// present and tools/SCRIPT found ($GG_TOOLS_DIR, else the first tools/ walking up from
// the executable's folder: build trees live inside the source tree). Returns the
// script's path; throws InputError naming what is missing.
std::filesystem::path require_plot_script(const std::string& script);

// Runs the program args[0] with args (no shell), its stdout sent to our stderr (stdout
// may be one JSON object). Returns its exit code, or -1.
int run_python(const std::vector<std::string>& args);

}  // namespace gg::cli
