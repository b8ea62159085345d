// A closed box full of fluid: no free surface, so the pressure Poisson equation fixes
// the pressure only up to a constant (SchemeSettings::closed_domain). Both treatments
// must give the hydrostatic pressure p = C - rho g y and keep the fluid at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "isph/geometry/fill.hpp"
#include "isph/geometry/wall_chain.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

constexpr Real L = 0.04, dx = 0.002, rho0 = 1260.0, g = 9.81;

Particles<2> closed_box() {
  using geometry::Piece;
  // Counter-clockwise around the fluid: bottom, right, top, left.
  const std::vector<Piece> chain = {Piece::segment({0, 0}, {L, 0}, 0), Piece::segment({L, 0}, {L, L}, 0),
                                    Piece::segment({L, L}, {0, L}, 0), Piece::segment({0, L}, {0, 0}, 0)};
  Particles<2> p;
  for (const auto& b : geometry::generate_walls(chain, true, {dx, 4}))
    p.add(b.x, Vec2::Zero(), rho0 * b.volume, rho0, b.is_wall ? Kind::wall : Kind::dummy, b.body, b.mirror, b.normal);
  for (const auto& f : geometry::lattice_fill(Vec2::Zero(), L, L, dx))
    p.add(f.x, Vec2::Zero(), rho0 * f.volume, rho0, Kind::fluid);
  return p;
}

// Glycerol (the paper's fluid) with the paper's scheme, and no free surface.
SchemeSettings glycerol(ClosedDomain how) {
  SchemeSettings s;
  s.rho0 = rho0;
  s.mu = 0.974;
  s.dx = dx;
  s.closed_domain = how;
  s.solver.tolerance = 1e-6;
  // With the mean removed the upper half of the box is at negative pressure, where
  // Eq. 10 clusters particles (tensile instability): the Hu & Adams background pressure
  // of section 2.5 is what the paper provides for it.
  s.background_pressure = true;
  s.free_surface_threshold = 0.0;  // a closed box has no free surface
  return s;
}

struct Fit {
  Real spread = 0, mean = 0;  ///< spread of p + rho g y about its mean, and the volume mean of p
};

Fit hydrostatic_fit(const Particles<2>& p) {
  Real sv = 0, spv = 0, sc = 0, n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::fluid) continue;
    const Real V = p.m[i] / rho0;
    sv += V;
    spv += V * p.p[i];
    sc += p.p[i] + rho0 * g * p.x[i].y();
    ++n;
  }
  const Real c = sc / n;
  Real var = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::fluid) var += std::pow(p.p[i] + rho0 * g * p.x[i].y() - c, 2);
  return {std::sqrt(var / n), spv / sv};
}

}  // namespace

class ClosedBox : public ::testing::TestWithParam<ClosedDomain> {};

// The first projection from rest: p + rho g y is the same everywhere within 1 % of
// rho g L (RMS); with "mean" the fluid's volume mean of p is zero, with "pin" the
// first fluid particle has p = 0.
TEST_P(ClosedBox, FirstProjectionIsHydrostatic) {
  Simulation<2> sim(closed_box(), {Body{"box", {}, {}}}, glycerol(GetParam()));
  const auto rep = sim.advance(sim.stable_time_step());
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(rep.free_surface, 0u);
  EXPECT_TRUE(sim.closed_domain());
  const auto fit = hydrostatic_fit(sim.particles());
  EXPECT_LT(fit.spread, 0.01 * rho0 * g * L);
  const auto& p = sim.particles();
  if (GetParam() == ClosedDomain::mean) {
    EXPECT_LT(std::abs(fit.mean), 1e-6 * rho0 * g * L);
  } else {
    std::size_t first = 0;
    while (p.kind[first] != Kind::fluid) ++first;
    EXPECT_EQ(p.p[first], 0.0);
  }
}

// 0.5 s at rest: the solver converges at every step, every particle stays slower than
// 1 % of sqrt(g L), and the pressure stays hydrostatic within 5 % of rho g L (RMS); the
// closed top wall, where the fluid is at its lowest pressure, adds to the error of an
// open tank at rest (docs/numerics.md, "Closed domains").
TEST_P(ClosedBox, StaysAtRest) {
  Simulation<2> sim(closed_box(), {Body{"box", {}, {}}}, glycerol(GetParam()));
  Real vmax = 0;
  int failed = 0;
  while (sim.time() < 0.5) {
    const auto rep = sim.advance(std::min(sim.stable_time_step(), 0.5 - sim.time() + 1e-12));
    failed += !rep.converged;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      if (sim.particles().kind[i] == Kind::fluid) vmax = std::max(vmax, sim.particles().v[i].norm());
  }
  EXPECT_EQ(failed, 0);
  EXPECT_LT(vmax, 0.01 * std::sqrt(g * L));
  std::printf("largest speed %.3e m/s = %.2f %% of sqrt(g L)\n", vmax, 100 * vmax / std::sqrt(g * L));
  const Real spread = hydrostatic_fit(sim.particles()).spread;
  std::printf("pressure spread %.2f %% of rho g L\n", 100 * spread / (rho0 * g * L));
  EXPECT_LT(spread, 0.05 * rho0 * g * L);
}

INSTANTIATE_TEST_SUITE_P(Treatments, ClosedBox, ::testing::Values(ClosedDomain::mean, ClosedDomain::pin),
                         [](const auto& param_info) { return param_info.param == ClosedDomain::mean ? "mean" : "pin"; });
