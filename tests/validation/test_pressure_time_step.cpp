// A deep column of water at rest at fine spacing: the time-step limit that the pressure
// sets through Eq. 10 (time.pressure_factor, Simulation::time_step_limits). The column is
// 20 dx wide and 200 dx deep at dx = 2.5 mm (dam-break-bench at 300k particles has 2.58
// mm), so p = rho g H = 4.9 kPa and c_p = sqrt(p / rho) = 2.2 m/s, while Eq. 14 alone gives
// the step 0.25 sqrt(h / g) = 4.55 ms = 3.1 h / c_p, past the 1.66 h / c_p at which a lone
// particle moved off its neighbours' lattice oscillates with growing amplitude (0.92 h / c_p
// for the stiffest lattice wave). Without the limit the bottom row is thrown about within
// the first steps and a particle leaves the tank through the bottom-left corner, as the
// 300k dam-break-bench run did (docs/numerics.md, "The pressure limit on the time step").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/run/runner.hpp"

using namespace isph;

namespace {

constexpr Real dx = 0.0025, width = 0.05, depth = 0.5, g = 9.81, rho0 = 1000.0;

/// dam-break-bench (water, the Euler position update, shifting, time.pressure_factor = 0.5)
/// with the column filling a narrow tank; pressure_factor empty: the case's own.
io::Parameters column(const std::string& pressure_factor) {
  std::vector<std::string> sets = {"discretisation.spacing=" + std::to_string(dx),
                                   "rectangular_tank.width=" + std::to_string(width), "rectangular_tank.height=0.6",
                                   "rectangular_tank.fill_width=" + std::to_string(width),
                                   "rectangular_tank.fill_height=" + std::to_string(depth), "output.pictures=false"};
  if (!pressure_factor.empty()) sets.push_back("time.pressure_factor=" + pressure_factor);
  return load_case("dam-break-bench", sets);
}

struct Record {
  Real vmax = 0.0;        ///< largest fluid speed over the run [m/s]
  Real pmax_last = 0.0;   ///< largest fluid pressure after the last step [Pa]
  Real dt_min = 1e30, dt_max = 0.0;  ///< over the steps after the first [s]
  bool outside = false;   ///< a fluid particle left the tank (seen after a step)
  std::string stopped;    ///< why the run stopped early (a particle lost, a collapsing step), if it did
  std::int64_t steps = 0;
};

Record run_column(const std::string& pressure_factor, int steps) {
  const auto params = column(pressure_factor);
  const auto setup = build_case(params);
  RunOptions opt;
  opt.progress = false;
  opt.max_steps = steps;
  Record rec;
  opt.on_step = [&](const Simulation<2>& sim, const CaseSetup& c) {
    const auto& p = sim.particles();
    rec.pmax_last = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::fluid) continue;
      rec.vmax = std::max(rec.vmax, p.v[i].norm());
      rec.pmax_last = std::max(rec.pmax_last, p.p[i]);
      rec.outside = rec.outside || !c.scene.container.contains(p.x[i], sim.time());
    }
    if (sim.steps() > 1) {
      rec.dt_min = std::min(rec.dt_min, sim.last_report().dt);
      rec.dt_max = std::max(rec.dt_max, sim.last_report().dt);
    }
    rec.steps = sim.steps();
  };
  try {
    run_case(setup, params, opt);
  } catch (const DivergenceError& e) {
    rec.stopped = e.what();
    std::printf("stopped: %s\n", e.what());
  }
  std::printf("pressure_factor %s: %lld steps, max speed %.4g m/s, last max p %.1f Pa, dt in [%.3g, %.3g] s%s\n",
              pressure_factor.empty() ? "(the case's)" : pressure_factor.c_str(), static_cast<long long>(rec.steps),
              rec.vmax, rec.pmax_last, rec.dt_min, rec.dt_max, rec.outside ? ", a particle left the tank" : "");
  return rec;
}

}  // namespace

// With the limit (the case's 0.5 h / sqrt(g L), L = 199 dx the extent of the particles:
// 0.735 ms) the column stays at rest for 30 steps (22 ms), and the bottom pressure is
// rho g (H - dx/2).
TEST(PressureTimeStep, DeepColumnAtFineSpacingStaysAtRest) {
  EXPECT_DOUBLE_EQ(build_case(column("")).scheme.pressure_factor, 0.5);
  const auto r = run_column("", 30);
  EXPECT_EQ(r.stopped, "");
  EXPECT_EQ(r.steps, 30);
  EXPECT_FALSE(r.outside);
  // At rest: below a tenth of the 0.22 m/s that free fall reaches in the 22 ms.
  EXPECT_LT(r.vmax, 0.022);
  // Hydrostatic at the bottom row (y = dx/2), within 3 %.
  EXPECT_NEAR(r.pmax_last, rho0 * g * (depth - 0.5 * dx), 0.03 * rho0 * g * depth);
  // The step is the pressure limit and stays there (no collapse).
  const Real limit = 0.5 * 1.3 * dx / std::sqrt(g * (depth - dx));
  EXPECT_NEAR(r.dt_min, limit, 1e-3 * limit);
  EXPECT_NEAR(r.dt_max, limit, 1e-3 * limit);
}

// The same column under Eq. 14 alone (the paper's scheme, the schema's default) is the
// failure the limit is there for: if this ever stays at rest, the test above tests nothing.
TEST(PressureTimeStep, WithoutTheLimitTheColumnBlowsUp) {
  const auto r = run_column("0", 30);
  EXPECT_TRUE(!r.stopped.empty() || r.outside || r.vmax > 1.0);
}
