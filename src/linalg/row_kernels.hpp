#pragma once
// The pieces the project's Krylov solvers (bicgstab.cpp, cg.cpp) share: the row product of
// a compressed row-major matrix, a barrier that a team of one thread skips, and the block
// of rows over which a dot product's partial sum is taken (partial sums added in block
// order give the same total for any thread count). Internal to src/linalg.
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "isph/linalg/solver.hpp"

namespace isph::linalg::detail {

inline constexpr Eigen::Index block_rows = 256;  ///< rows per partial sum of a dot product

/// (A u)_i for row i of a compressed row-major matrix.
inline Real row_times(const SparseMatrix& A, Eigen::Index i, const Real* u) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const Real* val = A.valuePtr();
  // Four interleaved partial sums: a row holds a few dozen entries, and one running sum
  // would make every addition wait for the one before it.
  Real s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int k = outer[i];
  const int end = outer[i + 1];
  for (; k + 3 < end; k += 4) {
    s0 += val[k] * u[inner[k]];
    s1 += val[k + 1] * u[inner[k + 1]];
    s2 += val[k + 2] * u[inner[k + 2]];
    s3 += val[k + 3] * u[inner[k + 3]];
  }
  for (; k < end; ++k) s0 += val[k] * u[inner[k]];
  return (s0 + s1) + (s2 + s3);
}

/// 1 / the diagonal of row i (1 where it is zero, as Eigen's DiagonalPreconditioner).
inline Real inverse_diagonal(const SparseMatrix& A, Eigen::Index i) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const Real* val = A.valuePtr();
  Real d = 0.0;
  for (int k = outer[i]; k < outer[i + 1]; ++k)
    if (inner[k] == i) d += val[k];
  return d != 0.0 ? 1.0 / d : 1.0;
}

/// A barrier of the enclosing parallel region, skipped in a team of one thread. libgomp
/// makes a futex system call at every barrier even in a team of one, which costs more
/// than a short loop it ends (docs/performance.md), so the loops are `nowait` and the
/// barriers explicit.
inline void team_barrier() {
  if (omp_get_num_threads() > 1) {
#pragma omp barrier
  }
}

/// The sum of the k-th partial of every block, in block order: the same in every thread
/// and for any thread count.
inline Real block_total(const Real* part, Eigen::Index slots, Eigen::Index nb, int k) {
  Real sum = 0.0;
  for (Eigen::Index q = 0; q < nb; ++q) sum += part[slots * q + k];
  return sum;
}

/// Inside a solver's parallel region: for each block of rows, the sum of (b - A x)_i^2 into
/// partial slot `k_sum` and whether its x_i are all finite into `k_ok` (an orphaned
/// worksharing loop; the barrier after it is the caller's).
inline void true_residual_blocks(const SparseMatrix& A, const Real* b, const Real* x, Real* part, Eigen::Index slots,
                                 int k_sum, int k_ok) {
  const Eigen::Index n = A.rows();
  const Eigen::Index nb = (n + block_rows - 1) / block_rows;
#pragma omp for schedule(static) nowait
  for (Eigen::Index q = 0; q < nb; ++q) {
    Real acc = 0.0;
    bool ok = true;
    const Eigen::Index end = std::min(n, (q + 1) * block_rows);
    for (Eigen::Index i = q * block_rows; i < end; ++i) {
      const Real e = b[i] - row_times(A, i, x);
      acc += e * e;
      ok = ok && std::isfinite(x[i]);
    }
    part[slots * q + k_sum] = acc;
    part[slots * q + k_ok] = ok ? 1.0 : 0.0;
  }
}

/// After the region: the verdict of a solve on the true residual of the returned x (the
/// partials of true_residual_blocks, summed in block order), with the allowance of 1.5
/// times the tolerance for the round-off between it and the recurrence's.
inline SolveResult verdict(int iterations, const Real* part, Eigen::Index slots, Eigen::Index nb, int k_sum, int k_ok,
                           const Vector& b, Real tol) {
  bool finite = true;
  for (Eigen::Index q = 0; q < nb; ++q) finite = finite && part[slots * q + k_ok] > 0.0;
  const Real residual = std::sqrt(block_total(part, slots, nb, k_sum));
  const Real bn = b.norm();
  SolveResult result;
  result.iterations = iterations;
  result.residual = bn > 0.0 ? residual / bn : residual;
  result.converged = finite && result.residual <= 1.5 * tol;
  return result;
}

}  // namespace isph::linalg::detail
