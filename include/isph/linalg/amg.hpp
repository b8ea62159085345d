#pragma once
// Algebraic multigrid (hypre's BoomerAMG) as the preconditioner of conjugate gradients or
// BiCGSTAB, for the large pressure systems where Jacobi's iteration count grows with the
// number of particles. Reached through linalg::Solver with Preconditioner::amg; nothing
// here knows about SPH.
//
// hypre runs on MPI. The solve uses one process (MPI_COMM_SELF), so that the same code can
// later carry one system across ranks; MPI is started on the first AMG solve of a process
// (only if the host program has not started it itself) and finished when the process exits.
#include <memory>

#include "isph/linalg/solver.hpp"

namespace isph::linalg {

/// A x = b by hypre's PCG (SolverType::cg; A must be symmetric positive definite) or
/// BiCGSTAB (SolverType::bicgstab), each preconditioned by one BoomerAMG V-cycle, from the
/// x passed in. Same contract as linalg::solve: the residual |b - A x| / |b| is the true
/// one of the returned x, and `converged` is judged on it. Throws isph::Error if hypre
/// reports an error other than non-convergence. Not for two threads at once: hypre keeps
/// process-wide state (its error flag, its handle).
///
/// The set-up (coarsening, interpolation, the coarse operators) costs about as much as the
/// iterations. Given a RowSpace and settings.amg_setup_interval > 1, the object keeps the
/// hierarchy and lets it precondition the next systems, up to that many solves, as long as
/// the space keeps its size and numbering. The systems are solved in the space's numbering
/// (rows outside the system are decoupled rows d x = 0 with d the mean diagonal, so that
/// the kept smoother's scale fits them), so a hierarchy built for one set of rows applies to
/// the next. The V-cycle relaxes on the new matrix (hypre's solve takes the fine-level
/// operator from its argument), only the coarse levels are the old ones; the Krylov method
/// works on the new matrix and its stopping test is unchanged, so a kept hierarchy can cost
/// iterations but not accuracy. It is set up anew when a solve with a kept one needed more
/// than twice the iterations of the solve after the last set-up (plus two), and at once
/// (the solve repeated) when a solve with a kept one missed the tolerance.
class AmgSolver {
 public:
  AmgSolver();
  ~AmgSolver();
  AmgSolver(const AmgSolver&) = delete;
  AmgSolver& operator=(const AmgSolver&) = delete;
  SolveResult solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s,
                    const RowSpace* space = nullptr);
  /// Set-ups done so far.
  [[nodiscard]] long setups() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

/// One solve with a fresh AmgSolver (a set-up of its own).
SolveResult solve_amg(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s);

}  // namespace isph::linalg
