// Unit tests of the SPH operators (include/isph/operators/operators.hpp) on a regular 2D
// lattice, evaluated at the particles whose kernel support lies wholly inside it.
//
// On a full lattice every operator's error is a lattice (quadrature) error that depends
// on h/dx only, not on dx: all lengths scale together. The tolerances below are the
// errors measured with the cubic spline at h/dx = 1.3 (and, as a second point, 2.0),
// rounded up; each test checks at two resolutions (dx and dx/2 at h/dx = 1.3) that the
// error does not grow as dx halves.
#include "isph/operators/operators.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <type_traits>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"

namespace {

using isph::CubicSpline;
using isph::NeighborList;
using isph::Real;
using isph::Vec2;
namespace ops = isph::ops;

struct Lattice {
  Real dx = 0.01, h = 0.013, rho0 = 1000.0;
  std::vector<Vec2> x;
  std::vector<Real> m, rho;
  std::vector<std::uint8_t> want;  // support wholly inside the lattice
  NeighborList nl;
  std::size_t interior = 0;
};

// n x n particles at (i + 1/2) dx, optionally shifted by `origin` so that the fields
// are not evaluated only near x = 0.
Lattice make_lattice(int n, Real dx, Real h_over_dx = 1.3, Vec2 origin = Vec2(0.3, -0.2)) {
  Lattice L;
  L.dx = dx;
  L.h = h_over_dx * dx;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) L.x.push_back(origin + Vec2((i + 0.5) * dx, (j + 0.5) * dx));
  L.m.assign(L.x.size(), L.rho0 * dx * dx);
  L.rho.assign(L.x.size(), L.rho0);
  // More than 2h from the outermost particles: the kernel support of such a particle
  // is covered by the lattice, as it would be by the fluid far from any boundary.
  const Real lo = origin.x() + 0.5 * dx, hi = origin.x() + (n - 0.5) * dx;
  const Real loy = origin.y() + 0.5 * dx, hiy = origin.y() + (n - 0.5) * dx;
  const Real margin = 2.0 * L.h;
  L.want.assign(L.x.size(), 0);
  for (std::size_t i = 0; i < L.x.size(); ++i) {
    const Vec2& p = L.x[i];
    const Real d = std::min({p.x() - lo, hi - p.x(), p.y() - loy, hiy - p.y()});
    L.want[i] = d > margin ? 1 : 0;
    L.interior += L.want[i];
  }
  isph::CellList<2> cl;
  cl.build(L.x, 2.0 * L.h);
  cl.neighbors(L.x, L.nl);
  return L;
}

template <class F>
Real max_over_interior(const Lattice& L, F&& f) {
  Real e = 0.0;
  for (std::size_t i = 0; i < L.x.size(); ++i)
    if (L.want[i]) e = std::max(e, f(i));
  return e;
}

TEST(OperatorsTest, LatticeHasAnInterior) {
  const auto L = make_lattice(40, 0.01);
  // 2h = 2.6 dx: the outer three rings are excluded, 34 x 34 remain.
  EXPECT_EQ(L.interior, 34u * 34u);
}

// Measured max |rho_i / rho0 - 1| over the interior at h/dx = 1.3: 5.32e-5 (the cubic
// spline's 2D lattice error, test_kernels). Asserted 1e-4.
TEST(OperatorsTest, SummationDensityIsReferenceDensity) {
  Real err[2];
  for (int c = 0; c < 2; ++c) {
    const auto L = make_lattice(c == 0 ? 40 : 80, c == 0 ? 0.01 : 0.005);
    const CubicSpline<2> k{L.h};
    std::vector<Real> rho;
    ops::summation_density<2>(k, L.x, L.m, L.nl, rho);
    ASSERT_EQ(rho.size(), L.x.size());
    err[c] = max_over_interior(L, [&](std::size_t i) { return std::abs(rho[i] / L.rho0 - 1.0); });
    std::printf("[ operators] summation density dx=%g: max rel error %.3e\n", L.dx, err[c]);
    EXPECT_LT(err[c], 1e-4);
    // A particle on the lattice edge has only part of its support: clearly below rho0
    // (a quarter-to-half kernel missing), which shows the interior mask matters.
    EXPECT_LT(rho[0], 0.6 * L.rho0);
  }
  EXPECT_LE(err[1], err[0] * (1.0 + 1e-6) + 1e-12);
}

// Eq. 11 for v = A x + b. On a full lattice
//   div v_i = -(1/rho) sum_j m_j (A r_ij) . grad W_ij = -sum_j V_j A : (grad W_ij r_ij^T),
// and the lattice moment -sum_j V grad W_ij r_ij^T = (1 + e) I with e the lattice error
// of the first moment; off-diagonal terms cancel by symmetry. So div v = trace(A)(1 + e).
// Measured max |div v - trace A| / |trace A|: 1.054e-2 at h/dx = 1.3 (the cubic
// spline's first-moment lattice error, e = 0.010543 computed independently from
// -sum_j V x_j dW/dx; larger than its zeroth-moment error 5.3e-5), 9.0e-4 at h/dx = 2.
// Asserted 1.2e-2 and 1.2e-3.
constexpr Real kGradTol13 = 1.2e-2, kGradTol20 = 1.2e-3;

TEST(OperatorsTest, VelocityDivergenceOfLinearField) {
  Eigen::Matrix2d A;
  A << 3.0, -1.5, 2.0, 1.0;  // trace 4, with rotation and shear
  const Vec2 b(0.7, -0.4);
  Real err[3];
  for (int c = 0; c < 3; ++c) {
    const Real hr = c < 2 ? 1.3 : 2.0;
    const auto L = make_lattice(c == 1 ? 80 : 40, c == 1 ? 0.005 : 0.01, hr);
    const CubicSpline<2> k{L.h};
    std::vector<Vec2> v(L.x.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = A * L.x[i] + b;
    std::vector<Real> div(L.x.size(), -12345.0);
    ops::velocity_divergence<2>(k, L.x, v, L.m, L.rho, L.nl, L.want, div);
    err[c] = max_over_interior(L, [&](std::size_t i) { return std::abs(div[i] - A.trace()) / A.trace(); });
    std::printf("[ operators] velocity divergence dx=%g h/dx=%g: max rel error %.4e\n", L.dx, hr, err[c]);
    EXPECT_LT(err[c], hr < 1.5 ? kGradTol13 : kGradTol20);
    // Rows not wanted are left untouched.
    for (std::size_t i = 0; i < L.x.size(); ++i)
      if (!L.want[i]) {
        EXPECT_EQ(div[i], -12345.0) << "row " << i << " written";  // the sentinel, copied
        break;
      }
  }
  EXPECT_LE(err[1], err[0] * (1.0 + 1e-6) + 1e-12);
  // A rigid rotation (trace 0) is divergence free: the error is then relative to
  // |A| = 1: e * 0 + round-off.
  const auto L = make_lattice(40, 0.01);
  const CubicSpline<2> k{L.h};
  std::vector<Vec2> v(L.x.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec2(-L.x[i].y(), L.x[i].x());
  std::vector<Real> div;
  ops::velocity_divergence<2>(k, L.x, v, L.m, L.rho, L.nl, L.want, div);
  EXPECT_LT(max_over_interior(L, [&](std::size_t i) { return std::abs(div[i]); }), 1e-10);
}

// Eq. 10 with p = p0 + g . x (rho uniform):
//   sum_j m (p_i + p_j)/rho^2 grad W_ij = (2 p_i / rho) sum_j V grad W_ij
//                                       + (1/rho) sum_j V (p_j - p_i) grad W_ij.
// The first sum vanishes on a full lattice (to round-off, test_kernels); the second is
// (1/rho) (-sum_j V grad W_ij r_ij^T) g = (1 + e) g / rho, the same lattice moment as
// the divergence. Measured max |F - g/rho| / |g/rho|: 1.054e-2 at h/dx = 1.3, 9.0e-4
// at h/dx = 2 (as for the divergence; the p_i term contributes only round-off).
TEST(OperatorsTest, PressureGradientOfLinearPressure) {
  const Vec2 g(3000.0, -9810.0);  // Pa/m
  const Real p0 = 2.0e4;           // a large offset: tests the cancellation of the first sum
  Real err[3];
  for (int c = 0; c < 3; ++c) {
    const Real hr = c < 2 ? 1.3 : 2.0;
    const auto L = make_lattice(c == 1 ? 80 : 40, c == 1 ? 0.005 : 0.01, hr);
    const CubicSpline<2> k{L.h};
    std::vector<Real> p(L.x.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = p0 + g.dot(L.x[i]);
    for (const Real pb : {0.0, 5.0e4}) {
      std::vector<Vec2> F;
      ops::pressure_gradient<2>(k, L.x, p, pb, L.m, L.rho, L.nl, L.want, F);
      const Vec2 exact = g / L.rho0;
      const Real e = max_over_interior(L, [&](std::size_t i) { return (F[i] - exact).norm() / exact.norm(); });
      std::printf("[ operators] pressure gradient dx=%g h/dx=%g p_b=%g: max rel error %.4e\n", L.dx, hr, pb, e);
      EXPECT_LT(e, hr < 1.5 ? kGradTol13 : kGradTol20) << "p_b = " << pb;
      if (pb == 0.0) err[c] = e;
    }
  }
  EXPECT_LE(err[1], err[0] * (1.0 + 1e-4) + 1e-9);
}

// Constant pressure: the force is (2 p / rho) sum_j V grad W_ij = 0 on a full lattice,
// to round-off. Scale of each term: p/rho * V |grad W| ~ p/(rho h); the sum of ~20
// terms cancels to ~1e-16 of that. Asserted 1e-12 p/(rho h).
TEST(OperatorsTest, ConstantPressureGivesNoForceOnFullLattice) {
  const auto L = make_lattice(40, 0.01);
  const CubicSpline<2> k{L.h};
  const Real p0 = 1.0e5;
  const std::vector<Real> p(L.x.size(), p0);
  for (const Real pb : {0.0, 1.0e5}) {
    std::vector<Vec2> F;
    ops::pressure_gradient<2>(k, L.x, p, pb, L.m, L.rho, L.nl, L.want, F);
    const Real scale = (p0 + pb) / (L.rho0 * L.h);
    const Real e = max_over_interior(L, [&](std::size_t i) { return F[i].norm(); });
    EXPECT_LT(e, 1e-12 * scale) << "p_b = " << pb;
  }
  // At the lattice edge the kernel is cut and a constant pressure does push: this is
  // what the mask excludes (and why the boundary needs dummy particles).
  std::vector<Vec2> F;
  std::vector<std::uint8_t> all(L.x.size(), 1);
  ops::pressure_gradient<2>(k, L.x, p, 0.0, L.m, L.rho, L.nl, all, F);
  EXPECT_GT(F[0].norm(), 0.1 * p0 / (L.rho0 * L.h));
}

// Eq. 13 on f = a x^2 + b y^2 + c x y: div((1/rho) grad f) = 2 (a + b) / rho.
// For a quadratic field f_i - f_j = -grad f . r_ij - r_ij^T H r_ij / 2 exactly; the odd
// term cancels on the lattice, the even one gives 2(a+b)/rho times a lattice moment of
// r^2/(r^2 + 0.01 h^2) kernel weights, i.e. the lattice error plus the eta^2 = 0.01 h^2
// regularisation error (about -0.01 h^2 / r^2 relative, r ~ dx..2h: ~1e-2).
// Measured max relative error (also computed independently of the library from the
// lattice sum -sum_j V dW r r_x^2 / (r^2 + 0.01 h^2)):
//   h/dx = 1.3: 1.578e-4 -- the two errors happen to nearly cancel at this ratio;
//   h/dx = 2.0: 1.333e-2 -- the eta^2 error, as expected for the Shao & Lo form.
// Asserted 2.5e-4 at 1.3 and 1.5e-2 at 2.0.
constexpr Real kLapTol13 = 2.5e-4, kLapTol20 = 1.5e-2;

TEST(OperatorsTest, LaplacianOfQuadraticField) {
  const Real a = 2.0e3, bq = -0.5e3, cq = 1.5e3;  // Pa/m^2
  const Real exact = 2.0 * (a + bq);
  Real err[3];
  for (int c = 0; c < 3; ++c) {
    const Real hr = c < 2 ? 1.3 : 2.0;
    const auto L = make_lattice(c == 1 ? 80 : 40, c == 1 ? 0.005 : 0.01, hr);
    const CubicSpline<2> k{L.h};
    std::vector<Real> f(L.x.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Real X = L.x[i].x(), Y = L.x[i].y();
      f[i] = 1.0e4 + a * X * X + bq * Y * Y + cq * X * Y;
    }
    std::vector<Real> lap;
    ops::laplacian<2>(k, L.x, f, L.m, L.rho, L.nl, L.want, lap);
    const Real ex = exact / L.rho0;
    err[c] = max_over_interior(L, [&](std::size_t i) { return std::abs(lap[i] - ex) / std::abs(ex); });
    std::printf("[ operators] laplacian dx=%g h/dx=%g: max rel error %.4e\n", L.dx, hr, err[c]);
    EXPECT_LT(err[c], hr < 1.5 ? kLapTol13 : kLapTol20);
  }
  EXPECT_LE(err[1], err[0] * (1.0 + 1e-4) + 1e-9);
}

// Morris (Eq. 12) with uniform mu and v = (y^2, 0): (1/rho) mu lap v = (2 mu / rho, 0).
// Its pair weight m 2 mu r.gradW / (rho^2 (r^2 + 0.01 h^2)) equals mu times the Eq. 13
// coefficient with rho_i = rho_j, so the error is the Laplacian's: measured 1.578e-4
// at h/dx = 1.3 and 1.333e-2 at h/dx = 2.0 (kLapTol13, kLapTol20).
TEST(OperatorsTest, ViscousAccelerationOfParabolicShear) {
  const Real mu = 1.0e-3 * 2.7;  // Pa s
  Real err[3];
  for (int c = 0; c < 3; ++c) {
    const Real hr = c < 2 ? 1.3 : 2.0;
    const auto L = make_lattice(c == 1 ? 80 : 40, c == 1 ? 0.005 : 0.01, hr);
    const CubicSpline<2> k{L.h};
    std::vector<Vec2> v(L.x.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = Vec2(L.x[i].y() * L.x[i].y(), 0.0);
    const Vec2 pre(0.25, -1.0);  // accumulates into acc
    std::vector<Vec2> acc(L.x.size(), pre);
    ops::viscous_acceleration<2>(k, mu, L.x, v, L.m, L.rho, L.nl, L.want, acc);
    const Real ex = 2.0 * mu / L.rho0;
    err[c] = max_over_interior(L, [&](std::size_t i) {
      const Vec2 a = acc[i] - pre;
      return std::max(std::abs(a.x() - ex) / ex, std::abs(a.y()) / ex);
    });
    std::printf("[ operators] viscous acceleration dx=%g h/dx=%g: max rel error %.4e\n", L.dx, hr, err[c]);
    EXPECT_LT(err[c], hr < 1.5 ? kLapTol13 : kLapTol20);
    // Rows not wanted are left as they were.
    for (std::size_t i = 0; i < L.x.size(); ++i)
      if (!L.want[i]) {
        EXPECT_EQ(acc[i], pre) << "row " << i << " written";  // copied values
        break;
      }
  }
  EXPECT_LE(err[1], err[0] * (1.0 + 1e-4) + 1e-9);
}

TEST(OperatorsTest, LaplacianCoefficientIsNonPositive) {
  // Every pair of the lattice, then a jittered lattice with unequal densities.
  auto L = make_lattice(20, 0.01);
  const CubicSpline<2> k{L.h};
  std::size_t pairs = 0, positive = 0, zero_inside = 0;
  auto check_all = [&](const Lattice& M, const std::vector<Real>& rho) {
    for (std::size_t i = 0; i < M.x.size(); ++i)
      for (auto q = M.nl.begin(i); q < M.nl.end(i); ++q) {
        const auto j = static_cast<std::size_t>(M.nl.indices[q]);
        const Vec2 rij = M.x[i] - M.x[j];
        const Real aij = ops::laplacian_coefficient<2>(k, rij, M.m[j], rho[i], rho[j]);
        ++pairs;
        positive += aij > 0.0;
        zero_inside += (aij == 0.0 && rij.norm() < 1.9 * k.h);  // strictly negative inside
      }
  };
  check_all(L, L.rho);
  std::vector<Real> rho(L.x.size());
  for (std::size_t i = 0; i < L.x.size(); ++i) {
    const Real s = std::sin(37.0 * static_cast<Real>(i));
    L.x[i] += 0.3 * L.dx * Vec2(s, std::cos(11.0 * static_cast<Real>(i)));
    rho[i] = L.rho0 * (1.0 + 0.05 * s);
  }
  isph::CellList<2> cl;
  cl.build(L.x, 2.0 * L.h);
  cl.neighbors(L.x, L.nl);
  check_all(L, rho);
  EXPECT_GT(pairs, 1000u);
  EXPECT_EQ(positive, 0u);
  EXPECT_EQ(zero_inside, 0u);
  // Coincident particles (r = 0): the gradient is zero, so is the coefficient.
  EXPECT_LE(ops::laplacian_coefficient<2>(k, Vec2::Zero(), 0.1, 1000.0, 1000.0), 0.0);
}

TEST(OperatorsTest, LaplacianOfConstantFieldIsZero) {
  // Each term carries (f_i - f_j) = 0, so the sum is zero whatever the lattice; 1e-12
  // of the field's scale |f| / (rho h^2) only allows for round-off.
  const auto L = make_lattice(20, 0.01);
  const CubicSpline<2> k{L.h};
  const std::vector<Real> f(L.x.size(), 3.0e4);
  const std::vector<std::uint8_t> all(L.x.size(), 1);
  std::vector<Real> lap;
  ops::laplacian<2>(k, L.x, f, L.m, L.rho, L.nl, all, lap);
  Real e = 0.0;
  for (const Real v : lap) e = std::max(e, std::abs(v));
  EXPECT_LT(e, 1e-12 * 3.0e4 / (L.rho0 * L.h * L.h));
}

TEST(OperatorsTest, InterpolateReproducesLinearFieldOnLattice) {
  // Eq. 8 for a linear field at an interior particle: f_i (1 + e0) + O(first moment),
  // whose odd part cancels; relative error = the lattice error of W, 5.3e-5 (< 1e-4).
  const auto L = make_lattice(40, 0.01);
  const CubicSpline<2> k{L.h};
  std::vector<Real> f(L.x.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = 5.0 + 2.0 * L.x[i].x() - 3.0 * L.x[i].y();
  std::size_t tested = 0;
  for (std::size_t i = 0; i < L.x.size(); i += 37) {
    if (!L.want[i]) continue;
    std::vector<std::int32_t> js(L.nl.indices.begin() + L.nl.begin(i), L.nl.indices.begin() + L.nl.end(i));
    js.push_back(static_cast<std::int32_t>(i));  // the particle itself
    const Real fi = ops::interpolate<2>(k, L.x[i], L.x, L.m, L.rho, f, js);
    EXPECT_NEAR(fi, f[i], 1e-4 * std::abs(f[i])) << "particle " << i;
    ++tested;
  }
  EXPECT_GT(tested, 10u);
}

}  // namespace

// Monaghan's central viscous form (ops::viscous_acceleration_monaghan). For a quadratic
// field its sum is the fourth kernel moment of the lattice, whose trace is the continuum's
// but which is anisotropic at h/dx = 1.3: for v = (y^2, 0) along the lattice axes it gives
// 0.863 of (mu/rho) lap v, along the diagonal 1.137 (computed independently of the library
// from the lattice sum sum_j V (-W'/r) x^2 y^2 / (r^2 + 0.01 h^2): 0.2158 and 0.2841
// against 1/4). The mean of the two orientations is the isotropic value (0.2500).
TEST(OperatorsTest, MonaghanViscousFormOfAQuadraticShear) {
  const Real mu = 0.1;
  const auto L = make_lattice(40, 0.01, 1.3);
  const CubicSpline<2> k{L.h};
  const Real ex = 2.0 * mu / L.rho0;
  Real ratio[2];
  for (int c = 0; c < 2; ++c) {
    // The shear direction e (along x, then at 45 degrees), the field v = (n . x)^2 e.
    const Real th = c == 0 ? 0.0 : isph::pi / 4.0;
    const Vec2 e(std::cos(th), std::sin(th)), nrm(-std::sin(th), std::cos(th));
    std::vector<Vec2> v(L.x.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Real s = nrm.dot(L.x[i]);
      v[i] = s * s * e;
    }
    std::vector<Vec2> acc(L.x.size(), Vec2::Zero());
    ops::viscous_acceleration_monaghan<2>(k, mu, L.x, v, L.m, L.rho, L.nl, L.want, acc);
    Real lo = 1e300, hi = -1e300, across = 0.0;
    for (std::size_t i = 0; i < L.x.size(); ++i) {
      if (!L.want[i]) continue;
      lo = std::min(lo, acc[i].dot(e) / ex);
      hi = std::max(hi, acc[i].dot(e) / ex);
      across = std::max(across, std::abs(acc[i].dot(nrm)) / ex);
    }
    std::printf("[ operators] Monaghan form, shear at %g deg: %.5f .. %.5f of (mu/rho) lap v, across %.2e\n",
                th * 180.0 / isph::pi, lo, hi, across);
    EXPECT_LT(hi - lo, 1e-9);   // the same at every interior particle of the lattice
    EXPECT_LT(across, 1e-9);    // no component across the shear
    ratio[c] = lo;
  }
  EXPECT_NEAR(ratio[0], 0.2158 / 0.25, 2e-3);
  EXPECT_NEAR(ratio[1], 0.2841 / 0.25, 2e-3);
  EXPECT_NEAR(0.5 * (ratio[0] + ratio[1]), 1.0, 2e-3);
}

// Central pair forces conserve angular momentum: sum_i m_i x_i x a_i = 0 for any
// velocities when every pair lies inside the set (all rows wanted), to round-off (measured
// 3e-18 of sum m |x| |a|). Eq. 12's pair force lies along v_ij and does not (2e-5). In a rigid
// rotation the central form vanishes pair by pair.
TEST(OperatorsTest, MonaghanViscousFormConservesAngularMomentum) {
  auto L = make_lattice(16, 0.01, 1.3);
  for (std::size_t i = 0; i < L.x.size(); ++i) {
    const Real s = std::sin(37.0 * static_cast<Real>(i));
    L.x[i] += 0.2 * L.dx * Vec2(s, std::cos(11.0 * static_cast<Real>(i)));
  }
  isph::CellList<2> cl;
  cl.build(L.x, 2.0 * L.h);
  cl.neighbors(L.x, L.nl);
  const std::vector<std::uint8_t> all(L.x.size(), 1);
  const CubicSpline<2> k{L.h};
  const Real mu = 0.1;
  std::vector<Vec2> v(L.x.size()), rigid(L.x.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = Vec2(std::sin(3.0 * static_cast<Real>(i)), std::cos(5.0 * static_cast<Real>(i)));
    rigid[i] = 2.0 * Vec2(-L.x[i].y(), L.x[i].x()) + Vec2(0.3, -0.1);
  }
  auto moments = [&](const std::vector<Vec2>& acc, Real& lin, Real& ang, Real& scale) {
    Vec2 p = Vec2::Zero();
    ang = 0.0;
    scale = 0.0;
    for (std::size_t i = 0; i < acc.size(); ++i) {
      p += L.m[i] * acc[i];
      ang += L.m[i] * isph::cross2(L.x[i], acc[i]);
      scale += L.m[i] * L.x[i].norm() * acc[i].norm();
    }
    lin = p.norm();
  };
  std::vector<Vec2> a_mon(L.x.size(), Vec2::Zero()), a_mor(L.x.size(), Vec2::Zero());
  ops::viscous_acceleration_monaghan<2>(k, mu, L.x, v, L.m, L.rho, L.nl, all, a_mon);
  ops::viscous_acceleration<2>(k, mu, L.x, v, L.m, L.rho, L.nl, all, a_mor);
  Real lin, ang, scale;
  moments(a_mon, lin, ang, scale);
  std::printf("[ operators] Monaghan: |sum m a| %.2e, sum m x x a %.2e (scale %.2e)\n", lin, ang, scale);
  EXPECT_LT(ang, 1e-12 * scale);
  EXPECT_LT(lin, 1e-12 * scale);
  moments(a_mor, lin, ang, scale);
  std::printf("[ operators] Morris:   |sum m a| %.2e, sum m x x a %.2e (scale %.2e)\n", lin, ang, scale);
  EXPECT_LT(lin, 1e-12 * scale);           // linear momentum: yes
  EXPECT_GT(std::abs(ang), 1e-9 * scale);  // angular momentum: no (measured 2e-5 of the scale)
  std::vector<Vec2> a_rigid(L.x.size(), Vec2::Zero());
  ops::viscous_acceleration_monaghan<2>(k, mu, L.x, rigid, L.m, L.rho, L.nl, all, a_rigid);
  Real largest = 0.0;
  for (const auto& a : a_rigid) largest = std::max(largest, a.norm());
  EXPECT_LT(largest, 1e-12 * mu / L.rho0 * 2.0 / (L.dx * L.dx) * L.dx);
}

// The pair cache (operators/pairs.hpp) against the direct forms: on a jittered lattice
// (every pair at its own distance) the density computed with the pairs, the cached
// gradient and Eq. 12/13 factor, and the cached divergence, pressure gradient and both
// viscous terms equal the direct evaluations to round-off (the cache evaluates the same
// kernel through its branchless form, and grad W as g r_ij, so not bit for bit).
TEST(OperatorsTest, PairCacheMatchesTheDirectForms) {
  auto L = make_lattice(30, 0.01);
  std::mt19937 gen(17);
  std::uniform_real_distribution<Real> jit(-0.2, 0.2);
  for (auto& p : L.x) p += L.dx * Vec2(jit(gen), jit(gen));
  isph::CellList<2> cl;
  cl.build(L.x, 2.0 * L.h);
  cl.neighbors(L.x, L.nl);
  const CubicSpline<2> k{L.h};
  isph::PairCache<2> pc;
  std::vector<Real> rho_cached, rho;
  isph::compute_pairs<2>(k, L.x, L.nl, isph::Periodicity<2>{}, L.m, pc, rho_cached);
  ops::summation_density<2>(k, L.x, L.m, L.nl, rho);
  ASSERT_EQ(rho_cached.size(), rho.size());
  for (std::size_t i = 0; i < rho.size(); ++i) EXPECT_NEAR(rho_cached[i], rho[i], 1e-13 * rho[i]) << i;
  // Per pair: grad W and f.
  const Real eta2 = 0.01 * L.h * L.h;
  Real gmax = 0.0, gerr = 0.0, ferr = 0.0, fmax = 0.0;
  for (std::size_t i = 0; i < L.x.size(); ++i)
    for (auto e = L.nl.begin(i); e < L.nl.end(i); ++e) {
      const auto j = static_cast<std::size_t>(L.nl.indices[e]);
      const Vec2 rij = L.x[i] - L.x[j];
      EXPECT_EQ(pc.r(i, j), rij);
      const Vec2 g = isph::grad_W<CubicSpline<2>, 2>(k, rij, rij.norm());
      const Real f = rij.dot(g) / (rij.squaredNorm() + eta2);
      gmax = std::max(gmax, g.norm());
      fmax = std::max(fmax, std::abs(f));
      gerr = std::max(gerr, (pc.grad(static_cast<std::size_t>(e), rij) - g).norm());
      ferr = std::max(ferr, std::abs(pc.f[static_cast<std::size_t>(e)] - f));
    }
  std::printf("[ operators] pair cache against the direct forms: |grad| error %.2e of %.2e, f error %.2e of %.2e\n",
              gerr, gmax, ferr, fmax);
  EXPECT_LT(gerr, 1e-13 * gmax);
  EXPECT_LT(ferr, 1e-13 * fmax);
  // The operators over the cache against the direct ones, with a non-trivial field.
  std::vector<Vec2> v(L.x.size());
  std::vector<Real> p(L.x.size());
  for (std::size_t i = 0; i < L.x.size(); ++i) {
    v[i] = Vec2(std::sin(30.0 * L.x[i].y()), L.x[i].x() * L.x[i].y());
    p[i] = 1000.0 * 9.81 * (1.0 - L.x[i].y());
  }
  auto close = [](const auto& a, const auto& b, const char* what) {
    Real scale = 0.0, err = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      if constexpr (std::is_same_v<std::decay_t<decltype(a[i])>, Real>) {
        scale = std::max(scale, std::abs(b[i]));
        err = std::max(err, std::abs(a[i] - b[i]));
      } else {
        scale = std::max(scale, b[i].norm());
        err = std::max(err, (a[i] - b[i]).norm());
      }
    }
    EXPECT_GT(scale, 0.0) << what;
    EXPECT_LT(err, 1e-12 * scale) << what;
  };
  std::vector<Real> div_c, div_d;
  ops::velocity_divergence<2>(pc, v, L.m, rho, L.nl, L.want, div_c);
  ops::velocity_divergence<2>(k, L.x, v, L.m, rho, L.nl, L.want, div_d);
  for (std::size_t i = 0; i < L.x.size(); ++i)
    if (!L.want[i]) div_c[i] = div_d[i] = 0.0;
  close(div_c, div_d, "divergence");
  std::vector<Vec2> gp_c, gp_d;
  ops::pressure_gradient<2>(pc, p, 0.0, L.m, rho, L.nl, L.want, gp_c);
  ops::pressure_gradient<2>(k, L.x, p, 0.0, L.m, rho, L.nl, L.want, gp_d);
  for (std::size_t i = 0; i < L.x.size(); ++i)
    if (!L.want[i]) gp_c[i] = gp_d[i] = Vec2::Zero();
  close(gp_c, gp_d, "pressure gradient");
  std::vector<Vec2> vm_c(L.x.size(), Vec2::Zero()), vm_d(L.x.size(), Vec2::Zero());
  ops::viscous_acceleration<2>(pc, 1e-3, v, L.m, rho, L.nl, L.want, vm_c);
  ops::viscous_acceleration<2>(k, 1e-3, L.x, v, L.m, rho, L.nl, L.want, vm_d);
  close(vm_c, vm_d, "viscous (Morris)");
  std::vector<Vec2> vn_c(L.x.size(), Vec2::Zero()), vn_d(L.x.size(), Vec2::Zero());
  ops::viscous_acceleration_monaghan<2>(pc, 1e-3, eta2, v, L.m, rho, L.nl, L.want, vn_c);
  ops::viscous_acceleration_monaghan<2>(k, 1e-3, L.x, v, L.m, rho, L.nl, L.want, vn_d);
  close(vn_c, vn_d, "viscous (Monaghan)");
}
