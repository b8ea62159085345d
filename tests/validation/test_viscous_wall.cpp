// The extrapolated no-slip wall (boundary.viscous_wall = "extrapolated", Morris, Fox & Zhu
// 1997): beta = min(beta_max, 1 + d_boundary / d_fluid) from the distances to the wall line.
#include <gtest/gtest.h>

#include <cmath>

#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

/// Index of the particle of kind k nearest to x.
std::size_t nearest(const Particles<2>& p, Kind k, const Vec2& x) {
  std::size_t best = 0;
  Real d = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == k && (p.x[i] - x).norm() < d) {
      d = (p.x[i] - x).norm();
      best = i;
    }
  return best;
}

}  // namespace

TEST(ViscousWall, ExtrapolationFactorFromTheDistancesToTheWallLine) {
  geometry::RectangularTankSpec spec;
  spec.dx = 0.002;
  const auto scene = geometry::rectangular_tank(spec);
  SchemeSettings s;
  s.dx = spec.dx;
  s.viscous_wall = ViscousWall::extrapolated;
  s.viscous_wall_beta_max = 10.0;  // so that the factor itself shows
  Simulation<2> sim(scene.particles, scene.bodies, s);
  const auto& p = sim.particles();
  const Real dx = spec.dx, x = 0.05 + 0.5 * dx;  // a lattice column mid-tank
  const auto first = nearest(p, Kind::fluid, {x, 0.5 * dx});
  const auto second = nearest(p, Kind::fluid, {x, 1.5 * dx});
  const auto dummy1 = nearest(p, Kind::dummy, {x, -0.5 * dx});
  const auto dummy2 = nearest(p, Kind::dummy, {x, -1.5 * dx});
  ASSERT_NEAR(p.x[dummy1].y(), -0.5 * dx, 1e-9);
  ASSERT_NEAR(p.x[dummy2].y(), -1.5 * dx, 1e-9);
  EXPECT_NEAR(sim.wall_beta(first, dummy1), 1.0 + 0.5 / 0.5, 1e-9);
  EXPECT_NEAR(sim.wall_beta(first, dummy2), 1.0 + 1.5 / 0.5, 1e-9);
  EXPECT_NEAR(sim.wall_beta(second, dummy1), 1.0 + 0.5 / 1.5, 1e-9);
  EXPECT_EQ(sim.wall_beta(first, second), 1.0);  // two fluid particles
  // The cap of Morris et al.
  s.viscous_wall_beta_max = 1.5;
  Simulation<2> capped(scene.particles, scene.bodies, s);
  EXPECT_NEAR(capped.wall_beta(first, dummy2), 1.5, 1e-12);
  // The paper's walls: the dummies carry the wall's velocity.
  s.viscous_wall = ViscousWall::wall_velocity;
  Simulation<2> paper(scene.particles, scene.bodies, s);
  EXPECT_EQ(paper.wall_beta(first, dummy1), 1.0);
}
