#include "cli/plot.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>

#include "core/error.h"

namespace gg::cli {

namespace {
std::filesystem::path find_tools_script(const std::string& script) {
  if (const char* dir = std::getenv("GG_TOOLS_DIR")) {
    const std::filesystem::path p = std::filesystem::path(dir) / script;
    if (std::filesystem::exists(p)) return p;
  }
  std::error_code ec;
  std::filesystem::path d = std::filesystem::read_symlink("/proc/self/exe", ec).parent_path();
  for (int i = 0; !ec && i < 8 && !d.empty(); ++i, d = d.parent_path()) {
    const std::filesystem::path p = d / "tools" / script;
    if (std::filesystem::exists(p)) return p;
    if (d == d.parent_path()) break;
  }
  return {};
}
}  // namespace

int run_python(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    dup2(STDERR_FILENO, STDOUT_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::filesystem::path require_plot_script(const std::string& script) {
  if (access(kPython, X_OK) != 0)
    throw InputError(std::string("--plot needs ") + kPython + " (Debian package python3), which is missing");
  if (run_python({kPython, "-c", "import matplotlib"}) != 0)
    throw InputError(std::string("--plot needs matplotlib for ") + kPython +
                     " (Debian package python3-matplotlib), which is missing");
  const std::filesystem::path p = find_tools_script(script);
  if (p.empty())
    throw InputError("--plot: tools/" + script + " not found (set GG_TOOLS_DIR to the tools directory)");
  return p;
}

}  // namespace gg::cli
