// Whole-case tests: short runs of the built-in cases against exact answers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "isph/case/case.hpp"
#include "isph/run/runner.hpp"

using namespace isph;

namespace {

RunSummary run(const std::string& name, const std::vector<std::string>& sets, Real end,
               std::function<void(const Simulation<2>&, const CaseSetup&)> on_step = {}) {
  const auto params = load_case(name, sets);
  const auto setup = build_case(params);
  RunOptions opt;
  opt.progress = false;
  opt.end_time = end;
  opt.on_step = std::move(on_step);
  return run_case(setup, params, opt);
}

}  // namespace

// The paper's case, a quarter turn at a coarse spacing (dx = 2.5 mm, 300 fluid
// particles): nothing diverges, the solver converges at every step, and no fluid
// particle crosses a wall line of the tank (barrel arc, side walls, bottom) by more
// than half a spacing at any step. Measured and not yet asserted (open defects, see
// docs/numerics.md): a few particle-steps cross a wall line by less than dx/2, and
// the summation-density volume drifts by about -5 % over the quarter turn.
TEST(RevolvingTank, QuarterTurnCoarseStaysInTheTank) {
  const Real quarter = 0.5 * pi / 1.5;
  std::int64_t checked = 0;
  std::size_t outside = 0;
  bool finite = true;
  auto check = [&](const Simulation<2>& sim, const CaseSetup& c) {
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::fluid) continue;
      finite = finite && p.x[i].allFinite() && p.v[i].allFinite() && std::isfinite(p.p[i]);
      // Inside the barrel arc, the side walls and the bottom, in the tank's own frame,
      // with half a spacing of slack across a wall line.
      bool out = !c.scene.container.contains(p.x[i], sim.time());
      const Real d = 0.5 * c.scheme.dx;
      for (const Vec2& e : {Vec2(d, 0), Vec2(-d, 0), Vec2(0, d), Vec2(0, -d)})
        out = out && !c.scene.container.contains(p.x[i] + e, sim.time());
      outside += out;
    }
    ++checked;
  };
  const auto s = run("revolving-tank", {"discretisation.spacing=0.0025"}, quarter, check);
  EXPECT_TRUE(finite);
  EXPECT_GT(checked, 100);
  EXPECT_EQ(outside, 0u) << "fluid particle-steps outside the tank";
  EXPECT_EQ(s.failed_solves, 0);
  std::printf("fluid volume change over the quarter turn: %+.2f %%\n", 100.0 * (s.final_volume / s.initial_volume - 1.0));
}

// The first projection in a tank at rest: the pressure Poisson equation with the
// dummy-particle Neumann walls must produce the hydrostatic pressure rho g H at the
// bottom wall (within 3 %), away from the corners.
TEST(Hydrostatic, FirstProjectionGivesHydrostaticBottomPressure) {
  const auto params = load_case("hydrostatic", {});
  const auto setup = build_case(params);
  Simulation<2> sim(setup.scene.particles, setup.scene.bodies, setup.scheme);
  sim.advance(sim.stable_time_step());
  const auto& p = sim.particles();
  Real sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == Kind::wall && std::abs(p.x[i].y()) < 1e-12 && p.x[i].x() > 0.02 && p.x[i].x() < 0.08) {
      sum += p.p[i];
      ++n;
    }
  }
  ASSERT_GT(n, 10);
  const Real rho_g_h = 1000.0 * 9.81 * 0.05;
  EXPECT_NEAR(sum / n / rho_g_h, 1.0, 0.03);
}
