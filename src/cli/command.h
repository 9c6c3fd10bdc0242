// How a subcommand joins the program: each cli/cmd_*.cpp defines a function that adds
// its CLI11 subcommand and registers it with GG_REGISTER_COMMAND(order, fn). No central
// list to edit. The function sets `run` (from the subcommand's callback) to the work to
// do once parsing has succeeded; main() calls it and maps exceptions to exit codes:
// InputError -> 1, UsageError -> 2 (CLI.md).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace gg::cli {

using Runner = std::function<int()>;
using CommandAdder = void (*)(CLI::App& app, Runner& run);

bool register_command(int order, CommandAdder adder);

}  // namespace gg::cli

#define GG_REGISTER_COMMAND(order, fn) \
  static const bool gg_registered_##fn = ::gg::cli::register_command(order, fn)
