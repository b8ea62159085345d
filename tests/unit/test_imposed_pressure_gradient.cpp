// The imposed mean pressure gradient (SchemeSettingsOf::pressure_gradient): plane
// Poiseuille flow in a periodic channel driven by -G / rho0. The implicit viscous step
// takes it inside its solve, so its steady state does not depend on the step and is the
// explicit step's; a gradient along an axis that is not periodic is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

constexpr Real rho0 = 1000.0, mu = 1.0, H = 0.01, dx = H / 10, G = -0.8;  // G in Pa/m

SchemeSettingsOf<2> settings(ViscousScheme scheme, Real max_dt) {
  SchemeSettingsOf<2> s;
  s.rho0 = rho0;
  s.mu = mu;
  s.dx = dx;
  s.gravity = Vec2::Zero();
  s.pressure_gradient = Vec2(G, 0.0);
  s.viscous_scheme = scheme;
  s.viscous_wall = ViscousWall::extrapolated;
  s.free_surface_threshold = 0.0;
  s.closed_domain = ClosedDomain::mean;
  s.wall_clearance = 0.0;
  s.max_dt = max_dt;
  s.periodic.axis = {true, false};
  s.periodic.hi = Vec2(8 * dx, 0.0);
  return s;
}

geometry::Scene channel() {
  geometry::PeriodicChannelSpec c;
  c.height = H;
  c.length = 8 * dx;
  c.dx = dx;
  c.rho0 = rho0;
  return geometry::periodic_channel(c);
}

/// The flow rate per unit depth after 15 time constants H^2 / (nu pi^2) from rest.
Real steady_rate(ViscousScheme scheme, Real max_dt) {
  const auto scene = channel();
  Simulation<2> sim(scene.particles, scene.bodies, settings(scheme, max_dt));
  const Real end = 15.0 * H * H * rho0 / (mu * pi * pi);
  while (sim.time() < end - 1e-12) sim.advance(std::min(sim.stable_time_step(), end - sim.time()));
  const auto& P = sim.particles();
  Real q = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == Kind::fluid) q += P.v[i].x() * P.m[i] / rho0;
  return q / (8 * dx);
}

}  // namespace

TEST(ImposedPressureGradient, ImplicitSteadyStateIsTheExplicitOneForAnyStep) {
  // nu dt / h^2 = 3 and 0.3 for the implicit steps; the explicit one runs at its limit.
  const Real coarse = steady_rate(ViscousScheme::backward_euler, 0.005);
  const Real fine = steady_rate(ViscousScheme::backward_euler, 0.0005);
  const Real explicit_rate = steady_rate(ViscousScheme::forward_euler, 1.0);
  const Real exact = -G * H * H * H / (12.0 * mu);
  std::printf("[ gradient ] steady Q: implicit dt 5e-3 %.6e, 5e-4 %.6e, explicit %.6e; exact %.6e\n", coarse, fine,
              explicit_rate, exact);
  // The fluid moves the right way, at the exact rate's order (the wall's own slip at 10
  // spacings across is the validation's business: tests/validation/test_screw_channel.cpp).
  EXPECT_GT(coarse, 0.5 * exact);
  EXPECT_LT(coarse, 1.5 * exact);
  // A body force added after the solve would move the steady rate with the step
  // (docs/numerics.md); inside it, only the solver tolerances separate them.
  EXPECT_NEAR(coarse / fine, 1.0, 1e-3);
  EXPECT_NEAR(coarse / explicit_rate, 1.0, 2e-3);
}

TEST(ImposedPressureGradient, RefusedAlongAnAxisThatIsNotPeriodic) {
  const auto scene = channel();
  auto s = settings(ViscousScheme::backward_euler, 0.005);
  s.pressure_gradient = Vec2(0.0, 1.0);
  EXPECT_THROW(Simulation<2>(scene.particles, scene.bodies, s), std::invalid_argument);
  s.pressure_gradient = Vec2(1.0, 0.0);
  EXPECT_NO_THROW(Simulation<2>(scene.particles, scene.bodies, s));
}
