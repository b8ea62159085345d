#pragma once
// The subcommands of the isph tool: each cmd_NAME.cpp adds one to the app and says what
// it does when chosen; main.cpp registers them all and turns errors into exit codes.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace isph::cli {

// The exit codes (main.cpp says what each means).
constexpr int exit_internal = 1, exit_input = 2, exit_output = 3, exit_diverged = 4, exit_validation = 5;

// Options that several subcommands take, each bound to the same variable in all of them.
struct SharedOptions {
  std::vector<std::string> sets;  ///< --set key=value, in the order given
  int threads = 0;                ///< --threads; 0 leaves OpenMP's default
  bool quiet = false;             ///< --quiet
};

// A registered subcommand: its node in the app, and what it does when it is the one
// chosen, returning the exit code. Its own options live as long as `run`.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_run(CLI::App& app, SharedOptions& shared);
Command add_cases(CLI::App& app, SharedOptions& shared);
Command add_show(CLI::App& app, SharedOptions& shared);
Command add_bench(CLI::App& app, SharedOptions& shared);
Command add_reproduce(CLI::App& app, SharedOptions& shared);
Command add_validate(CLI::App& app, SharedOptions& shared);

}  // namespace isph::cli
