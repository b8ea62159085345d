// The shift's own stability (include/isph/scheme/shifting_stability.hpp): the lattice sum
// M(q) against what one shifting pass does to a small lattice mode, and the bound
// shifting.stability_limit puts on D = A h |v| dt against a mode that the unbounded
// shift amplifies.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "isph/scheme/shifting_stability.hpp"
#include "isph/scheme/simulation.hpp"

namespace isph {
namespace {

constexpr Real dx = 0.01;
constexpr int n = 20;  // sites per period along each axis

// The sites of the periodic n x n lattice, site (i, j) at index i n + j.
Vec2 site(int i, int j) { return Vec2((i + 0.5) * dx, (j + 0.5) * dx); }

SchemeSettingsOf<2> periodic_settings(bool limit) {
  SchemeSettingsOf<2> s;
  s.rho0 = 1000.0;
  s.dx = dx;
  s.gravity = Vec2::Zero();
  s.shifting = true;
  s.shifting_coefficient = 2.0;
  s.shifting_stability_limit = limit;
  s.reorder_interval = 0;
  s.periodic.axis = {true, true};
  s.periodic.lo = Vec2::Zero();
  s.periodic.hi = Vec2(n * dx, n * dx);
  return s;
}

// The lattice displaced by eps e cos(q . (x - x_00)) (the phase from the first site, so
// that q = pi/dx does not fall on the zeros of the cosine), every particle moving at 1 m/s (so that
// D = A h dt); `passes` shifting passes with the step dt. Returns the mode's amplitude
// after them (the displacement from the sites projected on e cos(q . x)).
Real mode_after(const Vec2& q, const Vec2& e, Real eps, Real dt, int passes, bool limit) {
  Particles<2> p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 x0 = site(i, j);
      p.add(x0 + eps * std::cos(q.dot(x0 - site(0, 0))) * e, Vec2(1.0, 0.0), 1000.0 * dx * dx, 1000.0, Kind::fluid);
    }
  const auto s = periodic_settings(limit);
  Simulation<2> sim(p, {}, s);
  for (int k = 0; k < passes; ++k) {
    sim.update_neighbors();
    sim.shift_particles(dt);
  }
  Real a = 0.0, norm = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 x0 = site(i, j);
      const Vec2 d = s.periodic.nearest(sim.particles().x[static_cast<std::size_t>(i * n + j)] - x0);
      const Real c = std::cos(q.dot(x0 - site(0, 0)));
      a += c * d.dot(e);
      norm += c * c;
    }
  return a / norm;
}

// One pass multiplies a mode by 1 - D e.M(q)e where e is an eigenvector of M(q): along
// y with q along y (longitudinal) and along x (transverse), on the lattice's own modes.
TEST(ShiftingStability, ModeMatrixGivesOnePassOfTheShift) {
  const CubicSpline<2> kernel(1.3 * dx);
  const Real eps = 1e-5 * dx, h = 1.3 * dx, dt = 1e-3;
  const Real d = 2.0 * h * dt;  // A h |v| dt
  for (int m : {3, 7, 10}) {
    const Vec2 q(0.0, 2.0 * pi * m / (n * dx));
    const auto mq = shifting_mode_matrix<2>(kernel, dx, q);
    EXPECT_NEAR(mq(0, 1), 0.0, 1e-9 * mq.norm());
    for (int axis : {0, 1}) {
      const Vec2 e = axis == 0 ? Vec2(1.0, 0.0) : Vec2(0.0, 1.0);
      const Real measured = mode_after(q, e, eps, dt, 1, false) / eps;
      const Real predicted = 1.0 - d * mq(axis, axis);
      std::printf("[ shifting ] q = %d/%d pi/dx, %s: one pass %.6f, 1 - D M = %.6f\n", 2 * m, n,
                  axis == 0 ? "transverse" : "longitudinal", measured, predicted);
      EXPECT_NEAR(measured, predicted, 2e-3 * std::abs(1.0 - predicted) + 1e-6);
    }
  }
}

// D = 3 / lambda_max: the mode at the top of M's spectrum grows by about 2 every pass;
// with shifting.stability_limit D is 1 / lambda_max and the mode decays.
TEST(ShiftingStability, TheLimitHoldsAModeThatTheUnboundedShiftAmplifies) {
  const CubicSpline<2> kernel(1.3 * dx);
  const Real lmax = shifting_lambda_max<2>(kernel, dx);
  // The lattice's mode nearest the top: q = 0.7 pi/dx along y, displacement along y.
  const Vec2 q(0.0, 2.0 * pi * 7 / (n * dx));
  const Real l = shifting_mode_matrix<2>(kernel, dx, q)(1, 1);
  std::printf("[ shifting ] lambda_max h^2 = %.4f, at q = 0.7 pi/dx: %.4f of it\n", lmax * 1.69 * dx * dx, l / lmax);
  ASSERT_GT(l, 0.95 * lmax);
  ASSERT_LE(l, lmax * (1.0 + 1e-9));
  const Real h = 1.3 * dx, eps = 1e-7 * dx;
  const Real dt = 3.0 / lmax / (2.0 * h);  // A h |v| dt = 3 / lambda_max
  const int passes = 6;
  const Real unbounded = mode_after(q, Vec2(0.0, 1.0), eps, dt, passes, false) / eps;
  const Real bounded = mode_after(q, Vec2(0.0, 1.0), eps, dt, passes, true) / eps;
  std::printf("[ shifting ] after %d passes: %.4g unbounded, %.4g bounded\n", passes, unbounded, bounded);
  EXPECT_GT(std::abs(unbounded), std::pow(1.8, passes));
  EXPECT_NEAR(bounded, std::pow(1.0 - l / lmax, passes), 1e-3);
  EXPECT_LT(std::abs(bounded), 0.01);
}

// The closed-form eigenvalue against matrices built from known eigenvalues.
TEST(ShiftingStability, LargestEigenvalueOfASymmetricMatrix) {
  const Real c = std::cos(0.7), sn = std::sin(0.7);
  Eigen::Matrix2d r2;
  r2 << c, -sn, sn, c;
  const Eigen::Matrix2d a2 = r2 * Eigen::Vector2d(-1.5, 0.25).asDiagonal() * r2.transpose();
  EXPECT_NEAR(largest_symmetric_eigenvalue<2>(a2), 0.25, 1e-12);
  const Eigen::Matrix3d r3 = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(1.1, Eigen::Vector3d(1.0, 2.0, -0.5).normalized()))
                                 .toRotationMatrix();
  const Eigen::Matrix3d a3 = r3 * Eigen::Vector3d(-4.0, 3.0, 2.5).asDiagonal() * r3.transpose();
  EXPECT_NEAR(largest_symmetric_eigenvalue<3>(a3), 3.0, 1e-12);
  EXPECT_NEAR(largest_symmetric_eigenvalue<3>(Eigen::Matrix3d(2.0 * Eigen::Matrix3d::Identity())), 2.0, 1e-15);
}

}  // namespace
}  // namespace isph
