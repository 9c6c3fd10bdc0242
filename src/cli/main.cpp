// gyrogauss: one program, one subcommand per capability (CLI.md). Exit codes: 0 done,
// 1 bad input, 2 usage error.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "core/error.h"
#include "io/huge_pages.h"

namespace gg::cli {
namespace {
std::vector<std::pair<int, CommandAdder>>& registry() {
  static std::vector<std::pair<int, CommandAdder>> r;
  return r;
}
}  // namespace
bool register_command(int order, CommandAdder adder) {
  registry().emplace_back(order, adder);
  return true;
}
}  // namespace gg::cli

int main(int argc, char** argv) {
  using namespace gg;
  CLI::App app{"gyrogauss: discrete differential geometry on triangle meshes, and the spinning disk "
               "that moves like a charge in a field equal to the Gaussian curvature"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gyrogauss 0.1.0");
  cli::Runner run;
  auto& reg = cli::registry();
  std::stable_sort(reg.begin(), reg.end(), [](auto& a, auto& b) { return a.first < b.first; });
  for (auto& [order, adder] : reg) adder(app, run);
  // An unknown first word is named (CLI11 alone says only "A subcommand is required").
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == argv[1];
    }
    if (!found) {
      std::cerr << "error: unknown subcommand '" << argv[1] << "' (known: " << known << ")\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  if (!run) return 2;
  // Every command: freed blocks below 32 MB stay in the heap for the next allocation
  // instead of going back to the kernel to be zeroed again (io/huge_pages.h; the program
  // only, never the library). simulate on 1.31M faces: CPU 3-9% less, peak 4 MB lower (docs/performance.md).
  keep_freed_memory_for_reuse();
  try {
    return run();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: internal error: " << e.what() << "\n";
    return 1;
  }
}
