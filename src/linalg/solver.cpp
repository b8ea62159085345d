#include "isph/linalg/solver.hpp"

#include "isph/linalg/amg.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <numeric>

namespace isph::linalg {

namespace {

template <class Solver>
SolveResult run(Solver& solver, const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s) {
  solver.setTolerance(s.tolerance);
  solver.setMaxIterations(s.max_iterations);
  solver.compute(A);
  Vector guess = x;
  x = solver.solveWithGuess(b, guess);
  SolveResult r;
  r.iterations = static_cast<int>(solver.iterations());
  const Real bn = b.norm();
  r.residual = bn > 0.0 ? (b - A * x).norm() / bn : (A * x).norm();
  // Eigen's own stopping test uses the recurrence residual; the verdict here is on the
  // true residual of the returned solution, with a small allowance for round-off.
  r.converged = x.allFinite() && r.residual <= 1.5 * s.tolerance;
  return r;
}

}  // namespace

SolveResult solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s) {
  Solver solver;
  return solver.solve(A, b, x, s);
}

Solver::Solver() = default;
Solver::~Solver() = default;
Solver::Solver(const Solver& other) : bicgstab_(other.bicgstab_) {}
Solver& Solver::operator=(const Solver& other) {
  if (this != &other) {
    bicgstab_ = other.bicgstab_;
    amg_.reset();
  }
  return *this;
}
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

SolveResult Solver::solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s,
                          const RowSpace* space) {
  if (A.rows() == 0) return {0, 0.0, true};
  if (x.size() != b.size()) x = Vector::Zero(b.size());
  if (b.norm() == 0.0) {
    x.setZero();
    return {0, 0.0, true};
  }
  if (s.preconditioner == Preconditioner::amg) {
    if (!amg_) amg_ = std::make_unique<AmgSolver>();
    return amg_->solve(A, b, x, s, space);
  }
  if (s.type == SolverType::cg) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<Real>> cg;
    return run(cg, A, b, x, s);
  }
  if (s.type == SolverType::bicgstab) return bicgstab_.solve(A, b, x, s);
  Eigen::BiCGSTAB<SparseMatrix, Eigen::DiagonalPreconditioner<Real>> bicg;
  return run(bicg, A, b, x, s);
}

void CsrBuilder::reset(const std::vector<int>& capacity) {
  const std::size_t n = capacity.size();
  start_.resize(n + 1);
  start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] = start_[i] + capacity[i];
  count_.assign(n, 0);
  cols_.resize(static_cast<std::size_t>(start_[n]));
  vals_.resize(static_cast<std::size_t>(start_[n]));
}

void CsrBuilder::finish_row(int i, int n) {
  int* c = cols(i);
  Real* v = vals(i);
  // Insertion sort: rows hold a few dozen entries.
  for (int a = 1; a < n; ++a) {
    const int ck = c[a];
    const Real vk = v[a];
    int b = a - 1;
    while (b >= 0 && c[b] > ck) {
      c[b + 1] = c[b];
      v[b + 1] = v[b];
      --b;
    }
    c[b + 1] = ck;
    v[b + 1] = vk;
  }
  int w = 0;
  for (int a = 0; a < n; ++a) {
    if (w > 0 && c[w - 1] == c[a]) {
      v[w - 1] += v[a];
    } else {
      c[w] = c[a];
      v[w] = v[a];
      ++w;
    }
  }
  count_[i] = w;
}

void CsrBuilder::build(SparseMatrix& A, int ncols) const {
  const int n = static_cast<int>(count_.size());
  const int nnz = std::accumulate(count_.begin(), count_.end(), 0);
  A.resize(n, ncols);  // keeps the storage
  // When the storage must grow, 1/8 more than this step needs: the count creeps up by a
  // few entries a step, and each growth is an allocation, a copy and new pages.
  if (A.data().allocatedSize() < nnz) A.reserve(nnz + nnz / 8);
  A.resizeNonZeros(nnz);
  int* outer = A.outerIndexPtr();
  outer[0] = 0;
  for (int i = 0; i < n; ++i) outer[i + 1] = outer[i] + count_[i];
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    std::copy_n(cols_.data() + start_[i], count_[i], A.innerIndexPtr() + outer[i]);
    std::copy_n(vals_.data() + start_[i], count_[i], A.valuePtr() + outer[i]);
  }
}

}  // namespace isph::linalg
