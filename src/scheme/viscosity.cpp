#include "isph/scheme/viscosity.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "isph/scheme/simulation.hpp"

namespace isph {

template <int D>
void ExplicitMorris<D>::predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc,
                                std::vector<Vec<D>>& v_star, StepReport&) {
  const auto& p = in.p;
  ops::viscous_acceleration<D>(in.pairs, in.s.mu, p.v, p.m, in.rho_op, in.nl, in.is_fluid, acc, in.beta, in.offset);
  const auto n = static_cast<std::int64_t>(p.size());
  const Vec<D> a = in.s.imposed_acceleration();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) v_star[i] = in.is_fluid[i] ? Vec<D>(p.v[i] + dt * (acc[i] + a)) : p.v[i];
}

template <int D>
void ExplicitMonaghan<D>::predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc,
                                  std::vector<Vec<D>>& v_star, StepReport&) {
  const auto& p = in.p;
  ops::viscous_acceleration_monaghan<D>(in.pairs, in.s.mu, 0.01 * in.s.h() * in.s.h(), p.v, p.m, in.rho_op, in.nl,
                                        in.is_fluid, acc, in.beta, in.offset);
  const auto n = static_cast<std::int64_t>(p.size());
  const Vec<D> a = in.s.imposed_acceleration();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) v_star[i] = in.is_fluid[i] ? Vec<D>(p.v[i] + dt * (acc[i] + a)) : p.v[i];
}

template <int D>
void BackwardEulerMorris<D>::predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc,
                                     std::vector<Vec<D>>& v_star, StepReport& report) {
  // (I - dt L) v~ = v^n + dt a, warm-started from v^n, then v* = v~ + dt F: the body force
  // is added after the implicit viscous sub-step, not diffused by it, or the part of it
  // that the pressure balances leaks into the no-slip walls (docs/numerics.md); the
  // imposed pressure gradient's a = -G / rho0, which no pressure balances, goes inside.
  const auto& p = in.p;
  std::copy(p.v.begin(), p.v.end(), v_star.begin());
  system.assemble(in.pairs, in.s.mu, dt, p.v, p.m, in.rho_op, in.nl, in.is_fluid, in.beta, in.offset);
  const auto& b = implicit_rhs<D>(in, dt, nullptr, rhs);
  const auto res = system.solve(b, v_star, in.s.viscous_solver);
  report.viscous_iterations = res.iterations;
  report.viscous_residual = res.residual;
  report.viscous_converged = res.converged;
  const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    if (in.is_fluid[i]) v_star[i] += dt * acc[i];
}

template <int D>
ViscousTerm<D>::ViscousTerm(const SchemeSettingsOf<D>& s) {
  if (s.viscous_scheme == ViscousScheme::backward_euler) {
    if (s.viscous_operator == ViscousOperator::monaghan)
      throw std::invalid_argument(
          "Simulation: the Monaghan viscous operator couples the velocity components and is available with the "
          "explicit viscous step only");
    model_ = BackwardEulerMorris<D>{};
  } else if (s.viscous_operator == ViscousOperator::monaghan) {
    model_ = ExplicitMonaghan<D>{};
  } else {
    model_ = ExplicitMorris<D>{};
  }
}

template <int D>
ViscousTerm<D>::ViscousTerm(const SchemeSettingsOf<D>& s, rheology::Rheology rheology) {
  if (rheology.newtonian()) {
    *this = ViscousTerm<D>(s);
    return;
  }
  // A generalized-Newtonian fluid: the implicit step only (docs/numerics.md, "Variable
  // viscosity"). Its explicit limit h^2 rho / eta is nanoseconds for a polymer melt.
  if (resolved_viscous_scheme(s.viscous_scheme, false) != ViscousScheme::backward_euler)
    throw std::invalid_argument(
        "Simulation: a shear-dependent viscosity is available with the implicit viscous step only "
        "(time.viscous_scheme = \"implicit\" or \"auto\")");
  if (s.viscous_operator == ViscousOperator::monaghan)
    throw std::invalid_argument(
        "Simulation: the Monaghan viscous operator couples the velocity components and is available with the "
        "explicit viscous step only");
  model_ = GeneralizedBackwardEuler<D>(std::move(rheology), s);
}

template <int D>
const ImplicitViscosity<D>& ViscousTerm<D>::implicit_system() const {
  static const ImplicitViscosity<D> none;
  if (const auto* m = std::get_if<BackwardEulerMorris<D>>(&model_)) return m->system;
  if (const auto* g = std::get_if<GeneralizedBackwardEuler<D>>(&model_)) return g->system();
  return none;
}

template struct ExplicitMorris<2>;
template struct ExplicitMorris<3>;
template struct ExplicitMonaghan<2>;
template struct ExplicitMonaghan<3>;
template struct BackwardEulerMorris<2>;
template struct BackwardEulerMorris<3>;
template class ViscousTerm<2>;
template class ViscousTerm<3>;

}  // namespace isph
