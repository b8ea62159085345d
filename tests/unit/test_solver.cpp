// Unit tests of the sparse linear solvers, the multigrid preconditioner and the
// row-by-row CSR builder (include/isph/linalg/solver.hpp, amg.hpp).
#include "isph/linalg/solver.hpp"

#include "isph/linalg/amg.hpp"

#include <algorithm>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <random>
#include <string>
#include <vector>

namespace {

using isph::Real;
using isph::linalg::CsrBuilder;
using isph::linalg::Preconditioner;
using isph::linalg::SolverSettings;
using isph::linalg::SolverType;
using isph::linalg::SparseMatrix;
using isph::linalg::Vector;

// How poisson() writes each row into the CsrBuilder. sorted: the entries out of order and
// the diagonal in two halves, so that the builder's sorting and merging are exercised.
// as_written: the diagonal first, then the neighbours out of order, no duplicates, left
// in that order (CsrBuilder::finish_row_unsorted, as the pressure assembly leaves its rows).
enum class RowOrder { sorted, as_written };

// The 5-point Laplacian on an n x n grid with homogeneous Dirichlet conditions
// (unknowns at interior nodes only), scaled by -1 so that it is SPD:
//   4 u_ij - u_i-1,j - u_i+1,j - u_i,j-1 - u_i,j+1.
SparseMatrix poisson(int n, RowOrder order = RowOrder::sorted) {
  const int N = n * n;
  const bool sorted = order == RowOrder::sorted;
  CsrBuilder b;
  SparseMatrix A;
  b.reset(std::vector<int>(static_cast<std::size_t>(N), 6), N, A);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int r = j * n + i;
      int k = 0;
      auto put = [&](int col, Real val) {
        b.cols(r)[k] = col;
        b.vals(r)[k] = val;
        ++k;
      };
      if (!sorted) put(r, 4.0);
      if (i + 1 < n) put(r + 1, -1.0);
      if (sorted) put(r, 2.0);
      if (j > 0) put(r - n, -1.0);
      if (i > 0) put(r - 1, -1.0);
      if (j + 1 < n) put(r + n, -1.0);
      if (sorted) {
        put(r, 2.0);
        b.finish_row(r, k);
      } else {
        b.finish_row_unsorted(r, k);
      }
    }
  b.build(A);
  return A;
}

// Extreme eigenvalues of the 5-point Laplacian: 4 -+ 4 cos(pi/(n+1)).
Real poisson_condition(int n) {
  const Real c = std::cos(isph::pi / (n + 1));
  return (4.0 + 4.0 * c) / (4.0 - 4.0 * c);
}

Vector smooth_solution(int n) {
  Vector x(n * n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Real X = (i + 1.0) / (n + 1), Y = (j + 1.0) / (n + 1);
      x[j * n + i] = std::sin(3.0 * X) * std::cos(2.0 * Y) + X * Y + 0.3;
    }
  return x;
}

// A long row (the Shell sort's wide gaps) in a scrambled order with duplicates: the
// same row as its sorted, merged reference.
TEST(CsrBuilderTest, SortsALongScrambledRow) {
  const int n = 150, ncols = 60;
  CsrBuilder b;
  SparseMatrix A;
  b.reset({n}, ncols, A);
  std::vector<Real> expect(ncols, 0.0);
  for (int k = 0; k < n; ++k) {
    const int col = (k * 37 + 11) % ncols;  // every column two or three times, scrambled
    const Real val = 0.5 + k;
    b.cols(0)[k] = col;
    b.vals(0)[k] = val;
    expect[static_cast<std::size_t>(col)] += val;
  }
  b.finish_row(0, n);
  b.build(A);
  ASSERT_EQ(A.nonZeros(), ncols);
  for (int k = 0; k < ncols; ++k) {
    EXPECT_EQ(A.innerIndexPtr()[k], k);
    EXPECT_DOUBLE_EQ(A.valuePtr()[k], expect[static_cast<std::size_t>(k)]);
  }
}

TEST(CsrBuilderTest, SortsRowsAndMergesDuplicates) {
  CsrBuilder b;
  SparseMatrix A;
  b.reset({5, 3, 4, 2}, 5, A);
  {  // row 0: unsorted with two duplicated columns
    const int cols[] = {3, 1, 3, 0, 1};
    const Real vals[] = {1.0, 2.0, 3.0, 4.0, 5.0};
    for (int k = 0; k < 5; ++k) {
      b.cols(0)[k] = cols[k];
      b.vals(0)[k] = vals[k];
    }
    b.finish_row(0, 5);
  }
  {  // row 1: uses only 2 of its 3 slots, reverse order
    b.cols(1)[0] = 4;
    b.vals(1)[0] = -1.0;
    b.cols(1)[1] = 2;
    b.vals(1)[1] = 0.5;
    b.finish_row(1, 2);
  }
  b.finish_row(2, 0);  // row 2: empty
  {  // row 3: one column, twice
    b.cols(3)[0] = 2;
    b.vals(3)[0] = 1.25;
    b.cols(3)[1] = 2;
    b.vals(3)[1] = 0.75;
    b.finish_row(3, 2);
  }
  b.build(A);
  ASSERT_EQ(A.rows(), 4);
  ASSERT_EQ(A.cols(), 5);
  ASSERT_EQ(A.nonZeros(), 3 + 2 + 0 + 1);
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const std::vector<int> expect_outer{0, 3, 5, 5, 6};
  for (int i = 0; i <= 4; ++i) EXPECT_EQ(outer[i], expect_outer[i]) << "row start " << i;
  const std::vector<int> expect_inner{0, 1, 3, 2, 4, 2};
  for (int k = 0; k < 6; ++k) EXPECT_EQ(inner[k], expect_inner[k]) << "entry " << k;
  // Sums of a few small dyadic numbers are exact in binary; 1e-15 only guards the
  // comparison itself.
  EXPECT_NEAR(A.coeff(0, 0), 4.0, 1e-15);
  EXPECT_NEAR(A.coeff(0, 1), 7.0, 1e-15);
  EXPECT_NEAR(A.coeff(0, 3), 4.0, 1e-15);
  EXPECT_NEAR(A.coeff(1, 2), 0.5, 1e-15);
  EXPECT_NEAR(A.coeff(1, 4), -1.0, 1e-15);
  EXPECT_NEAR(A.coeff(3, 2), 2.0, 1e-15);
  EXPECT_NEAR(A.coeff(2, 0), 0.0, 1e-15);
  // The builder's matrix is a valid compressed Eigen matrix: a product works.
  Vector x = Vector::LinSpaced(5, 1.0, 5.0);
  const Vector y = A * x;
  EXPECT_NEAR(y[0], 4.0 * 1 + 7.0 * 2 + 4.0 * 4, 1e-13);
  EXPECT_NEAR(y[1], 0.5 * 3 - 1.0 * 5, 1e-13);
  EXPECT_NEAR(y[2], 0.0, 1e-13);
  EXPECT_NEAR(y[3], 2.0 * 3, 1e-13);
}

TEST(CsrBuilderTest, ReassemblesInTheMatrixOwnStorage) {
  // A matrix assembled again and again, as the pressure system is every step: the rows
  // are built in the matrix's storage and closed up in place. A second matrix that fits
  // the storage keeps it (no new allocation); one that does not gets new storage with room
  // to spare. Every entry lands where a dense reference puts it, whatever the rows' moves.
  CsrBuilder b;
  SparseMatrix A;
  auto assemble = [&](int rows, int cols, unsigned seed) {
    std::mt19937 gen(seed);
    std::uniform_int_distribution<int> cap_of(0, 9), col_of(0, cols - 1);
    std::vector<int> cap(static_cast<std::size_t>(rows));
    for (auto& c : cap) c = cap_of(gen);
    b.reset(cap, cols, A);
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(rows, cols);
    for (int r = 0; r < rows; ++r) {
      const int len = cap[static_cast<std::size_t>(r)] == 0 ? 0 : 1 + cap_of(gen) % cap[static_cast<std::size_t>(r)];
      for (int k = 0; k < len; ++k) {
        const int c = col_of(gen);
        const Real v = 0.25 * (r + 1) + 0.5 * k;
        b.cols(r)[k] = c;
        b.vals(r)[k] = v;
        dense(r, c) += v;
      }
      b.finish_row(r, len);
    }
    b.build(A);
    EXPECT_EQ(A.rows(), rows);
    EXPECT_EQ(A.cols(), cols);
    EXPECT_TRUE(A.isCompressed());
    EXPECT_EQ((Eigen::MatrixXd(A) - dense).norm(), 0.0);
  };
  assemble(200, 50, 1);
  const Real* first = A.valuePtr();
  const auto room = A.data().allocatedSize();
  assemble(150, 40, 2);  // fits: the same storage
  EXPECT_EQ(A.valuePtr(), first);
  EXPECT_EQ(A.data().allocatedSize(), room);
  assemble(600, 80, 3);  // does not fit: new storage, with an eighth to spare
  EXPECT_GE(A.data().allocatedSize(), room);
  assemble(100, 30, 4);
  EXPECT_EQ(Eigen::MatrixXd(A).rows(), 100);
}

TEST(CsrBuilderTest, PoissonMatrixStructure) {
  const int n = 6;
  const SparseMatrix A = poisson(n);
  ASSERT_EQ(A.rows(), n * n);
  // nnz: n^2 diagonals + 4 n (n - 1) off-diagonals.
  EXPECT_EQ(A.nonZeros(), n * n + 4 * n * (n - 1));
  for (int r = 0; r < A.rows(); ++r) {
    for (int k = A.outerIndexPtr()[r] + 1; k < A.outerIndexPtr()[r + 1]; ++k)
      EXPECT_LT(A.innerIndexPtr()[k - 1], A.innerIndexPtr()[k]) << "row " << r << " not strictly sorted";
    EXPECT_NEAR(A.coeff(r, r), 4.0, 1e-15);  // 2 + 2 merged
  }
  const SparseMatrix At = SparseMatrix(A.transpose());
  EXPECT_NEAR((A - At).norm(), 0.0, 1e-15);
}

struct SolverCase {
  SolverType type;
  Preconditioner preconditioner;
  const char* name;
};

void PrintTo(const SolverCase& c, std::ostream* os) { *os << c.name; }

class SolverTest : public ::testing::TestWithParam<SolverCase> {
 protected:
  /// The parameter's solver and preconditioner with this tolerance and iteration limit.
  static SolverSettings settings(Real tolerance = SolverSettings{}.tolerance,
                                 int max_iterations = SolverSettings{}.max_iterations) {
    SolverSettings s;
    s.type = GetParam().type;
    s.preconditioner = GetParam().preconditioner;
    s.tolerance = tolerance;
    s.max_iterations = max_iterations;
    return s;
  }
};

TEST_P(SolverTest, SolvesPoissonToTolerance) {
  const int n = 30;
  const SparseMatrix A = poisson(n);
  const Vector xs = smooth_solution(n);
  const Vector b = A * xs;
  for (const Real tol : {1e-6, 1e-10}) {
    const SolverSettings s = settings(tol, 5000);
    Vector x = Vector::Zero(b.size());
    const auto r = isph::linalg::solve(A, b, x, s);
    const Real true_res = (b - A * x).norm() / b.norm();
    const Real err = (x - xs).norm() / xs.norm();
    std::printf("[ solver   ] %s tol=%g: %d iterations, residual %.3e, error %.3e\n", GetParam().name, tol,
                r.iterations, r.residual, err);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.residual, tol);
    EXPECT_GT(r.iterations, 0);
    // The reported residual is the true one of the returned x.
    EXPECT_NEAR(r.residual, true_res, 1e-3 * true_res + 1e-16);
    // |x - x*| / |x*| <= cond(A) |b - A x| / |b| (an analytic bound; cond = 392 for n = 30).
    EXPECT_LE(err, poisson_condition(n) * r.residual * (1.0 + 1e-6));
    EXPECT_LT(err, poisson_condition(n) * tol);
  }
}

// Column order is not part of the matrix: each solver (and the multigrid set-up) gives
// the sorted matrix's solution, to its tolerance, from the unsorted one.
TEST_P(SolverTest, UnsortedRowsGiveTheSortedMatrixSolution) {
  const int n = 30;
  const SparseMatrix A = poisson(n);
  const SparseMatrix U = poisson(n, RowOrder::as_written);
  bool out_of_order = false;  // the rows of U really are not sorted
  for (int r = 0; r < U.outerSize(); ++r)
    for (int k = U.outerIndexPtr()[r] + 1; k < U.outerIndexPtr()[r + 1]; ++k)
      out_of_order = out_of_order || U.innerIndexPtr()[k - 1] > U.innerIndexPtr()[k];
  ASSERT_TRUE(out_of_order);
  // Compared densely: Eigen's sparse-sparse expressions (A - U) assume sorted rows and
  // must not be used on such a matrix.
  EXPECT_EQ(Eigen::MatrixXd(A), Eigen::MatrixXd(U));
  const Vector xs = smooth_solution(n);
  const Vector b = A * xs;
  const SolverSettings s = settings(1e-10, 5000);
  Vector xa = Vector::Zero(b.size()), xu = Vector::Zero(b.size());
  const auto ra = isph::linalg::solve(A, b, xa, s);
  const auto ru = isph::linalg::solve(U, b, xu, s);
  EXPECT_TRUE(ra.converged);
  EXPECT_TRUE(ru.converged);
  EXPECT_LE(ru.residual, s.tolerance);
  // Both solve A x = b to 1e-10; they differ by at most what the bound allows each.
  EXPECT_LT((xu - xa).norm() / xs.norm(), 2.0 * poisson_condition(n) * s.tolerance);
}

TEST_P(SolverTest, WarmStartAtSolutionNeedsNoIterations) {
  const int n = 20;
  const SparseMatrix A = poisson(n);
  const Vector xs = smooth_solution(n);
  const Vector b = A * xs;
  const SolverSettings s = settings(1e-8);
  Vector x = xs;
  const auto r = isph::linalg::solve(A, b, x, s);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  // x* is exact up to the round-off of b = A x*: relative ~1e-16 per entry.
  EXPECT_LT((x - xs).norm() / xs.norm(), 1e-12);
}

TEST_P(SolverTest, ZeroRightHandSideGivesZero) {
  const SparseMatrix A = poisson(10);
  const Vector b = Vector::Zero(100);
  const SolverSettings s = settings();
  Vector x = Vector::Constant(100, 3.5);  // a non-zero warm start must be discarded
  const auto r = isph::linalg::solve(A, b, x, s);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_NEAR(r.residual, 0.0, 1e-300);
  EXPECT_NEAR(x.norm(), 0.0, 1e-300);  // set to zero, not computed
  // A wrongly sized warm start is replaced.
  Vector y(3);
  y.setOnes();
  const auto r2 = isph::linalg::solve(A, b, y, s);
  EXPECT_TRUE(r2.converged);
  ASSERT_EQ(y.size(), 100);
  EXPECT_NEAR(y.norm(), 0.0, 1e-300);
}

TEST_P(SolverTest, NonConvergingSolveIsReported) {
  // 60 x 60 Poisson (cond ~ 1500) to 1e-12 in one iteration: impossible, since one
  // Krylov step reduces the residual by far less than 1e12 (measured after one
  // iteration: 0.30 for BiCGSTAB, 0.51 for CG, 0.028 and 0.13 with AMG).
  const int n = 60;
  const SparseMatrix A = poisson(n);
  const Vector b = A * smooth_solution(n);
  const SolverSettings s = settings(1e-12, 1);
  Vector x = Vector::Zero(b.size());
  const auto r = isph::linalg::solve(A, b, x, s);
  std::printf("[ solver   ] %s max_iterations=1: %d iterations, residual %.3e, converged %d\n", GetParam().name,
              r.iterations, r.residual, static_cast<int>(r.converged));
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.iterations, 1);
  EXPECT_GT(r.residual, s.tolerance);
  EXPECT_TRUE(x.allFinite());
  EXPECT_NEAR(r.residual, (b - A * x).norm() / b.norm(), 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Krylov, SolverTest,
                         ::testing::Values(SolverCase{SolverType::bicgstab, Preconditioner::jacobi, "bicgstab"},
                                           SolverCase{SolverType::eigen_bicgstab, Preconditioner::jacobi, "eigen_bicgstab"},
                                           SolverCase{SolverType::cg, Preconditioner::jacobi, "cg"},
                                           SolverCase{SolverType::eigen_cg, Preconditioner::jacobi, "eigen_cg"},
                                           SolverCase{SolverType::bicgstab, Preconditioner::amg, "bicgstab_amg"},
                                           SolverCase{SolverType::cg, Preconditioner::amg, "cg_amg"}),
                         [](const ::testing::TestParamInfo<SolverCase>& i) { return std::string(i.param.name); });

// Upwind convection + diffusion on an n x n grid: non-symmetric and diagonally dominant, as
// the pressure Poisson matrix with wall rows is. With `scaled_rows` each row is multiplied
// by its own factor in [0.5, 1.5], so that the Jacobi scaling matters.
SparseMatrix convection_diffusion(int n, bool scaled_rows = true) {
  const int N = n * n;
  CsrBuilder b;
  SparseMatrix A;
  b.reset(std::vector<int>(static_cast<std::size_t>(N), 5), N, A);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int r = j * n + i;
      int k = 0;
      auto put = [&](int col, Real val) {
        b.cols(r)[k] = col;
        b.vals(r)[k] = val;
        ++k;
      };
      const Real c = scaled_rows ? 1.0 + 0.5 * std::sin(0.37 * r) : 1.0;  // the row's scale
      put(r, c * (4.0 + 1.5));
      if (i > 0) put(r - 1, c * (-1.0 - 1.5));  // upwind in +x
      if (i + 1 < n) put(r + 1, -c);
      if (j > 0) put(r - n, -c);
      if (j + 1 < n) put(r + n, -c);
      b.finish_row(r, k);
    }
  b.build(A);
  return A;
}

TEST(SolverNonSymmetric, BicgstabSolvesConvectionDiffusion) {
  // A non-symmetric system, as the pressure Poisson matrix with wall rows is: BiCGSTAB
  // must solve it.
  const int n = 25, N = n * n;
  const SparseMatrix A = convection_diffusion(n, false);
  ASSERT_GT((A - SparseMatrix(A.transpose())).norm(), 1.0);  // really non-symmetric
  std::mt19937 gen(3);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  Vector xs(N);
  for (int i = 0; i < N; ++i) xs[i] = u(gen);
  const Vector rhs = A * xs;
  for (const auto pc : {Preconditioner::jacobi, Preconditioner::amg}) {
    SolverSettings s;
    s.type = SolverType::bicgstab;
    s.preconditioner = pc;
    s.tolerance = 1e-10;
    Vector x = Vector::Zero(N);
    const auto r = isph::linalg::solve(A, rhs, x, s);
    const char* name = pc == Preconditioner::amg ? "amg" : "jacobi";
    std::printf("[ solver   ] bicgstab %s, convection-diffusion: %d iterations\n", name, r.iterations);
    EXPECT_TRUE(r.converged) << name;
    EXPECT_LE(r.residual, s.tolerance) << name;
    // |x - x*| / |x*| <= cond_2(A) * residual; cond_2(A) = 100.2 for this matrix
    // (measured once with a dense SVD), so 1e3 * 1e-10 = 1e-7 bounds it with margin 10.
    EXPECT_LT((x - xs).norm() / xs.norm(), 1e-7) << name;
  }
}

// Conjugate gradients from zero on the n x n Poisson problem to |b - A x| / |b| <= tol.
isph::linalg::SolveResult poisson_cg(int n, Preconditioner pc, Real tol, Real* error) {
  const SparseMatrix A = poisson(n);
  const Vector xs = smooth_solution(n);
  const Vector b = A * xs;
  SolverSettings s;
  s.type = SolverType::cg;
  s.preconditioner = pc;
  s.tolerance = tol;
  s.max_iterations = 10000;
  Vector x = Vector::Zero(b.size());
  const auto r = isph::linalg::solve(A, b, x, s);
  *error = (x - xs).norm() / xs.norm();
  return r;
}

TEST(AmgSolver, CgNeedsFarFewerIterationsThanJacobi) {
  // 10,000 unknowns, cond(A) = 4134. CG's bound is sqrt(cond)/2 ln(2/tol) = 614
  // iterations for tol = 1e-8 (the diagonal is constant, so Jacobi is plain CG); a
  // V-cycle makes the preconditioned operator's condition number O(1), independent of n.
  const int n = 100;
  const Real tol = 1e-8;
  Real err_j = 0.0, err_a = 0.0;
  const auto jac = poisson_cg(n, Preconditioner::jacobi, tol, &err_j);
  const auto amg = poisson_cg(n, Preconditioner::amg, tol, &err_a);
  std::printf("[ solver   ] cg on %d x %d Poisson to %g: jacobi %d iterations, amg %d\n", n, n, tol, jac.iterations,
              amg.iterations);
  ASSERT_TRUE(jac.converged);
  ASSERT_TRUE(amg.converged);
  EXPECT_LE(amg.residual, tol);
  EXPECT_LE(err_a, poisson_condition(n) * amg.residual * (1.0 + 1e-6));
  EXPECT_GT(amg.iterations, 0);
  EXPECT_LT(10 * amg.iterations, jac.iterations);
}

TEST(AmgSolver, CgIterationsStayFlatAsTheGridGrows) {
  // Issue #5's criterion, on the model problem: with multigrid the iteration count on
  // 64 times the unknowns (32^2 -> 256^2, cond 441 -> 26,768) stays within twice that of
  // the small grid; Jacobi-CG's grows with sqrt(cond), about 8 times.
  const Real tol = 1e-8;
  Real err_small = 0.0, err_large = 0.0;
  const auto small = poisson_cg(32, Preconditioner::amg, tol, &err_small);
  const auto large = poisson_cg(256, Preconditioner::amg, tol, &err_large);
  std::printf("[ solver   ] amg-cg to %g: %d iterations on 32^2, %d on 256^2\n", tol, small.iterations,
              large.iterations);
  ASSERT_TRUE(small.converged);
  ASSERT_TRUE(large.converged);
  EXPECT_LE(large.residual, tol);
  EXPECT_LE(err_large, poisson_condition(256) * large.residual * (1.0 + 1e-6));
  EXPECT_LE(large.iterations, 2 * small.iterations);
}

TEST(AmgSolver, WarmStartImprovesOnTheLastSolution) {
  // The pressure solve starts from the last step's pressure: from a guess near the
  // solution AMG-CG must need fewer iterations than from zero, and still reach tol.
  const int n = 64;
  const SparseMatrix A = poisson(n);
  const Vector xs = smooth_solution(n);
  const Vector b = A * xs;
  SolverSettings s;
  s.type = SolverType::cg;
  s.preconditioner = Preconditioner::amg;
  s.tolerance = 1e-10;
  Vector cold = Vector::Zero(b.size());
  const auto rc = isph::linalg::solve(A, b, cold, s);
  Vector warm = xs;
  for (Eigen::Index i = 0; i < warm.size(); ++i) warm[i] *= 1.0 + 1e-4 * std::sin(0.37 * static_cast<Real>(i));
  const auto rw = isph::linalg::solve(A, b, warm, s);
  EXPECT_TRUE(rc.converged);
  EXPECT_TRUE(rw.converged);
  EXPECT_LE(rw.residual, s.tolerance);
  EXPECT_LT(rw.iterations, rc.iterations);
}

// A system as a particle method's pressure solve sees it from step to step: the n x n
// grid's 5-point operator (-div(c grad u), Dirichlet outside the grid) on the nodes that
// are not in a "surface" strip of the given depth at the top (those are u = 0, dropped
// from the system, as free-surface particles are), with the conductivity c = 1 + bump,
// rows numbered in a shuffled order (the unknowns' numbering changes every step) and
// `place` mapping each row to its grid node: the RowSpace of the grid's numbering.
struct GridSystem {
  SparseMatrix A;
  Vector b;
  std::vector<int> place;
};

GridSystem grid_system(int n, int surface_rows, Real bump, Real anisotropy, unsigned seed) {
  std::vector<int> row_of(static_cast<std::size_t>(n * n), -1);
  std::vector<int> nodes;
  for (int j = 0; j < n - surface_rows; ++j)
    for (int i = 0; i < n; ++i) nodes.push_back(j * n + i);
  std::mt19937 gen(seed);
  std::shuffle(nodes.begin(), nodes.end(), gen);
  GridSystem g;
  g.place = nodes;
  for (std::size_t r = 0; r < nodes.size(); ++r) row_of[static_cast<std::size_t>(nodes[r])] = static_cast<int>(r);
  auto c = [&](Real X, Real Y) { return 1.0 + bump * std::sin(4.0 * X + 1.0) * std::cos(3.0 * Y); };
  CsrBuilder bld;
  const int m = static_cast<int>(nodes.size());
  bld.reset(std::vector<int>(static_cast<std::size_t>(m), 5), m, g.A);
  g.b.resize(m);
  for (int r = 0; r < m; ++r) {
    const int node = nodes[static_cast<std::size_t>(r)], i = node % n, j = node / n;
    const Real X = (i + 1.0) / (n + 1), Y = (j + 1.0) / (n + 1), hh = 1.0 / (n + 1);
    int k = 0;
    Real diag = 0.0;
    // Face conductivities at the midpoints; the y faces weighted by the anisotropy.
    const Real faces[4][3] = {{-1, 0, c(X - hh / 2, Y)}, {1, 0, c(X + hh / 2, Y)},
                              {0, -1, anisotropy * c(X, Y - hh / 2)}, {0, 1, anisotropy * c(X, Y + hh / 2)}};
    for (const auto& f : faces) {
      diag += f[2];
      const int ii = i + static_cast<int>(f[0]), jj = j + static_cast<int>(f[1]);
      if (ii < 0 || ii >= n || jj < 0 || jj >= n) continue;  // Dirichlet outside the grid
      const int col = row_of[static_cast<std::size_t>(jj * n + ii)];
      if (col < 0) continue;  // a surface node: u = 0
      bld.cols(r)[k] = col;
      bld.vals(r)[k] = -f[2];
      ++k;
    }
    bld.cols(r)[k] = r;
    bld.vals(r)[k] = diag;
    bld.finish_row_unsorted(r, k + 1);
    g.b[r] = std::sin(5.0 * X) * Y + 0.5;
  }
  bld.build(g.A);
  return g;
}

SolverSettings kept_amg_settings(int interval) {
  SolverSettings s;
  s.type = SolverType::cg;
  s.preconditioner = Preconditioner::amg;
  s.tolerance = 1e-8;
  s.amg_setup_interval = interval;
  return s;
}

TEST(AmgSolver, AKeptHierarchyPreconditionsTheNextSystems) {
  // Six systems whose rows, numbering and coefficients change as a pressure system's do
  // from step to step. With a set-up interval of 10 the first set-up serves all six; each
  // solve reaches the tolerance on its own system, and its solution is the one a solve
  // with a set-up of its own gives, within what the tolerance allows.
  const int n = 48, N = n * n;
  isph::linalg::AmgSolver kept, fresh;
  const SolverSettings s = kept_amg_settings(10);
  const SolverSettings every = kept_amg_settings(1);
  int fresh_iterations = 0;
  for (int step = 0; step < 6; ++step) {
    const GridSystem g = grid_system(n, 2 + step % 3, 0.1 * step, 1.0, 11U + static_cast<unsigned>(step));
    const isph::linalg::RowSpace space{&g.place, N, 7};
    Vector x = Vector::Zero(g.b.size());
    const auto r = kept.solve(g.A, g.b, x, s, &space);
    Vector y = Vector::Zero(g.b.size());
    const auto q = fresh.solve(g.A, g.b, y, every, &space);
    std::printf("[ solver   ] kept hierarchy, system %d: %d iterations (own set-up: %d)\n", step, r.iterations,
                q.iterations);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.residual, s.tolerance);
    EXPECT_EQ(r.setups, step == 0 ? 1 : 0);
    if (step == 0) fresh_iterations = r.iterations;
    EXPECT_LE(r.iterations, 2 * fresh_iterations + 2);
    // Both residuals are below 1e-8 |b|; the smallest eigenvalue of A is above 0.5 h^2
    // pi^2 (the Dirichlet Laplacian's with c >= 0.5), so |x - y| <= 2e-8 |b| / lambda_min.
    const Real hh = 1.0 / (n + 1), lambda_min = 0.5 * hh * hh * isph::pi * isph::pi;
    EXPECT_LE((x - y).norm(), 2e-8 * g.b.norm() / lambda_min);
  }
  EXPECT_EQ(kept.setups(), 1);
  EXPECT_EQ(fresh.setups(), 6);  // interval 1: a set-up for every solve
}

TEST(AmgSolver, ARenumberedSpaceOrAnIntervalSpentSetsUpAnew) {
  const int n = 32, N = n * n;
  isph::linalg::AmgSolver amg;
  const SolverSettings s = kept_amg_settings(3);
  const GridSystem g = grid_system(n, 2, 0.0, 1.0, 5U);
  std::uint64_t numbering = 1;
  std::vector<int> setups;
  for (int step = 0; step < 5; ++step) {
    if (step == 4) ++numbering;  // the particles were renumbered: the hierarchy is of the old numbering
    const isph::linalg::RowSpace space{&g.place, N, numbering};
    Vector x = Vector::Zero(g.b.size());
    const auto r = amg.solve(g.A, g.b, x, s, &space);
    EXPECT_TRUE(r.converged);
    setups.push_back(r.setups);
  }
  // Solves 0-2 share a set-up (interval 3), solve 3 makes the next, solve 4 one for the
  // new numbering.
  EXPECT_EQ(setups, (std::vector<int>{1, 0, 0, 1, 1}));
  // Without a space nothing is kept.
  Vector x = Vector::Zero(g.b.size());
  EXPECT_EQ(amg.solve(g.A, g.b, x, s).setups, 1);
  x.setZero();
  EXPECT_EQ(amg.solve(g.A, g.b, x, s).setups, 1);
}

TEST(AmgSolver, ASystemTheKeptHierarchyCannotCarryIsSolvedWithItsOwn) {
  // The hierarchy of an isotropic system preconditions a strongly anisotropic one badly
  // (its coarse grids do not follow the strong direction). Within an iteration limit that
  // a solve with its own set-up meets and one with the kept hierarchy does not, the solve
  // is repeated from its start with a set-up of its own, and converges.
  const int n = 48, N = n * n;
  SolverSettings s = kept_amg_settings(10);
  const GridSystem iso = grid_system(n, 2, 0.0, 1.0, 3U);
  const GridSystem aniso = grid_system(n, 2, 0.0, 1e-3, 4U);
  // The iterations each needs with a set-up of its own, and the anisotropic one with the
  // isotropic hierarchy (no limit).
  int own = 0, carried = 0;
  {
    const isph::linalg::RowSpace si{&iso.place, N, 0}, sa{&aniso.place, N, 0};
    isph::linalg::AmgSolver a;
    Vector x = Vector::Zero(aniso.b.size());
    own = a.solve(aniso.A, aniso.b, x, s, &sa).iterations;
    isph::linalg::AmgSolver b;
    Vector y = Vector::Zero(iso.b.size());
    ASSERT_TRUE(b.solve(iso.A, iso.b, y, s, &si).converged);
    Vector z = Vector::Zero(aniso.b.size());
    const auto r = b.solve(aniso.A, aniso.b, z, s, &sa);
    ASSERT_EQ(r.setups, 0);
    carried = r.iterations;
    // It converged, with more than twice the iterations (plus two) of the solve after the
    // set-up: the hierarchy is stale, and the next solve sets up anew.
    ASSERT_TRUE(r.converged);
    Vector w = Vector::Zero(iso.b.size());
    EXPECT_EQ(b.solve(iso.A, iso.b, w, s, &si).setups, 1);
  }
  std::printf("[ solver   ] anisotropic system: %d iterations with its own set-up, %d with the isotropic one\n",
              own, carried);
  ASSERT_LT(own + 2, carried);
  s.max_iterations = own + 1;
  isph::linalg::AmgSolver amg;
  const isph::linalg::RowSpace si{&iso.place, N, 0}, sa{&aniso.place, N, 0};
  Vector y = Vector::Zero(iso.b.size());
  ASSERT_TRUE(amg.solve(iso.A, iso.b, y, s, &si).converged);
  Vector z = Vector::Zero(aniso.b.size());
  const auto r = amg.solve(aniso.A, aniso.b, z, s, &sa);
  EXPECT_EQ(r.setups, 1);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.residual, s.tolerance);
  EXPECT_EQ(r.iterations, s.max_iterations + own);  // the failed try's iterations count too
  EXPECT_EQ(amg.setups(), 2);
}

// Solves with a fresh Own solver on 1, 2 and 3 threads: the same iterate bit for bit and the
// same iteration count (dot products are summed per fixed block of rows, in block order).
template <class Own>
void expect_same_result_for_any_thread_count(const SparseMatrix& A, const Vector& rhs, const SolverSettings& s) {
  std::vector<Vector> xs;
  std::vector<int> its;
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    Vector x = Vector::Zero(rhs.size());
    Own solver;
    const auto r = solver.solve(A, rhs, x, s);
    EXPECT_TRUE(r.converged);
    xs.push_back(x);
    its.push_back(r.iterations);
  }
  omp_set_num_threads(saved);
  for (std::size_t k = 1; k < xs.size(); ++k) {
    EXPECT_EQ(its[k], its[0]);
    EXPECT_EQ((xs[k] - xs[0]).cwiseAbs().maxCoeff(), 0.0) << "threads " << k + 1;
  }
}

// The work vectors an Own solver keeps between solves (sized for a larger system first) do
// not leak into the next solve: the same result as a fresh solver.
template <class Own, class Make>
void expect_reused_workspace_is_clean(const Make& make_matrix, const SolverSettings& s) {
  Own solver;
  const SparseMatrix big = make_matrix(40);
  Vector xb = Vector::Zero(big.rows());
  solver.solve(big, big * smooth_solution(40), xb, s);
  const SparseMatrix A = make_matrix(20);
  const Vector rhs = A * smooth_solution(20);
  Vector x1 = Vector::Zero(rhs.size()), x2 = Vector::Zero(rhs.size());
  const auto r1 = solver.solve(A, rhs, x1, s);
  Own fresh;
  const auto r2 = fresh.solve(A, rhs, x2, s);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_EQ((x1 - x2).cwiseAbs().maxCoeff(), 0.0);
}

// The own solver `own` runs the recurrence of Eigen's `eigen` (Jacobi preconditioning,
// the same stopping test), so the two stop after the same number of iterations and agree to
// far better than the tolerance; they differ only in the order of the sums (round-off,
// amplified by at most a few tens of iterations).
void expect_follows_eigen(const SparseMatrix& A, SolverType own_type, SolverType eigen_type, unsigned seed) {
  ASSERT_GE(A.rows(), isph::linalg::BicgstabJacobi::parallel_min_rows);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(-1.0, 1.0);
  Vector rhs(A.rows());
  for (Eigen::Index i = 0; i < rhs.size(); ++i) rhs[i] = u(gen);
  for (const Real tol : {1e-3, 1e-8}) {
    SolverSettings s;
    s.tolerance = tol;
    s.type = own_type;
    Vector x_own = Vector::Zero(rhs.size());
    const auto own = isph::linalg::solve(A, rhs, x_own, s);
    s.type = eigen_type;
    Vector x_eigen = Vector::Zero(rhs.size());
    const auto eig = isph::linalg::solve(A, rhs, x_eigen, s);
    std::printf("[ solver   ] tol=%g: own %d iterations (residual %.3e), Eigen %d (%.3e)\n", tol, own.iterations,
                own.residual, eig.iterations, eig.residual);
    EXPECT_TRUE(own.converged);
    EXPECT_TRUE(eig.converged);
    EXPECT_EQ(own.iterations, eig.iterations);
    EXPECT_LT((x_own - x_eigen).norm() / x_eigen.norm(), 1e-9);
  }
}

TEST(OwnBicgstab, FollowsEigensRecurrence) {
  expect_follows_eigen(convection_diffusion(50), SolverType::bicgstab, SolverType::eigen_bicgstab, 11);
}

TEST(OwnBicgstab, SameResultForAnyThreadCount) {
  const SparseMatrix A = convection_diffusion(60);
  SolverSettings s;
  s.tolerance = 1e-6;
  expect_same_result_for_any_thread_count<isph::linalg::BicgstabJacobi>(A, A * smooth_solution(60), s);
}

TEST(OwnBicgstab, ReusedWorkspaceGivesTheSameResult) {
  SolverSettings s;
  s.tolerance = 1e-8;
  expect_reused_workspace_is_clean<isph::linalg::BicgstabJacobi>([](int n) { return convection_diffusion(n); }, s);
}

// The Poisson matrix with each row and column scaled by its own factor in [0.5, 1.5]: still
// symmetric positive definite, and the Jacobi scaling matters.
SparseMatrix scaled_poisson(int n) {
  const SparseMatrix P = poisson(n);
  std::mt19937 gen(5);
  std::uniform_real_distribution<Real> u(0.5, 1.5);
  Vector d(P.rows());
  for (Eigen::Index i = 0; i < d.size(); ++i) d[i] = u(gen);
  SparseMatrix A = d.asDiagonal() * P * d.asDiagonal();
  A.makeCompressed();
  return A;
}

TEST(OwnCg, FollowsEigensRecurrence) {
  expect_follows_eigen(scaled_poisson(50), SolverType::cg, SolverType::eigen_cg, 13);
}

TEST(OwnCg, SameResultForAnyThreadCount) {
  const SparseMatrix A = scaled_poisson(60);
  SolverSettings s;
  s.type = SolverType::cg;
  s.tolerance = 1e-8;
  expect_same_result_for_any_thread_count<isph::linalg::CgJacobi>(A, A * smooth_solution(60), s);
}

TEST(OwnCg, ReusedWorkspaceGivesTheSameResult) {
  SolverSettings s;
  s.type = SolverType::cg;
  s.tolerance = 1e-8;
  expect_reused_workspace_is_clean<isph::linalg::CgJacobi>([](int n) { return scaled_poisson(n); }, s);
}

// A warm start that already meets the tolerance takes no iteration, as Eigen's does.
TEST(OwnCg, AWarmStartWithinTheToleranceTakesNoIteration) {
  const SparseMatrix A = scaled_poisson(30);
  const Vector exact = smooth_solution(30);
  const Vector rhs = A * exact;
  SolverSettings s;
  s.type = SolverType::cg;
  Vector x = exact;
  const auto r = isph::linalg::solve(A, rhs, x, s);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ((x - exact).cwiseAbs().maxCoeff(), 0.0);
}

TEST(SolverEmpty, EmptySystemConverges) {
  SparseMatrix A(0, 0);
  Vector b(0), x(0);
  const auto r = isph::linalg::solve(A, b, x, SolverSettings{});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
}

}  // namespace
