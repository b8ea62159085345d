#pragma once
// The stability of the shift itself (ParticleShifting, Lind et al. 2012). One pass moves
// each particle by -D grad C_i, with grad C_i = sum_j V_j (1 + t (W_ij / W(dx))^n) grad W_ij
// = sum_j V_j grad G(r_ij), G' = W' (1 + t (W / W(dx))^n). On the square (cubic) lattice
// of spacing dx, a small displacement field e_j = e exp(i q . x_j) changes grad C_i by
// M(q) e, with the lattice sum
//   M(q) = sum_j V_j H_G(r_ij) (1 - cos(q . r_ij)),   H_G = G'' r^ r^T + G'/r (I - r^ r^T),
// so one pass multiplies the mode by I - D M(q): an explicit diffusion step (von Neumann).
// With lambda_max the largest eigenvalue of M over the Brillouin zone, a mode grows through
// the shift alone where D > 2 / lambda_max, and where D > 1 / lambda_max the shortest modes
// overshoot (change sign) every pass. D = A h |v| dt grows with the step's Courant number
// |v| dt / h, so a coefficient A that holds the lattice at one spacing and step can tear it
// at a finer one (docs/validation.md, taylor-green).
#include <algorithm>
#include <array>
#include <cmath>

#include "isph/core/types.hpp"

namespace isph {

/// The tensile correction of the shift's concentration gradient, 1 + t (W_ij / W(dx))^n
/// (Lind et al. 2012): the coefficient t and the power n.
inline constexpr Real shifting_tensile_coefficient = 0.2;
inline constexpr int shifting_tensile_power = 4;

/// M(q) of the header comment for `kernel` on the lattice of spacing dx (V_j = dx^D).
/// G'' by a central difference of G' (the kernels are C2, so G' is C1).
template <int D, class K>
Eigen::Matrix<Real, D, D> shifting_mode_matrix(const K& kernel, Real dx, const Vec<D>& q) {
  const Real w_dx = kernel.W(dx);
  auto g1 = [&](Real r) {
    const Real f = kernel.W(r) / w_dx;
    return kernel.dW(r) * (1.0 + shifting_tensile_coefficient * std::pow(f, shifting_tensile_power));
  };
  const Real support = kernel.support();
  const int reach = static_cast<int>(std::ceil(support / dx));
  const Real step = 1e-6 * dx;
  const Real volume = std::pow(dx, D);
  Eigen::Matrix<Real, D, D> m = Eigen::Matrix<Real, D, D>::Zero();
  std::array<int, D> n{};
  n.fill(-reach);
  while (true) {
    Vec<D> r;
    for (int d = 0; d < D; ++d) r[d] = n[d] * dx;
    const Real rn = r.norm();
    if (rn > 0.0 && rn < support) {
      const Vec<D> u = r / rn;
      const Real d1 = g1(rn);
      const Real d2 = (g1(rn + step) - g1(rn - step)) / (2.0 * step);
      const Eigen::Matrix<Real, D, D> uu = u * u.transpose();
      const Eigen::Matrix<Real, D, D> h = d2 * uu + (d1 / rn) * (Eigen::Matrix<Real, D, D>::Identity() - uu);
      m += (volume * (1.0 - std::cos(q.dot(r)))) * h;
    }
    int d = 0;
    while (d < D && ++n[d] > reach) n[d++] = -reach;
    if (d == D) break;
  }
  return m;
}

/// The largest eigenvalue of a symmetric 2x2 or 3x3 matrix, in closed form (the 3x3 one
/// by Smith's trigonometric solution of the characteristic cubic, Comm. ACM 4, 1961).
template <int D>
Real largest_symmetric_eigenvalue(const Eigen::Matrix<Real, D, D>& a) {
  if constexpr (D == 1) {
    return a(0, 0);
  } else if constexpr (D == 2) {
    const Real half = 0.5 * (a(0, 0) - a(1, 1));
    return 0.5 * (a(0, 0) + a(1, 1)) + std::sqrt(half * half + a(0, 1) * a(0, 1));
  } else {
    const Real off = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
    const Real q = a.trace() / 3.0;
    const Real d0 = a(0, 0) - q, d1 = a(1, 1) - q, d2 = a(2, 2) - q;
    const Real p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * off) / 6.0);
    if (!(p > 0.0)) return q;
    const Real b00 = d0 / p, b11 = d1 / p, b22 = d2 / p, b01 = a(0, 1) / p, b02 = a(0, 2) / p, b12 = a(1, 2) / p;
    const Real det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
    const Real phi = std::acos(std::clamp(0.5 * det, -1.0, 1.0)) / 3.0;
    return q + 2.0 * p * std::cos(phi);
  }
}

/// The largest eigenvalue of M(q) over q in [0, pi/dx]^D (the rest of the zone by the
/// lattice's symmetry): a grid, then a pattern search from its best point.
template <int D, class K>
Real shifting_lambda_max(const K& kernel, Real dx) {
  auto lambda = [&](const Vec<D>& q) { return largest_symmetric_eigenvalue<D>(shifting_mode_matrix<D>(kernel, dx, q)); };
  const int grid = D == 2 ? 32 : 12;
  const Real qmax = pi / dx;
  Vec<D> best = Vec<D>::Zero();
  Real top = 0.0;
  std::array<int, D> n{};
  while (true) {
    Vec<D> q;
    for (int d = 0; d < D; ++d) q[d] = qmax * n[d] / grid;
    const Real l = lambda(q);
    if (l > top) {
      top = l;
      best = q;
    }
    int d = 0;
    while (d < D && ++n[d] > grid) n[d++] = 0;
    if (d == D) break;
  }
  for (Real h = qmax / grid; h > 1e-6 * qmax; h *= 0.5) {
    bool moved = true;
    while (moved) {
      moved = false;
      for (int d = 0; d < D; ++d)
        for (Real sgn : {-1.0, 1.0}) {
          Vec<D> q = best;
          q[d] = std::clamp(q[d] + sgn * h, 0.0, qmax);
          const Real l = lambda(q);
          if (l > top) {
            top = l;
            best = q;
            moved = true;
          }
        }
    }
  }
  return top;
}

}  // namespace isph
