// The periodic-box geometry (case.geometry = "periodic-box") as the taylor-green case
// builds it: a lattice closing on itself across both periods, no walls, both axes
// periodic, and the Taylor-Green initial field.
#include <gtest/gtest.h>

#include <cmath>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"

using namespace isph;

TEST(PeriodicBox, TaylorGreenFillIsPeriodicWithTheExactKineticEnergy) {
  const auto c = build_case(load_case("taylor-green", {"discretisation.spacing=0.005"}));
  const Real L = 0.1, U = 0.01, rho = 1000.0;
  const auto& p = c.scene.particles;
  ASSERT_EQ(p.size(), 400u);  // (L / dx)^2, fluid only
  EXPECT_EQ(p.count(Kind::fluid), p.size());
  EXPECT_TRUE(c.scene.bodies.empty());
  EXPECT_TRUE(c.scheme.periodic.axis[0] && c.scheme.periodic.axis[1]);
  EXPECT_DOUBLE_EQ(c.scheme.periodic.hi.x(), L);
  EXPECT_DOUBLE_EQ(c.scheme.periodic.hi.y(), L);
  EXPECT_DOUBLE_EQ(c.scheme.free_surface_threshold, 0.0);
  // rho/2 * integral of |u|^2 over the period = rho U^2 L^2 / 4; the midpoint lattice
  // sums sin^2 and cos^2 over whole periods exactly.
  Real ke = 0.0, px = 0.0, py = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ke += 0.5 * p.m[i] * p.v[i].squaredNorm();
    px += p.m[i] * p.v[i].x();
    py += p.m[i] * p.v[i].y();
    EXPECT_TRUE(c.scene.container.contains(p.x[i], 0.0));
  }
  EXPECT_NEAR(ke / (rho * U * U * L * L / 4.0), 1.0, 1e-12);
  EXPECT_NEAR(px, 0.0, 1e-12);
  EXPECT_NEAR(py, 0.0, 1e-12);
}

TEST(PeriodicBox, RefusesASpacingThatDoesNotDivideThePeriod) {
  EXPECT_THROW(build_case(load_case("taylor-green", {"discretisation.spacing=0.003"})), InputError);
}

TEST(PeriodicBox, TaylorGreenNeedsASquareBox) {
  EXPECT_THROW(build_case(load_case("taylor-green", {"periodic_box.height=0.05"})), InputError);
  EXPECT_NO_THROW(build_case(load_case("taylor-green", {"periodic_box.height=0.05", "periodic_box.initial=\"rest\""})));
}
