// Unit tests of the geometry generators (include/isph/geometry/*.hpp): the revolving
// tank of the paper, the rectangular tank, and the wall/dummy generator on a square.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "isph/geometry/fill.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/geometry/wall_chain.hpp"

namespace {

using isph::Kind;
using isph::Real;
using isph::Vec2;
using namespace isph::geometry;

Real dist_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const Real s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

// Area of the part of an annular sector below y = level, independent of the library:
// for each angle, the radial extent below the line is found in closed form and
// int r dr is exact; only the angle is integrated numerically (midpoint, 20000 points:
// the integrand is piecewise smooth with at most two kinks, error ~1e-8 relative).
Real exact_area_below(const AnnularSector& s, Real level) {
  const int nt = 20000;
  const Real dt = (s.theta2 - s.theta1) / nt;
  const Real yl = level - s.centre.y();
  Real a = 0.0;
  for (int j = 0; j < nt; ++j) {
    const Real th = s.theta1 + (j + 0.5) * dt, sn = std::sin(th);
    Real lo = s.r_in, hi = s.r_out;  // radii with r sin(th) < yl
    if (sn > 0.0) hi = std::min(hi, yl / sn);
    else if (sn < 0.0) lo = std::max(lo, yl / sn);
    else if (!(0.0 < yl)) hi = lo;
    if (hi > lo) a += 0.5 * (hi * hi - lo * lo) * dt;
  }
  return a;
}

class RevolvingTankTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { scene_ = new Scene(revolving_tank(RevolvingTankSpec{})); }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  static const Scene& scene() { return *scene_; }
  static Scene* scene_;
};
Scene* RevolvingTankTest::scene_ = nullptr;

TEST_F(RevolvingTankTest, ParticleCounts) {
  const auto& P = scene().particles;
  const std::size_t nf = P.count(Kind::fluid), nw = P.count(Kind::wall), nd = P.count(Kind::dummy);
  std::printf("[ geometry ] revolving tank: %zu fluid, %zu wall, %zu dummy (%zu boundary)\n", nf, nw, nd, nw + nd);
  EXPECT_EQ(nf + nw + nd, P.size());
  // The paper's counts (section 5.1) for dx = 1 mm; the generators differ in detail.
  EXPECT_NEAR(static_cast<Real>(nf), 1825.0, 0.05 * 1825.0);
  EXPECT_NEAR(static_cast<Real>(nw + nd), 1559.0, 0.05 * 1559.0);
}

TEST_F(RevolvingTankTest, FluidInsideTankAndOffTheWalls) {
  const auto& P = scene().particles;
  const RevolvingTankSpec spec;
  const Real R = spec.barrel_radius, Rb = R - spec.tank_depth, dx = spec.dx;
  const Real th1 = spec.start_angle - 0.5 * spec.opening_angle, th2 = spec.start_angle + 0.5 * spec.opening_angle;
  const Vec2 e1(std::cos(th1), std::sin(th1)), e2(std::cos(th2), std::sin(th2));
  ASSERT_EQ(scene().container.kind, Container::Kind::sector);
  std::size_t outside = 0, too_close = 0, n = 0;
  Real dmin = 1.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    ++n;
    const Vec2& x = P.x[i];
    outside += !scene().container.contains(x, 0.0);
    // Distance to the four wall lines: the two arcs (the fluid's angles lie within the
    // sector, so the distance to an arc is the radial one) and the two side segments.
    const Real r = x.norm();
    const Real d = std::min({std::abs(r - R), std::abs(r - Rb), dist_to_segment(x, Rb * e1, R * e1),
                             dist_to_segment(x, Rb * e2, R * e2)});
    dmin = std::min(dmin, d);
    too_close += d < 0.25 * dx;
  }
  std::printf("[ geometry ] revolving tank: min fluid-wall distance %.4f dx\n", dmin / dx);
  EXPECT_GT(n, 0u);
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(too_close, 0u);
  // The container itself is the sector of the spec.
  EXPECT_NEAR(scene().container.sector.r_in, Rb, 1e-15);
  EXPECT_NEAR(scene().container.sector.r_out, R, 1e-15);
  EXPECT_FALSE(scene().container.contains(Vec2(0.5 * (R + Rb), 0.0), 0.0));  // the opposite side
  EXPECT_TRUE(scene().container.contains(Vec2(-0.5 * (R + Rb), 0.0), 0.0));
}

TEST_F(RevolvingTankTest, FluidVolumeIsHalfTheSector) {
  const auto& P = scene().particles;
  const RevolvingTankSpec spec;
  Real vol = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == Kind::fluid) vol += P.m[i] / spec.rho0;
  const Real area = scene().container.sector.area();
  const Real R = spec.barrel_radius, Rb = R - spec.tank_depth;
  EXPECT_NEAR(area, 0.5 * spec.opening_angle * (R * R - Rb * Rb), 1e-15);
  std::printf("[ geometry ] revolving tank: fluid volume / half sector = %.5f\n", vol / (0.5 * area));
  // The ring particles tile the sector exactly (volume r dtheta dr each); the free
  // surface cuts rings, so the kept volume differs from half by less than one row of
  // particles along the surface (~50 dx^2 of 1875 dx^2, 2.7 %), in practice half of
  // the particles left out because they sit on the surface line. Measured ratio
  // 0.99338; asserted within 2 %.
  EXPECT_NEAR(vol, 0.5 * area, 0.02 * 0.5 * area);
}

TEST_F(RevolvingTankTest, FluidBelowHalfFillLevel) {
  const auto& P = scene().particles;
  Real ymax = -1.0;
  std::size_t above = 0;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (P.kind[i] == Kind::fluid) {
      ymax = std::max(ymax, P.x[i].y());
      above += !(P.x[i].y() < 0.0);
    }
  EXPECT_EQ(above, 0u);
  // ...and it reaches the surface: the top particles are within one spacing of y = 0.
  EXPECT_GT(ymax, -RevolvingTankSpec{}.dx);
}

TEST_F(RevolvingTankTest, DummiesMirrorWallsOfTheSameBody) {
  const auto& P = scene().particles;
  std::size_t bad = 0, dummies = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    switch (P.kind[i]) {
      case Kind::dummy: {
        ++dummies;
        const auto w = P.mirror[i];
        if (w < 0 || static_cast<std::size_t>(w) >= P.size()) {
          ++bad;
          break;
        }
        if (P.kind[w] != Kind::wall || P.body[w] != P.body[i]) ++bad;
        // A dummy stands within its layers' depth of its wall particle (corner blocks:
        // the diagonal of a layers x layers block).
        if ((P.x[i] - P.x[w]).norm() > std::sqrt(2.0) * RevolvingTankSpec{}.dummy_layers * RevolvingTankSpec{}.dx)
          ++bad;
        break;
      }
      case Kind::wall:
        bad += P.mirror[i] != -1;
        bad += !(P.body[i] == tank_body || P.body[i] == barrel_body);
        // Wall particles carry no mass (see wall_chain.hpp): rho0 * 0 is exactly 0.
        bad += P.m[i] != 0.0;
        break;
      case Kind::fluid:
        bad += P.mirror[i] != -1 || P.body[i] != -1;
        break;
    }
  }
  EXPECT_GT(dummies, 0u);
  EXPECT_EQ(bad, 0u);
  ASSERT_EQ(scene().bodies.size(), 2u);
  EXPECT_EQ(scene().bodies[tank_body].name, "tank");
  EXPECT_EQ(scene().bodies[barrel_body].name, "barrel");
}

TEST_F(RevolvingTankTest, NoCoincidentParticles) {
  // Brute force over all pairs (~6e6): no two particles closer than 0.2 dx, in
  // particular no duplicate wall or dummy particles where pieces join.
  const auto& x = scene().particles.x;
  const Real lim2 = std::pow(0.2 * RevolvingTankSpec{}.dx, 2);
  std::size_t close = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) close += (x[i] - x[j]).squaredNorm() < lim2;
  EXPECT_EQ(close, 0u);
}

TEST(SectorFillTest, LevelOfSymmetricTank) {
  // The default tank (mid-line at 9 o'clock) is symmetric about y = 0.
  const AnnularSector s{Vec2::Zero(), 0.05, 0.1, isph::pi - 0.5, isph::pi + 0.5};
  const Real level = sector_fill_level(s, 0.5);
  std::printf("[ geometry ] sector_fill_level(0.5) = %.3e m\n", level);
  // The library integrates the area below y with a 400 x 400 polar midpoint rule: a
  // piecewise-constant function of y whose steps nearest y = 0 are the cell centres at
  // theta = pi -+ dtheta/2, at heights -+ r sin(dtheta/2) <= r_out dtheta / 2 =
  // 0.1 * (1/400) / 2 = 1.25e-4 m. The bisection can land anywhere on that plateau, so
  // |level| <= 1.25e-4 m. Measured: -6.26e-5 m (= -r_in' dtheta/2 for the innermost
  // ring of cells: the bisection lands at the bottom of the plateau). Asserted 1.3e-4.
  EXPECT_NEAR(level, 0.0, 1.3e-4);
  EXPECT_THROW(sector_fill_level(s, 0.0), std::invalid_argument);
  EXPECT_THROW(sector_fill_level(s, 1.0), std::invalid_argument);
}

TEST(SectorFillTest, QuarterAndThreeQuarterFill) {
  const AnnularSector s{Vec2::Zero(), 0.05, 0.1, isph::pi - 0.5, isph::pi + 0.5};
  const Real dx = 0.001;
  Real prev = -1.0;
  for (const Real fill : {0.25, 0.5, 0.75}) {
    const Real level = sector_fill_level(s, fill);
    EXPECT_GT(level, prev);  // monotone
    prev = level;
    const Real exact = exact_area_below(s, level) / s.area();
    Real vol = 0.0;
    for (const auto& p : ring_fill(s, dx, level)) vol += p.volume;
    std::printf("[ geometry ] fill %.2f: level %.5f m, exact area fraction %.5f, ring_fill %.5f\n", fill, level,
                exact, vol / s.area());
    // The level itself, checked with an independent exact-in-r area: a level error of
    // at most r_out dtheta / 2 = 1.25e-4 m (see LevelOfSymmetricTank) along a surface
    // chord of at most 0.05 m changes the area by <= 6.3e-6 m^2, i.e. 1.7e-3 of the
    // sector's 3.75e-3 m^2. Measured |fraction - fill|: 2e-5 (0.25), 8.4e-4 (0.5),
    // 2e-5 (0.75). Asserted 2e-3.
    EXPECT_NEAR(exact, fill, 2e-3) << "fill " << fill;
    // The ring particles kept below that level: within 2 % of the fill (the surface
    // cuts particles of volume ~dx^2 along a chord of ~50 dx: ~50 dx^2 / 3750 dx^2).
    // Measured fractions: 0.25028, 0.49669, 0.74972.
    EXPECT_NEAR(vol / s.area(), fill, 0.02) << "fill " << fill;
  }
}

TEST(SectorFillTest, RingFillTilesTheSector) {
  // With the level above the sector every ring particle is kept: the volumes tile it.
  const AnnularSector s{Vec2(0.01, -0.02), 0.05, 0.1, 0.3, 1.4};
  const auto pts = ring_fill(s, 0.001, 1.0);
  Real vol = 0.0;
  std::size_t outside = 0;
  for (const auto& p : pts) {
    vol += p.volume;
    outside += !s.contains(p.x);
  }
  // Sum over rings of r_k * (dtheta * n_t) * dr = (theta2 - theta1) sum r_k dr: the
  // midpoint rule for int r dr, exact for a linear integrand; round-off only.
  EXPECT_NEAR(vol, s.area(), 1e-12 * s.area());
  EXPECT_EQ(outside, 0u);
}

TEST(RectangularTankTest, FluidBlockAndThreeWalls) {
  const RectangularTankSpec spec;  // 0.1 x 0.1 tank, 0.1 x 0.05 fluid, dx 2.5 mm
  const Scene sc = rectangular_tank(spec);
  const auto& P = sc.particles;
  const Real dx = spec.dx, W = spec.width, H = spec.height, eps = 1e-12;
  const auto nx = static_cast<std::size_t>(std::lround(spec.fill_width / dx));
  const auto ny = static_cast<std::size_t>(std::lround(spec.fill_height / dx));
  EXPECT_EQ(P.count(Kind::fluid), nx * ny);
  EXPECT_EQ(P.count(Kind::fluid), 800u);
  std::size_t left = 0, bottom = 0, right = 0, elsewhere = 0, dummy_inside = 0, fluid_outside = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const Vec2& x = P.x[i];
    if (P.kind[i] == Kind::wall) {
      const bool on_left = std::abs(x.x()) < eps && x.y() > -eps && x.y() < H + eps;
      const bool on_right = std::abs(x.x() - W) < eps && x.y() > -eps && x.y() < H + eps;
      const bool on_bottom = std::abs(x.y()) < eps && x.x() > -eps && x.x() < W + eps;
      left += on_left;
      right += on_right;
      bottom += on_bottom;
      elsewhere += !(on_left || on_right || on_bottom);
    } else if (P.kind[i] == Kind::dummy) {
      dummy_inside += !(x.x() < 0.0 || x.x() > W || x.y() < 0.0);
    } else {
      fluid_outside += !(x.x() > 0.0 && x.x() < spec.fill_width && x.y() > 0.0 && x.y() < spec.fill_height);
      fluid_outside += !sc.container.contains(x, 0.0);
    }
  }
  // Three walls at spacing dx/2: 80 intervals each, the two bottom corners shared.
  EXPECT_EQ(left, 81u);
  EXPECT_EQ(right, 81u);
  EXPECT_EQ(bottom, 81u);
  EXPECT_EQ(P.count(Kind::wall), 81u * 3u - 2u);
  EXPECT_EQ(elsewhere, 0u);  // in particular none across the open top
  EXPECT_EQ(dummy_inside, 0u);
  EXPECT_EQ(fluid_outside, 0u);
  EXPECT_GT(P.count(Kind::dummy), 0u);
  // The open top: no particle of any kind above the walls' top ends.
  for (std::size_t i = 0; i < P.size(); ++i) EXPECT_LE(P.x[i].y(), H + eps) << "particle " << i;
}

namespace square {

// A closed counter-clockwise square [0, L]^2.
std::vector<Piece> chain(Real L) {
  return {Piece::segment({0.0, 0.0}, {L, 0.0}, 0), Piece::segment({L, 0.0}, {L, L}, 0),
          Piece::segment({L, L}, {0.0, L}, 0), Piece::segment({0.0, L}, {0.0, 0.0}, 0)};
}

}  // namespace square

TEST(GenerateWallsTest, ClosedSquareHasCornerQuadrants) {
  const Real L = 0.02, dx = 0.001;
  for (const int layers : {1, 2, 4}) {
    const auto pts = generate_walls(square::chain(L), true, {dx, layers});
    // Per side: L / (dx/2) = 40 intervals, so 40 wall particles (joints shared) and
    // 20 dummy columns of `layers` each; the four convex corners add layers^2 each.
    const int n = 40;
    std::size_t walls = 0, dummies = 0, outside_bad = 0, mirror_bad = 0;
    std::size_t corner[4] = {0, 0, 0, 0};
    Real dummy_volume = 0.0;
    for (const auto& p : pts) {
      if (p.is_wall) {
        ++walls;
        mirror_bad += p.mirror != -1;
        EXPECT_NEAR(p.volume, 0.0, 0.0);  // walls are massless by design
        continue;
      }
      ++dummies;
      dummy_volume += p.volume;
      const Vec2& x = p.x;
      // Strictly outside, at least half a spacing from the square (depth (l - 1/2) dx).
      const Real out = std::max({-x.x(), x.x() - L, -x.y(), x.y() - L});
      outside_bad += out < 0.5 * dx - 1e-12;
      if (p.mirror < 0 || static_cast<std::size_t>(p.mirror) >= pts.size() || !pts[p.mirror].is_wall) {
        ++mirror_bad;
      }
      // Corner quadrants: beyond both lines of a corner.
      const bool xl = x.x() < 0.0, xr = x.x() > L, yb = x.y() < 0.0, yt = x.y() > L;
      if (xl && yb) ++corner[0];
      if (xr && yb) ++corner[1];
      if (xr && yt) ++corner[2];
      if (xl && yt) ++corner[3];
      if ((xl || xr) && (yb || yt)) {
        // Mirrored on the corner wall particle itself.
        const Vec2 c(xl ? 0.0 : L, yb ? 0.0 : L);
        mirror_bad += (pts[p.mirror].x - c).norm() > 1e-12;
      }
    }
    const auto l = static_cast<std::size_t>(layers);
    EXPECT_EQ(walls, 4u * n) << "layers " << layers;
    EXPECT_EQ(dummies, 4u * (n / 2) * l + 4u * l * l) << "layers " << layers;
    for (int c = 0; c < 4; ++c) EXPECT_EQ(corner[c], l * l) << "corner " << c << ", layers " << layers;
    EXPECT_EQ(outside_bad, 0u) << "layers " << layers;
    EXPECT_EQ(mirror_bad, 0u) << "layers " << layers;
    // The dummies tile the band of width layers*dx around the square, corners included:
    // 4 L (layers dx) + 4 (layers dx)^2. Each volume is a product of exact lengths:
    // round-off only.
    const Real band = 4.0 * L * layers * dx + 4.0 * std::pow(layers * dx, 2);
    EXPECT_NEAR(dummy_volume, band, 1e-12 * band) << "layers " << layers;
    // No duplicates at the joints.
    std::size_t close = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
      for (std::size_t j = i + 1; j < pts.size(); ++j) close += (pts[i].x - pts[j].x).norm() < 0.2 * dx;
    EXPECT_EQ(close, 0u) << "layers " << layers;
  }
}

TEST(GenerateWallsTest, OpenChainHasNoClosingCorner) {
  // The same square, open: the joint between the last and the first piece is not a
  // joint, so only three corner blocks and one extra wall particle at the open end.
  const Real L = 0.02, dx = 0.001;
  const int layers = 3;
  const auto closed = generate_walls(square::chain(L), true, {dx, layers});
  const auto open = generate_walls(square::chain(L), false, {dx, layers});
  std::size_t wc = 0, wo = 0, dc = 0, d_o = 0;
  for (const auto& p : closed) (p.is_wall ? wc : dc)++;
  for (const auto& p : open) (p.is_wall ? wo : d_o)++;
  EXPECT_EQ(wo, wc + 1);
  EXPECT_EQ(dc - d_o, static_cast<std::size_t>(layers * layers));
}

}  // namespace
