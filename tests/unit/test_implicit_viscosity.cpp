// Unit tests of the implicit (backward Euler) viscous step,
// include/isph/scheme/implicit_viscosity.hpp: its matrix against the explicit operator
// of Eq. 12, and the decay of a shear mode against the exact backward-Euler factor.
#include "isph/scheme/implicit_viscosity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/operators.hpp"

namespace {

using isph::CubicSpline;
using isph::ImplicitViscosity;
using isph::NeighborList;
using isph::Real;
using isph::Vec2;
using isph::WendlandC2;
namespace ops = isph::ops;

constexpr Real kRho0 = 1260.0, kMu = 0.974;  // the paper's glycerol
constexpr Real kNu = kMu / kRho0;

// A block of n x n particles at spacing dx; the outer `frame` layers are boundary
// particles (known velocities), the rest fluid. Boundary particles get only their fluid
// neighbours, as in Simulation::update_neighbors.
struct Block {
  Real dx = 0.001, h = 0.0013;
  std::vector<Vec2> x;
  std::vector<Real> m, rho;
  std::vector<std::uint8_t> fluid;
  NeighborList nl;
};

Block make_block(int n, int frame, Real dx, Real jitter = 0.0, unsigned seed = 1) {
  Block b;
  b.dx = dx;
  b.h = 1.3 * dx;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      b.x.push_back(Vec2((i + 0.5) * dx, (j + 0.5) * dx) + jitter * dx * Vec2(u(gen), u(gen)));
      b.fluid.push_back(i >= frame && i < n - frame && j >= frame && j < n - frame);
    }
  b.m.assign(b.x.size(), kRho0 * dx * dx);
  b.rho.assign(b.x.size(), kRho0);
  isph::CellList<2> cl;
  cl.build(b.x, 2.0 * b.h);
  cl.neighbors(b.x, b.nl, &b.fluid);
  return b;
}

// (1) On a jittered block with unequal masses, for a random smooth velocity field
// (fluid and boundary particles alike), L v from the assembled matrix equals
// ops::viscous_acceleration (Eq. 12) to round-off, with the reference density and with
// a varying (summation-like) density. The matrix is symmetric and strictly diagonally
// dominant with a positive diagonal (hence positive definite) in both cases.
template <class K>
void check_matrix_against_operator(bool varying_density) {
  auto b = make_block(30, 3, 0.001, 0.15, 7);
  std::mt19937 gen(11);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  for (auto& mi : b.m) mi *= 1.0 + 0.1 * u(gen);
  if (varying_density)
    for (auto& r : b.rho) r *= 1.0 + 0.05 * u(gen);
  // Three Fourier modes with wavelengths of 10 to 30 dx and a linear part.
  struct Mode {
    Vec2 k, a;
    Real phase;
  };
  std::vector<Mode> modes;
  for (int q = 0; q < 3; ++q) {
    const Real lambda = (10.0 + 10.0 * q) * b.dx, ang = isph::pi * u(gen);
    modes.push_back({(2.0 * isph::pi / lambda) * Vec2(std::cos(ang), std::sin(ang)), Vec2(u(gen), u(gen)),
                     3.0 * u(gen)});
  }
  std::vector<Vec2> v(b.x.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = Vec2(0.3, -0.2) + 20.0 * Vec2(b.x[i].y(), 0.5 * b.x[i].x());
    for (const auto& md : modes) v[i] += md.a * std::sin(md.k.dot(b.x[i]) + md.phase);
  }
  const K kernel{b.h};
  const Real dt = b.h * b.h / kNu;  // dt L of order one: round-off of (m v - A v) stays small
  ImplicitViscosity<2> iv;
  iv.assemble(kernel, kMu, dt, b.x, v, b.m, b.rho, b.nl, b.fluid);
  std::vector<Vec2> from_matrix, explicit_acc(b.x.size(), Vec2::Zero());
  iv.apply_operator(v, from_matrix);
  ops::viscous_acceleration<2>(kernel, kMu, b.x, v, b.m, b.rho, b.nl, b.fluid, explicit_acc);
  Real scale = 0.0, err = 0.0;
  std::size_t rows = 0;
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    if (!b.fluid[i]) continue;
    ++rows;
    scale = std::max(scale, explicit_acc[i].norm());
    err = std::max(err, (from_matrix[i] - explicit_acc[i]).norm());
  }
  ASSERT_EQ(rows, 24u * 24u);
  ASSERT_GT(scale, 1.0);  // a real viscous acceleration [m/s^2], not zero
  std::printf("[ implicit ] %s density: max |L v - Eq. 12| / max |Eq. 12| = %.2e (max %.3g m/s^2)\n",
              varying_density ? "varying" : "reference", err / scale, scale);
  EXPECT_LT(err, 1e-11 * scale);

  const auto& A = iv.matrix();
  ASSERT_EQ(A.rows(), 24 * 24);
  const isph::linalg::SparseMatrix At = A.transpose();
  EXPECT_LE((A - At).norm(), 1e-14 * A.norm());
  Real min_margin = 1.0;
  for (int r = 0; r < A.rows(); ++r) {
    Real diag = 0.0, off = 0.0;
    for (isph::linalg::SparseMatrix::InnerIterator it(A, r); it; ++it) (it.col() == r ? diag : off) += std::abs(it.value());
    min_margin = std::min(min_margin, (diag - off) / diag);
    EXPECT_GT(A.coeff(r, r), 0.0);
  }
  EXPECT_GT(min_margin, 0.0) << "a row is not strictly diagonally dominant";
}

TEST(ImplicitViscosity, MatrixTimesVelocityIsTheExplicitOperatorCubicSpline) {
  check_matrix_against_operator<CubicSpline<2>>(false);
  check_matrix_against_operator<CubicSpline<2>>(true);
}

TEST(ImplicitViscosity, MatrixTimesVelocityIsTheExplicitOperatorWendland) {
  check_matrix_against_operator<WendlandC2<2>>(false);
}

// (2) The decay of a shear mode u_x = U sin(k y) in a block of glycerol (dx = 1 mm,
// h = 1.3 dx, one wavelength lambda = 40 dx across the fluid): the boundary frame moves at
// the exact backward-Euler solution U G sin(k y), G = 1/(1 + nu k^2 dt).
struct ShearMode {
  static constexpr int n = 46, frame = 3;  // 40 x 40 fluid particles
  Block b = make_block(n, frame, 0.001);
  Real lambda = 40.0 * b.dx, k = 2.0 * isph::pi / lambda, U = 0.1;
  CubicSpline<2> kernel{b.h};
  Real y0 = frame * b.dx;  // the bottom of the fluid block

  [[nodiscard]] Real profile(const Vec2& x) const { return std::sin(k * (x.y() - y0)); }
  /// v^n: the mode everywhere; boundary particles at factor g.
  [[nodiscard]] std::vector<Vec2> start(Real g) const {
    std::vector<Vec2> v(b.x.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec2((b.fluid[i] ? U : U * g) * profile(b.x[i]), 0.0);
    return v;
  }
  [[nodiscard]] Real exact_factor(Real dt) const { return 1.0 / (1.0 + kNu * k * k * dt); }
  /// One implicit step; returns v*.
  [[nodiscard]] std::vector<Vec2> implicit_step(Real dt, Real tol = 1e-10) const {
    auto v = start(exact_factor(dt));
    ImplicitViscosity<2> iv;
    iv.assemble(kernel, kMu, dt, b.x, v, b.m, b.rho, b.nl, b.fluid);
    const std::vector<Vec2> rhs = v;  // F = 0
    const auto res = iv.solve(rhs, v, {isph::linalg::SolverType::cg, isph::linalg::Preconditioner::jacobi, tol, 2000});
    EXPECT_TRUE(res.converged) << res.residual;
    return v;
  }
  /// The explicit step of the paper with the same boundary velocities: v^n + dt L v.
  [[nodiscard]] std::vector<Vec2> explicit_step(Real dt) const {
    auto v = start(exact_factor(dt));
    std::vector<Vec2> acc(v.size(), Vec2::Zero());
    ops::viscous_acceleration<2>(kernel, kMu, b.x, v, b.m, b.rho, b.nl, b.fluid, acc);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (b.fluid[i]) v[i] += dt * acc[i];
    return v;
  }
  /// Least-squares amplitude of v_x against the profile over the fluid, in units of U.
  [[nodiscard]] Real amplitude(const std::vector<Vec2>& v) const {
    Real num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!b.fluid[i]) continue;
      num += v[i].x() * profile(b.x[i]);
      den += profile(b.x[i]) * profile(b.x[i]);
    }
    return num / (den * U);
  }
};

// The discrete operator's own rate for the mode, lambda_h = -(L v)_i / v_i over the
// interior, against nu k^2: the discretisation error that bounds the implicit step's.
TEST(ImplicitViscosity, ShearModeDecaysByTheBackwardEulerFactor) {
  const ShearMode s;
  // The explicit operator on the mode (boundary particles on the mode too).
  const auto v = s.start(1.0);
  std::vector<Vec2> acc(v.size(), Vec2::Zero());
  ops::viscous_acceleration<2>(s.kernel, kMu, s.b.x, v, s.b.m, s.b.rho, s.b.nl, s.b.fluid, acc);
  Real num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!s.b.fluid[i]) continue;
    num -= acc[i].x() * v[i].x();
    den += v[i].x() * v[i].x();
  }
  const Real rate_error = num / den / (kNu * s.k * s.k) - 1.0;
  std::printf("[ implicit ] Eq. 12 on sin(k y), k h = %.3f: rate / (nu k^2) - 1 = %+.4f\n", s.k * s.b.h, rate_error);
  // The Morris operator's truncation error at k h = 0.2 with the 0.01 h^2 regulariser.
  EXPECT_LT(std::abs(rate_error), 0.03);

  const Real explicit_limit = 0.125 * s.b.h * s.b.h / kNu;
  for (const Real times : {30.0, 300.0, 3000.0}) {
    const Real dt = times * explicit_limit;
    const auto vs = s.implicit_step(dt);
    const Real g = s.amplitude(vs), G = s.exact_factor(dt);
    Real vy = 0.0, shape = 0.0;
    for (std::size_t i = 0; i < vs.size(); ++i) {
      if (!s.b.fluid[i]) continue;
      vy = std::max(vy, std::abs(vs[i].y()));
      shape = std::max(shape, std::abs(vs[i].x() - g * s.U * s.profile(s.b.x[i])));
    }
    // The factor's error from the rate's: G_h / G - 1 = -e X / (1 + (1 + e) X), X = nu k^2 dt.
    const Real X = kNu * s.k * s.k * dt;
    const Real predicted = 1.0 / (1.0 + (1.0 + rate_error) * X) / G - 1.0;
    std::printf("[ implicit ] dt = %.0f x explicit limit (nu k^2 dt = %.2f): factor %.5f, exact %.5f (%+.3f %%; "
                "from the rate error %+.3f %%), max |v_y| %.1e U, shape %.1e U\n",
                times, X, g, G, 100.0 * (g / G - 1.0), 100.0 * predicted, vy / s.U, shape / s.U);
    // The factor is the exact backward-Euler one to the operator's own accuracy: within
    // |rate error| (the large-dt limit of the bound above; the test prints both). And it
    // is the discrete backward-Euler factor 1/(1 + lambda_h dt) within 0.1 %: the
    // boundary frame, which moves at the continuous factor, pulls the fluid next to it.
    EXPECT_LT(std::abs(g / G - 1.0), std::abs(rate_error));
    EXPECT_NEAR(g / G - 1.0, predicted, 1e-3);
    EXPECT_LT(vy, 1e-8 * s.U);
    EXPECT_LT(shape, 2e-3 * s.U);
  }
}

// For small dt the implicit and explicit steps differ by dt L (v* - v^n) = O(dt^2):
// halving dt divides the difference by 4. Its constant, large against the smooth
// mode's (nu k^2 dt)^2 U, comes from the fluid next to the boundary frame, whose
// velocity jumps by dt nu k^2 U in the step: L of that jump is of order
// (1/(k h)^2) nu k^2 times it, much more than on the smooth mode.
TEST(ImplicitViscosity, SmallStepAgreesWithTheExplicitStepToSecondOrder) {
  const ShearMode s;
  const Real explicit_limit = 0.125 * s.b.h * s.b.h / kNu;
  Real diff[3];
  for (int c = 0; c < 3; ++c) {
    const Real dt = 0.2 * explicit_limit / std::pow(2.0, c);
    const auto vi = s.implicit_step(dt, 1e-14);
    const auto ve = s.explicit_step(dt);
    Real d = 0.0;
    for (std::size_t i = 0; i < vi.size(); ++i)
      if (s.b.fluid[i]) d = std::max(d, (vi[i] - ve[i]).norm());
    diff[c] = d;
    const Real rate = kNu * s.k * s.k;
    std::printf("[ implicit ] dt = %.3e s: max |v*_implicit - v*_explicit| = %.3e U = %.3f dt^2 (nu k^2)^2 U\n", dt,
                d / s.U, d / (s.U * dt * dt * rate * rate));
  }
  for (int c = 0; c < 2; ++c) {
    const Real ratio = diff[c] / diff[c + 1];
    EXPECT_GT(ratio, 3.6);
    EXPECT_LT(ratio, 4.4);
  }
}

}  // namespace
