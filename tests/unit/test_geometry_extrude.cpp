// Unit tests of the extrusion of 2D scenes along a periodic z (include/isph/geometry/
// extrude.hpp) and of the unwound screw channel built on it (screw_channel.hpp): counts,
// masses and mirrors layer by layer, the bodies' laws carried to 3D, a complete kernel
// next to the walls and their corners through the periodic ends, and bad input refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "isph/geometry/extrude.hpp"
#include "isph/geometry/screw_channel.hpp"
#include "isph/kernels/kernels.hpp"

namespace {

using isph::Kind;
using isph::Real;
using isph::Vec2;
using isph::Vec3;
using namespace isph::geometry;

std::size_t count(const isph::Particles<2>& P, Kind k) {
  std::size_t n = 0;
  for (auto q : P.kind) n += q == k;
  return n;
}
std::size_t count(const isph::Particles<3>& P, Kind k) {
  std::size_t n = 0;
  for (auto q : P.kind) n += q == k;
  return n;
}

}  // namespace

TEST(Extrude, EveryPlaneIsTheSectionWithItsMirrorsAndMasses) {
  CavitySpec c;
  c.size = 0.02;
  c.dx = 0.001;
  c.lid_speed = 0.05;
  const Scene plane = cavity(c);
  constexpr int layers = 6;
  const Scene3 sc = extrude(plane, c.dx, layers * c.dx);
  const auto& P = sc.particles;
  EXPECT_EQ(count(P, Kind::wall), 2u * layers * count(plane.particles, Kind::wall));
  EXPECT_EQ(count(P, Kind::dummy), layers * count(plane.particles, Kind::dummy));
  EXPECT_EQ(count(P, Kind::fluid), layers * count(plane.particles, Kind::fluid));
  Real m2 = 0.0, m3 = 0.0;
  for (std::size_t i = 0; i < plane.particles.size(); ++i) m2 += plane.particles.m[i];
  for (std::size_t i = 0; i < P.size(); ++i) {
    m3 += P.m[i];
    if (P.kind[i] == Kind::wall) {
      EXPECT_EQ(P.m[i], 0.0);
      EXPECT_NEAR(P.n0[i].norm(), 1.0, 1e-14);
      EXPECT_EQ(P.n0[i].z(), 0.0);
      // Walls every dx/2 along z from 0.
      const Real k = P.x[i].z() / (0.5 * c.dx);
      EXPECT_NEAR(k, std::round(k), 1e-9);
    } else {
      // Dummies and fluid on the lattice's (k + 1/2) dx.
      const Real k = P.x[i].z() / c.dx - 0.5;
      EXPECT_NEAR(k, std::round(k), 1e-9);
    }
    if (P.kind[i] == Kind::dummy) {
      const auto w = static_cast<std::size_t>(P.mirror[i]);
      ASSERT_EQ(P.kind[w], Kind::wall);
      // The wall particle of its own plane, the same body, closer to the fluid.
      EXPECT_EQ(P.x[w].z(), P.x[i].z());
      EXPECT_EQ(P.body[w], P.body[i]);
    }
    EXPECT_GE(P.x[i].z(), 0.0);
    EXPECT_LT(P.x[i].z(), layers * c.dx);
  }
  EXPECT_NEAR(m3, m2 * layers * c.dx, 1e-12 * m3);
  ASSERT_TRUE(sc.periodic.axis[2]);
  EXPECT_FALSE(sc.periodic.axis[0] || sc.periodic.axis[1]);
  EXPECT_NEAR(sc.periodic.length(2), layers * c.dx, 1e-15);
  // The lid's law is the 2D one, lifted.
  ASSERT_EQ(sc.bodies.size(), 2u);
  EXPECT_EQ(sc.bodies[lid_body].velocity.kind, isph::VelocityLawOf<3>::Kind::constant);
  EXPECT_EQ(sc.bodies[lid_body].velocity_at(Vec3(0.01, 0.02, 0.003), 1.0), Vec3(0.05, 0.0, 0.0));
  // The container: the section's square, any z in the period.
  EXPECT_TRUE(sc.contains(Vec3(0.01, 0.01, 0.0055), 0.0));
  EXPECT_FALSE(sc.contains(Vec3(0.021, 0.01, 0.003), 0.0));
  EXPECT_FALSE(sc.contains(Vec3(0.01, -1e-6, 0.003), 0.0));
}

TEST(Extrude, TurningBodiesTurnAboutTheAxis) {
  AnnulusSpec a;
  a.inner_omega = 2.0;
  a.ramp_time = 0.5;
  const Scene plane = annulus(a);
  const Scene3 sc = extrude(plane, a.dx, 8 * a.dx);
  const auto& b2 = plane.bodies[inner_body];
  const auto& b3 = sc.bodies[inner_body];
  for (const Real t : {0.1, 0.7}) {
    const Vec2 x(0.02, -0.013);
    const Vec2 v2 = b2.velocity_at(x, t);
    const Vec3 v3 = b3.velocity_at(Vec3(x.x(), x.y(), 0.004), t);
    EXPECT_NEAR((Vec3(v2.x(), v2.y(), 0.0) - v3).norm(), 0.0, 1e-15);
    const Vec2 p2 = b2.position_at(x, t);
    const Vec3 p3 = b3.position_at(Vec3(x.x(), x.y(), 0.004), t);
    EXPECT_NEAR((Vec3(p2.x(), p2.y(), 0.004) - p3).norm(), 0.0, 1e-15);
  }
  // The annular container turns with nothing and holds the gap.
  EXPECT_TRUE(sc.contains(Vec3(0.035, 0.0, 0.001), 0.3));
  EXPECT_FALSE(sc.contains(Vec3(0.01, 0.0, 0.001), 0.3));
}

// Sums of V_j W_ij over the nearest images (the periodic z), for every fluid particle of
// the screw channel: the dummies continue the lattice across the root, the flights, the
// barrel and the four corners, so each is the unbounded cubic lattice's sum to round-off.
TEST(ScrewChannelGeometry, KernelCompleteNextToWallsAndCornersAcrossThePeriod) {
  ScrewChannelSpec s;
  s.dx = 0.001;
  s.width = 0.010;
  s.depth = 0.009;
  s.length = 0.006;
  const Scene3 sc = screw_channel(s);
  const auto& P = sc.particles;
  const isph::CubicSpline<3> k(1.3 * s.dx);
  Real ref = 0.0;
  const int r = static_cast<int>(std::ceil(k.support() / s.dx));
  for (int a = -r; a <= r; ++a)
    for (int b = -r; b <= r; ++b)
      for (int c = -r; c <= r; ++c) ref += std::pow(s.dx, 3) * k.W(s.dx * Vec3(a, b, c).norm());
  Real worst = 0.0, worst_fluid_only = 1.0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    ++fluid;
    Real sum = 0.0, sum_fluid = 0.0;
    for (std::size_t j = 0; j < P.size(); ++j) {
      const Real w = P.m[j] / P.rho[j] * k.W(sc.periodic.nearest(Vec3(P.x[i] - P.x[j])).norm());
      sum += w;
      if (P.kind[j] == Kind::fluid) sum_fluid += w;
    }
    worst = std::max(worst, std::abs(sum - ref));
    worst_fluid_only = std::min(worst_fluid_only, sum_fluid);
  }
  std::printf("[ geometry ] screw channel: %zu fluid, |sum - lattice| <= %.2e, fluid alone down to %.3f\n", fluid,
              worst, worst_fluid_only);
  EXPECT_EQ(fluid, 10u * 9u * 6u);
  EXPECT_LE(worst, 1e-12);
  // Without the dummies a particle in a corner (an edge along z) would miss over a third of
  // its kernel, so this test can fail.
  EXPECT_LT(worst_fluid_only, 0.7 * ref);
}

TEST(ScrewChannelGeometry, BarrelSlidesAtTheHelixAngle) {
  ScrewChannelSpec s;
  s.barrel_speed = 0.2;
  s.helix_angle = 0.3;
  const Scene3 sc = screw_channel(s);
  ASSERT_EQ(sc.bodies.size(), 2u);
  EXPECT_EQ(sc.bodies[screw_body].velocity_at(Vec3(0.0, 0.0, 0.0), 1.0), Vec3::Zero());
  const Vec3 v = sc.bodies[screw_barrel_body].velocity_at(Vec3(0.01, s.depth, 0.0), 1.0);
  EXPECT_NEAR(v.z(), 0.2 * std::cos(0.3), 1e-15);
  EXPECT_NEAR(v.x(), 0.2 * std::sin(0.3), 1e-15);
  EXPECT_EQ(v.y(), 0.0);
  // The barrel is the lid at y = H; the flights own its corners.
  for (std::size_t i = 0; i < sc.particles.size(); ++i) {
    if (sc.particles.kind[i] != Kind::wall) continue;
    const Vec3& x = sc.particles.x[i];
    const bool corner = std::abs(x.y() - s.depth) < 1e-12 && (x.x() < 1e-12 || x.x() > s.width - 1e-12);
    if (corner) {
      EXPECT_EQ(sc.particles.body[i], screw_body);
    }
  }
}

TEST(Extrude, BadInputIsRefused) {
  CavitySpec c;
  const Scene plane = cavity(c);
  EXPECT_THROW((void)extrude(plane, c.dx, 2.5 * c.dx), std::invalid_argument);
  EXPECT_THROW((void)extrude(plane, c.dx, c.dx), std::invalid_argument);
  EXPECT_THROW((void)extrude(plane, -c.dx, 4 * c.dx), std::invalid_argument);
  RevolvingTankSpec t;
  t.corner_blend = 2.0;
  t.dx = 0.004;
  EXPECT_THROW((void)extrude(revolving_tank(t), t.dx, 8 * t.dx), std::invalid_argument);
  ScrewChannelSpec s;
  s.width = 0.0205;  // not a whole multiple of dx
  EXPECT_THROW((void)screw_channel(s), std::invalid_argument);
  s = {};
  s.helix_angle = 2.0;
  EXPECT_THROW((void)screw_channel(s), std::invalid_argument);
  s = {};
  s.depth = 0.008;  // eight spacings
  EXPECT_THROW((void)screw_channel(s), std::invalid_argument);
}

// The bodies' surfaces for ParaView: the box tank's floor and walls on its eight corners
// (three faces with a periodic depth), and an extruded outline as a closed band of quads.
TEST(Surfaces, BoxFacesAndExtrudedBands) {
  BoxTankSpec b;
  b.dx = 0.01;
  b.width = 0.1;
  b.depth = 0.08;
  b.height = 0.09;
  b.fill_width = 0.05;
  b.fill_depth = 0.08;
  b.fill_height = 0.04;
  const auto box = box_tank(b);
  ASSERT_EQ(box.surfaces.size(), 1u);
  EXPECT_EQ(box.surfaces[0].body, 0);
  EXPECT_EQ(box.surfaces[0].points.size(), 8u);
  EXPECT_EQ(box.surfaces[0].polygons.size(), 5u);
  for (const auto& q : box.surfaces[0].polygons) {
    // Each face is a rectangle of the box: its four corners share one coordinate.
    ASSERT_EQ(q.size(), 4u);
    int shared = 0;
    for (int d = 0; d < 3; ++d) {
      bool same = true;
      for (const int k : q) same = same && box.surfaces[0].points[static_cast<std::size_t>(k)][d] ==
                                                box.surfaces[0].points[static_cast<std::size_t>(q[0])][d];
      shared += same;
    }
    EXPECT_EQ(shared, 1);
  }
  b.periodic_depth = true;
  EXPECT_EQ(box_tank(b).surfaces[0].polygons.size(), 3u);

  CavitySpec c;
  c.size = 0.02;
  c.dx = 0.001;
  const auto sc = extrude(cavity(c), c.dx, 6 * c.dx);
  ASSERT_EQ(sc.surfaces.size(), 1u);  // the cavity's one closed outline
  EXPECT_EQ(sc.surfaces[0].polygons.size(), 4u);
  for (const auto& p : sc.surfaces[0].points) EXPECT_TRUE(p.z() == 0.0 || p.z() == 6 * c.dx);
}
