#pragma once
// The part of the stress divergence of a generalized-Newtonian fluid that the Morris form
// div(eta grad v) lacks (docs/numerics.md, "Variable viscosity"). With (grad v)_kl = dv_k / dx_l,
//
//   div(2 eta D) = div(eta grad v) + div(eta (grad v)^T),
//   div(eta (grad v)^T) = [(grad v)^T - (div v) I] grad eta + grad(eta div v),
//
// (componentwise: d_l(eta d_k v_l) = d_l eta d_k v_l + eta d_k div v; Bird, Armstrong &
// Hassager 1987, ch. 4, for the generalized-Newtonian stress 2 eta D). The last term is a
// gradient, which the pressure of the projection takes up (and zero for a solenoidal field),
// so the term added to the momentum equation is
//
//   t = [(grad v)^T - (div v) I] grad eta = div(eta [(grad v)^T - (div v) I]),
//
// the divergence of a stress as well: for a solenoidal field it is (grad v)^T grad eta. The
// trace is taken out because the predicted velocity of the implicit step is not solenoidal:
// (grad v)^T grad eta alone has the part (d_y v_y) d_y eta for a compressive v_y(y), which
// feeds on itself where eta changes steeply (the Picard iterations of a plug's edge diverge),
// while the term above has none. It vanishes for a uniform viscosity (grad eta = 0 exactly:
// every difference eta_j - eta_i is zero) and in a unidirectional flow v = (u(y), 0); in the
// circular Couette flow v = v(r) e_theta it is -eta'(r) v / r e_theta.
//
// Both gradients are kernel-gradient corrected (Bonet & Lok 1999; shear_rate.hpp), so the
// term is exact for a linear velocity and a linear viscosity at any particle whose
// correction matrix is invertible, one beside a wall or a free surface included. The
// velocity gradient is the shear rate's own (walls with their bodies' velocities, or the
// extrapolated wall's differences). The viscosity gradient is taken over the fluid
// neighbours alone, with its own correction matrix over the same neighbours: a wall has no
// viscosity of its own, and the corrected one-sided sum is still exact for a linear field.
// At a free surface no traction condition is imposed (as for the Morris term).
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/LU>

#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"

namespace isph::ops {

/// The corrected gradient of the scalar f at particle i over its neighbours j with want[j]:
/// [sum_j V_j (f_j - f_i) grad_i W_ij] applied to M_i^-T, M_i = sum_j V_j (x_j - x_i) (x)
/// grad_i W_ij over the same j (the row-vector form of shear_rate.hpp's S M^-1); the
/// uncorrected sum where |det M_i| <= min_det.
template <int D>
[[nodiscard]] inline Vec<D> scalar_gradient(const PairCache<D>& pc, const std::vector<Real>& f,
                                            const std::vector<Real>& m, const std::vector<Real>& rho,
                                            const NeighborList& nl, const std::vector<std::uint8_t>& want,
                                            std::size_t i, Real min_det) {
  using Mat = Eigen::Matrix<Real, D, D>;
  Vec<D> s = Vec<D>::Zero();
  Mat M = Mat::Zero();
  for (auto k = nl.begin(i); k < nl.end(i); ++k) {
    const auto j = static_cast<std::size_t>(nl.indices[k]);
    if (!want[j]) continue;
    const Vec<D> rij = pc.r(i, j);
    const Vec<D> g = pc.grad(static_cast<std::size_t>(k), rij);
    const Real vj = m[j] / rho[j];
    s += (vj * (f[j] - f[i])) * g;
    M -= vj * rij * g.transpose();  // x_j - x_i = -r_ij
  }
  // For f = f_0 + a . x the sum is M^T a, whence a = M^-T s.
  if (!(std::abs(M.determinant()) > min_det)) return s;
  return M.transpose().inverse() * s;
}

/// [(grad v)_i^T - (div v)_i I] (grad eta)_i / rho_i, the acceleration of the term above, at every
/// particle with fluid[i] (0 elsewhere), from each particle's velocity gradient grad_v[i]
/// (velocity_gradient of shear_rate.hpp) and viscosity eta (read at fluid particles only).
template <int D>
void stress_transpose(const PairCache<D>& pc, const std::vector<Eigen::Matrix<Real, D, D>>& grad_v,
                      const std::vector<Real>& eta, const std::vector<Real>& m, const std::vector<Real>& rho,
                      const NeighborList& nl, const std::vector<std::uint8_t>& fluid, std::vector<Vec<D>>& out,
                      Real min_det = 0.05) {
  const auto n = static_cast<std::int64_t>(nl.particles());
  out.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const auto ii = static_cast<std::size_t>(i);
    if (!fluid[ii]) {
      out[ii] = Vec<D>::Zero();
      continue;
    }
    const Vec<D> ge = scalar_gradient<D>(pc, eta, m, rho, nl, fluid, ii, min_det);
    const auto& G = grad_v[ii];
    out[ii] = (G.transpose() * ge - G.trace() * ge) / rho[ii];
  }
}

}  // namespace isph::ops
