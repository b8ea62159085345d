// Newton's method for the implicit viscous step of a generalized-Newtonian fluid
// (viscosity.nonlinear = "newton"; include/isph/scheme/generalized_viscosity.hpp).
//
// The step's unknowns are the fluid velocities v (both components), and its equations those
// whose fixed point the Picard iterations seek, in the mass-weighted form of
// implicit_viscosity.hpp:
//
//   R(v) = A(eta(v)) v - b(v),   b(v) = M (v^n + dt t(v, eta(v)) / rho) + dt B(eta(v)) v_wall,
//
// A the matrix of (I - dt L[eta]) with rows times m_i, B its boundary pairs, t the transpose term
// (0 with viscosity.stress_transpose off). A Picard step from v_k solves A(eta_k) v = b_k, which
// is v_k - A_k^-1 R(v_k): Newton's method with J replaced by A_k. Newton takes the full
// Jacobian J = dR/dv, which differs from A_k by the derivatives of eta(gamma(v)) (for a power
// law, the tangent viscosity n eta in place of the secant eta) and of t:
//
//  - J w ~ (R(v + eps w) - R(v)) / eps, Jacobian-free (Knoll & Keyes 2004, J. Comput. Phys.
//    193:357, Eq. 11: eps = b (mean_i |u_i| + 1) / |w| with b = 1e-6, for an unknown of order
//    one); here the velocities are measured in U, the largest speed of v^n and the walls, so
//    eps = b (mean_i |v_i| + U) / |w|;
//  - J s = -R(v_k) by flexible GMRES (linalg/fgmres.hpp), right-preconditioned by the Picard
//    matrix: z = A_k^-1 q, one component after the other, by the viscous step's own conjugate
//    gradients (Jacobi or AMG, viscosity.preconditioner), stopped at the Krylov solve's own
//    relative tolerance (an inner solve that changes from one iteration to the next, which
//    the flexible variant allows);
//  - the Krylov tolerance is the forcing term of Eisenstat & Walker (1996, SIAM J. Sci.
//    Comput. 17:16), choice 2: eta_0 = 0.5, eta_k = 0.9 (|R_k| / |R_(k-1)|)^2, kept above
//    0.9 eta_(k-1)^2 where that exceeds 0.1, within [time.viscous_tolerance, 0.9];
//  - the step is taken where |R| falls enough, |R(v + lambda s)| <= (1 - 1e-4 lambda (1 - eta_k))
//    |R(v)| (Eisenstat & Walker 1994, SIAM J. Optim. 4:393), backtracking lambda = 1, 1/2, 1/4;
//    where none does, the Picard step from v_k is taken instead, so that an iteration is never
//    worse than Picard's where the Jacobian's model fails (a plug's edge, a kink of a clamp).
//
// The stopping test is Picard's: the largest relative change of a particle's viscosity
// between two iterates at most viscosity.picard_tolerance, counted only after a full step (a
// damped step changes eta by less because it moves less), and a residual no larger than the
// one Picard's last iterate leaves, |R(v)| <= time.viscous_tolerance |b| +
// viscosity.picard_tolerance |M dt L v| (an inexact Newton step may change eta by little and
// still leave a residual: for a viscosity that hardly depends on v, at once). picard_iterations counts the
// nonlinear iterations, viscous_iterations the conjugate-gradient iterations with the Picard
// matrix (the preconditioner's and a fall-back step's), residual_evaluations the residuals.
#include <algorithm>
#include <cmath>
#include <limits>

#include "isph/scheme/generalized_viscosity.hpp"
#include "isph/scheme/simulation.hpp"
#include "isph/scheme/viscosity.hpp"

namespace isph {

namespace {

/// b of Knoll & Keyes (2004), Eq. 11: a relative perturbation far above the round-off of a
/// residual and far below the scale on which eta(gamma) curves.
constexpr Real fd_relative = 1e-6;
/// Eisenstat & Walker (1996), choice 2, and its safeguards.
constexpr Real forcing_first = 0.5, forcing_gamma = 0.9, forcing_max = 0.9, forcing_safeguard = 0.1;
/// Eisenstat & Walker (1994): the sufficient decrease, and the backtracking steps.
constexpr Real decrease = 1e-4;
constexpr int line_search_trials = 3;  // lambda = 1, 1/2, 1/4
/// Krylov vectors of one GMRES cycle (each made only when the cycle reaches it).
constexpr int restart = 30;

}  // namespace

template <int D>
typename GeneralizedBackwardEuler<D>::Norms GeneralizedBackwardEuler<D>::evaluate_residual(
    const ViscousInputs<D>& in, Real dt, const std::vector<Vec<D>>& v, std::vector<Real>& gamma, std::vector<Real>& eta,
    std::vector<Gradient>& grad, std::vector<Vec<D>>& transpose, std::vector<Vec<D>>& rhs, ImplicitViscosity<D>& system,
    linalg::Vector& residual) const {
  const auto& p = in.p;
  evaluate(in, v, gamma, eta, grad, transpose);
  // The boundary velocities of the assembly are the bodies' at the new time (those of p.v,
  // as in the Picard iterations).
  system.assemble(in.pairs, eta, dt, p.v, p.m, in.rho_op, in.nl, in.is_fluid, in.beta, in.offset);
  // v^n + dt (t + a): the transpose term and the imposed pressure gradient's acceleration.
  fill_implicit_rhs<D>(in, dt, transpose_ ? &transpose : nullptr, rhs);
  const auto scales = system.residual(rhs, v, residual);
  return {residual.norm(), scales.rhs, scales.viscous};
}

template <int D>
void GeneralizedBackwardEuler<D>::iterate_newton(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& v_star,
                                                 StepReport& report) {
  const auto& p = in.p;
  const auto n = static_cast<std::int64_t>(p.size());
  report.viscous_iterations = 0;
  report.viscous_residual = 0.0;
  report.viscous_converged = true;
  report.residual_evaluations = 0;
  // The trial's boundary entries are never read (assembly and gradients take the fluid's);
  // copies of the current ones keep them zero wherever an array of it becomes the stage's.
  trial_.gamma = gamma_;
  trial_.eta = eta_;
  Real norm = evaluate_residual(in, dt, v_star, gamma_, eta_, grad_v_, transpose_acc_, rhs_, system_, residual_).residual;
  ++report.residual_evaluations;
  const std::vector<int>& rows = system_.particle_of();
  const auto nr = static_cast<Eigen::Index>(rows.size());
  Real speed = 0.0;  // U: the largest speed of v^n and the walls
  for (std::int64_t i = 0; i < n; ++i) speed = std::max(speed, p.v[i].norm());

  // The perturbed or trial velocities: v_star's, with the fluid rows moved by a * w.
  const auto moved = [&](const linalg::Vector& w, Real a) {
    trial_.v = v_star;
    for (int c = 0; c < D; ++c)
      for (Eigen::Index r = 0; r < nr; ++r) trial_.v[static_cast<std::size_t>(rows[r])][c] += a * w[c * nr + r];
  };
  const auto trial_residual = [&]() -> Norms {
    ++report.residual_evaluations;
    return evaluate_residual(in, dt, trial_.v, trial_.gamma, trial_.eta, trial_.grad, trial_.transpose, trial_.rhs,
                             trial_.system, trial_.residual);
  };

  Real forcing = forcing_first;
  Real change = std::numeric_limits<Real>::infinity();
  bool converged = false;
  int k = 0;
  while (k < max_iterations_ && !converged) {
    ++k;
    if (!(norm > 0.0)) {
      // v_k solves the step's equations exactly (a fluid at rest between walls at rest).
      change = 0.0;
      converged = true;
      break;
    }
    forcing = std::clamp(forcing, in.s.viscous_solver.tolerance, forcing_max);
    Real mean = 0.0;
    for (Eigen::Index r = 0; r < nr; ++r) mean += v_star[static_cast<std::size_t>(rows[r])].cwiseAbs().sum();
    mean /= static_cast<Real>(D * nr);
    const auto jacobian = [&](const linalg::Vector& w, linalg::Vector& out) {
      const Real wn = w.norm();
      const Real eps = wn > 0.0 ? fd_relative * (mean + speed) / wn : 0.0;
      if (!(eps > 0.0)) {
        out.setZero(w.size());
        return;
      }
      moved(w, eps);
      (void)trial_residual();
      out = (trial_.residual - residual_) / eps;
    };
    linalg::SolverSettings inner = in.s.viscous_solver;
    inner.tolerance = forcing;
    const auto precondition = [&](const linalg::Vector& q, linalg::Vector& z) {
      z.resize(q.size());
      for (int c = 0; c < D; ++c) {
        component_b_ = q.segment(c * nr, nr);
        component_x_.setZero(nr);
        const auto res = system_.solve_rows(component_b_, component_x_, inner);
        report.viscous_iterations += res.iterations;
        z.segment(c * nr, nr) = component_x_;
      }
    };
    minus_residual_ = -residual_;
    step_.setZero(D * nr);
    const auto krylov = fgmres_.solve(jacobian, precondition, minus_residual_, step_,
                                      {forcing, restart, in.s.viscous_solver.max_iterations});
    report.viscous_residual = krylov.residual;
    report.viscous_converged = report.viscous_converged && krylov.converged;

    Real lambda = 1.0, trial_norm = 0.0;
    Norms trial_norms;
    bool accepted = false;
    for (int t = 0; t < line_search_trials && !accepted; ++t) {
      if (t > 0) lambda *= 0.5;
      moved(step_, lambda);
      trial_norms = trial_residual();
      trial_norm = trial_norms.residual;
      accepted = trial_norm <= (1.0 - decrease * lambda * (1.0 - forcing)) * norm;
    }
    if (!accepted) {
      // The Picard step from v_k: A_k v = b_k, warm-started from v_k.
      lambda = 1.0;
      trial_.v = v_star;
      const auto res = system_.solve(rhs_, trial_.v, in.s.viscous_solver);
      report.viscous_iterations += res.iterations;
      report.viscous_residual = res.residual;
      report.viscous_converged = report.viscous_converged && res.converged;
      trial_norms = trial_residual();
      trial_norm = trial_norms.residual;
    }
    // The trial becomes the current iterate; eta_previous_ keeps eta_k.
    eta_previous_.swap(eta_);
    eta_.swap(trial_.eta);
    gamma_.swap(trial_.gamma);
    grad_v_.swap(trial_.grad);
    transpose_acc_.swap(trial_.transpose);
    rhs_.swap(trial_.rhs);
    system_.swap(trial_.system);
    residual_.swap(trial_.residual);
    v_star.swap(trial_.v);
    change = viscosity_change(in.is_fluid);
    // Picard's final iterate v_k solves its linear system A(eta_(k-1)) v_k = b_(k-1) to
    // time.viscous_tolerance, and eta_(k-1) differs from eta(v_k) by at most the tolerance,
    // so its residual R(v_k) is at most about viscous_tolerance |b| + picard_tolerance |M dt L v|
    // (the viscous rows scale with eta); Newton's last iterate is held to the same.
    const Real termination = in.s.viscous_solver.tolerance * trial_norms.rhs + tolerance_ * trial_norms.viscous;
    converged = lambda == 1.0 && change <= tolerance_ && trial_norm <= termination;
    // Eisenstat & Walker's choice 2 for the next Krylov tolerance.
    Real next = forcing_gamma * (trial_norm / norm) * (trial_norm / norm);
    const Real kept = forcing_gamma * forcing * forcing;
    if (kept > forcing_safeguard) next = std::max(next, kept);
    // Not below what the stopping test needs (Kelley 1995, Iterative Methods for Linear and
    // Nonlinear Equations, SIAM, section 6.3: eta >= 0.5 tau / |R|, tau the residual of
    // termination): the step just taken had the residual |R_k| and changed eta by `change`, so
    // a residual of picard_tolerance |R_k| / change is that of a step that changes eta by
    // the tolerance; the residual of termination is the smaller of that and the one above.
    const Real tau = change > 0.0 ? std::min(termination, tolerance_ * norm / change) : termination;
    if (trial_norm > 0.0) next = std::max(next, 0.5 * tau / trial_norm);
    forcing = next;
    norm = trial_norm;
  }
  report.picard_iterations = k;
  report.picard_change = change;
  report.picard_converged = converged;
}

template void GeneralizedBackwardEuler<2>::iterate_newton(const ViscousInputs<2>&, Real, std::vector<Vec<2>>&,
                                                          StepReport&);
template void GeneralizedBackwardEuler<3>::iterate_newton(const ViscousInputs<3>&, Real, std::vector<Vec<3>>&,
                                                          StepReport&);

}  // namespace isph
