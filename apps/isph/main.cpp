// isph: the command-line tool. Arguments -> case -> simulation -> output; no physics.
//
// Exit codes: 0 success, 1 unexpected internal error, 2 bad input (case file, --set,
// arguments), 3 output cannot be written, 4 the run diverged or the pressure solve
// kept failing (the last state is written), 5 a validation case missed its tolerance.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <omp.h>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/io/builtin_cases.hpp"
#include "isph/run/runner.hpp"
#include "isph/validate/validate.hpp"

namespace {

constexpr int exit_internal = 1, exit_input = 2, exit_output = 3, exit_diverged = 4, exit_validation = 5;

// The one piece of global state in the project: a signal handler can only set a flag.
// The run polls it after every step, finishes that step, writes its state and stops.
volatile std::sig_atomic_t received_signal = 0;

extern "C" void on_signal(int sig) { received_signal = sig; }

void print_stages(const isph::RunSummary& s) {
  const double total = s.wall_seconds;
  auto row = [&](const char* name, double v) {
    std::printf("  %-14s %8.3f s  %5.1f %%\n", name, v, 100.0 * v / std::max(total, 1e-12));
  };
  row("boundaries", s.stages.boundaries);
  row("neighbours", s.stages.neighbors);
  row("free surface", s.stages.free_surface);
  row("prediction", s.stages.predict);
  row("assembly", s.stages.assembly);
  row("solve", s.stages.solve);
  row("correction", s.stages.correct);
  row("advection", s.stages.advect);
  row("output", s.output_seconds);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isph: incompressible SPH for free-surface flows driven by turning walls"};
  app.require_subcommand(1);

  std::string case_name = "revolving-tank", out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "run a case (default: the paper's revolving tank, one full turn)");
  run->add_option("case", case_name, "a built-in case name or a case file (.toml)");
  run->add_option("--out", out_dir, "output directory (default out/<case name>)");
  run->add_option("--set", sets, "override a setting: key=value (repeatable)")->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
  run->add_flag("--quiet", quiet, "no progress line");
  std::string restart_dir;
  run->add_option("--restart", restart_dir, "continue the run in DIR from its last checkpoint (DIR/case.toml)");

  auto* cases = app.add_subcommand("cases", "list the built-in cases");
  std::string show_name;
  auto* show = app.add_subcommand("show", "print a case file with every setting, ready to edit and run");
  show->add_option("case", show_name, "a built-in case name or a case file")->required();
  show->add_option("--set", sets, "override a setting: key=value (repeatable)")->take_all();

  std::string bench_case = "revolving-tank";
  double bench_time = 0.5;
  auto* bench = app.add_subcommand("bench", "time a run without output: particle-steps per second, time per stage");
  bench->add_option("case", bench_case, "a built-in case name or a case file");
  bench->add_option("--time", bench_time, "simulated time [s] (default 0.5; 0 = the whole case)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--set", sets, "override a setting: key=value (repeatable)")->take_all();
  bench->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 4096));

  std::vector<std::string> validate_names, convergence_names;
  std::string validate_out = "out/validation";
  bool fine = false;
  auto* validate = app.add_subcommand(
      "validate", "run the validation cases against their references; write DIR/report.md; exit 5 if any misses");
  validate->add_option("names", validate_names, "validation cases (default: all)");
  validate->add_flag("--fine", fine, "the finer resolution the tolerances are meant for");
  validate->add_option("--convergence", convergence_names, "run this case at three resolutions, report the order")
      ->take_all();
  validate->add_option("--out", validate_out, "report directory (default out/validation)");
  validate->add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  validate->add_flag("--quiet", quiet, "no progress lines");
  validate->add_option("--set", sets, "change a setting of every case run, key=value (investigations)")->take_all();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : exit_input;
  }

  try {
    if (threads > 0) omp_set_num_threads(threads);
    if (*cases) {
      for (const auto& c : isph::io::builtin_cases()) {
        std::string first;
        for (std::size_t pos = 0; pos < c.toml.size();) {  // first comment line as a summary
          const auto end = c.toml.find('\n', pos);
          const std::string line = c.toml.substr(pos, end - pos);
          if (line.rfind("# ", 0) == 0) {
            first = line.substr(2);
            break;
          }
          pos = end == std::string::npos ? c.toml.size() : end + 1;
        }
        std::printf("%-16s %s\n", c.name.c_str(), first.c_str());
      }
      return 0;
    }
    if (*show) {
      const auto params = isph::load_case(show_name, sets);
      std::printf("# %s, every setting resolved. Run it with: isph run FILE\n%s", params.source().c_str(),
                  isph::io::to_toml(params, isph::case_schema()).c_str());
      return 0;
    }
    if (*validate) {
      isph::validate::ReportOptions opt;
      opt.out_dir = validate_out;
      opt.resolution = fine ? isph::validate::Resolution::fine : isph::validate::Resolution::standard;
      opt.progress = !quiet;
      opt.overrides = sets;
      const auto report = isph::validate::run_report(validate_names, convergence_names, opt);
      for (const auto& c : report.cases) {
        if (!c.error.empty()) std::printf("%-16s the run failed: %s\n", c.name.c_str(), c.error.c_str());
        for (const auto& m : c.measures)
          std::printf("%-16s %-72s %10.4g %-3s <= %-8.4g %s\n", c.name.c_str(), m.name.c_str(), m.value,
                      m.unit.c_str(), m.tolerance, m.pass() ? "pass" : "FAIL");
      }
      for (const auto& cv : report.convergence)
        for (std::size_t k = 0; k < cv.runs.size(); ++k)
          std::printf("convergence %-12s dx = %-10.4g error %-10.4g%s\n", cv.name.c_str(), cv.runs[k].dx,
                      cv.runs[k].convergence_error,
                      k == 0 ? "" : (" order " + std::to_string(cv.orders[k - 1])).c_str());
      if (!report.plot_status.empty()) std::printf("plots %s\n", report.plot_status.c_str());
      std::printf("report: %s\n", (opt.out_dir / "report.md").c_str());
      return report.pass() ? 0 : exit_validation;
    }
    if (*bench) {
      const auto params = isph::load_case(bench_case, sets);
      const auto setup = isph::build_case(params);
      isph::RunOptions opt;
      opt.progress = false;
      opt.end_time = bench_time > 0.0 ? bench_time : setup.end_time;
      const auto s = isph::run_case(setup, params, opt);
      std::printf("case %s: %zu particles (%zu fluid), %lld steps to t = %.4g s on %d threads\n", setup.name.c_str(),
                  s.particles, s.fluid, static_cast<long long>(s.steps), opt.end_time, omp_get_max_threads());
      std::printf("wall time %.3f s, %.4g particle-steps/s, %.1f ns per particle per step\n", s.wall_seconds,
                  s.particle_steps_per_second, 1e9 / s.particle_steps_per_second);
      std::printf("solver iterations per step: mean %.1f, max %d; failed solves %d; wall safeguard used %lld times\n",
                  s.mean_iterations, s.max_iterations, s.failed_solves, static_cast<long long>(s.wall_contacts));
      std::printf("share of the solve in the step: %.1f %%\n", 100.0 * s.stages.solve / s.wall_seconds);
      print_stages(s);
      return 0;
    }
    // run
    if (!restart_dir.empty()) {
      case_name = (std::filesystem::path(restart_dir) / "case.toml").string();
      out_dir = restart_dir;
    }
    const auto params = isph::load_case(case_name, sets);
    const auto setup = isph::build_case(params);
    isph::RunOptions opt;
    opt.restart = !restart_dir.empty();
    opt.out_dir = out_dir.empty() ? std::filesystem::path("out") / setup.name : std::filesystem::path(out_dir);
    opt.progress = !quiet;
    opt.stop_requested = [] { return received_signal != 0; };
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    if (!quiet)
      std::fprintf(stderr, "isph: %s, %zu particles (%zu fluid), to t = %.4g s, output in %s\n", setup.name.c_str(),
                   setup.scene.particles.size(), setup.scene.particles.count(isph::Kind::fluid), setup.end_time,
                   opt.out_dir.c_str());
    const auto s = isph::run_case(setup, params, opt);
    if (s.stopped) {
      std::fprintf(stderr, "isph: stopped by signal %d at t = %.6g s after %lld steps; the frames up to now are in %s\n",
                   static_cast<int>(received_signal), s.end_time, static_cast<long long>(s.steps), opt.out_dir.c_str());
      return 128 + static_cast<int>(received_signal);
    }
    if (s.steps == 0) {
      std::printf("done: the run had already reached its end time, t = %.6g s\n", s.end_time);
      return 0;
    }
    std::printf("done: %lld steps in %.2f s (%.3g particle-steps/s), mean %.1f solver iterations, fluid volume %+.2f %%, "
                "wall safeguard used %lld times\n",
                static_cast<long long>(s.steps), s.wall_seconds, s.particle_steps_per_second, s.mean_iterations,
                100.0 * (s.final_volume / s.initial_volume - 1.0), static_cast<long long>(s.wall_contacts));
    return 0;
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
