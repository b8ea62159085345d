// The metric functions of `isph reproduce` on synthetic particle sets with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "isph/reproduce/metrics.hpp"

using namespace isph;
using namespace isph::reproduce;

namespace {

constexpr Real dx = 0.001;

/// The engine's fill (Monaghan 2006): rings at radii R_b + (k + 1/2) dx, points dx apart
/// along each ring from dx/2 off the side walls, so every wall is dx/2 from the nearest
/// ring; the tank turned by lab_angle, fluid below the lab level y_level.
FluidState lattice_state(const TankShape& tank, Real lab_angle, Real y_level) {
  FluidState s;
  s.lab_angle = lab_angle;
  const Real half = 0.5 * tank.opening_angle;
  for (Real r = tank.bottom_radius() + 0.5 * dx; r < tank.barrel_radius; r += dx) {
    const int n = static_cast<int>(std::floor(tank.opening_angle * r / dx));
    for (int j = 0; j < n; ++j) {
      const Real psi = -half + tank.opening_angle * (j + 0.5) / n;
      const Vec2 q = r * Vec2(std::cos(tank.start_angle + psi), std::sin(tank.start_angle + psi));
      const Vec2 xl = rotate(q, lab_angle);
      if (xl.y() > y_level) continue;
      s.x_lab.push_back(xl);
      s.x_tank.push_back(q);
      s.v_lab.push_back(Vec2::Zero());
      s.v_rel.push_back(Vec2::Zero());
      s.p.push_back(1260.0 * 9.81 * (y_level - xl.y()));  // hydrostatic
      s.surface.push_back(xl.y() > y_level - dx ? 1 : 0);
    }
  }
  return s;
}

}  // namespace

TEST(ReproduceMetrics, FitOfATiltedLineHasItsSlopeAndNoCurvature) {
  std::vector<Vec2> pts;
  for (int k = 0; k <= 40; ++k) {
    const Real x = -0.09 + 0.001 * k;
    pts.emplace_back(x, 0.3 * x + 0.01);
  }
  const auto f = fit_quadratic(pts);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.tilt, std::atan(0.3), 1e-12);
  EXPECT_NEAR(f.curvature, 0.0, 1e-9);
  EXPECT_NEAR(f.bow, 0.0, 1e-14);
  EXPECT_NEAR(f.rms, 0.0, 1e-14);
  EXPECT_NEAR(f.u_mid, -0.07, 1e-15);
  EXPECT_NEAR(f.at(-0.07), 0.3 * -0.07 + 0.01, 1e-14);
}

TEST(ReproduceMetrics, FitOfAParabolaGivesItsCurvatureAtTheMiddle) {
  // y = 5 (x - 0.01)^2 + 0.2 (x - 0.01): at the middle x = 0.01 the slope is 0.2 and the
  // curvature 10 / (1 + 0.04)^1.5; bow = 5 * 0.02^2.
  std::vector<Vec2> pts;
  for (int k = 0; k <= 40; ++k) {
    const Real x = -0.01 + 0.001 * k, u = x - 0.01;
    pts.emplace_back(x, 5.0 * u * u + 0.2 * u - 0.03);
  }
  const auto f = fit_quadratic(pts);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.a, 5.0, 1e-9);
  EXPECT_NEAR(f.b, 0.2, 1e-11);
  EXPECT_NEAR(f.tilt, std::atan(0.2), 1e-11);
  EXPECT_NEAR(f.curvature, 10.0 / std::pow(1.04, 1.5), 1e-8);
  EXPECT_NEAR(f.bow, 5.0 * 0.02 * 0.02, 1e-12);
}

TEST(ReproduceMetrics, FitNeedsThreePointsAtTwoPlaces) {
  EXPECT_FALSE(fit_quadratic({{0, 0}, {1, 1}}).valid);
  EXPECT_FALSE(fit_quadratic({{0, 0}, {0, 1}, {0, 2}}).valid);
}

TEST(ReproduceMetrics, CentroidOfAKnownSet) {
  const Vec2 c = centroid({{0, 0}, {2, 0}, {2, 1}, {0, 1}, {1, 3}});
  EXPECT_NEAR(c.x(), 1.0, 1e-15);
  EXPECT_NEAR(c.y(), 1.0, 1e-15);
  EXPECT_EQ(centroid({}), Vec2::Zero());
}

TEST(ReproduceMetrics, DistanceToTheWallsOfTheTank) {
  const TankShape tank;  // R = 0.1, depth 0.05, opening 1 rad, at 9 o'clock
  // Mid-way along the mid-line: 25 mm from both arcs, 75 sin(0.5) mm from the side walls.
  EXPECT_NEAR(tank.distance_to_walls({-0.075, 0.0}), 0.025, 1e-12);
  // 2 mm inside the side wall at pi - 0.5 (angle measured at the point's radius).
  const Vec2 q = 0.08 * Vec2(std::cos(pi - 0.5 + 0.002 / 0.08), std::sin(pi - 0.5 + 0.002 / 0.08));
  EXPECT_NEAR(tank.distance_to_walls(q), 0.08 * std::sin(0.002 / 0.08), 1e-9);
}

TEST(ReproduceMetrics, ZonesAtTheTopAndAtTheBottom) {
  const TankShape tank;
  const Real half = 0.5 * tank.opening_angle;
  auto at = [&](Real r, Real psi) { return Vec2(r * std::cos(pi + psi), r * std::sin(pi + psi)); };
  // Clockwise: alpha = pi/2 is lab angle -pi/2, the tank at the top; the wall at pi + half is on the left.
  const Real top = -pi / 2, bottom = -3 * pi / 2;
  const Real extent = 0.03;
  auto z1 = classify(tank, at(0.051, half - 0.02), top, extent);
  EXPECT_EQ(z1.zone, "lower left corner");
  EXPECT_NEAR(z1.across, 0.02 / tank.opening_angle, 1e-12);
  EXPECT_NEAR(z1.height, 0.001 / extent, 1e-12);
  EXPECT_EQ(classify(tank, at(0.051, 0.0), top, extent).zone, "bottom");
  EXPECT_EQ(classify(tank, at(0.07, half - 0.05), top, extent).zone, "left zone");
  EXPECT_EQ(classify(tank, at(0.07, 0.0), top, extent).zone, "middle");
  // At the bottom the fluid rests on the barrel, and the wall at pi + half is on the right.
  EXPECT_EQ(classify(tank, at(0.099, half - 0.02), bottom, extent).zone, "lower right corner");
  EXPECT_EQ(classify(tank, at(0.099, 0.0), bottom, extent).zone, "bottom");
  EXPECT_EQ(classify(tank, at(0.08, -half + 0.05), bottom, extent).zone, "left zone");
  EXPECT_NEAR(height_above_lower_arc(tank, at(0.09, 0.0), bottom), 0.01, 1e-12);
  EXPECT_NEAR(height_above_lower_arc(tank, at(0.06, 0.0), top), 0.01, 1e-12);
}

TEST(ReproduceMetrics, WallGapOfFluidAtRestAndWithAClearance) {
  const TankShape tank;
  const Real lab_angle = -3 * pi / 2;  // tank at the bottom, fluid on the barrel
  const Real level = -0.08;
  auto s = lattice_state(tank, lab_angle, level);
  std::vector<Vec2> surface_points;
  for (std::size_t i = 0; i < s.x_lab.size(); ++i)
    if (s.surface[i]) surface_points.push_back(s.x_lab[i]);
  const auto fit = fit_quadratic(surface_points);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.tilt, 0.0, 0.01);  // the rings cut by a level line: flat within a spacing
  const auto rest = wall_gaps(tank, s.x_tank, fit, lab_angle, true, dx);
  ASSERT_EQ(rest.size(), 4u);
  for (const auto& g : rest) {
    if (g.wall == "tank bottom") {
      EXPECT_EQ(g.samples, 0u) << "the tank bottom is above the fluid";
      continue;
    }
    EXPECT_GT(g.samples, 10u) << g.wall;
    // Rings dx/2 off the wall, points a little over dx apart along them: about dx/sqrt(2).
    EXPECT_LE(g.largest, 0.75 * dx) << g.wall;
    EXPECT_NEAR(g.area, 0.0, 1e-15) << g.wall;
  }
  // Empty a 5 mm strip along the barrel: the barrel's gap is 5 mm plus up to a spacing.
  std::vector<Vec2> lifted;
  for (const auto& q : s.x_tank)
    if (tank.barrel_radius - q.norm() > 0.005) lifted.push_back(q);
  const auto gaps = wall_gaps(tank, lifted, fit, lab_angle, true, dx);
  const auto& barrel = gaps[3];
  ASSERT_EQ(barrel.wall, "barrel");
  EXPECT_GT(barrel.largest, 0.005);
  EXPECT_LT(barrel.largest, 0.005 + dx);
  // Area: about (gap - dx) times the submerged arc length (R times the opening, less the corners).
  EXPECT_GT(barrel.area, 0.8 * (0.005 - dx) * 0.08);
  EXPECT_LT(barrel.area, 1.1 * (0.005 + dx) * 0.1);
}

TEST(ReproduceMetrics, MomentOfAHydrostaticTankAtTheBottom) {
  const TankShape tank;
  const Real lab_angle = -3 * pi / 2;
  auto s = lattice_state(tank, lab_angle, -0.08);
  s.alpha = 3 * pi / 2;
  const auto m = measure_moment(tank, s, true, dx);
  ASSERT_TRUE(m.surface.valid);
  EXPECT_NEAR(m.surface.tilt, 0.0, 0.01);
  EXPECT_LT(std::abs(m.surface.bow), 0.5 * dx);
  EXPECT_EQ(m.p_max_zone.zone, "bottom");  // the deepest point is the barrel arc's middle
  EXPECT_NEAR(m.p_max_zone.across, 0.5, 0.05);
  EXPECT_NEAR(m.p_max, 1260.0 * 9.81 * (0.1 - 0.5 * dx - 0.08), 1260.0 * 9.81 * 0.1 * dx);
  EXPECT_NEAR(m.mean_speed, 0.0, 1e-15);
  // A pressure bump by the right side wall on the barrel moves the maximum there.
  for (std::size_t i = 0; i < s.x_lab.size(); ++i)
    if ((s.x_lab[i] - Vec2(0.1 * std::sin(0.45), -0.1 * std::cos(0.45))).norm() < 0.004) s.p[i] += 500.0;
  const auto bumped = measure_moment(tank, s, true, dx);
  EXPECT_EQ(bumped.p_max_zone.zone, "lower right corner");
  // The centroid of a set symmetric about the tank's mid-line lies on it (y = 0 in the tank frame).
  EXPECT_NEAR(m.centroid_tank.y(), 0.0, 1e-12);
}
