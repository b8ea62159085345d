#pragma once
// 3D scenes from the 2D ones (scenes.hpp): a cross-section extruded along z over a
// periodic length, so that every 2D geometry (the paper's tank, the annulus, a channel's
// cross-section) becomes an axially periodic 3D scene with the same walls. The lattice
// conventions are the box tank's (box.hpp), carried along the new axis:
//   - each 2D wall particle becomes a row of wall particles along z at spacing dx/2,
//     with its normal, in the plane;
//   - each 2D dummy particle becomes a row of dummies at z = (k + 1/2) dx, each copying
//     the pressure of the wall particle at its own z (the odd rows of the wall's), with
//     volume its 2D area times dx;
//   - each fluid particle a row at z = (k + 1/2) dx, of volume its area times dx.
// So the fluid lattice is continued across every wall in all three directions, and a
// flow that does not vary along z sees the 2D scene's discretisation in each plane.
#include "isph/boundary/motion.hpp"
#include "isph/geometry/box.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/neighbors/periodic.hpp"

namespace isph::geometry {

/// A 2D motion law as the same law in 3D: the turning is about the axis e_z through the
/// centre (x, y, 0).
MotionLawOf<3> extruded(const MotionLaw& law);

/// A 2D body as a 3D body with the same laws (extruded above). Throws
/// std::invalid_argument for a corner blend, whose arc lengths are defined in the plane
/// only (BodyOf<3>::blend_weight has none).
BodyOf<3> extruded(const Body& body);

/// Extrudes `plane` (built at spacing dx) along z over [0, length), periodic along z;
/// `plane_periodic` carries the section's own periodic axes (a periodic channel's x),
/// which 2D scenes leave to their case. length must be a whole multiple of dx of at
/// least two spacings; the neighbour search needs three kernel supports of period.
/// Throws std::invalid_argument naming the bad argument.
Scene3 extrude(const Scene& plane, Real dx, Real length, const Periodicity<2>& plane_periodic = {});

}  // namespace isph::geometry
