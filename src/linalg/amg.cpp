#include "isph/linalg/amg.hpp"

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "isph/core/error.hpp"
#include "row_kernels.hpp"

namespace isph::linalg {

namespace {

void finish_hypre_and_mpi() {
  HYPRE_Finalize();
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized == 0) MPI_Finalize();
}

// MPI and hypre are started once per process, on the first AMG solve: the CLI, the tests
// and the benchmarks that never ask for AMG never start MPI. Their state lives inside MPI
// and hypre; the function-local constant only makes the first call thread-safe. A host
// program that started MPI itself also finishes it; otherwise it is finished at exit.
void start_hypre() {
  static const bool started = [] {
    int up = 0;
    MPI_Initialized(&up);
    if (up == 0) {
      int provided = 0;
      // Serialized: the solve is called from whichever thread runs the step, one at a time.
      if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS)
        throw Error("algebraic multigrid: MPI_Init_thread failed (hypre needs MPI)");
      std::atexit(finish_hypre_and_mpi);
    }
    HYPRE_Init();
    return true;
  }();
  (void)started;
}

// hypre returns an error flag from every call; non-convergence (HYPRE_ERROR_CONV) is not
// an error here, since the verdict is taken from the true residual afterwards.
void check(HYPRE_Int code, const char* what) {
  if ((code & ~HYPRE_ERROR_CONV) == 0) {
    if (code != 0) HYPRE_ClearAllErrors();
    return;
  }
  char text[256] = {};
  HYPRE_DescribeError(code, text);
  HYPRE_ClearAllErrors();
  throw Error(std::string("algebraic multigrid: hypre failed in ") + what + ": " + text);
}

/// The project's side of the hand-over to hypre, kept from one solve to the next so that
/// a time loop does not allocate (hypre's own objects are made anew by each solve).
struct Scratch {
  std::vector<HYPRE_Int> ncols, offd;
  std::vector<char> used;            ///< rows of A in the space
  std::vector<HYPRE_BigInt> cols;    ///< one row's columns, renumbered into the space
  std::vector<HYPRE_BigInt> rows;    ///< the system's rows in hypre's numbering
  std::vector<Real> start;           ///< the start of a solve that may be repeated
};

// Owners of the hypre objects, so that an exception between creation and the end of the
// solve frees them.
class Matrix {
 public:
  /// A itself, or with a space: A's rows at their places in a matrix of the space's size,
  /// whose other rows are `fill` on the diagonal and nothing else. scratch.rows holds the
  /// places of A's rows (place_rows).
  Matrix(const SparseMatrix& A, const RowSpace* space, Real fill, Scratch& scratch) {
    const int m = static_cast<int>(A.rows());
    const int n = space != nullptr ? space->size : m;
    check(HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &m_), "IJMatrixCreate");
    check(HYPRE_IJMatrixSetObjectType(m_, HYPRE_PARCSR), "IJMatrixSetObjectType");
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const Real* val = A.valuePtr();
    auto& ncols = scratch.ncols;
    auto& offd = scratch.offd;
    auto& used = scratch.used;
    ncols.assign(static_cast<std::size_t>(n), 1);
    offd.assign(static_cast<std::size_t>(n), 0);
    used.assign(space != nullptr ? static_cast<std::size_t>(n) : 0, 0);
    for (int r = 0; r < m; ++r) {
      const auto at = static_cast<std::size_t>(place(space, r));
      ncols[at] = outer[r + 1] - outer[r];
      if (space != nullptr) used[at] = 1;
    }
    // One process holds every column: all entries are in the "diagonal block".
    check(HYPRE_IJMatrixSetDiagOffdSizes(m_, ncols.data(), offd.data()), "IJMatrixSetDiagOffdSizes");
    check(HYPRE_IJMatrixInitialize(m_), "IJMatrixInitialize");
    if (space == nullptr) {
      // scratch.rows: the rows' places (place_rows), here 0 .. n-1.
      check(HYPRE_IJMatrixSetValues(m_, n, ncols.data(), scratch.rows.data(), inner, val), "IJMatrixSetValues");
    } else {
      // Row by row, with the columns renumbered into the space, through a buffer of one
      // row: no second copy of the matrix.
      auto& cols = scratch.cols;
      for (int r = 0; r < m; ++r) {
        HYPRE_Int len = outer[r + 1] - outer[r];
        const HYPRE_BigInt row = place(space, r);
        cols.resize(static_cast<std::size_t>(len));
        for (HYPRE_Int k = 0; k < len; ++k) cols[static_cast<std::size_t>(k)] = place(space, inner[outer[r] + k]);
        check(HYPRE_IJMatrixSetValues(m_, 1, &len, &row, cols.data(), val + outer[r]), "IJMatrixSetValues");
      }
      HYPRE_Int one = 1;
      for (HYPRE_BigInt i = 0; i < n; ++i)
        if (used[static_cast<std::size_t>(i)] == 0)
          check(HYPRE_IJMatrixSetValues(m_, 1, &one, &i, &i, &fill), "IJMatrixSetValues");
    }
    check(HYPRE_IJMatrixAssemble(m_), "IJMatrixAssemble");
    void* obj = nullptr;
    check(HYPRE_IJMatrixGetObject(m_, &obj), "IJMatrixGetObject");
    par_ = static_cast<HYPRE_ParCSRMatrix>(obj);
  }
  ~Matrix() { HYPRE_IJMatrixDestroy(m_); }
  Matrix(const Matrix&) = delete;
  Matrix& operator=(const Matrix&) = delete;
  [[nodiscard]] HYPRE_ParCSRMatrix par() const { return par_; }

  static int place(const RowSpace* space, int r) {
    return space != nullptr ? (*space->place)[static_cast<std::size_t>(r)] : r;
  }

 private:
  HYPRE_IJMatrix m_ = nullptr;
  HYPRE_ParCSRMatrix par_ = nullptr;
};

/// The places of the system's m rows in hypre's numbering (r itself without a space).
void place_rows(const RowSpace* space, Eigen::Index m, std::vector<HYPRE_BigInt>& rows) {
  rows.resize(static_cast<std::size_t>(m));
  for (int r = 0; r < static_cast<int>(m); ++r) rows[static_cast<std::size_t>(r)] = Matrix::place(space, r);
}

/// A vector of the system, in hypre's numbering: v itself, or placed in the space (zero
/// elsewhere); `rows` are the places of v's entries (place_rows).
class ParVector {
 public:
  ParVector(const Vector& v, const RowSpace* space, const std::vector<HYPRE_BigInt>& rows) : rows_(rows) {
    const int n = space != nullptr ? space->size : static_cast<int>(v.size());
    check(HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v_), "IJVectorCreate");
    check(HYPRE_IJVectorSetObjectType(v_, HYPRE_PARCSR), "IJVectorSetObjectType");
    check(HYPRE_IJVectorInitialize(v_), "IJVectorInitialize");
    // A space's other entries: IJVectorInitialize leaves them zero.
    check(HYPRE_IJVectorSetValues(v_, static_cast<int>(v.size()), rows_.data(), v.data()), "IJVectorSetValues");
    check(HYPRE_IJVectorAssemble(v_), "IJVectorAssemble");
    void* obj = nullptr;
    check(HYPRE_IJVectorGetObject(v_, &obj), "IJVectorGetObject");
    par_ = static_cast<HYPRE_ParVector>(obj);
  }
  ~ParVector() { HYPRE_IJVectorDestroy(v_); }
  ParVector(const ParVector&) = delete;
  ParVector& operator=(const ParVector&) = delete;
  [[nodiscard]] HYPRE_ParVector par() const { return par_; }
  /// Sets the system's entries (the space's other entries to zero).
  void assign(const Vector& v) {
    check(HYPRE_ParVectorSetConstantValues(par_, 0.0), "ParVectorSetConstantValues");
    check(HYPRE_IJVectorSetValues(v_, static_cast<int>(v.size()), rows_.data(), v.data()), "IJVectorSetValues");
  }
  void copy_to(Vector& v) const {
    check(HYPRE_IJVectorGetValues(v_, static_cast<int>(v.size()), rows_.data(), v.data()), "IJVectorGetValues");
  }

 private:
  const std::vector<HYPRE_BigInt>& rows_;
  HYPRE_IJVector v_ = nullptr;
  HYPRE_ParVector par_ = nullptr;
};

class HypreSolver {
 public:
  using Destroy = HYPRE_Int (*)(HYPRE_Solver);
  explicit HypreSolver(Destroy destroy) : destroy_(destroy) {}
  ~HypreSolver() {
    if (s_ != nullptr) destroy_(s_);
  }
  HypreSolver(const HypreSolver&) = delete;
  HypreSolver& operator=(const HypreSolver&) = delete;
  HYPRE_Solver* out() { return &s_; }
  void reset() {
    if (s_ != nullptr) destroy_(s_);
    s_ = nullptr;
  }
  [[nodiscard]] HYPRE_Solver get() const { return s_; }

 private:
  Destroy destroy_;
  HYPRE_Solver s_ = nullptr;
};

// One V-cycle per application (tolerance 0, one iteration). HMIS coarsening with
// extended+i interpolation truncated to 4 entries per row (hypre 2.26's defaults, set
// here so that another version gives the same preconditioner), and aggressive coarsening
// on the first level: with standard coarsening the coarse operators of the SPH rows grow
// denser than the fine one, so the set-up costs more than the iterations it saves; one
// aggressive level keeps the operator complexity near 1 (the comparison of standard, one
// and two aggressive levels is in docs/performance.md, "Multigrid"). Forward Gauss-Seidel on
// the way down and backward on the way up make the cycle a symmetric operator, as CG
// needs; Gaussian elimination on the coarsest level. hypre's plain (hybrid) Gauss-Seidel,
// types 3 and 4, divides by the diagonal of the matrix it relaxes on; the l1 variants
// (13 and 14) by norms stored at the set-up, the same on one process, but with a kept
// hierarchy (AmgSolver) those belong to the old matrix, and where a row's diagonal has
// changed since (an isolated row has diagonal 1, orders of magnitude above the others)
// the sweep need not converge nor the cycle stay positive definite: with them CG broke
// off early in the coarse dam break (docs/numerics.md, "Multigrid").
void configure_amg(HYPRE_Solver amg) {
  check(HYPRE_BoomerAMGSetPrintLevel(amg, 0), "BoomerAMGSetPrintLevel");
  check(HYPRE_BoomerAMGSetMaxIter(amg, 1), "BoomerAMGSetMaxIter");
  check(HYPRE_BoomerAMGSetTol(amg, 0.0), "BoomerAMGSetTol");
  check(HYPRE_BoomerAMGSetCoarsenType(amg, 10), "BoomerAMGSetCoarsenType");  // HMIS
  check(HYPRE_BoomerAMGSetInterpType(amg, 6), "BoomerAMGSetInterpType");     // extended+i
  check(HYPRE_BoomerAMGSetPMaxElmts(amg, 4), "BoomerAMGSetPMaxElmts");
  check(HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25), "BoomerAMGSetStrongThreshold");
  check(HYPRE_BoomerAMGSetAggNumLevels(amg, 1), "BoomerAMGSetAggNumLevels");
  check(HYPRE_BoomerAMGSetAggInterpType(amg, 4), "BoomerAMGSetAggInterpType");  // multipass
  check(HYPRE_BoomerAMGSetCycleRelaxType(amg, 3, 1), "BoomerAMGSetCycleRelaxType");  // forward GS down
  check(HYPRE_BoomerAMGSetCycleRelaxType(amg, 4, 2), "BoomerAMGSetCycleRelaxType");  // backward GS up
  check(HYPRE_BoomerAMGSetCycleRelaxType(amg, 9, 3), "BoomerAMGSetCycleRelaxType");   // direct, coarsest
  check(HYPRE_BoomerAMGSetNumSweeps(amg, 1), "BoomerAMGSetNumSweeps");
}

// |b - A x| / |b| of a compressed A, row by row: no temporary vector.
Real relative_residual(const SparseMatrix& A, const Vector& b, const Vector& x) {
  Real sum = 0.0;
  for (Eigen::Index r = 0; r < A.rows(); ++r) {
    const Real d = b[r] - detail::row_times(A, r, x.data());
    sum += d * d;
  }
  return std::sqrt(sum) / b.norm();
}

// The preconditioner's set-up for the Krylov solvers when the hierarchy is set up (or
// kept) outside them.
HYPRE_Int no_setup(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

// The mean |diagonal| of A (1 for a matrix without one): the diagonal of the decoupled rows.
Real mean_diagonal(const SparseMatrix& A) {
  Real sum = 0.0;
  Eigen::Index count = 0;
  for (Eigen::Index r = 0; r < A.outerSize(); ++r)
    for (SparseMatrix::InnerIterator it(A, r); it; ++it)
      if (it.col() == r) {
        sum += std::abs(it.value());
        ++count;
      }
  return count > 0 && sum > 0.0 ? sum / static_cast<Real>(count) : 1.0;
}

// The Krylov iterations on (A, b) from x, preconditioned by the set-up hierarchy `amg`.
int krylov(HYPRE_Solver amg, const Matrix& A, const ParVector& b, const ParVector& x, const SolverSettings& s) {
  HYPRE_Int iterations = 0;
  if (s.type == SolverType::cg || s.type == SolverType::eigen_cg) {
    HypreSolver pcg(HYPRE_ParCSRPCGDestroy);
    check(HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, pcg.out()), "ParCSRPCGCreate");
    check(HYPRE_PCGSetTol(pcg.get(), s.tolerance), "PCGSetTol");
    check(HYPRE_PCGSetMaxIter(pcg.get(), s.max_iterations), "PCGSetMaxIter");
    // Stop on the 2-norm of the residual relative to |b|, the criterion of linalg::solve
    // (hypre's default is the preconditioned norm).
    check(HYPRE_PCGSetTwoNorm(pcg.get(), 1), "PCGSetTwoNorm");
    check(HYPRE_PCGSetPrintLevel(pcg.get(), 0), "PCGSetPrintLevel");
    check(HYPRE_ParCSRPCGSetPrecond(pcg.get(), HYPRE_BoomerAMGSolve, no_setup, amg), "ParCSRPCGSetPrecond");
    check(HYPRE_ParCSRPCGSetup(pcg.get(), A.par(), b.par(), x.par()), "ParCSRPCGSetup");
    check(HYPRE_ParCSRPCGSolve(pcg.get(), A.par(), b.par(), x.par()), "ParCSRPCGSolve");
    check(HYPRE_PCGGetNumIterations(pcg.get(), &iterations), "PCGGetNumIterations");
  } else {
    HypreSolver bicg(HYPRE_ParCSRBiCGSTABDestroy);
    check(HYPRE_ParCSRBiCGSTABCreate(MPI_COMM_SELF, bicg.out()), "ParCSRBiCGSTABCreate");
    check(HYPRE_BiCGSTABSetTol(bicg.get(), s.tolerance), "BiCGSTABSetTol");
    check(HYPRE_BiCGSTABSetMaxIter(bicg.get(), s.max_iterations), "BiCGSTABSetMaxIter");
    check(HYPRE_BiCGSTABSetPrintLevel(bicg.get(), 0), "BiCGSTABSetPrintLevel");
    check(HYPRE_ParCSRBiCGSTABSetPrecond(bicg.get(), HYPRE_BoomerAMGSolve, no_setup, amg),
          "ParCSRBiCGSTABSetPrecond");
    check(HYPRE_ParCSRBiCGSTABSetup(bicg.get(), A.par(), b.par(), x.par()), "ParCSRBiCGSTABSetup");
    check(HYPRE_ParCSRBiCGSTABSolve(bicg.get(), A.par(), b.par(), x.par()), "ParCSRBiCGSTABSolve");
    check(HYPRE_BiCGSTABGetNumIterations(bicg.get(), &iterations), "BiCGSTABGetNumIterations");
  }
  return static_cast<int>(iterations);
}

}  // namespace

struct AmgSolver::State {
  HypreSolver amg{HYPRE_BoomerAMGDestroy};
  bool kept = false;  ///< amg holds a hierarchy for the space below
  int size = 0;
  std::uint64_t numbering = 0;
  int served = 0;            ///< solves preconditioned by the kept hierarchy, its own included
  int fresh_iterations = 0;  ///< iterations of the solve right after its set-up
  bool stale = false;        ///< set up anew at the next solve
  long setups = 0;
  Scratch scratch;
};

AmgSolver::AmgSolver() : state_(std::make_unique<State>()) {}
AmgSolver::~AmgSolver() = default;
long AmgSolver::setups() const { return state_->setups; }

SolveResult AmgSolver::solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s,
                             const RowSpace* space) {
  if (SolveResult r; settle_trivial(A, b, x, r)) return r;
  SparseMatrix compressed;
  const SparseMatrix* M = &A;
  if (!A.isCompressed()) {
    compressed = A;
    compressed.makeCompressed();
    M = &compressed;
  }
  // A warm start that already meets the tolerance needs neither the setup nor a cycle.
  if (const Real r0 = relative_residual(*M, b, x); r0 <= s.tolerance) return {0, r0, true};

  start_hypre();
  // Without a space (or with a set-up for every solve) the system is solved as it is.
  const bool keep = space != nullptr && s.amg_setup_interval > 1;
  const RowSpace* sp = keep ? space : nullptr;
  State& st = *state_;
  place_rows(sp, b.size(), st.scratch.rows);
  const Matrix hA(*M, sp, keep ? mean_diagonal(*M) : 1.0, st.scratch);
  const ParVector hb(b, sp, st.scratch.rows);
  ParVector hx(x, sp, st.scratch.rows);

  const bool reuse = keep && st.kept && !st.stale && st.size == space->size && st.numbering == space->numbering &&
                     st.served < s.amg_setup_interval;
  SolveResult r;
  auto set_up = [&] {
    st.kept = false;  // until the set-up has succeeded: a hypre error below leaves nothing to reuse
    st.amg.reset();
    check(HYPRE_BoomerAMGCreate(st.amg.out()), "BoomerAMGCreate");
    configure_amg(st.amg.get());
    check(HYPRE_BoomerAMGSetup(st.amg.get(), hA.par(), hb.par(), hx.par()), "BoomerAMGSetup");
    st.kept = keep;
    st.size = keep ? space->size : 0;
    st.numbering = keep ? space->numbering : 0;
    st.served = 0;
    st.stale = false;
    ++st.setups;
    ++r.setups;
  };
  auto judge = [&] {
    hx.copy_to(x);
    r.residual = relative_residual(*M, b, x);
    // As in linalg::solve: the verdict is on the true residual, with a small allowance
    // for the round-off between it and the solver's recurrence.
    r.converged = x.allFinite() && r.residual <= 1.5 * s.tolerance;
  };
  auto& start = st.scratch.start;
  if (reuse) {
    start.assign(x.data(), x.data() + x.size());  // for a repeat with a set-up of its own
  } else {
    set_up();
  }
  int last = krylov(st.amg.get(), hA, hb, hx, s);
  r.iterations = last;
  judge();
  if (reuse && !r.converged) {
    // The kept hierarchy did not carry this system: a set-up of its own, from the same start.
    std::copy(start.begin(), start.end(), x.data());
    hx.assign(x);
    set_up();
    last = krylov(st.amg.get(), hA, hb, hx, s);
    r.iterations += last;
    judge();
  }
  if (r.setups > 0) {
    st.fresh_iterations = last;
  } else if (r.iterations > 2 * st.fresh_iterations + 2) {
    st.stale = true;  // the kept hierarchy has drifted too far from the systems
  }
  ++st.served;
  if (!keep) st.amg.reset();  // nothing kept: the hierarchy's memory goes back now
  return r;
}

SolveResult solve_amg(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s) {
  AmgSolver amg;
  return amg.solve(A, b, x, s);
}

}  // namespace isph::linalg
