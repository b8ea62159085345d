// isph: the command-line tool. Arguments -> case -> simulation -> output; no physics.
// Each subcommand is in its own file, cmd_NAME.cpp; this one registers them, runs the
// chosen one and turns the library's errors into exit codes.
//
// Exit codes: 0 success, 1 unexpected internal error, 2 bad input (case file, --set,
// arguments, a damaged checkpoint), 3 output cannot be written (also: another run holds
// the output folder's lock), 4 the run diverged or the pressure solve kept failing (the
// last state is written), 5 a validation case missed its tolerance.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <omp.h>
#include <vector>

#include "commands.hpp"
#include "isph/core/error.hpp"

using namespace isph::cli;

int main(int argc, char** argv) {
  CLI::App app{"isph: incompressible SPH for free-surface flows driven by turning walls"};
  app.require_subcommand(1);

  // In the order `isph --help` lists them.
  SharedOptions shared;
  const std::vector<Command> commands = {add_run(app, shared),  add_cases(app, shared),     add_show(app, shared),
                                         add_bench(app, shared), add_reproduce(app, shared), add_validate(app, shared)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : exit_input;
  }

  try {
    if (shared.threads > 0) omp_set_num_threads(shared.threads);
    for (const auto& command : commands)
      if (*command.app) return command.run();
    return exit_internal;  // not reached: the parse requires one subcommand
  } catch (const isph::InputError& e) {
    std::fprintf(stderr, "isph: error: %s\n", e.what());
    return exit_input;
  } catch (const isph::OutputError& e) {
    std::fprintf(stderr, "isph: error: %s\n", e.what());
    return exit_output;
  } catch (const isph::DivergenceError& e) {
    std::fprintf(stderr, "\nisph: the run stopped: %s\n", e.what());
    return exit_diverged;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isph: internal error: %s\n", e.what());
    return exit_internal;
  }
}
