// Unit tests of the smoothing kernels (include/isph/kernels/kernels.hpp): normalisation,
// lattice consistency, derivative, support and smoothness.
#include "isph/kernels/kernels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>

namespace {

using isph::CubicSpline;
using isph::Real;
using isph::Vec;
using isph::WendlandC2;

// The kernels under test, with the dimension each is instantiated in.
template <class K>
constexpr int dim_of = 0;
template <int D>
constexpr int dim_of<CubicSpline<D>> = D;
template <int D>
constexpr int dim_of<WendlandC2<D>> = D;

template <class K>
class KernelTest : public ::testing::Test {};

using Kernels = ::testing::Types<CubicSpline<2>, CubicSpline<3>, WendlandC2<2>, WendlandC2<3>>;

class KernelNames {
 public:
  template <class K>
  static std::string GetName(int) {
    if constexpr (std::is_same_v<K, CubicSpline<2>>) return "CubicSpline2";
    if constexpr (std::is_same_v<K, CubicSpline<3>>) return "CubicSpline3";
    if constexpr (std::is_same_v<K, WendlandC2<2>>) return "WendlandC2_2";
    return "WendlandC2_3";
  }
};

TYPED_TEST_SUITE(KernelTest, Kernels, KernelNames);

// Integral of W over the whole support, reduced to a radial integral
//   2D: int_0^2h 2 pi r W(r) dr,   3D: int_0^2h 4 pi r^2 W(r) dr,
// by composite Simpson on [0, h] and [h, 2h] separately (the cubic spline changes
// formula at r = h). On each piece the integrand is a polynomial of degree <= 7, so
// Simpson's error with 2000 intervals per piece is ~ (1/2000)^4 ~ 1e-13 relative:
// far below the 1e-6 tolerance asserted.
template <class K>
Real radial_integral(const K& k) {
  constexpr int D = dim_of<K>;
  auto f = [&](Real r) {
    if constexpr (D == 2) return 2.0 * isph::pi * r * k.W(r);
    return 4.0 * isph::pi * r * r * k.W(r);
  };
  auto simpson = [&](Real a, Real b, int n) {
    const Real step = (b - a) / n;
    // Ends of the piece evaluated just inside it so that each piece sees one formula.
    const Real eps = 1e-14 * k.h;
    Real s = f(a + (a > 0.0 ? eps : 0.0)) + f(b - eps);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * step);
    return s * step / 3.0;
  };
  return simpson(0.0, k.h, 2000) + simpson(k.h, 2.0 * k.h, 2000);
}

TYPED_TEST(KernelTest, IntegratesToOne) {
  for (const Real h : {1.0, 0.013, 2.5e-4}) {
    const TypeParam k{h};
    EXPECT_NEAR(radial_integral(k), 1.0, 1e-6) << "h = " << h;
  }
}

// Lattice sum sum_j V W_ij and zero-sum gradient sum_j V grad_i W_ij at a lattice point
// of a square (cubic) lattice of spacing dx, V = dx^D, lattice wide enough to cover
// the support.
template <class K>
void lattice_sums(const K& k, Real dx, Real& sum, Vec<dim_of<K>>& grad) {
  constexpr int D = dim_of<K>;
  const int n = static_cast<int>(std::ceil(k.support() / dx)) + 1;
  const Real V = std::pow(dx, D);
  sum = 0.0;
  grad.setZero();
  Vec<D> rij;
  auto visit = [&](const Vec<D>& xj) {
    rij = -xj;  // x_i = 0
    const Real r = rij.norm();
    sum += V * k.W(r);
    grad += V * isph::grad_W<K, D>(k, rij, r);
  };
  if constexpr (D == 2) {
    for (int a = -n; a <= n; ++a)
      for (int b = -n; b <= n; ++b) visit(Vec<2>(a * dx, b * dx));
  } else {
    for (int a = -n; a <= n; ++a)
      for (int b = -n; b <= n; ++b)
        for (int c = -n; c <= n; ++c) visit(Vec<3>(a * dx, b * dx, c * dx));
  }
}

// Measured |sum_j V W_ij - 1| at h = 1.3 dx (independent of dx: the sum depends on
// h/dx only, which the test checks at two resolutions):
//   CubicSpline<2> 5.3e-5, CubicSpline<3> 2.7e-3, WendlandC2<2> 1.05e-2, WendlandC2<3> 9.5e-3.
// (Wendland C2 is known to need h/dx ~ 2 for a sub-1e-3 lattice error.) Each bound is
// the measured value rounded up by ~20-50 %; a wrong sigma or a kernel formula error
// changes the sum by O(1).
template <class K>
constexpr Real lattice_error_bound_13 = 0.0;
template <>
constexpr Real lattice_error_bound_13<CubicSpline<2>> = 8e-5;
template <>
constexpr Real lattice_error_bound_13<CubicSpline<3>> = 3.5e-3;
template <>
constexpr Real lattice_error_bound_13<WendlandC2<2>> = 1.3e-2;
template <>
constexpr Real lattice_error_bound_13<WendlandC2<3>> = 1.2e-2;

TYPED_TEST(KernelTest, LatticeSumIsOneWithinLatticeError) {
  constexpr int D = dim_of<TypeParam>;
  Real err[2];
  const Real dxs[2] = {0.01, 0.005};
  for (int c = 0; c < 2; ++c) {
    const Real dx = dxs[c];
    const TypeParam k{1.3 * dx};
    Real sum = 0.0;
    Vec<D> grad;
    lattice_sums(k, dx, sum, grad);
    err[c] = std::abs(sum - 1.0);
    std::printf("[ kernels  ] %s dx=%g: |sum V W - 1| = %.3e, |sum V gradW| h = %.3e\n",
                KernelNames::GetName<TypeParam>(0).c_str(), dx, err[c], grad.norm() * k.h);
    EXPECT_LT(err[c], lattice_error_bound_13<TypeParam>);
    // By the lattice's point symmetry the gradient sum cancels pair by pair: zero to
    // round-off. |grad W| ~ 1/h^(D+1), V ~ h^D, so each term is O(1/h) and the sum of
    // ~100-1000 of them cancels to ~1e-16/h; 1e-12/h leaves four orders of margin.
    EXPECT_LT(grad.norm() * k.h, 1e-12);
  }
  // The lattice error is a function of h/dx only (scale invariance): halving dx at
  // fixed h/dx must reproduce it to round-off, not grow.
  EXPECT_NEAR(err[1], err[0], 1e-10);
}

// The Laplacian of Eq. 12's pair form (Brookshaw 1985; Morris, Fox & Zhu 1997),
// 2 sum_j V_j (f_i - f_j) r_ij . grad_i W_ij / r_ij^2, applied to f = x^2 on the lattice
// at its point x_i = 0: the continuous integral gives exactly 2 in any dimension; the
// lattice gives 2 (1 + e) with a quadrature error e that depends on h/dx only, so at a
// fixed h/dx it does not shrink with dx, and it differs between 2D and 3D (the viscous
// flux and torque at a wall carry it: docs/validation.md, "3D: Taylor-Couette flow").
TYPED_TEST(KernelTest, PairLaplacianOfAQuadraticOnTheLattice) {
  constexpr int D = dim_of<TypeParam>;
  Real factor[2];
  const Real dxs[2] = {0.01, 0.005};
  for (int c = 0; c < 2; ++c) {
    const Real dx = dxs[c];
    const TypeParam k{1.3 * dx};
    const int n = static_cast<int>(std::ceil(k.support() / dx)) + 1;
    const Real V = std::pow(dx, D);
    Real lap = 0.0;
    auto visit = [&](const Vec<D>& xj) {
      const Vec<D> rij = -xj;
      const Real r = rij.norm();
      if (r == 0.0) return;
      lap += 2.0 * V * (0.0 - xj[0] * xj[0]) * rij.dot(isph::grad_W<TypeParam, D>(k, rij, r)) / (r * r);
    };
    if constexpr (D == 2) {
      for (int a = -n; a <= n; ++a)
        for (int b = -n; b <= n; ++b) visit(Vec<2>(a * dx, b * dx));
    } else {
      for (int a = -n; a <= n; ++a)
        for (int b = -n; b <= n; ++b)
          for (int cc = -n; cc <= n; ++cc) visit(Vec<3>(a * dx, b * dx, cc * dx));
    }
    factor[c] = lap / 2.0;
  }
  std::printf("[ kernels  ] %s, h = 1.3 dx: pair Laplacian of x^2 / exact = %.5f\n",
              KernelNames::GetName<TypeParam>(0).c_str(), factor[0]);
  // A wrong sign, factor or kernel derivative misses by O(1); the quadrature error of a
  // kernel with 1.3 points per h is a few per cent at most.
  EXPECT_NEAR(factor[0], 1.0, 0.03);
  EXPECT_NEAR(factor[1], factor[0], 1e-10);  // h/dx alone sets it
}

TYPED_TEST(KernelTest, LatticeSumImprovesWithMoreNeighbours) {
  // A larger h/dx means more neighbours and a smaller lattice error. Measured |sum - 1|
  // at h/dx = 1.3 -> 2.0: CS2 5.3e-5 -> 4.2e-5, CS3 2.7e-3 -> 7.9e-5,
  // W2 1.05e-2 -> 1.2e-3, W3 9.5e-3 -> 5.5e-4; so at h/dx = 2 every kernel is below
  // 2e-3 and strictly better than at 1.3.
  constexpr int D = dim_of<TypeParam>;
  const Real dx = 0.01;
  Real s13 = 0.0, s20 = 0.0;
  Vec<D> g;
  lattice_sums(TypeParam{1.3 * dx}, dx, s13, g);
  lattice_sums(TypeParam{2.0 * dx}, dx, s20, g);
  std::printf("[ kernels  ] %s: |sum-1| at h/dx=1.3: %.3e, at h/dx=2.0: %.3e\n",
              KernelNames::GetName<TypeParam>(0).c_str(), std::abs(s13 - 1.0), std::abs(s20 - 1.0));
  EXPECT_LT(std::abs(s20 - 1.0), 2e-3);
  EXPECT_LT(std::abs(s20 - 1.0), std::abs(s13 - 1.0));
}

TYPED_TEST(KernelTest, DerivativeMatchesCentralDifference) {
  // Central difference with step e = 1e-5 h: truncation error e^2/6 |W'''| with
  // |W'''| <= ~20 norm/h^3 for both kernels (norm = sigma/h^D), i.e. <= ~4e-10 norm/h,
  // plus round-off ~ eps |W| / e ~ 2e-11 norm/h. Tolerance 1e-8 norm/h is 25x above
  // both; an error in a coefficient of dW is O(norm/h).
  for (const Real h : {1.0, 0.013}) {
    const TypeParam k{h};
    const Real e = 1e-5 * h;
    const Real tol = 1e-8 * k.norm() / h;
    for (int i = 1; i <= 600; ++i) {
      const Real r = 2.3 * h * i / 600.0;  // through q = 1, q = 2 and beyond the support
      const Real fd = (k.W(r + e) - k.W(r - e)) / (2.0 * e);
      EXPECT_NEAR(k.dW(r), fd, tol) << "h = " << h << ", q = " << r / h;
    }
  }
}

TYPED_TEST(KernelTest, DerivativeIsNonPositive) {
  const TypeParam k{0.013};
  EXPECT_LE(k.dW(0.0), 0.0);
  for (int i = 0; i <= 5000; ++i) {
    const Real r = 2.5 * k.h * i / 5000.0;
    EXPECT_LE(k.dW(r), 0.0) << "q = " << r / k.h;
  }
  // dW vanishes at the centre (the kernel has a smooth maximum there).
  EXPECT_NEAR(k.dW(0.0), 0.0, 1e-14 * k.norm() / k.h);
}

TYPED_TEST(KernelTest, CompactSupport) {
  const TypeParam k{0.013};
  const Real s = k.support();
  EXPECT_NEAR(s, 2.0 * k.h, 1e-15 * k.h);
  for (const Real r : {s, std::nextafter(s, 10.0 * s), 1.5 * s, 10.0 * s, 1e6 * s}) {
    EXPECT_EQ(k.W(r), 0.0) << "r/h = " << r / k.h;  // exactly zero by construction
    EXPECT_EQ(k.dW(r), 0.0) << "r/h = " << r / k.h;
  }
  // Strictly positive everywhere inside the support.
  for (int i = 0; i < 2000; ++i) {
    const Real r = s * i / 2000.0;
    EXPECT_GT(k.W(r), 0.0) << "q = " << r / k.h;
  }
  EXPECT_GT(k.W(std::nextafter(s, 0.0)), 0.0);
  // ...and W decays continuously to zero at the edge (no jump at r = 2h).
  EXPECT_LT(k.W(s * (1.0 - 1e-6)), 1e-12 * k.norm());
  // The gradient helper is zero at r = 0 and beyond the support.
  constexpr int D = dim_of<TypeParam>;
  Vec<D> rij = Vec<D>::Zero();
  EXPECT_EQ((isph::grad_W<TypeParam, D>(k, rij, 0.0).norm()), 0.0);
  rij.setZero();
  rij[0] = 2.0 * s;
  EXPECT_EQ((isph::grad_W<TypeParam, D>(k, rij, rij.norm()).norm()), 0.0);
}

TYPED_TEST(KernelTest, GradientPointsAlongSeparation) {
  // grad_i W(r_i - r_j) = dW/dr r_ij/|r_ij|: antiparallel to r_ij (dW <= 0) with
  // magnitude |dW|. Round-off only: relative 1e-14.
  constexpr int D = dim_of<TypeParam>;
  const TypeParam k{0.013};
  Vec<D> rij;
  for (int d = 0; d < D; ++d) rij[d] = 0.3 * k.h * (d + 1);
  const Real r = rij.norm();
  const Vec<D> g = isph::grad_W<TypeParam, D>(k, rij, r);
  EXPECT_NEAR(g.norm(), std::abs(k.dW(r)), 1e-14 * std::abs(k.dW(r)));
  EXPECT_NEAR(g.dot(rij) / (g.norm() * r), -1.0, 1e-14);
}

TEST(CubicSplineKernel, ContinuousAtQEqualsOne) {
  // At q = 1 the inner formula 1 - 3/2 q^2 + 3/4 q^3 and the outer one (2 - q)^3 / 4
  // both give 1/4 (value), -3/4 (slope) and 3/2 (curvature) in units of norm, norm/h,
  // norm/h^2. Across one ulp of r, W and dW change by ~1e-16 relative to their scale.
  for (const Real h : {1.0, 0.013}) {
    const CubicSpline<2> k{h};
    const Real below = std::nextafter(h, 0.0);
    EXPECT_NEAR(k.W(below), k.W(h), 1e-13 * k.norm());
    EXPECT_NEAR(k.W(h), 0.25 * k.norm(), 1e-13 * k.norm());
    EXPECT_NEAR(k.dW(below), k.dW(h), 1e-13 * k.norm() / h);
    EXPECT_NEAR(k.dW(h), -0.75 * k.norm() / h, 1e-13 * k.norm() / h);
    // C2: one-sided differences of dW on each side agree with the curvature 3/2 norm/h^2;
    // the one-sided difference errs by e/2 |W'''| <= e/2 * 4.5 norm/h^3 = 2.25e-6 norm/h^2
    // for e = 1e-6 h, so 1e-5 norm/h^2 bounds it.
    const Real e = 1e-6 * h;
    const Real left = (k.dW(h) - k.dW(h - e)) / e;
    const Real right = (k.dW(h + e) - k.dW(h)) / e;
    EXPECT_NEAR(left, 1.5 * k.norm() / (h * h), 1e-5 * k.norm() / (h * h));
    EXPECT_NEAR(right, 1.5 * k.norm() / (h * h), 1e-5 * k.norm() / (h * h));
  }
  const CubicSpline<3> k3{0.02};
  EXPECT_NEAR(k3.W(std::nextafter(k3.h, 0.0)), k3.W(k3.h), 1e-13 * k3.norm());
  EXPECT_NEAR(k3.dW(std::nextafter(k3.h, 0.0)), k3.dW(k3.h), 1e-13 * k3.norm() / k3.h);
}

TEST(CubicSplineKernel, PeakValueMatchesPaperNormalisation) {
  // W(0) = sigma_D / h^D with sigma = 10/(7 pi) (2D), 1/pi (3D): Shao & Lo section 2.3.
  const Real h = 0.013;
  EXPECT_NEAR(CubicSpline<2>{h}.W(0.0), 10.0 / (7.0 * isph::pi * h * h), 1e-12 / (h * h));
  EXPECT_NEAR(CubicSpline<3>{h}.W(0.0), 1.0 / (isph::pi * h * h * h), 1e-12 / (h * h * h));
  EXPECT_NEAR(WendlandC2<2>{h}.W(0.0), 7.0 / (4.0 * isph::pi * h * h), 1e-12 / (h * h));
  EXPECT_NEAR(WendlandC2<3>{h}.W(0.0), 21.0 / (16.0 * isph::pi * h * h * h), 1e-12 / (h * h * h));
}

TEST(KernelFactory, MakesTheNamedKernel) {
  EXPECT_EQ(isph::kernel_from_name("wendland-c2"), isph::KernelType::wendland_c2);
  EXPECT_EQ(isph::kernel_from_name("cubic-spline"), isph::KernelType::cubic_spline);
  const auto k = isph::make_kernel<2>(isph::KernelType::wendland_c2, 0.01);
  ASSERT_TRUE(std::holds_alternative<WendlandC2<2>>(k));
  EXPECT_NEAR(std::get<WendlandC2<2>>(k).h, 0.01, 1e-18);
  const auto c = isph::make_kernel<3>(isph::KernelType::cubic_spline, 0.02);
  ASSERT_TRUE(std::holds_alternative<CubicSpline<3>>(c));
  EXPECT_NEAR(std::get<CubicSpline<3>>(c).h, 0.02, 1e-18);
}

}  // namespace

// The branch-free evaluation of the pair-cache loop gives eval's values bit for bit, from
// r = 0 through both pieces to past the support (zero there).
template <class K>
void expect_branchless_equals_eval(const K& k) {
  const Real h = k.h;
  for (int s = 0; s <= 3000; ++s) {
    const Real r = 2.5 * h * s / 3000.0;
    const auto a = k.eval(r), b = k.eval_branchless(r);
    ASSERT_EQ(a.w, b.w) << "r = " << r;
    ASSERT_EQ(a.dw, b.dw) << "r = " << r;
  }
  EXPECT_EQ(k.eval_branchless(2.0 * h).w, 0.0);
  EXPECT_EQ(k.eval_branchless(std::nextafter(2.0 * h, 0.0)).w, k.eval(std::nextafter(2.0 * h, 0.0)).w);
}

TEST(Kernels, BranchFreeEvaluationEqualsEval) {
  expect_branchless_equals_eval(CubicSpline<2>(0.0013));
  expect_branchless_equals_eval(CubicSpline<3>(0.0013));
  expect_branchless_equals_eval(WendlandC2<2>(0.0013));
  expect_branchless_equals_eval(WendlandC2<3>(0.0013));
}
