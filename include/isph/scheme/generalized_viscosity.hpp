#pragma once
// The implicit viscous step of a generalized-Newtonian fluid, whose viscosity eta(gamma, T)
// varies from particle to particle with the local shear rate gamma (rheology/rheology.hpp):
// backward Euler of the Morris operator with a pair viscosity (ImplicitViscosity's second
// assembly), the viscosity taken by Picard iterations (docs/numerics.md, "Variable viscosity"):
//
//   eta^0 = eta(gamma(v^n)),
//   (I - dt L[eta^(k-1)]) v~^k = v^n + dt t(v~^(k-1), eta^(k-1)) / rho,
//   eta^k = eta(gamma(v~^k)),   k = 1, 2, ...   (v~^0 = v^n)
//
// with t the transpose term of the stress divergence (operators/stress_transpose.hpp), which
// L = div(eta grad v) lacks, taken from the last iterate (viscosity.stress_transpose; 0 when off)
// until max_i |eta^k_i - eta^(k-1)_i| / eta^(k-1)_i <= viscosity.picard_tolerance (or
// viscosity.max_picard_iterations solves), then v* = v~ + dt F as in the Newtonian step.
// The fixed point solves the nonlinear backward-Euler step (I - dt L[eta(v~)]) v~ = v^n + dt t / rho.
//
// The stage owns the per-particle viscosity, shear rate and temperature (for_each_field:
// renumbered with the particles; the first two are written to the frames). None is restart
// state: eta and gamma are recomputed from v^n at the start of every step, and T is the
// case's initial temperature at each particle's initial position, which a restarted run
// computes again from the same case.
#include <cstdint>
#include <vector>

#include "isph/particles/fields.hpp"
#include "isph/particles/particles.hpp"
#include "isph/rheology/rheology.hpp"
#include "isph/scheme/implicit_viscosity.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

struct StepReport;
template <int D>
struct ViscousInputs;

template <int D>
class GeneralizedBackwardEuler {
 public:
  GeneralizedBackwardEuler(rheology::Rheology rheology, const SchemeSettingsOf<D>& s);

  /// Sizes the fields for the particles of p: T_i = rheology::initial_temperature at x_i,
  /// gamma_i = 0 and eta_i = eta(0, T_i) (the fluid at rest) at fluid particles; 0 at
  /// boundary particles, which have no viscosity of their own.
  void start(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const SchemeSettingsOf<D>& s);

  /// See ViscousTerm::predict. Throws DivergenceError if the model gives a viscosity that
  /// is not finite and >= 0 (a power law at zero shear rate without fluid.min_shear_rate).
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report);

  /// eta_i of the last Picard iterate [Pa s] (0 at boundary particles).
  [[nodiscard]] const std::vector<Real>& viscosity() const { return eta_; }
  [[nodiscard]] const std::vector<Real>& shear_rate() const { return gamma_; }
  [[nodiscard]] const std::vector<Real>& temperature() const { return temperature_; }
  [[nodiscard]] const ImplicitViscosity<D>& system() const { return system_; }
  [[nodiscard]] const rheology::Rheology& rheology() const { return rheology_; }

  template <class F>
  void for_each_field(F&& f) {
    fields(*this, f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    fields(*this, f);
  }

 private:
  template <class Self, class F>
  static void fields(Self& s, F& f) {
    f(Field{"viscosity", field_output}, s.eta_);
    f(Field{"shear_rate", field_output}, s.gamma_);
    f(Field{"temperature"}, s.temperature_);
    f(Field{"viscosity_previous"}, s.eta_previous_);
  }
  /// gamma and eta at the fluid particles from the velocities v (boundary entries: the
  /// bodies' velocities).
  void update_viscosity(const ViscousInputs<D>& in, const std::vector<Vec<D>>& v);

  rheology::Rheology rheology_;
  Real tolerance_;
  int max_iterations_;
  bool transpose_;  ///< viscosity.stress_transpose: add the transpose term (stress_transpose.hpp)
  ImplicitViscosity<D> system_;
  std::vector<Real> eta_, gamma_, temperature_;
  std::vector<Real> eta_previous_;  ///< eta^(k-1) during the Picard loop
  // Scratch of one step, recomputed from each iterate (no state between steps).
  std::vector<Eigen::Matrix<Real, D, D>> grad_v_;  ///< the velocity gradient gamma comes from
  std::vector<Vec<D>> transpose_acc_;               ///< the transpose term / rho at fluid particles
  std::vector<Vec<D>> rhs_;                         ///< v^n + dt transpose_acc_
};

}  // namespace isph
