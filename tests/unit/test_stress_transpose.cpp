// The transpose term of the stress divergence, t = [(grad v)^T - (div v) I] grad eta
// (include/isph/operators/stress_transpose.hpp), on a jittered block of fluid over three
// layers of boundary particles, in 2D and 3D:
//  - for a linear velocity v = v0 + G x and a linear viscosity eta = eta0 + a . x it is
//    (G^T - tr G I) a / rho at every fluid particle, beside the wall and (2D) at the block's
//    free edges and corners too: both corrected gradients are exact for linear fields;
//  - for the circular Couette field v = (A r + B/r) e_theta with eta = c r^2 it converges to
//    the exact -eta'(r) v / r e_theta in the interior as the spacing falls;
//  - a uniform viscosity gives exactly zero (the term of a constant viscosity vanishes to the bit).
#include "isph/operators/stress_transpose.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/shear_rate.hpp"

namespace {

using isph::Real;
template <int D>
using Vec = isph::Vec<D>;
template <int D>
using Mat = Eigen::Matrix<Real, D, D>;

constexpr Real kRho = 1000.0;
constexpr int kLayers = 3;  // boundary layers below y = 0

// n^D particles at spacing dx, jittered by up to `jitter` dx and moved by `origin`; the
// kLayers lowest layers are boundary particles, the rest fluid.
template <int D>
struct Block {
  Real dx;
  std::vector<Vec<D>> x;
  std::vector<Real> m, rho, rho_sum;
  std::vector<std::uint8_t> fluid;
  isph::NeighborList nl;
  isph::PairCache<D> pc;
  isph::CubicSpline<D> kernel;

  Block(int n, Real spacing, Real jitter, unsigned seed, const Vec<D>& origin)
      : dx(spacing), kernel(1.3 * spacing) {
    std::mt19937 gen(seed);
    std::uniform_real_distribution<Real> u(-1.0, 1.0);
    int count = 1;
    for (int d = 0; d < D; ++d) count *= n;
    for (int c = 0; c < count; ++c) {
      Vec<D> p;
      int rest = c;
      for (int d = 0; d < D; ++d) {
        p[d] = (rest % n + 0.5) * dx;
        rest /= n;
      }
      p[1] -= kLayers * dx;
      fluid.push_back(p[1] > 0.0);
      for (int d = 0; d < D; ++d) p[d] += jitter * dx * u(gen);
      x.push_back(p + origin);
    }
    m.assign(x.size(), kRho * std::pow(dx, D));
    rho.assign(x.size(), kRho);
    isph::CellList<D> cl;
    cl.build(x, 2.0 * kernel.h);
    cl.neighbors(x, nl, &fluid);
    isph::compute_pairs(kernel, x, nl, isph::Periodicity<D>{}, m, pc, rho_sum);
  }

  // The term at every particle from the velocities v and viscosities eta.
  std::vector<Vec<D>> transpose(const std::vector<Vec<D>>& v, const std::vector<Real>& eta) const {
    std::vector<Mat<D>> grad(x.size(), Mat<D>::Zero());
    for (std::size_t i = 0; i < x.size(); ++i)
      if (fluid[i]) grad[i] = isph::ops::velocity_gradient<D>(pc, v, m, rho, nl, i, nullptr, nullptr, 0.05);
    std::vector<Vec<D>> out;
    isph::ops::stress_transpose<D>(pc, grad, eta, m, rho, nl, fluid, out);
    return out;
  }
};

template <int D>
void check_linear(int n) {
  const Real dx = 0.001;
  const Block<D> b(n, dx, 0.15, 7, Vec<D>::Zero());
  std::mt19937 gen(11);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  const Real s = 20.0;  // [1/s]
  Mat<D> G;
  Vec<D> a, v0;
  for (int r = 0; r < D; ++r) {
    v0[r] = 0.1 * u(gen);
    a[r] = 500.0 * u(gen);  // [Pa s / m]
    for (int c = 0; c < D; ++c) G(r, c) = s * u(gen);
  }
  const Real eta0 = 2.0;
  std::vector<Vec<D>> v(b.x.size());
  // Boundary particles carry the linear field's velocity (a wall in that motion) and a
  // viscosity that must not be read.
  std::vector<Real> eta(b.x.size(), std::numeric_limits<Real>::quiet_NaN());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = v0 + G * b.x[i];
    if (b.fluid[i]) eta[i] = eta0 + a.dot(b.x[i]);
  }
  const Vec<D> exact = (G.transpose() * a - G.trace() * a) / kRho;
  const auto t = b.transpose(v, eta);
  Real worst = 0.0;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!b.fluid[i]) {
      EXPECT_EQ(t[i], Vec<D>::Zero());
      continue;
    }
    worst = std::max(worst, (t[i] - exact).norm());
    ++fluid;
  }
  std::printf("[ stress transpose %dD ] %zu fluid particles, every one: largest error / |exact| %.1e\n", D, fluid,
              worst / exact.norm());
  ASSERT_GT(exact.norm(), 0.0);
  EXPECT_LT(worst, 1e-9 * exact.norm());

  // A uniform viscosity: every difference eta_j - eta_i is zero, so the term is exactly zero.
  std::vector<Real> uniform(b.x.size(), eta0);
  for (const auto& ti : b.transpose(v, uniform)) EXPECT_EQ(ti, Vec<D>::Zero());
}

// Every fluid particle of the 2D block, its free edges and corners included.
TEST(StressTranspose, ExactForLinearVelocityAndViscosity2D) { check_linear<2>(24); }

// In 3D the corners and edges of a block of 12^3 leave too few neighbours for M_i (the
// uncorrected sum is taken there, as in the shear rate's test), so the particles whose support
// reaches past a free face are left out; those beside the wall are checked.
TEST(StressTranspose, ExactForLinearVelocityAndViscosity3D) {
  const Real dx = 0.001;
  const int n = 12;
  const Block<3> b(n, dx, 0.1, 3, Vec<3>::Zero());
  Mat<3> G;
  G << 1.0, -4.0, 2.0, 3.0, 0.5, -1.0, -2.0, 6.0, -0.5;  // tr G = 1
  const Vec<3> a(300.0, -200.0, 100.0);
  std::vector<Vec<3>> v(b.x.size());
  std::vector<Real> eta(b.x.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = G * b.x[i];
    if (b.fluid[i]) eta[i] = 1.0 + a.dot(b.x[i]);
  }
  const Vec<3> exact = (G.transpose() * a - G.trace() * a) / kRho;
  const auto t = b.transpose(v, eta);
  Real worst = 0.0;
  int checked = 0;
  const Real reach = 2.0 * b.kernel.h, top = (n - kLayers) * dx, side = n * dx;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!b.fluid[i]) continue;
    const auto& p = b.x[i];
    if (p.x() < reach || p.z() < reach || side - p.x() < reach || side - p.z() < reach || top - p.y() < reach)
      continue;  // the wall's side is kept: the one-sided viscosity gradient is checked there
    worst = std::max(worst, (t[i] - exact).norm());
    ++checked;
  }
  std::printf("[ stress transpose 3D ] %d fluid particles: largest error / |exact| %.1e\n", checked,
              worst / exact.norm());
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 1e-9 * exact.norm());
}

// The circular Couette field v = (A r + B/r) e_theta, eta = c r^2 (the power law n = 0.5's
// viscosity, eta ~ gamma^-1/2 ~ r^2): the term is -eta' v / r e_theta = -2 c (A r + B/r) e_theta.
// A block in the annulus' first quadrant, away from its free faces: the error falls with dx
// (second order in the interior, where the kernel sums are symmetric).
Real couette_error(Real dx) {
  const Real L = 0.01;
  const int n = static_cast<int>(std::lround(L / dx));
  const Vec<2> origin(0.02, 0.02);
  const Block<2> b(n, dx, 0.1, 5, origin);
  const Real A = -1.0 / 3.0, B = 2.0 / 3.0 * 0.025 * 0.025, c = 1600.0;  // eta = 1 Pa s at r = 25 mm
  std::vector<Vec<2>> v(b.x.size());
  std::vector<Real> eta(b.x.size(), 0.0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Real r = b.x[i].norm();
    const Vec<2> et(-b.x[i].y() / r, b.x[i].x() / r);
    v[i] = (A * r + B / r) * et;
    if (b.fluid[i]) eta[i] = c * r * r;
  }
  const auto t = b.transpose(v, eta);
  Real e2 = 0.0, x2 = 0.0;
  const Real reach = 2.0 * b.kernel.h;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec<2> q = b.x[i] - origin;
    if (!b.fluid[i] || q.x() < reach || q.y() < reach || L - q.x() < reach ||
        (L - kLayers * dx) - q.y() < reach)
      continue;
    const Real r = b.x[i].norm();
    const Vec<2> et(-b.x[i].y() / r, b.x[i].x() / r);
    const Vec<2> exact = -2.0 * c * (A * r + B / r) * et / kRho;
    e2 += (t[i] - exact).squaredNorm();
    x2 += exact.squaredNorm();
  }
  return std::sqrt(e2 / x2);
}

TEST(StressTranspose, ConvergesForTheCircularCouetteField) {
  const Real coarse = couette_error(0.0005), fine = couette_error(0.00025);
  std::printf("[ stress transpose couette ] relative L2 error %.2e at dx = 0.5 mm, %.2e at 0.25 mm\n", coarse, fine);
  EXPECT_LT(coarse, 1e-2);
  EXPECT_LT(fine, 0.5 * coarse);
}

}  // namespace
