// The scheme below the case layer is one template for 2D and 3D (core/dim.hpp): a
// periodic box of fluid in three dimensions, built here, advances with the same
// Simulation, at rest and with a decaying shear wave; and the 3D motion law turning
// about e_z is the 2D one.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "isph/boundary/motion.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

constexpr int cells = 10;  // particles per side: a thousand in all
constexpr Real dx = 0.01;

/// A cubic lattice of fluid particles filling the periodic box [0, L)^3, L = cells dx.
Particles<3> lattice(const SchemeSettingsOf<3>& s) {
  Particles<3> p;
  const Real m = s.rho0 * dx * dx * dx;
  for (int k = 0; k < cells; ++k)
    for (int j = 0; j < cells; ++j)
      for (int i = 0; i < cells; ++i)
        p.add(Vec3((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx), Vec3::Zero(), m, s.rho0, Kind::fluid);
  return p;
}

SchemeSettingsOf<3> periodic_box() {
  SchemeSettingsOf<3> s;
  s.dx = dx;
  s.gravity = Vec3::Zero();
  s.periodic.axis = {true, true, true};
  s.periodic.lo = Vec3::Zero();
  s.periodic.hi = Vec3::Constant(cells * dx);
  s.free_surface_threshold = 0.5;  // a full lattice: no free surface, a closed domain
  s.solver.type = linalg::SolverType::cg;
  s.solver.tolerance = 1e-8;
  s.reorder_interval = 4;  // renumber along the 3D Morton curve within the run
  return s;
}

Real kinetic_energy(const Particles<3>& p) {
  Real e = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.m[i] * p.v[i].squaredNorm();
  return e;
}

bool all_finite(const Particles<3>& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!p.x[i].allFinite() || !p.v[i].allFinite() || !std::isfinite(p.p[i])) return false;
  return true;
}

}  // namespace

TEST(Simulation3d, PeriodicBoxAtRestStaysAtRest) {
  const SchemeSettingsOf<3> s = periodic_box();
  Simulation<3> sim(lattice(s), {}, s);
  const Real dt = sim.stable_time_step();
  ASSERT_TRUE(std::isfinite(dt));
  ASSERT_GT(dt, 0.0);
  for (int step = 0; step < 10; ++step) sim.advance(dt);
  EXPECT_EQ(sim.steps(), 10);
  EXPECT_TRUE(sim.closed_domain());
  EXPECT_EQ(sim.last_report().free_surface, 0u);
  EXPECT_EQ(sim.last_report().unknowns, static_cast<std::size_t>(cells * cells * cells));
  ASSERT_TRUE(all_finite(sim.particles()));
  Real vmax = 0.0;
  for (const auto& v : sim.particles().v) vmax = std::max(vmax, v.norm());
  EXPECT_LT(vmax, 1e-12);
  // A neighbour list of the whole lattice: each particle has its neighbours within 2h
  // through the periodic faces too, the same count for all.
  const auto& nl = sim.neighbor_list();
  for (std::size_t i = 1; i < sim.particles().size(); ++i) ASSERT_EQ(nl.end(i) - nl.begin(i), nl.end(0) - nl.begin(0));
}

TEST(Simulation3d, ShearWaveDecaysInAPeriodicBox) {
  // v_x = U sin(2 pi z / L): divergence-free, so the projection leaves it and the
  // viscous term makes it decay.
  const SchemeSettingsOf<3> s = periodic_box();
  Particles<3> p = lattice(s);
  const Real L = cells * dx, U = 1e-3;
  for (std::size_t i = 0; i < p.size(); ++i) p.v[i] = Vec3(U * std::sin(2.0 * pi * p.x[i].z() / L), 0.0, 0.0);
  Simulation<3> sim(std::move(p), {}, s);
  const Real e0 = kinetic_energy(sim.particles());
  Real last = e0;
  for (int step = 0; step < 10; ++step) {
    sim.advance(sim.stable_time_step());
    ASSERT_TRUE(all_finite(sim.particles())) << "step " << step;
    const Real e = kinetic_energy(sim.particles());
    EXPECT_LT(e, last) << "step " << step;
    last = e;
  }
  EXPECT_GT(last, 0.0);
  EXPECT_LT(last, e0);
}

TEST(Simulation3d, MotionLawAboutTheZAxisIsThePlaneOne) {
  MotionLawOf<2> m2;
  m2.kind = MotionLawOf<2>::Kind::rotation;
  m2.centre = Vec2(0.1, -0.2);
  m2.omega = 1.7;
  m2.ramp_time = 0.5;
  MotionLawOf<3> m3;
  m3.kind = MotionLawOf<3>::Kind::rotation;
  m3.centre = Vec3(0.1, -0.2, 0.3);
  m3.omega = m2.omega;
  m3.ramp_time = m2.ramp_time;
  m3.axis = Vec3::UnitZ();
  for (Real t : {0.1, 0.4, 1.3}) {
    const Vec2 x2(0.4, 0.25);
    const Vec3 x3(0.4, 0.25, 0.7);
    const Vec2 p2 = m2.position(x2, t), v2 = m2.velocity(x2, t);
    const Vec3 p3 = m3.position(x3, t), v3 = m3.velocity(x3, t);
    EXPECT_NEAR((p3.head<2>() - p2).norm(), 0.0, 1e-15) << t;
    EXPECT_NEAR(p3.z(), 0.7, 1e-15) << t;
    EXPECT_NEAR((v3.head<2>() - v2).norm(), 0.0, 1e-15) << t;
    EXPECT_NEAR(v3.z(), 0.0, 1e-15) << t;
    EXPECT_NEAR((m3.spin(t) - Vec3(0, 0, m2.spin(t))).norm(), 0.0, 1e-15) << t;
  }
}
