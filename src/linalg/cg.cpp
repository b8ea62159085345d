// Conjugate gradients with Jacobi preconditioning (Hestenes & Stiefel 1952), for the
// symmetric positive definite systems (the pressure Poisson equation with its rows
// weighted by volume, the implicit viscous step). It follows Eigen's ConjugateGradient
// step for step (the same recurrence, the same stopping test on the recurrence's
// residual), so the two take the same iterations; it exists for speed, as the own
// BiCGSTAB does: one OpenMP parallel region for the whole solve, the vector updates fused
// into the matrix-vector product and into each other, three barriers an iteration, and
// dot products summed over fixed blocks of rows in block order, so that the result is the
// same for any thread count.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "isph/core/growth.hpp"
#include "isph/linalg/solver.hpp"
#include "row_kernels.hpp"

namespace isph::linalg {

namespace {

// Partial sums per block. Consecutive reductions use different slots (as in
// bicgstab.cpp): a thread may run on into the next loop while another still reads the
// last totals. The final pass has its own two (6 and 7): it may follow the first totals
// (a warm start that already meets the tolerance) or slot 4's without a barrier between.
constexpr Eigen::Index slots = 8;

using detail::block_rows;
using detail::inverse_diagonal;
using detail::row_times;
using detail::team_barrier;
using detail::true_residual_blocks;

}  // namespace

SolveResult CgJacobi::solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s) {
  const Eigen::Index n = A.rows();
  if (!A.isCompressed()) throw std::invalid_argument("CgJacobi: the matrix must be compressed");
  const Eigen::Index nb = (n + block_rows - 1) / block_rows;
  for (std::vector<Real>* w : {&r_, &z_, &p_, &q_, &dinv_}) resize_discarding(*w, static_cast<std::size_t>(n));
  partial_.resize(static_cast<std::size_t>(slots * nb));

  const Real tol = s.tolerance;
  const int max_it = s.max_iterations;
  Real* part = partial_.data();
  Real* r = r_.data();
  Real* z = z_.data();
  Real* p = p_.data();
  Real* q = q_.data();
  Real* dinv = dinv_.data();
  Real* xv = x.data();
  const Real* bv = b.data();
  int iterations = 0;

  auto total = [&](int k) { return detail::block_total(part, slots, nb, k); };

#pragma omp parallel if (n >= BicgstabJacobi::parallel_min_rows)
  {
    // r = b - A x, z = M^-1 r, p = z; |b|^2, |r|^2 and r . z.
#pragma omp for schedule(static) nowait
    for (Eigen::Index c = 0; c < nb; ++c) {
      Real bb = 0.0, rr = 0.0, rz = 0.0;
      const Eigen::Index end = std::min(n, (c + 1) * block_rows);
      for (Eigen::Index i = c * block_rows; i < end; ++i) {
        dinv[i] = inverse_diagonal(A, i);
        r[i] = bv[i] - row_times(A, i, xv);
        z[i] = dinv[i] * r[i];
        p[i] = z[i];
        bb += bv[i] * bv[i];
        rr += r[i] * r[i];
        rz += r[i] * z[i];
      }
      part[slots * c] = bb;
      part[slots * c + 1] = rr;
      part[slots * c + 2] = rz;
    }
    team_barrier();
    // Eigen's threshold: tol^2 |b|^2, and no smaller than the least normal number.
    const Real threshold = std::max(tol * tol * total(0), std::numeric_limits<Real>::min());
    Real rr = total(1);
    Real rz = total(2);
    int it = 0;
    if (rr >= threshold) {
      while (it < max_it) {
        // q = A p, with p . q.
#pragma omp for schedule(static) nowait
        for (Eigen::Index c = 0; c < nb; ++c) {
          Real pq = 0.0;
          const Eigen::Index end = std::min(n, (c + 1) * block_rows);
          for (Eigen::Index i = c * block_rows; i < end; ++i) {
            q[i] = row_times(A, i, p);
            pq += p[i] * q[i];
          }
          part[slots * c + 3] = pq;
        }
        team_barrier();
        const Real pq = total(3);
        const Real alpha = rz / pq;
        // x += alpha p, r -= alpha q, z = M^-1 r; |r|^2 and r . z.
#pragma omp for schedule(static) nowait
        for (Eigen::Index c = 0; c < nb; ++c) {
          Real acc_rr = 0.0, acc_rz = 0.0;
          const Eigen::Index end = std::min(n, (c + 1) * block_rows);
          for (Eigen::Index i = c * block_rows; i < end; ++i) {
            xv[i] += alpha * p[i];
            r[i] -= alpha * q[i];
            z[i] = dinv[i] * r[i];
            acc_rr += r[i] * r[i];
            acc_rz += r[i] * z[i];
          }
          part[slots * c + 4] = acc_rr;
          part[slots * c + 5] = acc_rz;
        }
        team_barrier();
        rr = total(4);
        // Eigen counts an iteration only once the next direction is formed.
        if (rr < threshold || !std::isfinite(rr)) break;
        const Real rz_new = total(5);
        const Real beta = rz_new / rz;
        rz = rz_new;
        // p = z + beta p.
#pragma omp for schedule(static) nowait
        for (Eigen::Index i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
        team_barrier();
        ++it;
      }
    }
    // The verdict is on the true residual of the returned x, not the recurrence's.
    true_residual_blocks(A, bv, xv, part, slots, 6, 7);
#pragma omp masked
    iterations = it;
  }
  return detail::verdict(iterations, part, slots, nb, 6, 7, b, tol);
}

}  // namespace isph::linalg
