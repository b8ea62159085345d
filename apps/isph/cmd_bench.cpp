// isph bench: a run timed without output: particle-steps per second, time per stage,
// solver iterations and peak memory.
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "commands.hpp"
#include "isph/case/case.hpp"
#include "isph/run/runner.hpp"

namespace isph::cli {

namespace {

struct BenchArgs {
  std::string case_name = "revolving-tank";
  double time = 0.5;
  long long steps = 0, particles = 0;
};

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

Command add_bench(CLI::App& app, SharedOptions& shared) {
  auto a = std::make_shared<BenchArgs>();
  auto* bench = app.add_subcommand("bench", "time a run without output: particle-steps per second, time per stage");
  bench->add_option("case", a->case_name, "a built-in case name or a case file");
  bench->add_option("--time", a->time, "simulated time [s] (default 0.5; 0 = the whole case)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--set", shared.sets, "override a setting: key=value (repeatable)")->take_all();
  bench->add_option("--threads", shared.threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  bench->add_option("--steps", a->steps, "stop after this many steps (default: run to --time)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--particles", a->particles,
                    "about this many fluid particles: the case's spacing scaled by sqrt(fluid / N)")
      ->check(CLI::PositiveNumber);
  return {bench, [a, &shared] {
            auto& sets = shared.sets;
            auto params = isph::load_case(a->case_name, sets);
            if (a->particles > 0) {
              // A 2D case: the fluid count goes as 1 / dx^2.
              const auto probe = isph::build_case(params);
              std::size_t fluid = 0;
              for (auto k : probe.scene.particles.kind) fluid += k == isph::Kind::fluid;
              const double dx =
                  probe.scheme.dx * std::sqrt(static_cast<double>(fluid) / static_cast<double>(a->particles));
              sets.push_back("discretisation.spacing=" + std::to_string(dx));
              params = isph::load_case(a->case_name, sets);
            }
            auto setup = isph::build_case(params);
            isph::RunOptions opt;
            opt.progress = false;
            opt.end_time = a->time > 0.0 && a->steps == 0 ? a->time : setup.end_time;
            opt.max_steps = a->steps;
            // The particles move into the run (the setup's copy would stay allocated beside it).
            const auto s = isph::run_case(std::move(setup), params, opt);
            std::printf("case %s: %zu particles (%zu fluid, dx = %.4g m), %lld steps to t = %.4g s on %d threads\n",
                        setup.name.c_str(), s.particles, s.fluid, setup.scheme.dx, static_cast<long long>(s.steps),
                        s.end_time, omp_get_max_threads());
            std::printf("wall time %.3f s, %.4g particle-steps/s, %.1f ns per particle per step\n", s.wall_seconds,
                        s.particle_steps_per_second, 1e9 / s.particle_steps_per_second);
            std::printf("CPU time of the steps %.3f s (all threads)\n", s.cpu_seconds);
            std::printf(
                "solver iterations per step: mean %.1f, max %d; failed solves %d; wall safeguard used %lld times\n",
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
          }};
}

}  // namespace isph::cli
