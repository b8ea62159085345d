#pragma once
// The viscous term of the prediction (Eq. 4, 12), behind one interface: the paper's
// explicit Morris (1997) operator, Monaghan's (2005) explicit central form, or the
// implicit backward-Euler step of the Morris operator (implicit_viscosity.hpp). The
// choice is one std::variant, visited once a step: no virtual call in a pair loop.
//
// A generalized-Newtonian fluid (a viscosity that depends on the shear rate) is the fourth
// alternative, GeneralizedBackwardEuler (generalized_viscosity.hpp), taken only when the
// rheology is not Newtonian: the Newtonian alternatives are untouched by it. Its
// per-particle viscosity and shear rate are its own fields, carried by its for_each_field.
#include <cstdint>
#include <variant>
#include <vector>

#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/operators.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/particles/particles.hpp"
#include "isph/rheology/rheology.hpp"
#include "isph/scheme/generalized_viscosity.hpp"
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
/// cached pairs (loads on bodies, tests). With `eta` (a generalized-Newtonian fluid) the
/// viscosity is fluid particle i's own, eta[i], in place of mu: what the implicit step gives
/// a boundary pair.
template <int D>
[[nodiscard]] inline Vec<D> viscous_pair(const Particles<D>& p, const std::vector<Real>& rho_op,
                                         const SchemeSettingsOf<D>& s, std::size_t i, std::size_t j,
                                         const Vec<D>& rij, const Vec<D>& g, Real f, Real beta,
                                         const Vec<D>& offset, const std::vector<Real>* eta = nullptr) {
  const Vec<D> dv = beta * (p.v[i] - p.v[j] - offset);
  const Real c = p.m[i] * (eta ? (*eta)[i] : s.mu) * p.m[j] / (rho_op[i] * rho_op[j]);
  if (s.viscous_operator == ViscousOperator::monaghan)
    return ops::monaghan_pair<D>(c, rij, g, 0.01 * s.h() * s.h(), dv);
  return ops::morris_pair<D>(c, f, dv);
}

/// The right-hand side of an implicit viscous sub-step, written into `out`: v^n + dt (t + a)
/// at the fluid particles, v^n elsewhere, with `t` an explicit acceleration taken inside
/// the solve (the transpose term of a variable viscosity; none: null) and a the imposed
/// pressure gradient's (SchemeSettingsOf::imposed_acceleration).
template <int D>
inline void fill_implicit_rhs(const ViscousInputs<D>& in, Real dt, const std::vector<Vec<D>>* t,
                              std::vector<Vec<D>>& out) {
  const auto& v = in.p.v;
  const Vec<D> a = in.s.imposed_acceleration();
  out.resize(v.size());
  const auto n = static_cast<std::int64_t>(v.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    out[i] = in.is_fluid[i] ? Vec<D>(v[i] + dt * ((t ? (*t)[i] : Vec<D>::Zero()) + a)) : v[i];
}

/// The same right-hand side, or v^n itself when there is nothing to add (no t, a = 0).
template <int D>
[[nodiscard]] inline const std::vector<Vec<D>>& implicit_rhs(const ViscousInputs<D>& in, Real dt,
                                                            const std::vector<Vec<D>>* t,
                                                            std::vector<Vec<D>>& scratch) {
  if (!t && in.s.imposed_acceleration().isZero(0.0)) return in.p.v;
  fill_implicit_rhs(in, dt, t, scratch);
  return scratch;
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

/// Backward Euler of the Morris operator: (I - dt L) v~ = v^n + dt a (the imposed pressure
/// gradient's), then v* = v~ + dt F.
template <int D>
struct BackwardEulerMorris {
  ImplicitViscosity<D> system;
  std::vector<Vec<D>> rhs;  ///< v^n + dt a, when a is not zero
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report);
};

template <int D>
class ViscousTerm {
 public:
  /// The model the settings name (viscous_operator, viscous_scheme) for a Newtonian fluid of
  /// viscosity s.mu. Throws std::invalid_argument for Monaghan's operator with the implicit step.
  explicit ViscousTerm(const SchemeSettingsOf<D>& s);
  /// The same for the fluid of `rheology`: a Newtonian one as above, a generalized-Newtonian
  /// one by GeneralizedBackwardEuler. Throws std::invalid_argument for a generalized-Newtonian
  /// fluid with the explicit step or with Monaghan's operator.
  ViscousTerm(const SchemeSettingsOf<D>& s, rheology::Rheology rheology);
  ViscousTerm() = default;
  /// Sizes the model's own per-particle fields for p (a generalized-Newtonian fluid's).
  void start(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const SchemeSettingsOf<D>& s) {
    if (auto* g = std::get_if<GeneralizedBackwardEuler<D>>(&model_)) g->start(p, is_fluid, s);
  }
  /// On entry acc holds the body force of each fluid particle (zero elsewhere); on exit
  /// v_star holds v* = v^n + dt (F + viscous term) at the fluid particles, v^n elsewhere.
  void predict(const ViscousInputs<D>& in, Real dt, std::vector<Vec<D>>& acc, std::vector<Vec<D>>& v_star,
               StepReport& report) {
    std::visit([&](auto& m) { m.predict(in, dt, acc, v_star, report); }, model_);
  }
  /// False for the implicit steps, which have no viscous time-step limit.
  [[nodiscard]] bool limits_step() const {
    return !std::holds_alternative<BackwardEulerMorris<D>>(model_) &&
           !std::holds_alternative<GeneralizedBackwardEuler<D>>(model_);
  }
  /// The last implicit viscous system (an empty one with an explicit model).
  [[nodiscard]] const ImplicitViscosity<D>& implicit_system() const;
  /// Each particle's viscosity of the last step (a generalized-Newtonian fluid), or null.
  [[nodiscard]] const std::vector<Real>* local_viscosity() const {
    const auto* g = std::get_if<GeneralizedBackwardEuler<D>>(&model_);
    return g ? &g->viscosity() : nullptr;
  }
  /// The generalized-Newtonian model, or null.
  [[nodiscard]] const GeneralizedBackwardEuler<D>* generalized() const {
    return std::get_if<GeneralizedBackwardEuler<D>>(&model_);
  }

  /// The model's per-particle fields (particles/fields.hpp): none for a Newtonian fluid.
  template <class F>
  void for_each_field(F&& f) {
    if (auto* g = std::get_if<GeneralizedBackwardEuler<D>>(&model_)) g->for_each_field(f);
  }
  template <class F>
  void for_each_field(F&& f) const {
    if (const auto* g = std::get_if<GeneralizedBackwardEuler<D>>(&model_)) g->for_each_field(f);
  }

 private:
  std::variant<ExplicitMorris<D>, ExplicitMonaghan<D>, BackwardEulerMorris<D>, GeneralizedBackwardEuler<D>> model_;
};

}  // namespace isph
