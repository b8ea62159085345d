#pragma once
// The kernel of every neighbour pair of a step, computed once: the factor of Eq. 12 and
// 13, 8 bytes a pair. The separations (nearest image along periodic axes) are recomputed
// from the positions the cache keeps, the kernel gradient from the factor and the
// separation, and W itself, which only the summation density (Eq. 8) needs, goes into
// that sum in the same pass.
// Every operator of the step reads it instead of evaluating the kernel again; the
// operators of operators.hpp that take a kernel and positions are the same formulas
// evaluated directly (kept for probes and as the tests' reference).
#include <omp.h>

#include <cmath>
#include <vector>

#include "isph/core/growth.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/neighbors/periodic.hpp"

namespace isph {

template <int D>
struct PairCache {
  /// The positions the pairs were computed at: r_ij is recomputed from them where it is
  /// needed, the same subtraction (and nearest image) as here, so the same bits, and a
  /// query after the particles have moved (Simulation::load_on_body) still sees the
  /// step's geometry. 16 bytes a particle instead of 16 a pair.
  std::vector<Vec<D>> x;
  std::vector<Real> f;  ///< r_ij . grad_i W_ij / (|r_ij|^2 + eta^2), Eq. 12 and 13
  Real w0 = 0.0;        ///< W(0), the particle's own term of Eq. 8
  Real eta2 = 0.0;      ///< eta^2 = 0.01 h^2 of Eq. 12 and 13
  Periodicity<D> periodic;
  /// compute_pairs' per-thread scratch row, kept so that a time loop does not allocate.
  std::vector<std::vector<Real>> rows;

  /// x_i - x_j (nearest image) at the cached positions.
  [[nodiscard]] Vec<D> r(std::size_t i, std::size_t j) const {
    return periodic.any() ? periodic.nearest(x[i] - x[j]) : Vec<D>(x[i] - x[j]);
  }
  /// grad_i W_ij of pair k, whose separation is rij = r(i, j): (dW/dr) r_ij / r, and
  /// f = r dW/dr / (r^2 + eta^2), so grad_i W_ij = f (r^2 + eta^2) / r^2 r_ij (zero for
  /// coincident particles). Recomputing the factor costs a division where a gradient is
  /// used; keeping it would cost 8 bytes a pair.
  [[nodiscard]] Vec<D> grad(std::size_t k, const Vec<D>& rij) const {
    const Real r2 = rij.squaredNorm();
    return r2 > 0.0 ? Vec<D>((f[k] * (r2 + eta2) / r2) * rij) : Vec<D>(Vec<D>::Zero());
  }
};

/// Fills the cache for the pairs of `nl`, in its order (parallel, thread-count
/// independent), and the summation density of Eq. 8 with f = rho, rho_i = m_i W(0) +
/// sum_j m_j W_ij over the list (the sum of ops::summation_density, in the same order).
template <int D, class K>
void compute_pairs(const K& kernel, const std::vector<Vec<D>>& x, const NeighborList& nl,
                   const Periodicity<D>& periodic, const std::vector<Real>& m, PairCache<D>& out,
                   std::vector<Real>& rho) {
  const std::size_t np = nl.pairs();
  out.x = x;
  out.periodic = periodic;
  rho.resize(x.size());
  resize_discarding(out.f, np);
  out.w0 = kernel.W(0.0);
  const Real eta2 = 0.01 * kernel.h * kernel.h;
  out.eta2 = eta2;
  const auto n = static_cast<std::int64_t>(nl.particles());
  const bool wrap = periodic.any();
  // Local copies of the kernel and raw pointers: the stores into the cache are doubles,
  // and through references the compiler would have to reload the kernel's constants and
  // the vectors' data pointers after every one of them.
  const K k = kernel;
  const std::int64_t* off = nl.offsets.data();
  const std::int32_t* idx = nl.indices.data();
  const Vec<D>* xp = x.data();
  const Real* mp = m.data();
  Real* rho_p = rho.data();
  const Real w0 = out.w0;
  Real* out_f = out.f.data();
  // Three passes per particle: the squared separations (a gather through the neighbour
  // indices) into a scratch row; the kernel of each, a loop without branches or
  // indirection that the compiler turns into vector instructions, which leaves W_ij in
  // the row; the density sum over the row, in list order.
#pragma omp parallel
  {
#pragma omp single
    if (out.rows.size() < static_cast<std::size_t>(omp_get_num_threads()))
      out.rows.resize(static_cast<std::size_t>(omp_get_num_threads()));
    std::vector<Real>& row = out.rows[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      const Vec<D> xi = xp[i];
      const auto b = off[i];
      const auto len = off[i + 1] - b;
      if (row.size() < static_cast<std::size_t>(len)) row.resize(static_cast<std::size_t>(len));
      // This particle's stretch of the pair arrays, indexed from 0 like the row.
      Real* R2 = row.data();
      const std::int32_t* js = idx + b;
      Real* fs = out_f + b;
      for (std::int64_t q = 0; q < len; ++q) {
        const Vec<D> rij = wrap ? periodic.nearest(xi - xp[js[q]]) : Vec<D>(xi - xp[js[q]]);
        Real r2 = 0.0;
        for (int d = 0; d < D; ++d) r2 += rij[d] * rij[d];
        R2[q] = r2;
      }
      for (std::int64_t q = 0; q < len; ++q) {
        const Real r2 = R2[q];
        const Real r = std::sqrt(r2);
        const KernelValue kv = k.eval_branchless(r);
        R2[q] = kv.w;  // r^2 is not needed again
        // r_ij . grad_i W = r dW/dr, so f = r dW/dr / (r^2 + eta^2) (zero for coincident
        // particles, whose gradient is zero).
        const Real inv = r > 0.0 ? 1.0 / (r * (r2 + eta2)) : 0.0;
        fs[q] = kv.dw * r2 * inv;
      }
      Real sum = mp[i] * w0;
      for (std::int64_t q = 0; q < len; ++q) sum += mp[js[q]] * R2[q];
      rho_p[i] = sum;
    }
  }
}

}  // namespace isph
