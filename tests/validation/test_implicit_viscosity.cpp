// Whole-case tests of the implicit (backward Euler) viscous step
// (time.viscous_scheme = "implicit"): the tank at rest at steps well above the explicit
// viscous limit, and a quarter turn of the paper's case against the explicit run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/run/runner.hpp"

using namespace isph;

namespace {

/// Mean pressure of the bottom wall particles away from the corners.
Real bottom_pressure(const Particles<2>& p) {
  Real sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == Kind::wall && std::abs(p.x[i].y()) < 1e-12 && p.x[i].x() > 0.02 && p.x[i].x() < 0.08) {
      sum += p.p[i];
      ++n;
    }
  }
  return n > 10 ? sum / n : std::numeric_limits<Real>::quiet_NaN();
}

Vec2 fluid_centroid(const Particles<2>& p) {
  Vec2 c = Vec2::Zero();
  Real m = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::fluid) continue;
    c += p.m[i] * p.x[i];
    m += p.m[i];
  }
  return c / m;
}

}  // namespace

// The glycerol tank at rest for 1 s at dx = 1 mm with the implicit viscous step and a
// fixed step of 8 times the explicit viscous limit 0.125 h^2/nu (2.19e-3 s, under the
// force limit 0.25 sqrt(h/g) = 2.88e-3 s): the bounds of Hydrostatic.StaysAtRestForOneSecond
// (bottom pressure within 3 % of rho g H, every fluid particle slower than 1 % of
// sqrt(g H), the load carrying the weight) and every solve converged.
TEST(ImplicitViscosityCase, TankAtRestStaysAtRestAtEightTimesTheViscousLimit) {
  const Real dx = 0.001, h = 1.3 * dx, nu = 0.974 / 1260.0;
  const Real dt = 8.0 * 0.125 * h * h / nu;
  char step[64];
  std::snprintf(step, sizeof step, "time.fixed_step=%.17g", dt);
  const auto params =
      load_case("hydrostatic", {"discretisation.spacing=0.001", "time.viscous_scheme=implicit", step});
  const auto setup = build_case(params);
  Real bottom = 0.0, vmax = 0.0;
  int viscous_iterations = 0;
  bool viscous_converged = true;
  Simulation<2>::Load load;
  RunOptions opt;
  opt.progress = false;
  opt.on_step = [&](const Simulation<2>& sim, const CaseSetup&) {
    bottom = bottom_pressure(sim.particles());
    load = sim.load_on_body(0, Vec2(0.05, 0.0));
    vmax = 0.0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      if (sim.particles().kind[i] == Kind::fluid) vmax = std::max(vmax, sim.particles().v[i].norm());
    viscous_iterations = std::max(viscous_iterations, sim.last_report().viscous_iterations);
    viscous_converged = viscous_converged && sim.last_report().viscous_converged;
  };
  const auto s = run_case(setup, params, opt);
  const Real H = 0.05, g = 9.81;
  std::printf("implicit viscosity, dt = %.3e s: %lld steps, bottom pressure / rho g H = %.4f, max speed %.2e m/s, "
              "viscous iterations per step max %d (mean %.1f)\n",
              dt, static_cast<long long>(s.steps), bottom / (setup.scheme.rho0 * g * H), vmax, viscous_iterations,
              s.mean_viscous_iterations);
  EXPECT_EQ(s.failed_solves, 0);
  EXPECT_TRUE(viscous_converged);
  EXPECT_GT(viscous_iterations, 0);  // the implicit step did run
  EXPECT_LE(s.steps, 460);           // 1 s at the fixed step: the viscous limit did not cut it
  EXPECT_NEAR(bottom / (setup.scheme.rho0 * g * H), 1.0, 0.03);
  EXPECT_LT(vmax, 0.01 * std::sqrt(g * H));
  const Real weight = setup.scheme.rho0 * g * 0.1 * H;
  EXPECT_NEAR(-load.force.y() / weight, 1.0, 0.03);
  EXPECT_LT(std::abs(load.force.x()), 0.01 * weight);
  EXPECT_LT(std::abs(load.torque), 0.01 * weight * 0.05);
}

// With the explicit step the same fixed step is refused before any work: the viscous
// limit applies to it.
TEST(ImplicitViscosityCase, TheSameFixedStepIsRefusedWithTheExplicitStep) {
  const Real dx = 0.001, h = 1.3 * dx, nu = 0.974 / 1260.0;
  char step[64];
  std::snprintf(step, sizeof step, "time.fixed_step=%.17g", 8.0 * 0.125 * h * h / nu);
  const auto params = load_case("hydrostatic", {"discretisation.spacing=0.001", step});
  const auto setup = build_case(params);
  RunOptions opt;
  opt.progress = false;
  EXPECT_THROW(run_case(setup, params, opt), InputError);
}

// A quarter turn of the paper's case at dx = 2.5 mm with the implicit viscous step, at
// the stable step of Eq. 14 alone: every fluid particle inside the tank at every step,
// every solve converged, the volume within 2 %, and the fluid's centroid within 2 dx of
// the explicit run's.
TEST(ImplicitViscosityCase, QuarterTurnCoarseAgreesWithTheExplicitRun) {
  const Real quarter = 0.5 * pi / 1.5;
  auto run = [&](const char* scheme, std::size_t& outside, Vec2& centroid) {
    const auto params = load_case("revolving-tank", {"discretisation.spacing=0.0025", scheme});
    const auto setup = build_case(params);
    RunOptions opt;
    opt.progress = false;
    opt.end_time = quarter;
    opt.on_step = [&](const Simulation<2>& sim, const CaseSetup& c) {
      const auto& p = sim.particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.kind[i] == Kind::fluid) outside += !c.scene.container.contains(p.x[i], sim.time());
      centroid = fluid_centroid(p);
    };
    return run_case(setup, params, opt);
  };
  std::size_t out_e = 0, out_i = 0;
  Vec2 c_e, c_i;
  const auto se = run("time.viscous_scheme=explicit", out_e, c_e);
  const auto si = run("time.viscous_scheme=implicit", out_i, c_i);
  const Real dx = 0.0025;
  std::printf("quarter turn, dx = 2.5 mm: explicit %lld steps, implicit %lld steps (mean %.1f viscous iterations); "
              "fluid centroid explicit (%.5f, %.5f), implicit (%.5f, %.5f) m: %.2f dx apart; volume change "
              "implicit %+.2f %%\n",
              static_cast<long long>(se.steps), static_cast<long long>(si.steps), si.mean_viscous_iterations,
              c_e.x(), c_e.y(), c_i.x(), c_i.y(), (c_i - c_e).norm() / dx,
              100.0 * (si.final_volume / si.initial_volume - 1.0));
  EXPECT_EQ(out_i, 0u) << "fluid particle-steps outside the tank";
  EXPECT_EQ(si.failed_solves, 0);
  EXPECT_NEAR(si.final_volume / si.initial_volume, 1.0, 0.02);
  EXPECT_LT(si.steps, se.steps);  // the viscous limit no longer sets the step
  EXPECT_GT(si.mean_viscous_iterations, 0.0);
  EXPECT_LT((c_i - c_e).norm(), 2.0 * dx);
}
