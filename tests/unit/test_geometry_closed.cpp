// The closed geometries of the validation cases: a filled circular container, a filled
// annulus with a turning inner cylinder, and a lid-driven cavity. Wall particles on
// their lines with normals pointing away from the fluid, dummies outside, the fluid
// filling the right area, and a complete kernel for the fluid next to a curved wall.
#include <gtest/gtest.h>

#include <cmath>

#include "isph/geometry/scenes.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/scheme/simulation.hpp"

namespace {

using isph::Kind;
using isph::Real;
using isph::Vec2;
using namespace isph::geometry;

Real fluid_area(const isph::Particles<2>& p) {
  Real a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::fluid) a += p.m[i] / p.rho[i];
  return a;
}

/// The kernel sum sum_j V_j W_ij over fluid and dummy particles, smallest over the
/// fluid particles: 1 where the kernel is complete.
Real smallest_kernel_sum(const isph::Particles<2>& p, Real dx) {
  const auto k = isph::CubicSpline<2>(1.3 * dx);
  Real worst = 10.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::fluid) continue;
    Real s = 0.0;
    for (std::size_t j = 0; j < p.size(); ++j) s += p.m[j] / p.rho[j] * k.W((p.x[i] - p.x[j]).norm());
    worst = std::min(worst, s);
  }
  return worst;
}

}  // namespace

TEST(CircularContainer, WallsDummiesAndFill) {
  CircularContainerSpec s;
  s.radius = 0.05;
  s.dx = 0.0025;
  const auto sc = circular_container(s);
  const auto& p = sc.particles;
  ASSERT_EQ(sc.bodies.size(), 1u);
  EXPECT_EQ(sc.bodies[0].position.kind, isph::MotionLaw::Kind::rotation);
  int walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Real r = p.x[i].norm();
    if (p.kind[i] == Kind::wall) {
      ++walls;
      EXPECT_NEAR(r, s.radius, 1e-12);
      EXPECT_NEAR(p.n0[i].dot(p.x[i] / r), 1.0, 1e-9) << "outward normal";
    } else if (p.kind[i] == Kind::dummy) {
      EXPECT_GT(r, s.radius);
      EXPECT_LT(r, s.radius + s.dummy_layers * s.dx);
      ASSERT_GE(p.mirror[i], 0);
      EXPECT_EQ(p.kind[static_cast<std::size_t>(p.mirror[i])], Kind::wall);
    } else {
      EXPECT_LT(r, s.radius);
    }
  }
  // Wall spacing dx/2 around the circle.
  EXPECT_NEAR(walls, 2.0 * isph::pi * s.radius / (0.5 * s.dx), 2.0);
  EXPECT_NEAR(fluid_area(p) / (isph::pi * s.radius * s.radius), 1.0, 1e-9);
  // The dummies continue the rings: the kernel of the outermost fluid ring is complete.
  EXPECT_NEAR(smallest_kernel_sum(p, s.dx), 1.0, 0.06);
}

TEST(Annulus, InnerCylinderTurnsAndItsNormalsPointInwards) {
  AnnulusSpec s;
  s.inner_radius = 0.025;
  s.outer_radius = 0.05;
  s.dx = 0.0025;
  const auto sc = annulus(s);
  const auto& p = sc.particles;
  ASSERT_EQ(sc.bodies.size(), 2u);
  EXPECT_EQ(sc.bodies[outer_body].position.kind, isph::MotionLaw::Kind::fixed);
  EXPECT_EQ(sc.bodies[inner_body].position.kind, isph::MotionLaw::Kind::rotation);
  int inner_walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Real r = p.x[i].norm();
    if (p.kind[i] == Kind::fluid) {
      EXPECT_GT(r, s.inner_radius);
      EXPECT_LT(r, s.outer_radius);
    } else if (p.body[i] == inner_body) {
      if (p.kind[i] == Kind::wall) {
        ++inner_walls;
        EXPECT_NEAR(r, s.inner_radius, 1e-12);
        EXPECT_NEAR(p.n0[i].dot(p.x[i] / r), -1.0, 1e-9) << "away from the fluid, towards the centre";
      } else {
        EXPECT_LT(r, s.inner_radius);
      }
    } else {
      EXPECT_GE(r, s.outer_radius - 1e-12);
    }
  }
  EXPECT_NEAR(inner_walls, 2.0 * isph::pi * s.inner_radius / (0.5 * s.dx), 2.0);
  const Real area = isph::pi * (s.outer_radius * s.outer_radius - s.inner_radius * s.inner_radius);
  EXPECT_NEAR(fluid_area(p) / area, 1.0, 1e-9);
  EXPECT_NEAR(smallest_kernel_sum(p, s.dx), 1.0, 0.06);
}

TEST(Cavity, LidSlidesInPlaceAndTheFixedWallsOwnTheCorners) {
  CavitySpec s;
  s.size = 0.1;
  s.lid_speed = 0.01;
  s.dx = 0.005;
  const auto sc = cavity(s);
  isph::SchemeSettings st;
  st.dx = s.dx;
  st.rho0 = s.rho0;
  isph::Simulation<2> sim(sc.particles, sc.bodies, st);
  sim.move_boundaries(3.0);
  const auto& p = sim.particles();
  EXPECT_EQ(p.count(Kind::fluid), 400u);
  int lid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == Kind::fluid) continue;
    EXPECT_EQ(p.x[i], p.x0[i]) << "nothing moves";
    const bool on_lid_line = p.kind[i] == Kind::wall && std::abs(p.x[i].y() - s.size) < 1e-12;
    const bool corner = on_lid_line && (p.x[i].x() < 1e-12 || p.x[i].x() > s.size - 1e-12);
    if (on_lid_line && !corner) {
      ++lid;
      EXPECT_EQ(p.body[i], lid_body);
      EXPECT_NEAR(p.v[i].x(), s.lid_speed, 1e-15);
      EXPECT_EQ(p.v[i].y(), 0.0);
    }
    if (corner) {
      EXPECT_EQ(p.body[i], 0);
      EXPECT_EQ(p.v[i].norm(), 0.0);
    }
  }
  EXPECT_EQ(lid, static_cast<int>(std::lround(2.0 * s.size / s.dx)) - 1);
  // The kernel of every fluid particle is complete, corners included.
  EXPECT_NEAR(smallest_kernel_sum(sc.particles, s.dx), 1.0, 0.02);
}
