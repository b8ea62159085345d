#pragma once
// Boundary generation (paper section 5.1): one layer of wall particles on each wall
// line at spacing dx/2, and layers of dummy particles at spacing dx outside it along
// the wall normal. Convex corners between pieces are closed with a block of dummy
// particles so that no fluid particle can slip out.
#include <string>
#include <vector>

#include "isph/core/types.hpp"

namespace isph::geometry {

/// A straight segment or a circular arc. Traversed so that the fluid lies on the left
/// (a closed chain around the fluid runs counter-clockwise); the outward normal, away
/// from the fluid, is then the right-hand normal of the direction of travel.
struct Piece {
  enum class Kind { segment, arc };
  Kind kind = Kind::segment;
  Vec2 a = Vec2::Zero(), b = Vec2::Zero();  ///< segment end points
  Vec2 centre = Vec2::Zero();               ///< arc centre
  Real radius = 0.0;
  Real theta_start = 0.0, theta_end = 0.0;  ///< arc angles; end < start runs clockwise
  int body = 0;                             ///< index of the body that owns the piece
  int corner_rank = 0;  ///< at a joint the piece with the lower rank owns the corner particle

  static Piece segment(Vec2 a, Vec2 b, int body, int rank = 0);
  static Piece arc(Vec2 centre, Real radius, Real theta_start, Real theta_end, int body, int rank = 0);

  [[nodiscard]] Real length() const;
  [[nodiscard]] Vec2 point(Real s) const;    ///< s in [0, 1]
  [[nodiscard]] Vec2 tangent(Real s) const;  ///< unit, direction of travel
  [[nodiscard]] Vec2 normal(Real s) const { const Vec2 t = tangent(s); return {t.y(), -t.x()}; }
};

/// One generated boundary particle.
struct BoundaryPoint {
  Vec2 x;
  Real volume;  ///< area it represents (2D), for its mass
  bool is_wall;
  int body;
  int mirror;  ///< dummy: index (into the generated list) of its wall particle; wall: -1
  Vec2 normal = Vec2::Zero();  ///< wall: unit outward normal (at a joint, the bisector); dummy: zero
};

struct WallSettings {
  Real dx = 0.001;     ///< fluid particle spacing
  int dummy_layers = 4;
};

/// Generates the wall and dummy particles of a chain of pieces that join end to start
/// (closed: the last joins the first).
///
/// Wall particles stand on the wall line at spacing close to dx/2 (an even number of
/// intervals on each piece). Dummy particles stand in columns along the outward normal,
/// one column per two wall intervals, at depths (l - 1/2) dx, l = 1..layers: they
/// continue the fluid's lattice (or rings, which start dx/2 off the wall) across the
/// wall line, so that the kernel of a fluid particle next to the wall is complete:
/// sum_j V_j grad W_ij = 0 there, the condition under which the symmetric pressure
/// gradient (Eq. 10) exerts no spurious force proportional to the pressure itself.
/// The wall particles therefore carry no mass (volume 0): they mark the wall, carry its
/// velocity, and hold the pressure unknown that their dummy particles copy (paper
/// section 5.1). A massive wall line at half spacing would over-fill the kernel and
/// push the fluid off the wall, the "clearance" the paper reports in section 6.
std::vector<BoundaryPoint> generate_walls(const std::vector<Piece>& chain, bool closed, const WallSettings& s);

}  // namespace isph::geometry
