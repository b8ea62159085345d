// Turning walls in the viscous term and the load: the extrapolated no-slip wall taken
// relative to the body's rigid motion (Simulation::wall_offset), and the torque of Eq. 12
// on a turning body with the traction its pair forces do not carry
// (Simulation::load_on_body, docs/numerics.md "The viscous operator and torques").
#include <gtest/gtest.h>

#include <cmath>

#include "isph/geometry/extrude.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

SchemeSettings closed_settings(Real dx) {
  SchemeSettings s;
  s.rho0 = 1000.0;
  s.mu = 0.1;
  s.gravity = Vec2::Zero();
  s.dx = dx;
  s.free_surface_threshold = 0.0;
  s.viscous_wall = ViscousWall::extrapolated;
  s.viscous_wall_beta_max = 4.0;
  return s;
}

/// The viscous acceleration of every fluid particle at the present velocities: predict()
/// with no body force gives v* = v + dt a.
std::vector<Vec2> viscous_acceleration(Simulation<2>& sim) {
  sim.update_neighbors();
  sim.detect_free_surface();
  const Real dt = 1e-3;
  const std::vector<Vec2> v = sim.particles().v;
  sim.predict(dt);
  // predict() leaves v untouched and writes v*; correct() with p = 0 copies v* into v.
  sim.correct(dt);
  std::vector<Vec2> a(v.size(), Vec2::Zero());
  const auto& P = sim.particles();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (P.kind[i] == Kind::fluid) a[i] = (P.v[i] - v[i]) / dt;
  return a;
}

}  // namespace

// A fluid turning rigidly with its container sees no shear from an extrapolated wall: the
// extrapolation is of the velocity relative to the wall's rigid motion, so the boundary
// pairs give what the paper's dummies (their own rigid velocity) give. Extrapolating the
// absolute velocity would add (beta - 1) times the rigid velocity difference of each pair.
TEST(RotatingWalls, ExtrapolatedWallAddsNothingToARigidRotation) {
  geometry::CircularContainerSpec spec;
  spec.dx = 0.05 / 12.0;
  const auto scene = geometry::circular_container(spec);
  Real largest_difference = 0.0, largest_wall_term = 0.0;
  std::vector<Vec2> a[2];
  for (int c = 0; c < 2; ++c) {
    SchemeSettings s = closed_settings(spec.dx);
    if (c == 1) s.viscous_wall = ViscousWall::wall_velocity;
    Simulation<2> sim(scene.particles, scene.bodies, s);
    auto& P = sim.particles();
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.kind[i] == Kind::fluid) P.v[i] = spec.omega * Vec2(-P.x[i].y(), P.x[i].x());
    a[c] = viscous_acceleration(sim);
    if (c == 0) {
      // Without the offset: the wall pairs' share of (beta - 1) (V(x_i) - V(x_j)).
      const auto& nl = sim.neighbor_list();
      for (std::size_t i = 0; i < P.size(); ++i) {
        if (P.kind[i] != Kind::fluid) continue;
        for (auto q = nl.begin(i); q < nl.end(i); ++q) {
          const auto j = static_cast<std::size_t>(nl.indices[q]);
          if (P.kind[j] == Kind::fluid) continue;
          const Vec2 off = sim.wall_offset(i, j);
          largest_wall_term = std::max(largest_wall_term, off.norm());
        }
      }
    }
  }
  Real scale = 0.0;
  for (std::size_t i = 0; i < a[0].size(); ++i) {
    largest_difference = std::max(largest_difference, (a[0][i] - a[1][i]).norm());
    scale = std::max(scale, a[1][i].norm());
  }
  std::printf("rigid rotation: largest viscous acceleration (paper's walls) %.3e m/s^2, largest difference with "
              "extrapolated walls %.3e; largest offset %.3e m/s\n",
              scale, largest_difference, largest_wall_term);
  EXPECT_GT(largest_wall_term, 0.1 * spec.omega * spec.dx);  // the offset is not trivially zero
  EXPECT_LT(largest_difference, 1e-9 * std::max(scale, 1e-12));
}

// Taylor-Couette: the exact steady field A r + B/r on the particles of the annulus. The
// torque of Eq. 12's pair forces on the inner cylinder is the flux of mu grad v,
// 2 pi mu (A R1^2 - B) = 0.625 of the exact -4 pi mu B here; with the traction mu
// (grad V)^T n of the turning wall (-2 pi mu Omega R1^2) load_on_body gives the exact
// torque. Measured at dx = gap/16 (no time step, so these are fixed numbers): 1.59 % below
// it; the pair forces alone 2.5 % below the flux of mu grad v; the outer wall 2.65 % above.
TEST(RotatingWalls, TorqueOfTheExactCouetteFieldOnTheInnerCylinder) {
  geometry::AnnulusSpec spec;
  spec.dx = (spec.outer_radius - spec.inner_radius) / 16.0;
  const auto scene = geometry::annulus(spec);
  SchemeSettings s = closed_settings(spec.dx);
  Simulation<2> sim(scene.particles, scene.bodies, s);
  const Real R1 = spec.inner_radius, R2 = spec.outer_radius, W = spec.inner_omega;
  const Real A = -W * R1 * R1 / (R2 * R2 - R1 * R1), B = W * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);
  auto& P = sim.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    const Real r = P.x[i].norm();
    P.v[i] = (A + B / (r * r)) * Vec2(-P.x[i].y(), P.x[i].x());
  }
  sim.update_neighbors();
  const auto load = sim.load_on_body(geometry::inner_body, Vec2::Zero());
  const Real exact = -4.0 * pi * s.mu * B;
  const Real transpose = -2.0 * pi * s.mu * W * R1 * R1;
  std::printf("inner cylinder: torque %.6g N (exact %.6g, %+.2f %%); less the wall's transpose traction %.6g N "
              "against the flux of mu grad v %.6g N\n",
              load.torque, exact, 100.0 * (load.torque / exact - 1.0), load.torque - transpose,
              2.0 * pi * s.mu * (A * R1 * R1 - B));
  EXPECT_NEAR(load.torque, load.viscous_torque, 1e-15);  // no pressure
  EXPECT_NEAR(load.torque / exact, 1.0, 0.02);
  EXPECT_NEAR((load.torque - transpose) / (2.0 * pi * s.mu * (A * R1 * R1 - B)), 1.0, 0.03);
  // The outer wall is at rest: nothing to add, and Eq. 12's flux there is the exact torque.
  const auto outer = sim.load_on_body(geometry::outer_body, Vec2::Zero());
  std::printf("outer wall: torque %.6g N (exact %.6g)\n", outer.torque, -exact);
  EXPECT_NEAR(outer.torque / -exact, 1.0, 0.03);
  // The drive's power: the pair forces on the body against its particles' velocities
  // Omega x r, so -Omega T for a rigid rotation about the load's centre, and positive (the
  // cylinder works on the fluid); a wall at rest takes none.
  EXPECT_GT(load.power, 0.0);
  EXPECT_NEAR(load.power, -W * load.torque, 1e-12 * std::abs(load.power));
  EXPECT_EQ(outer.power, 0.0);
}

// A sliding lid's power is -F . U: the cavity's lid at the first step from rest.
TEST(RotatingWalls, SlidingLidPowerIsItsForceAgainstItsVelocity) {
  geometry::CavitySpec spec;
  spec.size = 0.02;
  spec.dx = 0.001;
  spec.lid_speed = 0.01;
  const auto scene = geometry::cavity(spec);
  Simulation<2> sim(scene.particles, scene.bodies, closed_settings(spec.dx));
  (void)sim.advance(1e-3);
  const auto lid = sim.load_on_body(geometry::lid_body, Vec2::Zero());
  EXPECT_GT(lid.power, 0.0);
  EXPECT_NEAR(lid.power, -lid.force.x() * spec.lid_speed, 1e-12 * lid.power);
  EXPECT_EQ(sim.load_on_body(0, Vec2::Zero()).power, 0.0);
}

// The same exact field on the annulus extruded along its axis (8 spacings, periodic): the
// 3D load per unit length against the 2D one. No time step is taken, so the difference is
// the operators' alone: Eq. 12's pair form on the cubic lattice against the square one
// (KernelTest.PairLaplacianOfAQuadraticOnTheLattice: its quadrature factor at h = 1.3 dx
// differs between 2D and 3D and does not shrink with dx).
TEST(RotatingWalls, TorqueOfTheExactCouetteFieldInThreeDimensions) {
  geometry::AnnulusSpec spec;
  spec.dx = (spec.outer_radius - spec.inner_radius) / 16.0;
  const auto plane = geometry::annulus(spec);
  const Real R1 = spec.inner_radius, R2 = spec.outer_radius, W = spec.inner_omega;
  const Real A = -W * R1 * R1 / (R2 * R2 - R1 * R1), B = W * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);
  const Real length = 8 * spec.dx;
  const auto scene = geometry::extrude(plane, spec.dx, length);
  SchemeSettingsOf<3> s;
  s.rho0 = 1000.0;
  s.mu = 0.1;
  s.gravity = Vec3::Zero();
  s.dx = spec.dx;
  s.free_surface_threshold = 0.0;
  s.viscous_wall = ViscousWall::extrapolated;
  s.viscous_wall_beta_max = 4.0;
  s.periodic = scene.periodic;
  Simulation<3> sim(scene.particles, scene.bodies, s);
  auto& P = sim.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    const Real r = std::hypot(P.x[i].x(), P.x[i].y());
    P.v[i] = (A + B / (r * r)) * Vec3(-P.x[i].y(), P.x[i].x(), 0.0);
  }
  sim.update_neighbors();
  const auto load = sim.load_on_body(geometry::inner_body, Vec3::Zero());
  Simulation<2> flat(plane.particles, plane.bodies, closed_settings(spec.dx));
  auto& Q = flat.particles();
  for (std::size_t i = 0; i < Q.size(); ++i) {
    if (Q.kind[i] != Kind::fluid) continue;
    const Real r = Q.x[i].norm();
    Q.v[i] = (A + B / (r * r)) * Vec2(-Q.x[i].y(), Q.x[i].x());
  }
  flat.update_neighbors();
  const Real t2 = flat.load_on_body(geometry::inner_body, Vec2::Zero()).torque;
  const Real exact = -4.0 * pi * s.mu * B, t3 = load.torque.z() / length;
  std::printf("exact Couette field, gap/16: torque per unit length 3D %.6g N (%+.2f %%), 2D %.6g N (%+.2f %%)\n", t3,
              100.0 * (t3 / exact - 1.0), t2, 100.0 * (t2 / exact - 1.0));
  // Only the axial torque: the field does not vary along z.
  EXPECT_LT(std::hypot(load.torque.x(), load.torque.y()), 1e-6 * std::abs(load.torque.z()));  // round-off
  EXPECT_NEAR(t3 / exact, 1.0, 0.03);
  EXPECT_NEAR(t3 / t2, 1.0, 0.015);
  EXPECT_GT(load.power, 0.0);
  EXPECT_NEAR(load.power, -W * load.torque.z(), 1e-12 * load.power);
}
