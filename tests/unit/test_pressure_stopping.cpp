// pressure.stopping = "density-error": the solve stops when the density error that its
// residual leaves after the correction, dt^2 |r_i| / V_i in the RMS over the rows, is
// below pressure.density_error, and not long after.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "isph/scheme/simulation.hpp"

namespace isph {
namespace {

constexpr Real dx = 0.01, rho0 = 1000.0, dt = 1e-3;
constexpr int n = 24;

// A square block of fluid with the velocity field v = (a x, -b y) + a swirl, so the
// divergence that the projection removes is not uniform; one pressure solve without
// gravity or viscosity, stopped by `s`.
Simulation<2> solved(PressureStopping stopping, Real density_error, Real tolerance) {
  Particles<2> p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 x((i + 0.5) * dx, (j + 0.5) * dx);
      const Vec2 v(0.3 * x.x() + 0.2 * std::sin(40.0 * x.y()), -0.1 * x.y() + 0.1 * std::cos(30.0 * x.x()));
      p.add(x, v, rho0 * dx * dx, rho0, Kind::fluid);
    }
  SchemeSettingsOf<2> s;
  s.rho0 = rho0;
  s.dx = dx;
  s.mu = 0.0;
  s.gravity = Vec2::Zero();
  s.reorder_interval = 0;
  s.solver.type = linalg::SolverType::cg;
  s.solver.tolerance = tolerance;
  s.pressure_stopping = stopping;
  s.density_error = density_error;
  Simulation<2> sim(p, {}, s);
  sim.update_neighbors();
  sim.detect_free_surface();
  sim.predict(dt);
  sim.solve_pressure(dt);
  return sim;
}

/// RMS over the rows of dt^2 |b - A x|_r / V_r, x the solved pressure (every row here is
/// one fluid particle of volume dx^2).
Real density_error_left(const Simulation<2>& sim) {
  const auto A = sim.pressure_matrix();
  const auto& b = sim.pressure_rhs();
  linalg::Vector x(b.size());
  const auto& rows = sim.unknown_index();
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i] >= 0) x[rows[i]] = sim.particles().p[i];
  const linalg::Vector r = b - A * x;
  return dt * dt * r.norm() / (dx * dx * std::sqrt(static_cast<Real>(r.size())));
}

TEST(PressureStopping, TheDensityErrorLeftIsBelowTheBoundAndNotFarBelow) {
  const auto exact = solved(PressureStopping::residual, 1e-3, 1e-12);
  const Real start = density_error_left(solved(PressureStopping::residual, 1e-3, 0.5));
  ASSERT_GT(exact.last_report().iterations, 5);
  for (const Real eps : {1e-5, 1e-6, 1e-7}) {
    const auto sim = solved(PressureStopping::density_error, eps, 1e-12);
    const Real left = density_error_left(sim);
    std::printf("[ stopping ] eps %.0e: density error left %.3e in %d iterations (%d to 1e-12)\n", eps, left,
                sim.last_report().iterations, exact.last_report().iterations);
    EXPECT_TRUE(sim.last_report().converged);
    EXPECT_LE(left, 1.5 * eps);  // the solver's own test allows 1.5 times its tolerance
    // Stopped by the density test, not run to the end: fewer iterations than to 1e-12,
    // and an error left that is not orders of magnitude below what was asked.
    EXPECT_LT(sim.last_report().iterations, exact.last_report().iterations);
    if (start > eps) {
      EXPECT_GT(left, 1e-3 * eps);
    }
  }
}

}  // namespace
}  // namespace isph
