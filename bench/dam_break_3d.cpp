// dam-break-3d-bench: a 3D dam break timed step by step, the 3D counterpart of
// `isph bench dam-break-bench`. A column of water a x a x 2a stands in one corner of the
// open box tank 4a x 2a x 3a (geometry::box_tank): the 2D case's 1 m x 2 m column in its
// 4 m x 3 m tank, given a depth, with the tank twice as deep as the column so that the
// collapse spreads along both horizontal axes. The spacing is a / n with n the whole
// number that brings the fluid count 2 n^3 closest to --fluid, so that every side of the
// tank and the column is a whole multiple of dx (then the dummies continue the fluid's
// lattice, box.hpp).
//
// The scheme takes the 2D case's settings (cases/dam-break-bench/case.toml) on
// SchemeSettingsOf<3>, with the case layer's departures from a default-constructed struct
// (case_scheme_defaults()), and the pressure solve on conjugate gradients preconditioned
// by one BoomerAMG V-cycle (the matrix is symmetric positive definite; docs/performance.md,
// "Fifth round"). It reports particle-steps per second, the time of each stage per step,
// the pressure iterations and the peak resident set per particle.
#include <omp.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isph/core/error.hpp"
#include "isph/geometry/box.hpp"
#include "isph/io/vtk.hpp"
#include "isph/run/runner.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

// The exit codes of the command-line tool (apps/isph/commands.hpp).
constexpr int exit_internal = 1, exit_input = 2, exit_output = 3, exit_diverged = 4;

struct Options {
  long long fluid = 100000;
  long long steps = 200;
  double time = 0.0;
  int threads = 0;
  std::string csv;
  std::string frames;      ///< folder for ParaView frames; empty: none
  long long frame_every = 20;
};

// The 2D case's column (1 m wide, 2 m high) and tank (4 m x 3 m), with the depths of
// the header comment.
constexpr Real column = 1.0;
constexpr Real rho0 = 1000.0, mu = 1e-3;
// The pressure solves that may miss the tolerance in a row before the run counts as
// diverged: a case's default (pressure.max_failed_solves, case.hpp).
constexpr int max_failed_solves = 5;
// A stable step that falls below this fraction of the first one: a velocity blowing up
// (the runner's test, src/run/runner.cpp).
constexpr Real collapse_factor = 1e-6;

/// Lattice cells along the column's side: the n whose fluid count 2 n^3 is nearest N.
int cells_for(long long target) {
  int n = std::max(1, static_cast<int>(std::floor(std::cbrt(0.5 * static_cast<double>(target)))));
  const auto count = [](int k) { return 2.0 * k * k * k; };
  const auto t = static_cast<double>(target);
  if (std::abs(count(n + 1) - t) < std::abs(count(n) - t)) ++n;
  return n;
}

geometry::Scene3 scene(Real dx, int n) {
  geometry::BoxTankSpec spec;
  spec.dx = dx;
  spec.width = 4 * n * dx;
  spec.depth = 2 * n * dx;
  spec.height = 3 * n * dx;
  spec.fill_width = n * dx;
  spec.fill_depth = n * dx;
  spec.fill_height = 2 * n * dx;
  spec.rho0 = rho0;
  return geometry::box_tank(spec);
}

/// cases/dam-break-bench/case.toml's keys on SchemeSettingsOf<3>; the rest the case layer's
/// defaults (the wall safeguard among them: the case leaves it at its default).
SchemeSettingsOf<3> settings(Real dx, const geometry::Scene3& sc) {
  SchemeSettingsOf<3> s;
  s.rho0 = rho0;
  s.mu = mu;
  s.dx = dx;
  s.gravity = Vec3(0.0, 0.0, -9.81);
  // case_scheme_defaults(): the step bounded to 10 ms, one multigrid set-up for up to ten steps.
  s.max_dt = 0.01;
  s.solver.amg_setup_interval = 10;
  // time.position_update = "euler", time.pressure_factor = 0.5, shifting.enabled = true:
  // the case file gives the reasons (docs/numerics.md).
  s.position_update = PositionUpdate::euler;
  s.pressure_factor = 0.5;
  s.shifting = true;
  s.solver.type = linalg::SolverType::cg;
  s.solver.preconditioner = linalg::Preconditioner::amg;
  s.periodic = sc.periodic;
  return s;
}

/// The first fluid particle farther than `tol` outside the box's walls, or P.size().
std::size_t first_outside(const Particles<3>& P, const geometry::BoxRegion& box, Real tol) {
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    const Vec3& x = P.x[i];
    if ((x.array() < box.lo.array() - tol).any() || (x.array() > box.hi.array() + tol).any()) return i;
  }
  return P.size();
}

/// Peak resident set of the process in bytes (ru_maxrss is in KiB on Linux).
double peak_rss_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0;
}

struct StepRow {
  std::int64_t step;
  Real t, dt;
  int iterations;
  Real residual;
  bool converged;
  int setups;
  std::size_t free_surface, wall_contacts;
  double seconds;
};

void write_csv(const std::string& path, const std::vector<StepRow>& rows) {
  std::ofstream out(path);
  if (!out) throw OutputError("cannot write --csv file " + path);
  out << "step,t,dt,iterations,residual,converged,amg_setups,free_surface,wall_contacts,wall_seconds\n";
  out.precision(10);
  for (const auto& r : rows)
    out << r.step << ',' << r.t << ',' << r.dt << ',' << r.iterations << ',' << r.residual << ','
        << (r.converged ? 1 : 0) << ',' << r.setups << ',' << r.free_surface << ',' << r.wall_contacts << ','
        << r.seconds << '\n';
  if (!out) throw OutputError("cannot write --csv file " + path);
}

void print_stages(const StageTimes& st, double loop_seconds, std::int64_t steps) {
  const double per = 1.0 / static_cast<double>(std::max<std::int64_t>(steps, 1));
  std::printf("time per step by stage (share of the step loop):\n");
  auto row = [&](const char* name, double v) {
    std::printf("  %-14s %10.3f ms  %5.1f %%\n", name, 1e3 * v * per, 100.0 * v / std::max(loop_seconds, 1e-12));
  };
  row("boundaries", st.boundaries);
  row("neighbours", st.neighbors);
  row("free surface", st.free_surface);
  row("prediction", st.predict);
  row("assembly", st.assembly);
  row("solve", st.solve);
  row("correction", st.correct);
  row("advection", st.advect);
  // The loop's own work outside advance(): the stable step, the checks below.
  row("other", std::max(0.0, loop_seconds - st.total()));
}

int run(const Options& o) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const int n = cells_for(o.fluid);
  const Real dx = column / n;
  auto sc = scene(dx, n);
  std::size_t fluid = 0;
  for (const auto k : sc.particles.kind) fluid += k == Kind::fluid;
  const std::size_t all = sc.particles.size();
  // The particles move into the simulation: a copy left in the scene would count in the
  // peak resident set.
  const auto s = settings(dx, sc);
  Simulation<3> sim(std::move(sc.particles), sc.bodies, s);

  std::printf("3D dam break: column %d x %d x %d cells of dx = %.6g m in a %d x %d x %d tank\n", n, n, 2 * n, dx,
              4 * n, 2 * n, 3 * n);
  std::printf("particles: %zu fluid, %zu all (walls and dummies included); %d threads\n", fluid, all,
              omp_get_max_threads());
  std::fflush(stdout);

  const bool by_time = o.time > 0.0;
  const Real end = by_time ? o.time : std::numeric_limits<Real>::infinity();
  const Real eps = 1e-9 * std::max<Real>(by_time ? end : 1.0, 1.0);
  std::vector<StepRow> rows;
  long long iterations = 0, setups = 0, wall_contacts = 0;
  int failed = 0, failed_in_row = 0, max_iterations = 0;
  Real first_dt = 0.0;
  using Clock = std::chrono::steady_clock;
  const auto diverged = [&](const std::string& why) {
    std::fprintf(stderr, "dam-break-3d-bench: the run diverged at step %lld, t = %.6g s: %s\n",
                 static_cast<long long>(sim.steps()), sim.time(), why.c_str());
    return exit_diverged;
  };

  // ParaView output (--frames): the particles and the tank's surface every frame_every
  // steps and at the end, outside the timed work (output_seconds is taken off the loop).
  double output_seconds = 0.0;
  std::optional<io::PvdSeries> particle_series, surface_series;
  const auto write_output = [&] {
    const auto t0 = Clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "%05lld.vtp", static_cast<long long>(sim.steps()));
    const std::filesystem::path dir(o.frames);
    write_frame(dir / "frames" / name, sim);
    particle_series->add(sim.time(), std::string("frames/") + name);
    for (std::size_t b = 0; b < sc.surfaces.size(); ++b) {
      const std::string file = "surfaces/" + std::to_string(b) + "-" + name;
      write_surface(dir / file, sc.surfaces[b], sc.bodies, sim.time());
      if (b == 0) surface_series->add(sim.time(), file);
    }
    output_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  };
  if (!o.frames.empty()) {
    const std::filesystem::path dir(o.frames);
    std::error_code ec;
    std::filesystem::create_directories(dir / "frames", ec);
    std::filesystem::create_directories(dir / "surfaces", ec);
    if (ec) throw OutputError("cannot create the --frames folder " + o.frames + ": " + ec.message());
    particle_series.emplace(dir / "frames.pvd");
    surface_series.emplace(dir / "tank.pvd");
    write_output();
  }

  const auto start = Clock::now();
  while (by_time ? sim.time() < end - eps : sim.steps() < o.steps) {
    const Real stable = sim.stable_time_step();
    if (first_dt <= 0.0) first_dt = stable;
    if (stable < collapse_factor * first_dt)
      return diverged("the stable time step has fallen to " + std::to_string(stable) + " s from " +
                      std::to_string(first_dt) + " s at the start");
    const Real dt = by_time ? std::min(stable, end - sim.time()) : stable;
    const auto t0 = Clock::now();
    StepReport r;
    try {
      r = sim.advance(dt);
    } catch (const DivergenceError& e) {
      return diverged(e.what());
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    iterations += r.iterations;
    max_iterations = std::max(max_iterations, r.iterations);
    setups += r.setups;
    wall_contacts += static_cast<long long>(r.wall_contacts);
    if (!r.converged) {
      ++failed;
      if (++failed_in_row >= max_failed_solves)
        return diverged("the pressure solve missed its tolerance " + std::to_string(failed_in_row) +
                        " steps in a row (residual " + std::to_string(r.residual) + " after " +
                        std::to_string(r.iterations) + " iterations)");
    } else {
      failed_in_row = 0;
    }
    const std::size_t out = first_outside(sim.particles(), sc.container, 0.5 * dx);
    if (out < sim.particles().size()) {
      const Vec3& x = sim.particles().x[out];
      char where[160];
      std::snprintf(where, sizeof where, "fluid particle %lld left the tank at (%.4g, %.4g, %.4g)",
                    static_cast<long long>(sim.particles().id[out]), x.x(), x.y(), x.z());
      return diverged(where);
    }
    if (!o.csv.empty())
      rows.push_back({sim.steps(), sim.time(), dt, r.iterations, r.residual, r.converged, r.setups, r.free_surface,
                      r.wall_contacts, seconds});
    if (!o.frames.empty() && sim.steps() % o.frame_every == 0) write_output();
  }
  if (!o.frames.empty() && sim.steps() % o.frame_every != 0) write_output();
  const double loop = std::chrono::duration<double>(Clock::now() - start).count() - output_seconds;
  const std::int64_t steps = sim.steps();
  const double peak = peak_rss_bytes();

  std::printf("steps: %lld to t = %.6g s (simulated)\n", static_cast<long long>(steps), sim.time());
  std::printf("wall time of the step loop: %.3f s (%.3f ms per step)\n", loop,
              1e3 * loop / static_cast<double>(std::max<std::int64_t>(steps, 1)));
  std::printf("fluid particle-steps per second: %.4g\n",
              static_cast<double>(fluid) * static_cast<double>(steps) / loop);
  std::printf("all particle-steps per second:   %.4g\n", static_cast<double>(all) * static_cast<double>(steps) / loop);
  print_stages(sim.stage_times(), loop, steps);
  std::printf("pressure iterations per step: mean %.2f, max %d (CG + AMG); multigrid set-ups: %lld\n",
              static_cast<double>(iterations) / static_cast<double>(std::max<std::int64_t>(steps, 1)),
              max_iterations, setups);
  std::printf("wall safeguard used %lld times\n", wall_contacts);
  std::printf("peak resident set %.1f MB: %.0f bytes per fluid particle, %.0f bytes per particle (all)\n",
              peak / 1e6, peak / static_cast<double>(fluid), peak / static_cast<double>(all));
  if (failed == 0)
    std::printf("every pressure solve converged\n");
  else
    std::printf("%d of %lld pressure solves missed the tolerance\n", failed, static_cast<long long>(steps));
  if (!o.csv.empty()) write_csv(o.csv, rows);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dam-break-3d-bench: a 3D dam break in an open box tank, timed step by step"};
  Options o;
  app.add_option("--fluid", o.fluid, "about this many fluid particles (the column holds 2 n^3)")
      ->check(CLI::Range(2LL, 1000000000LL));
  auto* steps = app.add_option("--steps", o.steps, "steps to run (default 200)")->check(CLI::PositiveNumber);
  app.add_option("--time", o.time, "simulated time to run to [s], instead of --steps")
      ->check(CLI::PositiveNumber)
      ->excludes(steps);
  app.add_option("--threads", o.threads, "OpenMP threads (default: OpenMP's)")->check(CLI::Range(1, 4096));
  app.add_option("--csv", o.csv, "write one row per step: iterations, residual, AMG set-ups, wall time");
  app.add_option("--frames", o.frames,
                 "write ParaView frames into this folder: frames.pvd (particles) and tank.pvd (the tank's "
                 "surface), untimed");
  app.add_option("--frame-every", o.frame_every, "steps between frames (default 20)")->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : exit_input;
  }
  try {
    return run(o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "dam-break-3d-bench: %s\n", e.what());
    return exit_input;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "dam-break-3d-bench: %s\n", e.what());
    return exit_output;
  } catch (const DivergenceError& e) {
    std::fprintf(stderr, "dam-break-3d-bench: the run diverged: %s\n", e.what());
    return exit_diverged;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dam-break-3d-bench: %s\n", e.what());
    return exit_internal;
  }
}
