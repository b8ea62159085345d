#pragma once
// Body forces and the frame (gravity, and the fictitious forces of a turning frame), and
// the limits of the time step (Eq. 14, the viscous and the pressure limits).
#include <array>
#include <cstdint>
#include <vector>

#include "isph/core/dim.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

/// The parts of the body force that depend on time alone, for a loop over particles:
/// the frame's angle, rate and acceleration once, not once per particle.
template <int D>
struct FrameAt {
  Vec<D> gravity;  ///< in the solving frame
  Vec<D> centre;
  Spin<D> w = Dim<D>::zero_spin(), dw = Dim<D>::zero_spin();
  bool centrifugal = false, coriolis = false, euler = false;
  /// Body force per unit mass on a fluid particle at x with velocity v.
  [[nodiscard]] Vec<D> body_force(const Vec<D>& x, const Vec<D>& v) const {
    Vec<D> a = gravity;
    const Vec<D> r = x - centre;
    if (centrifugal) a += Dim<D>::centrifugal(w, r);  // -Omega x (Omega x r)
    if (coriolis) a += Dim<D>::coriolis(w, v);        // -2 Omega x v
    if (euler) a -= Dim<D>::euler(dw, r);             // -dOmega/dt x r
    return a;
  }
};

/// The frame's body force at time t.
template <int D>
[[nodiscard]] FrameAt<D> frame_at(const SchemeSettingsOf<D>& s, Real t) {
  FrameAt<D> f;
  f.gravity = s.gravity;
  f.centre = Vec<D>::Zero();
  if (!s.frame.rotating) return f;
  const MotionLawOf<D>& m = s.frame.rotation;
  // Gravity is fixed in the inertial frame, so in the turning frame it turns back by
  // the frame's angle.
  f.gravity = typename Dim<D>::Rotation(m.axis_d(), -m.angle(t))(s.gravity);
  f.centre = m.centre;
  f.w = m.spin(t);
  f.dw = m.spin_rate(t);
  f.centrifugal = s.frame.centrifugal;
  f.coriolis = s.frame.coriolis;
  f.euler = s.frame.euler;
  return f;
}

/// The four limits of the stable step: {velocity, force, viscous, pressure}, for the
/// particles at time t (the viscous one is infinite with the implicit viscous step, the
/// pressure one with time.pressure_factor = 0).
template <int D>
[[nodiscard]] std::array<Real, 4> time_step_limits(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                                                   const SchemeSettingsOf<D>& s, Real t);

}  // namespace isph
