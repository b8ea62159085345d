// A fully periodic square of fluid with a sinusoidal shear u_x = U sin(k y): no walls, no
// free surface, no body force. The mode is divergence-free, so the pressure stays flat
// and the shear decays as exp(-nu k^2 t) (the exact solution of the Navier-Stokes
// equations for this flow). It tests the periodic neighbour search and position wrap,
// the viscous term Eq. 12 and the closed-domain pressure solve together.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "isph/geometry/fill.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

constexpr Real L = 0.02, dx = 0.0005, U = 0.01, rho0 = 1000.0, mu = 1.0;  // nu = 1e-3 m^2/s

Simulation<2> shear_layer() {
  const Real k = 2.0 * pi / L;
  Particles<2> p;
  for (const auto& f : geometry::lattice_fill(Vec2::Zero(), L, L, dx))
    p.add(f.x, Vec2(U * std::sin(k * f.x.y()), 0.0), rho0 * f.volume, rho0, Kind::fluid);
  SchemeSettings s;
  s.rho0 = rho0;
  s.mu = mu;
  s.dx = dx;
  s.gravity = Vec2::Zero();
  s.free_surface_threshold = 0.0;
  s.solver.tolerance = 1e-8;
  s.periodic.axis = {true, true};
  s.periodic.lo = Vec2::Zero();
  s.periodic.hi = Vec2(L, L);
  return Simulation<2>(std::move(p), {}, s);
}

/// Least-squares amplitude of u_x against sin(k y), and the largest |u_y|.
std::pair<Real, Real> amplitude(const Particles<2>& p) {
  const Real k = 2.0 * pi / L;
  Real su = 0, ss = 0, vmax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Real sn = std::sin(k * p.x[i].y());
    su += p.v[i].x() * sn;
    ss += sn * sn;
    vmax = std::max(vmax, std::abs(p.v[i].y()));
  }
  return {su / ss, vmax};
}

}  // namespace

// After one e-folding time 1/(nu k^2) the amplitude is within 1 % of U/e; the flow stays
// one-dimensional (|u_y| below 0.1 % of U) and every particle stays in the period.
TEST(PeriodicShear, DecaysAtTheViscousRate) {
  auto sim = shear_layer();
  const Real k = 2.0 * pi / L, nu = mu / rho0, t_end = 1.0 / (nu * k * k);
  while (sim.time() < t_end - 1e-12) {
    const auto rep = sim.advance(std::min(sim.stable_time_step(), t_end - sim.time()));
    ASSERT_TRUE(rep.converged);
  }
  const auto [a, vy] = amplitude(sim.particles());
  const Real exact = U * std::exp(-nu * k * k * sim.time());
  std::printf("amplitude %.5e, exact %.5e (%.3f %%), max |u_y| %.2e, %lld steps\n", a, exact,
              100.0 * (a / exact - 1.0), vy, static_cast<long long>(sim.steps()));
  EXPECT_NEAR(a / exact, 1.0, 0.01);
  EXPECT_LT(vy, 1e-3 * U);
  for (const auto& x : sim.particles().x) {
    EXPECT_GE(x.x(), 0.0);
    EXPECT_LT(x.x(), L);
  }
  EXPECT_TRUE(sim.closed_domain());
}
