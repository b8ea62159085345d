// 3D circular Couette flow: the taylor-couette case's annulus (cases/taylor-couette)
// extruded along its axis over a periodic length (geometry/extrude.hpp), the inner
// cylinder turning about e_z, against the exact steady flow (data/reference analytic.md
// section 3):
//   v_theta = A r + B / r,  A = -Omega1 R1^2 / (R2^2 - R1^2),  B = Omega1 R1^2 R2^2 / (R2^2 - R1^2),
// and the torque per unit length on the inner cylinder, M = -4 pi mu B. The same 2D case
// runs beside it at the same spacing: the flow does not vary along z, so the 3D scheme
// sees the 2D scene's discretisation in every plane and must find the 2D answer but for
// the 3D kernel's sums over the cubic lattice.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <vector>

#include "isph/geometry/extrude.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

// The case's fluid and annulus (Re = Omega1 R1 (R2 - R1) / nu = 6.25, far below the
// Taylor instability, so the steady flow is the circular one in 3D as well).
constexpr Real rho0 = 1000.0, mu = 0.1, R1 = 0.025, R2 = 0.05, W1 = 1.0, gap = R2 - R1;
// The case's end time: about 8 of the slowest start-up mode's time constants (0.61 s).
constexpr Real end_time = 5.0;
constexpr Real A = -W1 * R1 * R1 / (R2 * R2 - R1 * R1), B = W1 * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);

// gap/12: the coarsest spacing at which the 3D torque meets 3 %; gap/10, the 2D case's
// test spacing, misses it (the 3D torque is a little further below the exact one than
// the 2D one at the same spacing). Explicit viscous steps, as in the case: implicit steps
// (ViscousScheme::backward_euler) at twice the step keep the torque but nearly double
// the profile error, and at the explicit step's own limit they save no time.
constexpr Real dx = gap / 12.0;

/// The scheme keys the case sets (cases/taylor-couette/case.toml), with the case layer's
/// departures from a default-constructed struct (case_scheme_defaults(): the step bounded
/// to 10 ms, one multigrid set-up for up to ten steps).
template <int D>
SchemeSettingsOf<D> case_settings() {
  SchemeSettingsOf<D> s;
  s.rho0 = rho0;
  s.mu = mu;
  s.dx = dx;
  s.gravity = Vec<D>::Zero();
  s.max_dt = 0.01;
  s.solver.amg_setup_interval = 10;
  // Shifting on: without it the 2D run blows up (docs/validation.md, "spin-up and
  // taylor-couette"). The no-slip wall extrapolated relative to the cylinder's rigid
  // motion (Morris, Fox & Zhu 1997) with beta up to 4, so that the first fluid ring sees
  // the exact extrapolation from every dummy in its kernel.
  s.shifting = true;
  s.viscous_wall = ViscousWall::extrapolated;
  s.viscous_wall_beta_max = 4.0;
  // A closed domain: no free surface, the pressure level fixed by its zero mean.
  s.free_surface_threshold = 0.0;
  s.closed_domain = ClosedDomain::mean;
  return s;
}

geometry::AnnulusSpec annulus_spec() {
  geometry::AnnulusSpec a;
  a.inner_radius = R1;
  a.outer_radius = R2;
  a.inner_omega = W1;
  a.rho0 = rho0;
  a.dx = dx;
  return a;
}

struct Flow {
  Real profile = 0.0;  ///< L2 of (v_theta - A r - B/r) / (Omega1 R1), every fluid particle at its own radius
  Real axial = 0.0;    ///< RMS of v_z / (Omega1 R1) over the fluid (0 in 2D)
  Real torque = 0.0;   ///< on the inner cylinder per unit length, the mean over the last tenth [N]
  Real drift = 0.0;    ///< that mean's relative change from the tenth before
  int failed = 0;      ///< pressure solves that did not converge
  std::size_t fluid = 0, particles = 0;
  double seconds = 0.0;
};

/// Runs sim from rest to end_time; `length` divides the torque into one per unit length.
template <int D>
Flow run(Simulation<D>& sim, Real length) {
  const auto start = std::chrono::steady_clock::now();
  Flow f;
  Real sum9 = 0.0, sum8 = 0.0;
  int n9 = 0, n8 = 0;
  while (sim.time() < end_time - 1e-12) {
    const auto rep = sim.advance(std::min(sim.stable_time_step(), end_time - sim.time()));
    f.failed += !rep.converged;
    const auto load = sim.load_on_body(geometry::inner_body, Vec<D>::Zero());
    Real tq = 0.0;
    if constexpr (D == 2)
      tq = load.torque;
    else
      tq = load.torque.z() / length;
    if (sim.time() >= 0.9 * end_time) {
      sum9 += tq;
      ++n9;
    } else if (sim.time() >= 0.8 * end_time) {
      sum8 += tq;
      ++n8;
    }
  }
  f.torque = sum9 / std::max(n9, 1);
  const Real before = sum8 / std::max(n8, 1);
  f.drift = std::abs(f.torque - before) / std::abs(f.torque);
  const auto& P = sim.particles();
  Real s2 = 0.0, z2 = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    const Real x = P.x[i][0], y = P.x[i][1];
    const Real r = std::hypot(x, y);
    const Real vt = (-y * P.v[i][0] + x * P.v[i][1]) / r;
    const Real e = (vt - (A * r + B / r)) / (W1 * R1);
    s2 += e * e;
    if constexpr (D == 3) z2 += P.v[i][2] * P.v[i][2];
    ++f.fluid;
  }
  f.profile = std::sqrt(s2 / static_cast<Real>(f.fluid));
  f.axial = std::sqrt(z2 / static_cast<Real>(f.fluid)) / (W1 * R1);
  f.particles = P.size();
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

}  // namespace

// The steady profile within 1 % and the torque within 3 % in 3D, the tolerances of the 2D
// case at its standard resolution; no axial flow; and the 3D answer close to the 2D one.
TEST(TaylorCouette3d, SteadyProfileAndTorqueMatchTheExactFlow) {
  const Real length = 8 * dx;  // three kernel supports (2.6 dx each) of period
  const auto plane = geometry::annulus(annulus_spec());
  const auto scene = geometry::extrude(plane, dx, length);
  auto s3 = case_settings<3>();
  s3.periodic = scene.periodic;
  Simulation<3> sim3(scene.particles, scene.bodies, s3);
  Simulation<2> sim2(plane.particles, plane.bodies, case_settings<2>());
  const Flow f3 = run(sim3, length);
  const Flow f2 = run(sim2, 1.0);
  const Real M = -4.0 * pi * mu * B;
  const Real t3 = std::abs(f3.torque - M) / std::abs(M), t2 = std::abs(f2.torque - M) / std::abs(M);
  for (const auto& [name, f, t] : {std::tuple{"3D", f3, t3}, std::tuple{"2D", f2, t2}})
    std::printf("[ tc3d ] %s, dx = gap/%.0f: v_theta L2 error %.3f %%, torque %.5e N/m (exact %.5e), error %.3f %%, "
                "drift %.1e, axial RMS %.1e; %zu fluid of %zu particles, %.1f s\n",
                name, gap / dx, 100.0 * f.profile, f.torque, M, 100.0 * t, f.drift, f.axial, f.fluid, f.particles,
                f.seconds);
  EXPECT_EQ(f3.failed, 0);
  EXPECT_EQ(f2.failed, 0);
  EXPECT_LT(f3.drift, 5e-3) << "not steady";
  EXPECT_LT(f3.profile, 0.01);
  EXPECT_LT(t3, 0.03);
  // Nothing drives a flow along the axis: the periodic images along z must cancel.
  EXPECT_LT(f3.axial, 1e-9);
  // The 3D scheme against the 2D one on the same section: the profiles within a tenth of
  // the profile's tolerance, the torques within a third of the torque's. A missing row
  // of the extruded walls, a wrong wall element area in the traction term or a periodic
  // image counted twice moves them further apart.
  EXPECT_LT(std::abs(f3.profile - f2.profile), 0.001);
  EXPECT_LT(std::abs(f3.torque - f2.torque) / std::abs(M), 0.01);
}
