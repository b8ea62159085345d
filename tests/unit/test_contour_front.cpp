// The front of a fluid read as the farthest reach of its kernel-sum region joined to a
// seed (validate::contour_front): a lattice block's face lies on its edge line, a row of
// particles at the fill spacing carries the region on, and a chain of particles that
// stand farther apart than that does not.
#include <gtest/gtest.h>

#include <cmath>

#include "isph/geometry/fill.hpp"
#include "isph/validate/contour_front.hpp"

namespace isph {
namespace {

constexpr Real rho0 = 1000.0, dx = 0.01;
constexpr int nx = 20, ny = 20;

// A block of nx x ny lattice particles over [0, nx dx] x [0, ny dx], and a row of `count`
// more along its bottom row's line, the first one `spacing` beyond the block's last column.
Particles<2> block_and_row(Real spacing, int count) {
  Particles<2> p;
  for (const auto& f : geometry::lattice_fill(Vec2(0.0, 0.0), nx * dx, ny * dx, dx))
    p.add(f.x, Vec2::Zero(), rho0 * f.volume, rho0, Kind::fluid);
  for (int k = 1; k <= count; ++k)
    p.add(Vec2((nx - 0.5) * dx + k * spacing, 0.5 * dx), Vec2::Zero(), rho0 * dx * dx, rho0, Kind::fluid);
  return p;
}

Real front_of(const Particles<2>& p) {
  ContourArea<2> contour(CubicSpline<2>{1.3 * dx}, dx);
  (void)contour.measure(p, rho0);
  return validate::contour_front(contour, Vec2(0.5 * dx, 0.5 * dx));
}

}  // namespace

// The face of a block: C = 1/2 on its edge line, to the lattice's quadrature of the
// kernel's half integral (the contour-area test's straight edge), here within 0.05 dx.
TEST(ContourFront, ABlockEndsAtItsFace) {
  EXPECT_NEAR(front_of(block_and_row(dx, 0)), nx * dx, 0.05 * dx);
}

// A row at the fill spacing has C = 0.53 on its line (h = 1.3 dx): it belongs to the
// region, which reaches out along it to within a spacing of its last particle (at the
// row's end half of the line's kernel sum is missing, so C falls below 1/2 near it).
TEST(ContourFront, ARowAtTheFillSpacingIsFluid) {
  const int count = 10;
  const Real last = (nx - 0.5) * dx + count * dx;
  const Real front = front_of(block_and_row(dx, count));
  EXPECT_GT(front, last - dx);
  EXPECT_LT(front, last + dx);
}

// A chain at 1.5 dx, each particle within the kernel support 2h = 2.6 dx of the next,
// has C = 0.35 on its line: the region stops near the block's face, not at the chain's
// end ten links on.
TEST(ContourFront, AChainOfLooseParticlesIsNot) {
  const Real front = front_of(block_and_row(1.5 * dx, 10));
  EXPECT_NEAR(front, nx * dx, 0.5 * dx);
}

// No region at the seed: not a number.
TEST(ContourFront, NoFluidAtTheSeed) {
  Particles<2> p;
  p.add(Vec2(0.5, 0.5), Vec2::Zero(), rho0 * dx * dx, rho0, Kind::fluid);
  EXPECT_TRUE(std::isnan(front_of(p)));
}

}  // namespace isph
