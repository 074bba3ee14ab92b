#pragma once
// Each `bsc` subcommand lives in its own cmd_*.cpp and registers itself with
// BSC_REGISTER_COMMAND(order, function); main() adds them in `order`.
#include <CLI/CLI.hpp>
#include <functional>

namespace bsc::cli {

// Set by the chosen subcommand's callback; main() runs it after parsing and maps
// exceptions to exit codes (InputError -> 2, others -> 1).
using CommandRun = std::function<int()>;
using CommandAdder = void (*)(CLI::App& app, CommandRun& run);

// Registry filled by static initialisers in the command files.
int register_command(int order, CommandAdder adder);
void add_registered_commands(CLI::App& app, CommandRun& run);

}  // namespace bsc::cli

#define BSC_CONCAT_INNER(a, b) a##b
#define BSC_CONCAT(a, b) BSC_CONCAT_INNER(a, b)
#define BSC_REGISTER_COMMAND(order, adder)                            \
  static const int BSC_CONCAT(bsc_command_registered_, __COUNTER__) = \
      ::bsc::cli::register_command(order, adder)
