#pragma once
// The implicit (backward Euler) viscous prediction, an option beside the paper's
// explicit Eq. 4 (docs/numerics.md, "Implicit viscosity"):
//
//   (I - dt L) v* = v^n + dt F,
//
// with L the Morris (1997) viscous operator of Eq. 12,
//   (L v)_i = sum_j a_ij (v_j - v_i),
//   a_ij = -2 mu m_j r_ij . grad_i W_ij / (rho_i rho_j (|r_ij|^2 + 0.01 h^2))  (>= 0),
// which is linear in the velocities. Every fluid particle has a row; its fluid
// neighbours are unknowns, its boundary (wall and dummy) neighbours have known
// velocities (the body's, at the new time) and go to the right-hand side. Both
// velocity components share one matrix.
//
// Row i is multiplied by the mass m_i, so that its pair terms m_i a_ij =
// -2 mu m_i m_j r_ij . grad W_ij / (rho_i rho_j (...)) are symmetric in i and j for
// any masses and any operator density. The matrix
//   A_ii = m_i (1 + dt sum_j a_ij),  A_ij = -dt m_i a_ij  (j fluid),
// is then symmetric with a positive diagonal and strictly diagonally dominant
// (the boundary pairs and the m_i add to the diagonal only), hence positive definite:
// conjugate gradients with the Jacobi preconditioner (linalg::solve) applies.
#include <array>
#include <cstdint>
#include <vector>

#include "isph/core/types.hpp"
#include "isph/linalg/solver.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"

namespace isph {

template <int D>
class ImplicitViscosity {
 public:
  /// Assembles the system for the particles with fluid[i] (the unknowns, in index
  /// order): the matrix above, and the boundary part of the right-hand side,
  /// dt sum_{j boundary} m_i a_ij v_j, from the boundary velocities in v. The neighbour
  /// list must hold every neighbour of a fluid particle (boundary particles may hold
  /// fewer: their rows are not used). K is the kernel type (CubicSpline<D>, WendlandC2<D>).
  template <class K>
  void assemble(const K& kernel, Real mu, Real dt, const std::vector<Vec<D>>& x, const std::vector<Vec<D>>& v,
                const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                const std::vector<std::uint8_t>& fluid);
  /// The same from a step's pair cache (what the time step uses; periodic-aware).
  /// With `beta`, a boundary pair's coefficient is scaled by beta[k] (an extrapolated no-slip wall),
  /// and with `offset` the boundary velocity of pair k is v_j + offset[k] (the body's rigid
  /// motion correction, Simulation::wall_offset).
  void assemble(const PairCache<D>& pc, Real mu, Real dt, const std::vector<Vec<D>>& v, const std::vector<Real>& m,
                const std::vector<Real>& rho, const NeighborList& nl, const std::vector<std::uint8_t>& fluid,
                const std::vector<Real>* beta = nullptr, const std::vector<Vec<D>>* offset = nullptr);
  /// The same with a viscosity eta[i] of each fluid particle in place of mu (a
  /// generalized-Newtonian fluid, docs/numerics.md): 2 mu becomes 2 eta_ij with the harmonic
  /// mean eta_ij = 2 eta_i eta_j / (eta_i + eta_j) between fluid particles (Cleary 1998),
  /// symmetric in i and j, so the matrix keeps its symmetry and positive definiteness, and
  /// eta_i for a boundary neighbour (a wall has no viscosity of its own).
  void assemble(const PairCache<D>& pc, const std::vector<Real>& eta, Real dt, const std::vector<Vec<D>>& v,
                const std::vector<Real>& m, const std::vector<Real>& rho, const NeighborList& nl,
                const std::vector<std::uint8_t>& fluid, const std::vector<Real>* beta = nullptr,
                const std::vector<Vec<D>>* offset = nullptr);

  /// Solves the assembled system, one component after the other, for v* at the fluid
  /// particles, given rhs[i] = v^n_i + dt F_i. On entry v holds the warm start at the
  /// fluid particles; on exit v* there (other entries untouched). iterations is the sum
  /// over the components, residual the largest |b - A x| / |b|, converged both.
  linalg::SolveResult solve(const std::vector<Vec<D>>& rhs, std::vector<Vec<D>>& v, const linalg::SolverSettings& s);

  /// L v at the fluid particles from the assembled matrix and the boundary velocities of
  /// the assembly (the fluid velocities are those of v): m_i dt (L v)_i =
  /// m_i v_i - (A v)_i + boundary_i. Other entries of out are set to zero. For tests.
  void apply_operator(const std::vector<Vec<D>>& v, std::vector<Vec<D>>& out) const;

  /// R = A v - b of the assembled system at the velocities v (fluid entries; the boundary
  /// ones are the assembly's), b_r = m_r rhs_i + boundary_r: out[c rows + r] for component c
  /// of row r (sized here). The nonlinear residual of the Newton iterations
  /// (generalized_newton.cpp). Returns |b| and |(A - M) v - boundary| = dt |M L v|, the
  /// viscous term's part of the rows, the scales the residual is measured against.
  struct ResidualScales {
    Real rhs = 0.0, viscous = 0.0;
  };
  ResidualScales residual(const std::vector<Vec<D>>& rhs, const std::vector<Vec<D>>& v, linalg::Vector& out) const;

  /// Solves A x = b for one component in the row numbering (x: the warm start on entry), with
  /// the solver of solve(): the Picard matrix as the Newton iterations' preconditioner.
  linalg::SolveResult solve_rows(const linalg::Vector& b, linalg::Vector& x, const linalg::SolverSettings& s);

  [[nodiscard]] const linalg::SparseMatrix& matrix() const { return A_; }
  /// The particle of each row (the unknowns in index order).
  [[nodiscard]] const std::vector<int>& particle_of() const { return particle_of_; }
  /// The row of each particle, -1 for a particle that is not an unknown.
  [[nodiscard]] const std::vector<int>& row_of() const { return row_of_; }

 public:
  /// Exchanges two systems member by member. Eigen's SparseMatrix has no move constructor,
  /// so std::swap would copy the matrix; the Newton iterations exchange their trial system
  /// with the current one every iteration (generalized_newton.cpp).
  void swap(ImplicitViscosity& o) noexcept {
    std::swap(dt_, o.dt_);
    row_of_.swap(o.row_of_);
    particle_of_.swap(o.particle_of_);
    capacity_.swap(o.capacity_);
    mass_.swap(o.mass_);
    boundary_.swap(o.boundary_);
    std::swap(csr_, o.csr_);
    A_.swap(o.A_);
    b_.swap(o.b_);
    x_.swap(o.x_);
    std::swap(solver_, o.solver_);
  }

 private:
  /// factor(q, i, j): the geometric factor of pair q; visc(i, j): its viscosity (mu of Eq. 12).
  template <class F, class V>
  void assemble_rows(const F& factor, const V& visc, Real dt, const std::vector<Vec<D>>& v, const std::vector<Real>& m,
                     const std::vector<Real>& rho, const NeighborList& nl, const std::vector<std::uint8_t>& fluid,
                     const std::vector<Vec<D>>* offset = nullptr);

  Real dt_ = 0.0;
  std::vector<int> row_of_, particle_of_, capacity_;
  std::vector<Real> mass_;          ///< m_i per row
  std::vector<Vec<D>> boundary_;    ///< dt sum_{j boundary} m_i a_ij v_j per row
  linalg::CsrBuilder csr_;
  linalg::SparseMatrix A_;
  linalg::Vector b_, x_;  // one component at a time
  linalg::Solver solver_;  ///< keeps its work vectors from one solve to the next
};

}  // namespace isph
