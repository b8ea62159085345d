#include "isph/scheme/generalized_viscosity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "isph/core/error.hpp"
#include "isph/operators/shear_rate.hpp"
#include "isph/operators/stress_transpose.hpp"
#include "isph/scheme/simulation.hpp"
#include "isph/scheme/viscosity.hpp"

namespace isph {

namespace {

/// det M_i below which the shear rate takes the uncorrected gradient: the free-surface
/// correction's threshold (SchemeSettings::surface_correction_min_det's default), for the
/// same reason: too few neighbours to trust M_i.
constexpr Real min_det = 0.05;

}  // namespace

template <int D>
GeneralizedBackwardEuler<D>::GeneralizedBackwardEuler(rheology::Rheology rheology, const SchemeSettingsOf<D>& s)
    : rheology_(std::move(rheology)),
      tolerance_(s.picard_tolerance),
      max_iterations_(s.max_picard_iterations),
      transpose_(s.stress_transpose),
      method_(s.nonlinear) {
  if (!(tolerance_ > 0.0) || !std::isfinite(tolerance_))
    throw std::invalid_argument("viscosity.picard_tolerance must be finite and > 0");
  if (max_iterations_ < 1) throw std::invalid_argument("viscosity.max_picard_iterations must be >= 1");
}

template <int D>
void GeneralizedBackwardEuler<D>::start(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                                        const SchemeSettingsOf<D>& s) {
  const std::size_t n = p.size();
  temperature_.assign(n, 0.0);
  gamma_.assign(n, 0.0);
  eta_.assign(n, 0.0);
  eta_previous_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_fluid[i]) continue;
    temperature_[i] = rheology::initial_temperature<D>(s.rheology, p.x[i]);
    eta_[i] = rheology_.viscosity(0.0, temperature_[i]);
  }
}

template <int D>
void GeneralizedBackwardEuler<D>::update_viscosity(const ViscousInputs<D>& in, const std::vector<Vec<D>>& v) {
  evaluate(in, v, gamma_, eta_, grad_v_, transpose_acc_);
}

template <int D>
void GeneralizedBackwardEuler<D>::evaluate(const ViscousInputs<D>& in, const std::vector<Vec<D>>& v,
                                           std::vector<Real>& gamma, std::vector<Real>& eta,
                                           std::vector<Gradient>& grad, std::vector<Vec<D>>& transpose) const {
  // The velocity gradient the shear rate comes from is kept for the transpose term.
  ops::shear_rate<D>(in.pairs, v, in.p.m, in.rho_op, in.nl, in.is_fluid, gamma, in.beta, in.offset, min_det,
                     &grad);
  const auto n = static_cast<std::int64_t>(in.p.size());
  // The first particle whose viscosity is not usable, if any (a minimum: the same for any
  // thread count).
  std::int64_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!in.is_fluid[i]) continue;
    eta[i] = rheology_.viscosity(gamma[i], temperature_[i]);
    if (!(eta[i] >= 0.0) || !std::isfinite(eta[i])) bad = std::min(bad, i);
  }
  if (bad < n) {
    const auto i = static_cast<std::size_t>(bad);
    std::ostringstream msg;
    msg << "the viscosity model gives eta = " << eta[i] << " Pa s at shear rate " << gamma[i]
        << " 1/s and temperature " << temperature_[i] << " K (fluid particle " << in.p.id[i]
        << "): the implicit viscous step needs a finite viscosity >= 0 (a power law needs fluid.min_shear_rate > 0)";
    throw DivergenceError(msg.str());
  }
  if (transpose_)
    ops::stress_transpose<D>(in.pairs, grad, eta, in.p.m, in.rho_op, in.nl, in.is_fluid, transpose, min_det);
}

template <int D>
void GeneralizedBackwardEuler<D>::predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc,
                                          std::vector<Vec<D>>& v_star, StepReport& report) {
  const auto& p = in.p;
  const auto n = static_cast<std::int64_t>(p.size());
  // eta^0 from v^n on this step's pairs; v~ is warm-started from v^n, and its boundary
  // entries are the bodies' velocities at the new time throughout.
  std::copy(p.v.begin(), p.v.end(), v_star.begin());
  if (method_ == NonlinearMethod::newton)
    iterate_newton(in, dt, v_star, report);
  else
    iterate_picard(in, dt, v_star, report);
  // The body force after the implicit sub-step, as in BackwardEulerMorris (docs/numerics.md).
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    if (in.is_fluid[i]) v_star[i] += dt * acc[i];
}

template <int D>
void GeneralizedBackwardEuler<D>::iterate_picard(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& v_star,
                                                 StepReport& report) {
  const auto& p = in.p;
  update_viscosity(in, p.v);
  report.viscous_iterations = 0;
  report.viscous_converged = true;
  Real change = std::numeric_limits<Real>::infinity();
  int k = 0;
  while (k < max_iterations_ && !(change <= tolerance_)) {
    ++k;
    system_.assemble(in.pairs, eta_, dt, p.v, p.m, in.rho_op, in.nl, in.is_fluid, in.beta, in.offset);
    // With the transpose term t (stress_transpose.hpp), the right-hand side v^n + dt t / rho of
    // the last iterate (its eta and its velocity gradient): at the fixed point the step is
    // backward Euler of div(2 eta D), up to a gradient that the projection takes up. Without
    // it, v^n itself, as before.
    // The imposed pressure gradient's acceleration goes inside as well, as in
    // BackwardEulerMorris.
    const auto& b = implicit_rhs<D>(in, dt, transpose_ ? &transpose_acc_ : nullptr, rhs_);
    // Each solve starts from the last iterate: near the fixed point it is nearly the answer.
    const auto res = system_.solve(b, v_star, in.s.viscous_solver);
    report.viscous_iterations += res.iterations;
    report.viscous_residual = res.residual;  // the last solve's: the one v~ comes from
    report.viscous_converged = report.viscous_converged && res.converged;
    eta_previous_.swap(eta_);
    update_viscosity(in, v_star);
    change = viscosity_change(in.is_fluid);
  }
  report.picard_iterations = k;
  report.picard_change = change;
  report.picard_converged = change <= tolerance_;
}

template <int D>
Real GeneralizedBackwardEuler<D>::viscosity_change(const std::vector<std::uint8_t>& is_fluid) const {
  const auto n = static_cast<std::int64_t>(eta_.size());
  Real change = 0.0;
#pragma omp parallel for schedule(static) reduction(max : change)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!is_fluid[i]) continue;
    const Real d = std::abs(eta_[i] - eta_previous_[i]);
    const Real inf = std::numeric_limits<Real>::infinity();
    change = std::max(change, eta_previous_[i] > 0.0 ? d / eta_previous_[i] : (d > 0.0 ? inf : 0.0));
  }
  return change;
}

template class GeneralizedBackwardEuler<2>;
template class GeneralizedBackwardEuler<3>;

}  // namespace isph
