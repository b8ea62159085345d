// BiCGSTAB with Jacobi preconditioning (van der Vorst 1992), right-preconditioned as in
// Eigen's implementation, so that the two follow the same recurrence and stop on the
// same test. It exists for speed: one OpenMP parallel region for the whole solve, the
// vector updates fused into the two matrix-vector products, and dot products summed over
// fixed blocks of rows in block order, so the result is the same for any thread count
// (an OpenMP reduction clause would round differently on 1 and 2 threads).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "isph/core/growth.hpp"
#include "isph/linalg/solver.hpp"
#include "row_kernels.hpp"

namespace isph::linalg {

namespace {

// Partial sums per block. Consecutive reductions use different slots: a thread that has
// read one total may run on into the next loop and write its partials while another
// thread is still summing the previous ones (there is no barrier between them).
constexpr Eigen::Index slots = 7;

using detail::block_rows;
using detail::inverse_diagonal;
using detail::row_times;
using detail::team_barrier;
using detail::true_residual_blocks;

}  // namespace

SolveResult BicgstabJacobi::solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s) {
  const Eigen::Index n = A.rows();
  if (!A.isCompressed()) throw std::invalid_argument("BicgstabJacobi: the matrix must be compressed");
  const Eigen::Index nb = (n + block_rows - 1) / block_rows;
  for (std::vector<Real>* w : {&r_, &r0_, &p_, &v_, &s_, &t_, &y_, &z_, &dinv_})
    resize_discarding(*w, static_cast<std::size_t>(n));
  partial_.resize(static_cast<std::size_t>(slots * nb));

  const Real eps2 = std::numeric_limits<Real>::epsilon() * std::numeric_limits<Real>::epsilon();
  const Real tol = s.tolerance;
  const int max_it = s.max_iterations;
  Real* part = partial_.data();
  Real* r = r_.data();
  Real* r0 = r0_.data();
  Real* p = p_.data();
  Real* v = v_.data();
  Real* sv = s_.data();
  Real* t = t_.data();
  Real* y = y_.data();
  Real* z = z_.data();
  Real* dinv = dinv_.data();
  Real* xv = x.data();
  const Real* bv = b.data();
  int iterations = 0;

  auto total = [&](int k) { return detail::block_total(part, slots, nb, k); };

#pragma omp parallel if (n >= parallel_min_rows)
  {
    // r = b - A x, r0 = r; |r|^2 and |b|^2.
#pragma omp for schedule(static) nowait
    for (Eigen::Index q = 0; q < nb; ++q) {
      Real rr = 0.0, bb = 0.0;
      const Eigen::Index end = std::min(n, (q + 1) * block_rows);
      for (Eigen::Index i = q * block_rows; i < end; ++i) {
        dinv[i] = inverse_diagonal(A, i);  // the Jacobi preconditioner
        r[i] = bv[i] - row_times(A, i, xv);
        r0[i] = r[i];
        p[i] = 0.0;
        v[i] = 0.0;
        rr += r[i] * r[i];
        bb += bv[i] * bv[i];
      }
      part[slots * q] = rr;
      part[slots * q + 1] = bb;
    }
    team_barrier();
    Real rr = total(0);
    const Real tol2 = tol * tol * total(1);
    Real r0_sq = rr;
    Real rho = 1.0, alpha = 1.0, w = 1.0;
    Real rho_new = rr;  // r0 . r, with r0 = r
    int it = 0, restarts = 0;
    while (rr > tol2 && it < max_it) {
      if (std::abs(rho_new) < eps2 * r0_sq) {
        // r has become orthogonal to the shadow residual r0: restart from the true
        // residual with a new r0 (as Eigen does). Every thread takes this branch; the
        // barrier lets all of them finish reading the last totals first.
        team_barrier();
#pragma omp for schedule(static) nowait
        for (Eigen::Index q = 0; q < nb; ++q) {
          Real acc = 0.0;
          const Eigen::Index end = std::min(n, (q + 1) * block_rows);
          for (Eigen::Index i = q * block_rows; i < end; ++i) {
            r[i] = bv[i] - row_times(A, i, xv);
            r0[i] = r[i];
            acc += r[i] * r[i];
          }
          part[slots * q] = acc;
        }
        team_barrier();
        rho_new = r0_sq = rr = total(0);
        if (restarts++ == 0) it = 0;
      }
      const Real beta = (rho_new / rho) * (alpha / w);
      rho = rho_new;
      // p = r + beta (p - w v), y = M^-1 p.
#pragma omp for schedule(static) nowait
      for (Eigen::Index i = 0; i < n; ++i) {
        p[i] = r[i] + beta * (p[i] - w * v[i]);
        y[i] = dinv[i] * p[i];
      }
      team_barrier();
      // v = A y, with r0 . v.
#pragma omp for schedule(static) nowait
      for (Eigen::Index q = 0; q < nb; ++q) {
        Real acc = 0.0;
        const Eigen::Index end = std::min(n, (q + 1) * block_rows);
        for (Eigen::Index i = q * block_rows; i < end; ++i) {
          v[i] = row_times(A, i, y);
          acc += r0[i] * v[i];
        }
        part[slots * q] = acc;
      }
      team_barrier();
      const Real r0v = total(0);
      if (!(std::abs(r0v) > 0.0) || !std::isfinite(r0v)) break;  // breakdown: reported as not converged
      alpha = rho / r0v;
      // s = r - alpha v, z = M^-1 s.
#pragma omp for schedule(static) nowait
      for (Eigen::Index i = 0; i < n; ++i) {
        sv[i] = r[i] - alpha * v[i];
        z[i] = dinv[i] * sv[i];
      }
      team_barrier();
      // t = A z, with t . s and t . t.
#pragma omp for schedule(static) nowait
      for (Eigen::Index q = 0; q < nb; ++q) {
        Real ts = 0.0, tt = 0.0;
        const Eigen::Index end = std::min(n, (q + 1) * block_rows);
        for (Eigen::Index i = q * block_rows; i < end; ++i) {
          t[i] = row_times(A, i, z);
          ts += t[i] * sv[i];
          tt += t[i] * t[i];
        }
        part[slots * q + 1] = ts;
        part[slots * q + 2] = tt;
      }
      team_barrier();
      const Real ts = total(1), tt = total(2);
      w = tt > 0.0 ? ts / tt : 0.0;
      // x += alpha y + w z, r = s - w t, with |r|^2 and r0 . r for the next step.
#pragma omp for schedule(static) nowait
      for (Eigen::Index q = 0; q < nb; ++q) {
        Real acc_rr = 0.0, acc_rho = 0.0;
        const Eigen::Index end = std::min(n, (q + 1) * block_rows);
        for (Eigen::Index i = q * block_rows; i < end; ++i) {
          xv[i] += alpha * y[i] + w * z[i];
          r[i] = sv[i] - w * t[i];
          acc_rr += r[i] * r[i];
          acc_rho += r0[i] * r[i];
        }
        part[slots * q + 3] = acc_rr;
        part[slots * q + 4] = acc_rho;
      }
      team_barrier();
      rr = total(3);
      rho_new = total(4);
      ++it;
      if (!std::isfinite(rr)) break;
    }
    // The verdict is on the true residual of the returned x, not the recurrence's.
    true_residual_blocks(A, bv, xv, part, slots, 5, 6);
#pragma omp masked
    iterations = it;
  }
  return detail::verdict(iterations, part, slots, nb, 5, 6, b, tol);
}

}  // namespace isph::linalg
