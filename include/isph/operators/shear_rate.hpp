#pragma once
// The shear rate gamma = sqrt(2 D:D), D = (grad v + grad v^T) / 2, of a generalized-Newtonian
// fluid (Bird, Armstrong & Hassager 1987, ch. 4), from the kernel-gradient-corrected velocity
// gradient of Bonet & Lok (1999, Comput. Methods Appl. Mech. Engrg. 180:97):
//
//   (grad v)_i = [sum_j V_j (v_j - v_i) (x) grad_i W_ij] M_i^-1,
//   M_i        =  sum_j V_j (x_j - x_i) (x) grad_i W_ij,          V_j = m_j / rho_j,
//
// with (a (x) b)_kl = a_k b_l and (grad v)_kl = dv_k / dx_l. For v = v_0 + G x the first sum is
// G M_i exactly, so the corrected gradient is G to round-off at any particle whose M_i is
// invertible, a free-surface or wall particle with a one-sided neighbourhood included. Where
// det M_i is small (too few neighbours to trust M_i; M_i -> I for a full support) the
// uncorrected sum is taken instead. Boundary particles (walls and dummies) are neighbours
// like fluid ones, with their body's velocity; with an extrapolated no-slip wall (Morris, Fox
// & Zhu 1997) pair k's velocity difference is the viscous term's, v_j - v_i = -beta_k (v_i -
// v_j - offset_k), so that the shear rate is the one the viscous term sees.
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/LU>  // determinant() and inverse() of the small matrix M_i

#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"

namespace isph::ops {

/// The velocity gradient of fluid particle i from the step's pairs (see above); min_det: the
/// smallest det M_i for which the correction is applied.
template <int D>
[[nodiscard]] inline Eigen::Matrix<Real, D, D> velocity_gradient(const PairCache<D>& pc, const std::vector<Vec<D>>& v,
                                                                 const std::vector<Real>& m,
                                                                 const std::vector<Real>& rho, const NeighborList& nl,
                                                                 std::size_t i, const std::vector<Real>* beta,
                                                                 const std::vector<Vec<D>>* offset, Real min_det) {
  using Mat = Eigen::Matrix<Real, D, D>;
  Mat S = Mat::Zero(), M = Mat::Zero();
  for (auto k = nl.begin(i); k < nl.end(i); ++k) {
    const auto j = static_cast<std::size_t>(nl.indices[k]);
    const auto q = static_cast<std::size_t>(k);
    const Vec<D> rij = pc.r(i, j);
    const Vec<D> g = pc.grad(q, rij);
    const Real vj = m[j] / rho[j];
    const Real b = beta ? (*beta)[q] : 1.0;
    const Vec<D> dv = offset ? Vec<D>(v[i] - v[j] - (*offset)[q]) : Vec<D>(v[i] - v[j]);
    S -= (vj * b) * dv * g.transpose();  // v_j - v_i = -beta (v_i - v_j - offset)
    M -= vj * rij * g.transpose();       // x_j - x_i = -r_ij
  }
  const Real det = M.determinant();
  if (!(std::abs(det) > min_det)) return S;
  return S * M.inverse();
}

/// sqrt(2 D:D) of a velocity gradient G, D = (G + G^T) / 2: 0 for a rigid motion, |s| for
/// the simple shear v = (s y, 0).
template <int D>
[[nodiscard]] inline Real shear_rate_of(const Eigen::Matrix<Real, D, D>& G) {
  const Eigen::Matrix<Real, D, D> d = 0.5 * (G + G.transpose());
  return std::sqrt(2.0 * d.cwiseProduct(d).sum());
}

/// gamma_i of every particle with want[i] (the others are left untouched), from the pairs of
/// nl with their extrapolated-wall factors (or none); with gradient_out, also the velocity
/// gradient it came from (for the transpose term of stress_transpose.hpp).
template <int D>
void shear_rate(const PairCache<D>& pc, const std::vector<Vec<D>>& v, const std::vector<Real>& m,
                const std::vector<Real>& rho, const NeighborList& nl, const std::vector<std::uint8_t>& want,
                std::vector<Real>& gamma_out, const std::vector<Real>* beta = nullptr,
                const std::vector<Vec<D>>* offset = nullptr, Real min_det = 0.05,
                std::vector<Eigen::Matrix<Real, D, D>>* gradient_out = nullptr) {
  const auto n = static_cast<std::int64_t>(nl.particles());
  gamma_out.resize(static_cast<std::size_t>(n));
  if (gradient_out) gradient_out->resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    const auto G = velocity_gradient<D>(pc, v, m, rho, nl, static_cast<std::size_t>(i), beta, offset, min_det);
    gamma_out[i] = shear_rate_of<D>(G);
    if (gradient_out) (*gradient_out)[i] = G;
  }
}

}  // namespace isph::ops
