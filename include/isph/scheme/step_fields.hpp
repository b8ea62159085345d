#pragma once
// The per-particle arrays that several stages of one time step share: what the
// prediction writes and the projection, the correction and the position update read.
// Each stage's own arrays stay with the stage.
#include <cstdint>
#include <vector>

#include "isph/core/types.hpp"

namespace isph {

template <int D>
struct StepFields {
  std::vector<std::uint8_t> is_fluid;  ///< kind == fluid, one byte a particle for the loops
  std::vector<Vec<D>> v_old;           ///< v^n, for the position update (Eq. 7)
  std::vector<Vec<D>> v_star;          ///< the intermediate velocity v* (Eq. 4)
  std::vector<Vec<D>> acc;             ///< accelerations of a stage; the shifting's displacements
  std::vector<Real> rho_op;            ///< the density of the operators (SchemeSettings::operator_density)

  /// Every field by name (particles/fields.hpp): renumbering carries them all, so that
  /// none is ever out of step with the particles, though most are refilled every step
  /// before they are read.
  template <class F>
  void for_each_field(F&& f) {
    f("is_fluid", is_fluid);
    f("v_old", v_old);
    f("v_star", v_star);
    f("acc", acc);
    f("rho_op", rho_op);
  }
};

}  // namespace isph
