// bsc: the pipeline on the command line. Exit codes: 0 success, 2 bad input or usage,
// 1 internal error, 130 interrupted.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "process_tuning.h"
#include "atomic_file.h"
#include "cli_support.h"
#include "commands.h"
#include "errors.h"

namespace bsc::cli {
namespace {
std::vector<std::pair<int, CommandAdder>>& registry() {
  static std::vector<std::pair<int, CommandAdder>> commands;
  return commands;
}
}  // namespace

int register_command(int order, CommandAdder adder) {
  registry().emplace_back(order, adder);
  return order;
}

void add_registered_commands(CLI::App& app, CommandRun& run) {
  auto commands = registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [order, adder] : commands) adder(app, run);
}
}  // namespace bsc::cli

int main(int argc, char** argv) {
  bsc::tune_process_for_batch_work();
  CLI::App app{"BSC Rig: consistent skeletons and rigs from human pose sequences"};
  app.set_version_flag("--version", std::string("bsc ") + BSC_VERSION);
  app.require_subcommand(1);
  bsc::cli::CommandRun run;
  bsc::cli::add_registered_commands(app, run);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  bsc::cli::install_interrupt_handlers();
  try {
    return run ? run() : 2;
  } catch (const bsc::InputError& e) {
    std::cerr << "bsc: " << e.what() << '\n';
    return 2;
  } catch (const bsc::Cancelled&) {
    std::cerr << "bsc: cancelled\n";
    return 130;
  } catch (const std::bad_alloc&) {
    std::cerr << "bsc: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "bsc: internal error: " << e.what() << '\n';
    return 1;
  }
}
