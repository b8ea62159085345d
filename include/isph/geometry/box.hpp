#pragma once
// A 3D geometry, as an addition beside the 2D scenes (scenes.hpp): an open-topped box
// tank with a block of fluid in one corner. It places particles by the conventions of
// the 2D generator (wall_chain.hpp) carried to a third axis:
//   - one layer of massless wall particles on each face, on a grid of spacing close to
//     dx/2 along both of the face's axes (an even number of intervals per side);
//   - dummy particles of volume dx^3 outside, in columns along the outward normal at
//     depths (l - 1/2) dx, l = 1..layers, under every other wall particle along each
//     axis: the fluid's lattice continued across the wall (paper section 5.1), so that
//     the kernel of a fluid particle next to a wall is complete;
//   - at the convex edges and corners, the block between the faces' last columns, on
//     the same lattice, mirrored on the edge or corner wall particle, whose normal is
//     the normalised sum of the normals of the faces it lies on (the bisector of 2D).
// Axes: x along the width, y along the depth, z up (the open top at z = height).
// With a periodic depth the y faces are left open: the floor and the x walls run on
// across y with period `depth`, and the scene's periodicity says so, so that a flow
// extruded across the depth (a 2D flow) is a 3D run with walls on three faces.
#include <optional>
#include <string>
#include <vector>

#include "isph/boundary/motion.hpp"
#include "isph/core/types.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/neighbors/periodic.hpp"
#include "isph/particles/particles.hpp"

namespace isph::geometry {

/// The region the fluid must stay in: an axis-aligned box (hi may be infinite: open top;
/// along a periodic axis [lo, hi) is the period, which positions are wrapped into).
struct BoxRegion {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  /// True if x lies inside the walls (on a wall counts as inside).
  [[nodiscard]] bool contains(const Vec3& x) const {
    return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
  }
};

/// A body's wall surface for ParaView: polygons (lists of point indices) over points in
/// the body's own frame, its position at t = 0; body -1 is fixed in space. The 3D
/// counterpart of the 2D Outline.
struct Surface3 {
  int body = -1;
  std::vector<Vec3> points;
  std::vector<std::vector<int>> polygons;
};

/// A 3D scene, as the 2D Scene holds one: particles, bodies with their motion laws, the
/// container, the bodies' surfaces.
struct Scene3 {
  Particles<3> particles;
  std::vector<BodyOf<3>> bodies;
  BoxRegion container;
  /// An extruded scene (extrude.hpp): the 2D region the (x, y) of the fluid must stay in,
  /// which may turn with its body; the box `container` then bounds it and the period.
  std::optional<Container> section;
  Periodicity<3> periodic;  ///< the scene's periodic axes, for SchemeSettingsOf<3>
  std::vector<Surface3> surfaces;

  /// True if x lies inside the container at time t (and in its section, if extruded).
  [[nodiscard]] bool contains(const Vec3& x, Real t) const {
    if (section && !section->contains(Vec2(x.x(), x.y()), t)) return false;
    return container.contains(x);
  }
};

/// The box [0, width] x [0, depth] x [0, height], open at z = height, with a block of
/// fluid [0, fill_width] x [0, fill_depth] x [0, fill_height] on a cubic lattice at
/// (i + 1/2) dx. The kernel of the fluid next to the walls is complete when the box's
/// sides are whole multiples of dx (then the dummy lattice is the fluid's).
struct BoxTankSpec {
  Real dx = 0.005;
  Real width = 0.1, depth = 0.05, height = 0.1;
  Real fill_width = 0.05, fill_depth = 0.05, fill_height = 0.05;
  Real rho0 = 1000.0;
  int dummy_layers = 4;
  /// No walls on the y faces: periodic along y with period `depth`, which must then be a
  /// whole multiple of dx, with the fluid across all of it (fill_depth = depth).
  bool periodic_depth = false;
};

/// Builds the box tank: one body (0, "tank"); wall particles first, then dummies, then
/// fluid. Throws std::invalid_argument naming the field of a bad spec.
Scene3 box_tank(const BoxTankSpec& spec);

}  // namespace isph::geometry
