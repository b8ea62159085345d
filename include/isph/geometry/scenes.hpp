#pragma once
// The geometries of the built-in cases, assembled from the wall and fluid generators:
// particles, bodies with their motion laws, outlines for pictures, and the container
// region used to check that no fluid particle has left it.
#include <string>
#include <vector>

#include "isph/boundary/motion.hpp"
#include "isph/geometry/fill.hpp"
#include "isph/geometry/wall_chain.hpp"
#include "isph/particles/particles.hpp"

namespace isph::geometry {

/// The region the fluid must stay in, carried by a motion law (identity when fixed).
struct Container {
  enum class Kind { sector, box };
  Kind kind = Kind::box;
  AnnularSector sector;
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  MotionLaw motion;

  /// True if x (at time t) lies inside the container's walls (on a wall line counts as inside).
  [[nodiscard]] bool contains(const Vec2& x, Real t) const;
  /// The same for a point y already in the container's own frame.
  [[nodiscard]] bool contains_local(const Vec2& y) const { return local_test()(y); }
  /// contains_local with its set-up done once, for a loop over many points.
  struct LocalTest {
    Kind kind;
    AnnularSector::Test sector;
    Vec2 lo, hi;
    [[nodiscard]] bool operator()(const Vec2& y) const {
      if (kind == Kind::sector) return sector(y);
      return y.x() >= lo.x() && y.x() <= hi.x() && y.y() >= lo.y() && y.y() <= hi.y();
    }
  };
  [[nodiscard]] LocalTest local_test() const { return {kind, sector.test(), lo, hi}; }
  /// The container at one time, for a loop over many points: the frame's cos and sin and
  /// the local test's set-up done once.
  struct TestAt {
    bool moving;
    Vec2 centre;
    Real cos_back, sin_back;  ///< of minus the container's angle
    LocalTest local;
    /// x mapped into the container's own frame (its position at t = 0).
    [[nodiscard]] Vec2 to_local(const Vec2& x) const {
      return moving ? Vec2(centre + rotate(x - centre, cos_back, sin_back)) : x;
    }
    [[nodiscard]] bool operator()(const Vec2& x) const { return local(to_local(x)); }
  };
  [[nodiscard]] TestAt test_at(Real t) const;
  /// Maps x at time t into the container's own frame (its position at t = 0).
  [[nodiscard]] Vec2 to_container_frame(const Vec2& x, Real t) const { return test_at(t).to_local(x); }
};

/// A polyline drawn in pictures; it moves with `body` (-1: fixed in space).
struct Outline {
  std::vector<Vec2> points;
  int body = -1;
  bool closed = false;
};

struct Scene {
  Particles<2> particles;
  std::vector<Body> bodies;
  std::vector<Outline> outlines;
  Container container;
  std::array<Real, 4> view{-1, 1, -1, 1};  ///< xmin, xmax, ymin, ymax for pictures
};

/// The paper's model (sections 3 and 5, as pinned in the specification): a stationary
/// barrel of radius R about the origin and an annular-sector tank of depth Rr and
/// opening angle phi turning about it, half filled.
struct RevolvingTankSpec {
  Real barrel_radius = 0.1;
  Real tank_depth = 0.05;
  Real opening_angle = 1.0;
  Real start_angle = pi;  ///< direction of the tank's mid-line at t = 0 (9 o'clock)
  Real fill_fraction = 0.5;
  Real omega = -1.5;      ///< counter-clockwise positive; the paper turns clockwise
  Real ramp_time = 0.0;
  bool rotating_frame = false;  ///< solve in the frame turning with the tank
  Real rho0 = 1260.0;
  Real dx = 0.001;
  int dummy_layers = 4;
  /// The arc length, in spacings, over which the barrel's velocity goes from the tank's
  /// at each corner of the tank to 0 (VelocityLawOf::CornerBlend); 0 = the velocity jump.
  Real corner_blend = 0.0;
};

Scene revolving_tank(const RevolvingTankSpec& spec);

/// An open-topped rectangular tank with a block of fluid in its lower left corner
/// (a tank at rest when the block fills the width; a dam break otherwise).
struct RectangularTankSpec {
  Real width = 0.1, height = 0.1;
  Real fill_width = 0.1, fill_height = 0.05;
  Real rho0 = 1000.0;
  Real dx = 0.0025;
  int dummy_layers = 4;
};

Scene rectangular_tank(const RectangularTankSpec& spec);

/// A circular container of radius R about the origin, completely filled, whose wall
/// starts to turn at t = 0 (spin-up, refdata/analytic.md section 4a). One body (0).
struct CircularContainerSpec {
  Real radius = 0.05;
  Real omega = 1.0;      ///< counter-clockwise positive [rad/s]
  Real ramp_time = 0.0;  ///< 0: impulsive start
  Real rho0 = 1000.0;
  Real dx = 0.0025;
  int dummy_layers = 4;
};

Scene circular_container(const CircularContainerSpec& spec);

/// The annulus between two circles about the origin, completely filled: the outer
/// wall (body 0) fixed, the inner cylinder (body 1) turning (circular Couette flow).
struct AnnulusSpec {
  Real inner_radius = 0.025, outer_radius = 0.05;
  Real inner_omega = 1.0;  ///< counter-clockwise positive [rad/s]
  Real ramp_time = 0.0;
  Real rho0 = 1000.0;
  Real dx = 0.0015625;
  int dummy_layers = 4;
};

Scene annulus(const AnnulusSpec& spec);
inline constexpr int outer_body = 0;
inline constexpr int inner_body = 1;

/// A closed box [0, W] x [0, L], completely filled, whose top wall (the lid, body 1)
/// stays in place and slides along itself with speed U (lid-driven cavity: a square,
/// W = L). The fixed walls (body 0) own the lid's corners.
struct CavitySpec {
  Real size = 0.1;   ///< L, the height
  Real width = 0.0;  ///< W; 0: the size (a square)
  Real lid_speed = 0.01;
  Real rho0 = 1000.0;
  Real dx = 0.0025;
  int dummy_layers = 4;
};

Scene cavity(const CavitySpec& spec);
inline constexpr int lid_body = 1;

/// An open shallow tank [0, L] x [0, H] filled to depth d on a lattice, whose floor (the
/// belt, body 1) stays in place and slides along itself at speed U to +x; the end walls
/// (body 0) rest. The end walls own the floor's two corner wall particles and the corner
/// dummy blocks, so the velocity jump sits between the belt's end particles and the
/// corners, as at the cavity's lid.
struct BeltTankSpec {
  Real length = 0.1, depth = 0.01;
  Real wall_height = 0.02;
  Real belt_speed = 0.01;
  Real rho0 = 1000.0;
  Real dx = 0.0005;
  int dummy_layers = 4;
};

Scene belt_tank(const BeltTankSpec& spec);
inline constexpr int belt_body = 1;

/// A box [0, W) x [0, H) filled with fluid on a lattice, periodic along both axes (the
/// case sets SchemeSettings::periodic): no walls, no bodies. The initial velocity is
/// rest, or the Taylor-Green vortex u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky) with
/// k = 2 pi / W (a square box), an exact decaying solution of the Navier-Stokes equations.
struct PeriodicBoxSpec {
  enum class Initial { rest, taylor_green };
  Real width = 0.1, height = 0.1;
  Initial initial = Initial::taylor_green;
  Real velocity = 0.01;  ///< U
  Real rho0 = 1000.0;
  Real dx = 0.0025;
};

Scene periodic_box(const PeriodicBoxSpec& spec);

/// A channel between two straight walls at y = 0 and y = height, periodic along x over
/// [0, length) (the caller sets the scheme's periodicity to match): body 0 is the lower
/// wall, at rest; body 1 the upper wall, which slides along itself at top_velocity
/// (plane Couette flow) or rests (Poiseuille flow, driven by a body force). The walls run
/// across the periodic ends, so they have no end particles and no corners.
struct PeriodicChannelSpec {
  Real length = 0.0005, height = 0.001;
  Real top_velocity = 0.0;
  Real rho0 = 1000.0;
  Real dx = 5e-5;
  int dummy_layers = 4;
};

Scene periodic_channel(const PeriodicChannelSpec& spec);

/// Body index of the tank and the barrel in revolving_tank().
inline constexpr int tank_body = 0;
inline constexpr int barrel_body = 1;

}  // namespace isph::geometry
