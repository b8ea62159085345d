#pragma once
// The SPH operators of the paper, one formula each (section 2.3). Every function loops
// over particles in parallel; each particle sums its own neighbours in the fixed order
// of the neighbour list, so the result does not depend on the number of threads.
//
// `rho` is the density that the operators use: the reference density of an
// incompressible fluid (default) or the summation density of Eq. 8.
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"

namespace isph::ops {

/// Eq. 8 with f = rho: rho_i = sum_j m_j W_ij, the particle itself included.
template <int D, class K>
void summation_density(const K& kernel, const std::vector<Vec<D>>& x, const std::vector<Real>& m,
                       const NeighborList& nl, std::vector<Real>& rho_out) {
  const auto n = static_cast<std::int64_t>(x.size());
  rho_out.resize(x.size());
  const Real w0 = kernel.W(0.0);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    Real s = m[i] * w0;
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = nl.indices[k];
      s += m[j] * kernel.W((x[i] - x[j]).norm());
    }
    rho_out[i] = s;
  }
}

/// Eq. 8 for any field: the kernel interpolant f_i = sum_j (m_j / rho_j) f_j W_ij.
template <int D, class K>
Real interpolate(const K& kernel, const Vec<D>& xi, const std::vector<Vec<D>>& x, const std::vector<Real>& m,
                 const std::vector<Real>& rho, const std::vector<Real>& f, const std::vector<std::int32_t>& js) {
  Real s = 0.0;
  for (auto j : js) s += m[j] / rho[j] * f[j] * kernel.W((xi - x[j]).norm());
  return s;
}

/// Eq. 11: div v_i = -(1/rho_i) sum_j m_j (v_i - v_j) . grad_i W_ij. Only the rows
/// with `want[i]` are computed (the others are left untouched). With `only_from`, row i
/// sums only over the neighbours j with only_from[j] set, unless only_from[i] is set.
template <int D, class K>
void velocity_divergence(const K& kernel, const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v,
                         const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                         const std::vector<std::uint8_t>& want, std::vector<Real>& div_out,
                         const std::vector<std::uint8_t>* only_from = nullptr) {
  const auto n = static_cast<std::int64_t>(x.size());
  div_out.resize(x.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    const bool all = only_from == nullptr || (*only_from)[i];
    Real s = 0.0;
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = nl.indices[k];
      if (!all && !(*only_from)[j]) continue;
      const Vec<D> rij = x[i] - x[j];
      s += m[j] * (v[i] - v[j]).dot(grad_W<K, D>(kernel, rij, rij.norm()));
    }
    div_out[i] = -s / rho[i];
  }
}

/// acc[i] += sum_j term(i, j, k) over the neighbours j (pair k of the list) of every
/// particle with want[i], in the list's order (the same result for any thread count).
template <int D, class Term>
void add_pair_sums(const NeighborList& nl, const std::vector<std::uint8_t>& want, std::vector<Vec<D>>& acc,
                   Term&& term) {
  const auto n = static_cast<std::int64_t>(nl.particles());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    Vec<D> s = Vec<D>::Zero();
    for (auto k = nl.begin(i); k < nl.end(i); ++k)
      s += term(static_cast<std::size_t>(i), static_cast<std::size_t>(nl.indices[k]), static_cast<std::size_t>(k));
    acc[i] += s;
  }
}

/// Eq. 12 (Morris 1997): ((1/rho) div(mu grad) v)_i
///   = sum_j m_j (mu_i + mu_j) r_ij . grad_i W_ij / (rho_i rho_j (|r_ij|^2 + 0.01 h^2)) v_ij.
/// With a uniform dynamic viscosity mu, (mu_i + mu_j) = 2 mu. Accumulates into acc for
/// the rows with want[i].
template <int D, class K>
void viscous_acceleration(const K& kernel, Real mu, const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v,
                          const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                          const std::vector<std::uint8_t>& want, std::vector<Vec<D>>& acc) {
  const Real eta2 = 0.01 * kernel.h * kernel.h;
  add_pair_sums<D>(nl, want, acc, [&](std::size_t i, std::size_t j, std::size_t) {
    const Vec<D> rij = x[i] - x[j];
    const Real r = rij.norm();
    const Real f = rij.dot(grad_W<K, D>(kernel, rij, r)) / (r * r + eta2);
    return Vec<D>((m[j] * 2.0 * mu * f / (rho[i] * rho[j])) * (v[i] - v[j]));
  });
}

/// The viscous pair terms: the acceleration of particle i from neighbour j for the velocity
/// difference dv (v_i - v_j, or its extrapolated-wall form), with c = mu m_j / (rho_i rho_j).
/// Morris (1997), the paper's Eq. 12: along dv; f = r_ij . grad_i W_ij / (|r_ij|^2 + 0.01 h^2).
template <int D>
[[nodiscard]] inline Vec<D> morris_pair(Real c, Real f, const Vec<D>& dv) {
  return (2.0 * c * f) * dv;
}
/// Monaghan (2005): along grad_i W_ij, i.e. along r_ij (a central force, so that pairs
/// conserve angular momentum). Expanding v_ij to second order, the sum becomes the fourth
/// moment of the kernel, which is isotropic: sum_j V_j (v_ij . r_ij) grad_i W_ij / r_ij^2
/// -> (lap v + 2 grad div v) / (2 (d + 2)) for a normalised kernel, hence the factor
/// (docs/numerics.md; tested on a quadratic field in tests/unit/test_operators.cpp).
template <int D>
[[nodiscard]] inline Vec<D> monaghan_pair(Real c, const Vec<D>& rij, const Vec<D>& gw, Real eta2, const Vec<D>& dv) {
  return (2.0 * (D + 2) * c * dv.dot(rij) / (rij.squaredNorm() + eta2)) * gw;
}

/// The Monaghan (2005) viscous term (see monaghan_pair), evaluated directly; accumulates
/// into acc for the rows with want[i].
template <int D, class K>
void viscous_acceleration_monaghan(const K& kernel, Real mu, const std::vector<Vec<D>>& x,
                                   const std::vector<Vec<D>>& v, const std::vector<Real>& m,
                                   const std::vector<Real>& rho, const NeighborList& nl,
                                   const std::vector<std::uint8_t>& want, std::vector<Vec<D>>& acc) {
  const Real eta2 = 0.01 * kernel.h * kernel.h;
  add_pair_sums<D>(nl, want, acc, [&](std::size_t i, std::size_t j, std::size_t) {
    const Vec<D> rij = x[i] - x[j];
    return monaghan_pair<D>(mu * m[j] / (rho[i] * rho[j]), rij, grad_W<K, D>(kernel, rij, rij.norm()), eta2,
                            Vec<D>(v[i] - v[j]));
  });
}

/// Eq. 10: (grad p / rho)_i = sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad_i W_ij, with
/// the Hu & Adams (2009) background pressure p_b added to every pressure (section 2.5).
/// Rows with want[i] only.
template <int D, class K>
void pressure_gradient(const K& kernel, const std::vector<Vec<D>>& x, const std::vector<Real>& p, Real p_background,
                       const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                       const std::vector<std::uint8_t>& want, std::vector<Vec<D>>& out) {
  const auto n = static_cast<std::int64_t>(x.size());
  out.resize(x.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    Vec<D> s = Vec<D>::Zero();
    const Real pi_ = (p[i] + p_background) / (rho[i] * rho[i]);
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = nl.indices[k];
      const Vec<D> rij = x[i] - x[j];
      s += (m[j] * (pi_ + (p[j] + p_background) / (rho[j] * rho[j]))) * grad_W<K, D>(kernel, rij, rij.norm());
    }
    out[i] = s;
  }
}

/// The pair coefficient of the Shao & Lo (2003) Laplacian, Eq. 13:
///   div((1/rho) grad p)_i = sum_j a_ij (p_i - p_j),
///   a_ij = m_j 8/(rho_i + rho_j)^2 r_ij . grad_i W_ij / (|r_ij|^2 + 0.01 h^2)   (<= 0).
template <int D, class K>
[[nodiscard]] inline Real laplacian_coefficient(const K& kernel, const Vec<D>& rij, Real mj, Real rhoi, Real rhoj) {
  const Real r = rij.norm();
  const Real eta2 = 0.01 * kernel.h * kernel.h;
  const Real sr = rhoi + rhoj;
  return mj * 8.0 / (sr * sr) * rij.dot(grad_W<K, D>(kernel, rij, r)) / (r * r + eta2);
}

/// Eq. 13 applied to a field: the Laplacian of f (divided by rho) at the rows with want[i].
template <int D, class K>
void laplacian(const K& kernel, const std::vector<Vec<D>>& x, const std::vector<Real>& f, const std::vector<Real>& m,
               const std::vector<Real>& rho, const NeighborList& nl, const std::vector<std::uint8_t>& want,
               std::vector<Real>& out) {
  const auto n = static_cast<std::int64_t>(x.size());
  out.resize(x.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    Real s = 0.0;
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = nl.indices[k];
      s += laplacian_coefficient<D, K>(kernel, x[i] - x[j], m[j], rho[i], rho[j]) * (f[i] - f[j]);
    }
    out[i] = s;
  }
}

// ---------------------------------------------------------------------------------
// The same formulas over a step's pair cache (pairs.hpp): what the time step uses.

/// Eq. 11 from the cache (see the direct form above for want and only_from).
template <int D>
void velocity_divergence(const PairCache<D>& pc, const std::vector<Vec<D>>& v, const std::vector<Real>& m,
                         const std::vector<Real>& rho, const NeighborList& nl, const std::vector<std::uint8_t>& want,
                         std::vector<Real>& div_out, const std::vector<std::uint8_t>* only_from = nullptr) {
  const auto n = static_cast<std::int64_t>(nl.particles());
  div_out.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    const bool all = only_from == nullptr || (*only_from)[i];
    Real s = 0.0;
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = nl.indices[k];
      if (!all && !(*only_from)[j]) continue;
      s += m[j] * (v[i] - v[j]).dot(pc.grad(static_cast<std::size_t>(k), pc.r(static_cast<std::size_t>(i), j)));
    }
    div_out[i] = -s / rho[i];
  }
}

/// Eq. 12 (Morris 1997) from the cache; accumulates into acc for the rows with want[i].
/// With `beta` (an extrapolated no-slip wall, Morris, Fox & Zhu 1997), pair k's velocity
/// difference is beta[k] (v_i - v_j - offset[k]), the offset (if given) being the body's
/// rigid motion correction (Simulation::wall_offset); beta is 1 and the offset zero
/// between fluid particles.
template <int D>
void viscous_acceleration(const PairCache<D>& pc, Real mu, const std::vector<Vec<D>>& v, const std::vector<Real>& m,
                          const std::vector<Real>& rho, const NeighborList& nl, const std::vector<std::uint8_t>& want,
                          std::vector<Vec<D>>& acc, const std::vector<Real>* beta = nullptr,
                          const std::vector<Vec<D>>* offset = nullptr) {
  add_pair_sums<D>(nl, want, acc, [&](std::size_t i, std::size_t j, std::size_t k) {
    const Real b = beta ? (*beta)[k] : 1.0;
    const Vec<D> dv = offset ? Vec<D>(v[i] - v[j] - (*offset)[k]) : Vec<D>(v[i] - v[j]);
    return Vec<D>((b * m[j] * 2.0 * mu * pc.f[k] / (rho[i] * rho[j])) * dv);
  });
}

/// The Monaghan (2005) viscous term (monaghan_pair) from the cache, with the same
/// extrapolated-wall factors as above; eta2 = 0.01 h^2.
template <int D>
void viscous_acceleration_monaghan(const PairCache<D>& pc, Real mu, Real eta2, const std::vector<Vec<D>>& v,
                                   const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                                   const std::vector<std::uint8_t>& want, std::vector<Vec<D>>& acc,
                                   const std::vector<Real>* beta = nullptr,
                                   const std::vector<Vec<D>>* offset = nullptr) {
  add_pair_sums<D>(nl, want, acc, [&](std::size_t i, std::size_t j, std::size_t k) {
    const Real b = beta ? (*beta)[k] : 1.0;
    const Vec<D> dv = offset ? Vec<D>(v[i] - v[j] - (*offset)[k]) : Vec<D>(v[i] - v[j]);
    const Vec<D> rij = pc.r(i, j);
    return monaghan_pair<D>(b * mu * m[j] / (rho[i] * rho[j]), rij, pc.grad(k, rij), eta2, dv);
  });
}

/// Eq. 10 with the Hu & Adams background pressure, from the cache.
template <int D>
void pressure_gradient(const PairCache<D>& pc, const std::vector<Real>& p, Real p_background,
                       const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                       const std::vector<std::uint8_t>& want, std::vector<Vec<D>>& out) {
  const auto n = static_cast<std::int64_t>(nl.particles());
  out.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!want[i]) continue;
    Vec<D> s = Vec<D>::Zero();
    const Real pi_ = (p[i] + p_background) / (rho[i] * rho[i]);
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto j = nl.indices[k];
      s += (m[j] * (pi_ + (p[j] + p_background) / (rho[j] * rho[j]))) *
           pc.grad(static_cast<std::size_t>(k), pc.r(static_cast<std::size_t>(i), j));
    }
    out[i] = s;
  }
}

/// The pair coefficient of Eq. 13 from the cached factor f of pair k.
[[nodiscard]] inline Real laplacian_coefficient(Real f, Real mj, Real rhoi, Real rhoj) {
  const Real sr = rhoi + rhoj;
  return mj * 8.0 / (sr * sr) * f;
}

}  // namespace isph::ops
