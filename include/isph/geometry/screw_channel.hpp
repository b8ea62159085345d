#pragma once
// The unwound single-screw channel (the flat-plate model of screw extrusion; Tadmor &
// Klein, "Engineering Principles of Plasticating Extrusion", 1970; data/reference
// extrusion.md section 4): the channel between two flights, unrolled flat and seen from
// the screw, so that the screw's root and flights stand still and the barrel slides over
// them as a lid, at the helix angle to the channel.
#include "isph/geometry/box.hpp"

namespace isph::geometry {

/// A rectangular channel of width W (between the flights) and depth H (from the root to
/// the barrel), completely filled, periodic along the channel over `length`. Axes: x
/// across the channel, y from the root (y = 0) to the barrel (y = H), z down the
/// channel. Body 0, the screw (root and both flights), rests; body 1, the barrel at
/// y = H, stays in place and slides along itself at barrel_speed V_b, at helix_angle
/// theta to the channel: V_bz = V_b cos theta down it, V_bx = V_b sin theta across it.
/// The flights own the two corners with the barrel, as the cavity's fixed walls own its
/// lid's. The cross-section is the cavity's box (scenes.hpp) extruded (extrude.hpp), so
/// length must be a whole multiple of dx, and so must W and H, of more than 8 spacings
/// each, for the lattice to meet the walls.
struct ScrewChannelSpec {
  Real width = 0.02, depth = 0.01;
  Real length = 0.008;
  Real barrel_speed = 0.01;
  Real helix_angle = 0.0;  ///< [rad], from the down-channel direction
  Real rho0 = 1000.0;
  Real dx = 0.001;
  int dummy_layers = 4;
};

/// Throws std::invalid_argument naming the field of a bad spec.
Scene3 screw_channel(const ScrewChannelSpec& spec);
inline constexpr int screw_body = 0;
inline constexpr int screw_barrel_body = 1;

}  // namespace isph::geometry
