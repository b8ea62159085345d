// The unwound screw channel (geometry/screw_channel.hpp): steady Newtonian flow in a
// rectangular channel, periodic along it, driven by the barrel sliding over it as a lid
// and by a pressure gradient along it (a body force, as in the 2D Poiseuille case),
// against the flat-plate model's flow rate (data/reference extrusion.md section 4):
//   Q = 1/2 W H V_bz F_d - (W H^3 / (12 mu)) (dp/dz) F_p.
// The down-channel flow is a Stokes problem of its own: at the Reynolds number here the
// cross-channel circulation that V_bx drives does not enter it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "isph/geometry/screw_channel.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

/// F_d and F_p of the flat-plate model, by their series (extrusion.md section 4).
Real drag_factor(Real w_over_h) {
  Real s = 0.0;
  for (int i = 1; i < 400; i += 2) s += std::tanh(i * pi / (2.0 * w_over_h)) / (i * i * i);
  return 16.0 * w_over_h / (pi * pi * pi) * s;
}
Real pressure_factor(Real w_over_h) {
  Real s = 0.0;
  for (int i = 1; i < 400; i += 2) s += std::tanh(i * pi * w_over_h / 2.0) / std::pow(i, 5);
  return 1.0 - 192.0 / (std::pow(pi, 5) * w_over_h) * s;
}

// A melt-like viscous liquid in a channel 20 spacings deep: Re = V_b H rho / mu = 0.1.
constexpr Real rho0 = 1000.0, mu = 1.0, H = 0.01, dx = H / 20, Vb = 0.01;

struct Flow {
  Real q = 0.0;           ///< down-channel flow rate, the mean of the last steps [m^3/s]
  Real drift = 0.0;       ///< its relative change over the last tenth of the run
  int failed = 0;         ///< solves that did not converge
  std::size_t fluid = 0;
};

/// Runs the channel from rest to steady state, 15 of its slowest mode's time constants
/// 1 / (nu pi^2 (1/W^2 + 1/H^2)), and measures Q = sum_i u_z,i V_i / length.
Flow run(Real w_over_h, Real barrel_speed, Real helix_angle, Real dp_dz) {
  geometry::ScrewChannelSpec spec;
  spec.dx = dx;
  spec.depth = H;
  spec.width = w_over_h * H;
  spec.length = 8 * dx;
  spec.barrel_speed = barrel_speed;
  spec.helix_angle = helix_angle;
  spec.rho0 = rho0;
  const auto scene = geometry::screw_channel(spec);
  SchemeSettingsOf<3> s;
  s.rho0 = rho0;
  s.mu = mu;
  s.dx = dx;
  s.gravity = Vec3::Zero();
  s.pressure_gradient = Vec3(0.0, 0.0, dp_dz);
  s.viscous_scheme = ViscousScheme::backward_euler;
  s.viscous_wall = ViscousWall::extrapolated;
  s.free_surface_threshold = 0.0;
  s.closed_domain = ClosedDomain::mean;
  s.wall_clearance = 0.0;
  s.max_dt = 0.005;
  // Particle shifting (Lind et al. 2012), as in the cavity: the barrel's cross-channel
  // component drags the particles under it into the flights' corners, and without it
  // the lattice there comes apart within the run (docs/validation.md, "3D: the unwound
  // screw channel").
  s.shifting = true;
  s.periodic = scene.periodic;
  Simulation<3> sim(scene.particles, scene.bodies, s);
  const Real nu = mu / rho0, W = spec.width;
  const Real end = 15.0 / (nu * pi * pi * (1.0 / (W * W) + 1.0 / (H * H)));
  auto rate = [&] {
    const auto& P = sim.particles();
    Real q = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (P.kind[i] == Kind::fluid) q += P.v[i].z() * P.m[i] / rho0;
    return q / spec.length;
  };
  Flow f;
  Real q_at_90 = 0.0;
  bool marked = false;
  while (sim.time() < end - 1e-12) {
    const auto rep = sim.advance(std::min(sim.stable_time_step(), end - sim.time()));
    f.failed += !rep.converged;
    if (!marked && sim.time() >= 0.9 * end) {
      q_at_90 = rate();
      marked = true;
    }
  }
  f.q = rate();
  f.drift = std::abs(f.q - q_at_90) / std::max(std::abs(f.q), 1e-300);
  for (std::size_t i = 0; i < sim.particles().size(); ++i) f.fluid += sim.particles().kind[i] == Kind::fluid;
  return f;
}

}  // namespace

TEST(ScrewChannel, ShapeFactorsMatchTheTabulatedValues) {
  // extrusion.md section 4's table, to its last digit (the series gives 0.68605 and 0.89145
  // where the table has 0.6861 and 0.8915).
  EXPECT_NEAR(drag_factor(1.0), 0.5000, 1e-4);
  EXPECT_NEAR(drag_factor(2.0), 0.7296, 1e-4);
  EXPECT_NEAR(drag_factor(5.0), 0.8915, 1e-4);
  EXPECT_NEAR(pressure_factor(1.0), 0.4217, 1e-4);
  EXPECT_NEAR(pressure_factor(2.0), 0.6861, 1e-4);
  EXPECT_NEAR(pressure_factor(5.0), 0.8740, 1e-4);
}

// Drag flow at W/H = 2 and 5: Q = 1/2 W H V_bz F_d, within 3 %. The W/H = 2 channel runs
// with the barrel at the helix angle of a square-pitched screw (tan theta = 1 / pi), so
// that V_bx drives the cross-channel circulation beside it.
TEST(ScrewChannel, DragFlowMatchesTheFlatPlateModel) {
  const Real square_pitch = std::atan(1.0 / pi);
  for (const auto& [ratio, angle] : {std::pair<Real, Real>{2.0, square_pitch}, std::pair<Real, Real>{5.0, 0.0}}) {
    const Flow f = run(ratio, Vb, angle, 0.0);
    const Real W = ratio * H;
    const Real exact = 0.5 * W * H * Vb * std::cos(angle) * drag_factor(ratio);
    const Real err = std::abs(f.q - exact) / exact;
    std::printf("[ screw ] drag flow W/H = %.0f, theta = %.4f: Q %.6e, exact %.6e, error %.3f %% (%zu fluid, drift "
                "%.1e)\n",
                ratio, angle, f.q, exact, 100.0 * err, f.fluid, f.drift);
    EXPECT_EQ(f.failed, 0);
    EXPECT_LT(f.drift, 1e-3) << "not steady";
    EXPECT_LT(err, 0.03) << "W/H = " << ratio;
  }
}

// Pressure flow with the barrel at rest: Q = (W H^3 / (12 mu)) (-dp/dz) F_p, from the
// imposed mean pressure gradient (SchemeSettingsOf::pressure_gradient); -dp/dz = 8 mu V_b /
// H^2 gives the drag flow's speed scale. Then both together, with an adverse gradient
// that halves the drag flow (a throttled extruder): Q within 3 % of the sum of the two
// terms, which the scheme can meet only if the two superpose.
TEST(ScrewChannel, PressureFlowAndSuperposition) {
  const Real ratio = 2.0, W = ratio * H;
  const Real G = -8.0 * mu * Vb / (H * H);
  const Real per_gradient = -W * H * H * H / (12.0 * mu) * pressure_factor(ratio);  // Q per unit dp/dz
  const Flow p = run(ratio, 0.0, 0.0, G);
  const Real exact_p = per_gradient * G;
  const Real err_p = std::abs(p.q - exact_p) / exact_p;
  const Real drag = 0.5 * W * H * Vb * drag_factor(ratio);
  const Real adverse = -0.5 * drag / per_gradient;
  const Flow both = run(ratio, Vb, 0.0, adverse);
  const Real exact_both = drag + per_gradient * adverse;
  const Real err_both = std::abs(both.q - exact_both) / exact_both;
  std::printf("[ screw ] pressure flow W/H = 2: Q %.6e, exact %.6e, error %.3f %%; throttled drag flow: Q %.6e, "
              "exact %.6e, error %.3f %%\n",
              p.q, exact_p, 100.0 * err_p, both.q, exact_both, 100.0 * err_both);
  EXPECT_EQ(p.failed + both.failed, 0);
  EXPECT_LT(p.drift, 1e-3);
  EXPECT_LT(both.drift, 1e-3);
  EXPECT_LT(err_p, 0.03);
  EXPECT_LT(err_both, 0.03);
}

