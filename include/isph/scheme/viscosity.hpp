#pragma once
// The viscous term of the prediction (Eq. 4, 12), behind one interface: the paper's
// explicit Morris (1997) operator, Monaghan's (2005) explicit central form, or the
// implicit backward-Euler step of the Morris operator (implicit_viscosity.hpp). The
// choice is one std::variant, visited once a step: no virtual call in a pair loop.
//
// A new viscosity model (a shear-dependent viscosity, say) is one more alternative here
// with a predict() of the same signature, and its case in ViscousTerm's constructor; a
// per-particle viscosity it needs is a field of its own, carried by its for_each_field.
#include <cstdint>
#include <variant>
#include <vector>

#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/operators.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/implicit_viscosity.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

struct StepReport;

/// What the viscous term reads: the step's pairs and the particles.
template <int D>
struct ViscousInputs {
  const PairCache<D>& pairs;
  const NeighborList& nl;
  const Particles<D>& p;
  const std::vector<Real>& rho_op;
  const std::vector<std::uint8_t>& is_fluid;
  const std::vector<Real>* beta;       ///< the extrapolated wall's factor of each pair, or none
  const std::vector<Vec<D>>* offset;   ///< its rigid-motion offset of each pair, or none
  const SchemeSettingsOf<D>& s;
};

/// The viscous force (per unit depth in 2D) on fluid particle i from neighbour j, from
/// the pair's geometry (r_ij, grad_i W_ij, the factor f of Eq. 12 and 13) and its wall
/// factor and offset, with the settings' operator: one formula for the direct and the
/// cached pairs (loads on bodies, tests).
template <int D>
[[nodiscard]] inline Vec<D> viscous_pair(const Particles<D>& p, const std::vector<Real>& rho_op,
                                         const SchemeSettingsOf<D>& s, std::size_t i, std::size_t j,
                                         const Vec<D>& rij, const Vec<D>& g, Real f, Real beta,
                                         const Vec<D>& offset) {
  const Vec<D> dv = beta * (p.v[i] - p.v[j] - offset);
  const Real c = p.m[i] * s.mu * p.m[j] / (rho_op[i] * rho_op[j]);
  if (s.viscous_operator == ViscousOperator::monaghan)
    return ops::monaghan_pair<D>(c, rij, g, 0.01 * s.h() * s.h(), dv);
  return ops::morris_pair<D>(c, f, dv);
}

/// Explicit Eq. 12 (Morris 1997): acc += the viscous acceleration, v* = v + dt acc.
template <int D>
struct ExplicitMorris {
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report);
};

/// Explicit Monaghan (2005) central pair force (settings.hpp, ViscousOperator::monaghan).
template <int D>
struct ExplicitMonaghan {
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report);
};

/// Backward Euler of the Morris operator: (I - dt L) v~ = v^n, then v* = v~ + dt F.
template <int D>
struct BackwardEulerMorris {
  ImplicitViscosity<D> system;
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report);
};

template <int D>
class ViscousTerm {
 public:
  /// The model the settings name (viscous_operator, viscous_scheme). Throws
  /// std::invalid_argument for Monaghan's operator with the implicit step.
  explicit ViscousTerm(const SchemeSettingsOf<D>& s);
  ViscousTerm() = default;
  /// On entry acc holds the body force of each fluid particle (zero elsewhere); on exit
  /// v_star holds v* = v^n + dt (F + viscous term) at the fluid particles, v^n elsewhere.
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report) {
    std::visit([&](auto& m) { m.predict(in, dt, acc, v_star, report); }, model_);
  }
  /// False for the implicit step, which has no viscous time-step limit.
  [[nodiscard]] bool limits_step() const { return !std::holds_alternative<BackwardEulerMorris<D>>(model_); }
  /// The last implicit viscous system (an empty one with an explicit model).
  [[nodiscard]] const ImplicitViscosity<D>& implicit_system() const;

 private:
  std::variant<ExplicitMorris<D>, ExplicitMonaghan<D>, BackwardEulerMorris<D>> model_;
};

}  // namespace isph
