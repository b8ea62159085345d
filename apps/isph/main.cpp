// isph: the command-line tool. Arguments -> case -> simulation -> output; no physics.
//
// Exit codes: 0 success, 1 unexpected internal error, 2 bad input (case file, --set,
// arguments, a damaged checkpoint), 3 output cannot be written (also: another run holds
// the output folder's lock), 4 the run diverged or the pressure solve kept failing (the
// last state is written), 5 a validation case missed its tolerance.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <omp.h>
#include <sys/resource.h>

#include <cmath>
#include <utility>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/io/builtin_cases.hpp"
#include "isph/reproduce/reproduce.hpp"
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
  long long bench_steps = 0, bench_particles = 0;
  bench->add_option("--steps", bench_steps, "stop after this many steps (default: run to --time)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--particles", bench_particles,
                    "about this many fluid particles: the case's spacing scaled by sqrt(fluid / N)")
      ->check(CLI::PositiveNumber);

  std::string repro_out = "out/reproduce";
  bool coarse = false, no_animations = false;
  auto* reproduce = app.add_subcommand(
      "reproduce", "the paper's section 6 (Figs. 5-11): seven one-turn runs, figures, metrics.json and report.md");
  reproduce->add_option("--out", repro_out, "output directory (default out/reproduce)");
  reproduce->add_option("--set", sets, "override a setting in every run: key=value (repeatable)")->take_all();
  reproduce->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
  reproduce->add_flag("--coarse", coarse, "particle spacing 2.5 mm instead of the paper's 1 mm (a quick look)");
  reproduce->add_flag("--no-animations", no_animations, "skip the animated GIFs");
  int concurrent_runs = 0;
  reproduce
      ->add_option("--concurrent-runs", concurrent_runs,
                   "runs done side by side, each on its share of the threads (default: one per thread)")
      ->check(CLI::Range(1, 7));
  std::vector<std::string> only_runs;
  reproduce->add_option("--runs", only_runs, "only these runs (e.g. inertial-1.5); the paper's statements need all seven")
      ->delimiter(',');
  reproduce->add_flag("--quiet", quiet, "no progress lines");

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
      auto params = isph::load_case(bench_case, sets);
      if (bench_particles > 0) {
        // A 2D case: the fluid count goes as 1 / dx^2.
        const auto probe = isph::build_case(params);
        std::size_t fluid = 0;
        for (auto k : probe.scene.particles.kind) fluid += k == isph::Kind::fluid;
        const double dx = probe.scheme.dx * std::sqrt(static_cast<double>(fluid) / static_cast<double>(bench_particles));
        sets.push_back("discretisation.spacing=" + std::to_string(dx));
        params = isph::load_case(bench_case, sets);
      }
      auto setup = isph::build_case(params);
      isph::RunOptions opt;
      opt.progress = false;
      opt.end_time = bench_time > 0.0 && bench_steps == 0 ? bench_time : setup.end_time;
      opt.max_steps = bench_steps;
      // The particles move into the run (the setup's copy would stay allocated beside it).
      const auto s = isph::run_case(std::move(setup), params, opt);
      std::printf("case %s: %zu particles (%zu fluid, dx = %.4g m), %lld steps to t = %.4g s on %d threads\n",
                  setup.name.c_str(), s.particles, s.fluid, setup.scheme.dx, static_cast<long long>(s.steps),
                  s.end_time, omp_get_max_threads());
      std::printf("wall time %.3f s, %.4g particle-steps/s, %.1f ns per particle per step\n", s.wall_seconds,
                  s.particle_steps_per_second, 1e9 / s.particle_steps_per_second);
      std::printf("CPU time of the steps %.3f s (all threads)\n", s.cpu_seconds);
      std::printf("solver iterations per step: mean %.1f, max %d; failed solves %d; wall safeguard used %lld times\n",
                  s.mean_iterations, s.max_iterations, s.failed_solves, static_cast<long long>(s.wall_contacts));
      if (setup.scheme.solver.preconditioner == isph::linalg::Preconditioner::amg)
        std::printf("multigrid set-ups: %lld in %lld steps\n", static_cast<long long>(s.amg_setups),
                    static_cast<long long>(s.steps));
      if (setup.scheme.viscous_scheme == isph::ViscousScheme::backward_euler)
        std::printf("implicit viscous iterations per step (both components): mean %.1f, max %d\n",
                    s.mean_viscous_iterations, s.max_viscous_iterations);
      std::printf("share of the solve in the step: %.1f %%\n", 100.0 * s.stages.solve / s.wall_seconds);
      print_stages(s);
      rusage usage{};
      getrusage(RUSAGE_SELF, &usage);
      const double peak = static_cast<double>(usage.ru_maxrss) * 1024.0;  // ru_maxrss is in KiB on Linux
      std::printf("peak memory %.1f MB (%.0f bytes per particle, including the program)\n", peak / 1e6,
                  peak / static_cast<double>(std::max<std::size_t>(s.particles, 1)));
      return 0;
    }
    if (*reproduce) {
      isph::reproduce::Options opt;
      opt.out_dir = repro_out;
      opt.overrides = sets;
      opt.coarse = coarse;
      opt.progress = !quiet;
      opt.animations = !no_animations;
      opt.only = only_runs;
      opt.concurrent_runs = concurrent_runs;
      const auto r = isph::reproduce::reproduce(opt);
      int holds = 0;
      for (const auto& s : r.statements) holds += s.holds ? 1 : 0;
      if (r.statements.empty()) {
        std::printf("done: %zu runs in %.1f s (the paper's statements need all seven); report in %s\n", r.runs.size(),
                    r.total_seconds, (opt.out_dir / "report.md").c_str());
        return 0;
      }
      std::printf("done: %zu runs in %.1f s; %d of %zu statements of the paper hold; report in %s\n", r.runs.size(),
                  r.total_seconds, holds, r.statements.size(), (opt.out_dir / "report.md").c_str());
      return 0;
    }
    // run
    if (!restart_dir.empty()) {
      case_name = (std::filesystem::path(restart_dir) / "case.toml").string();
      out_dir = restart_dir;
    }
    const auto params = isph::load_case(case_name, sets);
    auto setup = isph::build_case(params);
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
    const auto s = isph::run_case(std::move(setup), params, opt);  // the particles move into the run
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
