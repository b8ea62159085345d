#pragma once
// The geometry of every neighbour pair of a step, computed once: the separation (nearest
// image along periodic axes), the kernel, its gradient and the factor of Eq. 12 and 13.
// Every operator of the step reads it instead of evaluating the kernel again; the
// operators of operators.hpp that take a kernel and positions are the same formulas
// evaluated directly (kept for probes and as the tests' reference).
#include <cmath>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/neighbors/periodic.hpp"

namespace isph {

template <int D>
struct PairCache {
  std::vector<Vec<D>> r;   ///< x_i - x_j (nearest image)
  std::vector<Real> w;     ///< W_ij
  std::vector<Vec<D>> gw;  ///< grad_i W_ij
  std::vector<Real> f;     ///< r_ij . grad_i W_ij / (|r_ij|^2 + 0.01 h^2), Eq. 12 and 13
  Real w0 = 0.0;           ///< W(0), the particle's own term of Eq. 8
};

/// Fills the cache for the pairs of `nl`, in its order (parallel, thread-count independent).
template <int D, class K>
void compute_pairs(const K& kernel, const std::vector<Vec<D>>& x, const NeighborList& nl,
                   const Periodicity<D>& periodic, PairCache<D>& out) {
  const std::size_t np = nl.pairs();
  out.r.resize(np);
  out.w.resize(np);
  out.gw.resize(np);
  out.f.resize(np);
  out.w0 = kernel.W(0.0);
  const Real eta2 = 0.01 * kernel.h * kernel.h;
  const auto n = static_cast<std::int64_t>(nl.particles());
  const bool wrap = periodic.any();
  // Local copies of the kernel and raw pointers: the stores into the cache are doubles,
  // and through references the compiler would have to reload the kernel's constants and
  // the vectors' data pointers after every one of them.
  const K k = kernel;
  const std::int64_t* off = nl.offsets.data();
  const std::int32_t* idx = nl.indices.data();
  const Vec<D>* xp = x.data();
  Vec<D>* out_r = out.r.data();
  Real* out_w = out.w.data();
  Vec<D>* out_gw = out.gw.data();
  Real* out_f = out.f.data();
  // Two passes per particle: the separations (a gather through the neighbour indices),
  // then the kernel of each, a loop without branches or indirection that the compiler
  // turns into vector instructions.
  Real* R = out_r->data();  // D reals per pair
  Real* G = out_gw->data();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const Vec<D> xi = xp[i];
    const auto b = off[i], end = off[i + 1];
    for (auto e = b; e < end; ++e) out_r[e] = wrap ? periodic.nearest(xi - xp[idx[e]]) : Vec<D>(xi - xp[idx[e]]);
    for (auto e = b; e < end; ++e) {
      Real r2 = 0.0;
      for (int d = 0; d < D; ++d) r2 += R[D * e + d] * R[D * e + d];
      const Real r = std::sqrt(r2);
      const KernelValue kv = k.eval_branchless(r);
      out_w[e] = kv.w;
      // grad_i W = dW/dr r_ij / r (zero for coincident particles), r_ij . grad W = r dW/dr,
      // so f = r dW/dr / (r^2 + eta^2): both from the one division by r (r^2 + eta^2).
      const Real s = r2 + eta2;
      const Real inv = r > 0.0 ? 1.0 / (r * s) : 0.0;
      const Real g = kv.dw * s * inv;
      for (int d = 0; d < D; ++d) G[D * e + d] = g * R[D * e + d];
      out_f[e] = kv.dw * r2 * inv;
    }
  }
}

}  // namespace isph
