#include "isph/linalg/solver.hpp"

#include "isph/core/growth.hpp"
#include "isph/linalg/amg.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <algorithm>
#include <cstring>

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
Solver::Solver(const Solver& other) : bicgstab_(other.bicgstab_), cg_(other.cg_) {}
Solver& Solver::operator=(const Solver& other) {
  if (this != &other) {
    bicgstab_ = other.bicgstab_;
    cg_ = other.cg_;
    amg_.reset();
  }
  return *this;
}
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

bool settle_trivial(const SparseMatrix& A, const Vector& b, Vector& x, SolveResult& result) {
  if (x.size() != b.size()) x = Vector::Zero(b.size());
  if (A.rows() != 0 && b.norm() != 0.0) return false;
  x.setZero();
  result = {0, 0.0, true};
  return true;
}

SolveResult Solver::solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s,
                          const RowSpace* space) {
  if (SolveResult r; settle_trivial(A, b, x, r)) return r;
  if (s.preconditioner == Preconditioner::amg) {
    if (!amg_) amg_ = std::make_unique<AmgSolver>();
    return amg_->solve(A, b, x, s, space);
  }
  if (s.type == SolverType::cg) return cg_.solve(A, b, x, s);
  if (s.type == SolverType::eigen_cg) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<Real>> cg;
    return run(cg, A, b, x, s);
  }
  if (s.type == SolverType::bicgstab) return bicgstab_.solve(A, b, x, s);
  Eigen::BiCGSTAB<SparseMatrix, Eigen::DiagonalPreconditioner<Real>> bicg;
  return run(bicg, A, b, x, s);
}

void CsrBuilder::reset(const std::vector<int>& capacity, int ncols, SparseMatrix& A) {
  const std::size_t n = capacity.size();
  start_.resize(n + 1);
  start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) start_[i + 1] = start_[i] + capacity[i];
  count_.assign(n, 0);
  const int total = start_[n];
  A.resize(static_cast<Eigen::Index>(n), ncols);  // no entries; the storage stays
  // As resize_discarding (core/growth.hpp): when the storage must grow, the old one is
  // given back first and the new one has 1/8 to spare.
  if (A.data().allocatedSize() < total) {
    A.data().squeeze();  // of size 0 after resize: frees the storage
    A.reserve(total + total / 8);
  }
  A.resizeNonZeros(total);
  cols_ = A.innerIndexPtr();
  vals_ = A.valuePtr();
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

void CsrBuilder::build(SparseMatrix& A) {
  const int n = static_cast<int>(count_.size());
  int* outer = A.outerIndexPtr();
  int* inner = A.innerIndexPtr();
  Real* val = A.valuePtr();
  // In row order, each row to the end of the one before: a row's new place ends before
  // the next row's slots begin, and the rows before it have already moved, so nothing
  // is overwritten before it is read (one thread: in parallel that would not hold).
  int w = 0;
  outer[0] = 0;
  for (int i = 0; i < n; ++i) {
    if (start_[i] != w) {
      std::memmove(inner + w, inner + start_[i], sizeof(int) * static_cast<std::size_t>(count_[i]));
      std::memmove(val + w, val + start_[i], sizeof(Real) * static_cast<std::size_t>(count_[i]));
    }
    w += count_[i];
    outer[i + 1] = w;
  }
  A.resizeNonZeros(w);  // fewer than reserved: the storage stays
  cols_ = nullptr;
  vals_ = nullptr;
}

}  // namespace isph::linalg
