#pragma once
// Sparse linear systems and their iterative solvers. Nothing here knows about SPH.
// As in core/types.hpp: GCC 12's false warning in its AVX-512 intrinsics (bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Sparse>
#pragma GCC diagnostic pop
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "isph/core/types.hpp"

namespace isph::linalg {

using SparseMatrix = Eigen::SparseMatrix<Real, Eigen::RowMajor, int>;
using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

/// bicgstab: the project's BiCGSTAB (the paper's solver); eigen_bicgstab: Eigen's, the
/// same method, kept as the reference the own one is measured against; cg: the project's
/// conjugate gradients, for symmetric positive definite matrices; eigen_cg: Eigen's, its
/// reference.
enum class SolverType { bicgstab, eigen_bicgstab, cg, eigen_cg };
/// jacobi: the paper's (the diagonal); amg: one BoomerAMG V-cycle (hypre, linalg/amg.hpp).
enum class Preconditioner { jacobi, amg };

struct SolverSettings {
  SolverType type = SolverType::bicgstab;
  Preconditioner preconditioner = Preconditioner::jacobi;
  Real tolerance = 1e-3;  ///< on the normalised residual |b - A x| / |b|
  int max_iterations = 1000;
  /// With Preconditioner::amg and a RowSpace: one BoomerAMG set-up serves up to this many
  /// solves (1: a set-up for every solve). See AmgSolver.
  int amg_setup_interval = 1;
};

struct SolveResult {
  int iterations = 0;
  Real residual = 0.0;  ///< |b - A x| / |b| of the returned x
  bool converged = false;
  int setups = 0;  ///< preconditioner set-ups this solve made (AMG; 0 when it reused an earlier one)
};

/// Where the rows of a system sit in a larger numbering that stays fixed from one solve to
/// the next while the set of rows changes (a particle method's unknowns: the particles
/// minus those on the free surface). A preconditioner set up for one system stays a valid
/// one for the next in that numbering; the rows outside the system are decoupled there
/// (x = 0).
struct RowSpace {
  const std::vector<int>* place = nullptr;  ///< place[r]: the index of row r in the space (all distinct)
  int size = 0;                             ///< the size of the space
  std::uint64_t numbering = 0;              ///< changes whenever the space is renumbered
};

class AmgSolver;

/// BiCGSTAB with Jacobi preconditioning, the project's own (src/linalg/bicgstab.cpp): the
/// same recurrence and stopping test as Eigen's, in one OpenMP region with fused vector
/// updates and block-ordered dot products (the same result for any thread count). It keeps
/// its work vectors between solves, so a time loop does not allocate.
class BicgstabJacobi {
 public:
  /// Matrices with fewer rows are solved on one thread (the fork and the barriers of a
  /// parallel region cost more than they save there). The paper's case at dx = 1 mm lies
  /// above this limit, where two threads gain (docs/performance.md, "Fourth round").
  static constexpr Eigen::Index parallel_min_rows = 1024;
  SolveResult solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s);

 private:
  // Plain arrays, not Eigen vectors: an Eigen vector reallocates at every change of size,
  // and the number of unknowns changes every step.
  std::vector<Real> r_, r0_, p_, v_, s_, t_, y_, z_, dinv_;
  std::vector<Real> partial_;
};

/// Conjugate gradients with Jacobi preconditioning, the project's own (src/linalg/cg.cpp):
/// Eigen's recurrence and stopping test, parallel as BicgstabJacobi is (one region, fused
/// updates, block-ordered dot products: the same result for any thread count), one
/// matrix-vector product and three barriers an iteration, and its work vectors kept
/// between solves. For symmetric positive definite matrices.
class CgJacobi {
 public:
  SolveResult solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s);

 private:
  std::vector<Real> r_, z_, p_, q_, dinv_;
  std::vector<Real> partial_;
};

/// Solves A x = b with the solver the settings name, starting from the x passed in (a warm
/// start). The residual is recomputed from the returned x, not taken from the solver's
/// recurrence. An object keeps the solvers' work space from one solve to the next.
class Solver {
 public:
  Solver();
  ~Solver();
  /// A copy starts without a kept AMG hierarchy (the next AMG solve sets one up).
  Solver(const Solver& other);
  Solver& operator=(const Solver& other);
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;
  /// `space`, if given, lets the AMG preconditioner be kept between solves
  /// (settings.amg_setup_interval); the other solvers ignore it.
  SolveResult solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s,
                    const RowSpace* space = nullptr);

 private:
  BicgstabJacobi bicgstab_;
  CgJacobi cg_;
  std::unique_ptr<AmgSolver> amg_;  ///< made on the first AMG solve
};

/// What every solver settles before it iterates: sizes x to b (zero if it had another
/// size), and for a system without rows or with b = 0 sets x = 0 and `result` and returns
/// true; otherwise returns false.
bool settle_trivial(const SparseMatrix& A, const Vector& b, Vector& x, SolveResult& result);

/// One solve with a fresh Solver (tests and one-off solves).
SolveResult solve(const SparseMatrix& A, const Vector& b, Vector& x, const SolverSettings& s);

/// Builds a row-major matrix row by row without triplets: each row's entries are
/// written into its own slots, sorted and merged, so rows can be filled in parallel.
/// The slots are the matrix's own storage: reset() sizes it for every row's capacity,
/// build() closes the rows up in place, so a matrix assembled every step takes one copy
/// of its entries, not two (a separate scratch array and the compacted copy of it were
/// 12 bytes an entry each).
class CsrBuilder {
 public:
  /// Makes A a rows x ncols matrix (rows = capacity.size()) with room for capacity[i]
  /// entries in row i, in its storage (grown by 1/8 when it must grow, kept otherwise).
  /// A holds no matrix until build().
  void reset(const std::vector<int>& capacity, int ncols, SparseMatrix& A);
  /// Row i's slots; the caller writes up to capacity[i] (col, value) pairs.
  int* cols(int i) { return cols_ + start_[i]; }
  Real* vals(int i) { return vals_ + start_[i]; }
  /// Sorts row i by column, merges duplicates and records its length n.
  void finish_row(int i, int n);
  /// Records the length n of row i as written: for a caller whose row has no duplicate
  /// column and that needs no column order (the matrix-vector product does not).
  void finish_row_unsorted(int i, int n) { count_[i] = n; }
  /// Closes up the rows of A, the matrix of the last reset(), in place: A is then a
  /// compressed matrix of the recorded rows.
  void build(SparseMatrix& A);

 private:
  std::vector<int> start_, count_;
  int* cols_ = nullptr;  ///< A's storage between reset() and build()
  Real* vals_ = nullptr;
};

}  // namespace isph::linalg
