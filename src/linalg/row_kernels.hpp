#pragma once
// The pieces the project's Krylov solvers (bicgstab.cpp, cg.cpp) share: the row product of
// a compressed row-major matrix, a barrier that a team of one thread skips, and the block
// of rows over which a dot product's partial sum is taken (partial sums added in block
// order give the same total for any thread count). Internal to src/linalg.
#include <omp.h>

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
/// makes a futex system call at every barrier even in a team of one (measured 1.25 us
/// per barrier on the CI machine's virtual CPUs, against 0.2 us for the loop it ends;
/// the paper's case passes about 140 of them per step), so the loops are `nowait` and
/// the barriers explicit.
inline void team_barrier() {
  if (omp_get_num_threads() > 1) {
#pragma omp barrier
  }
}

}  // namespace isph::linalg::detail
