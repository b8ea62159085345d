#pragma once
// The numbers that test the paper's section 6 statements, as functions of plain particle
// sets: a free-surface fit (tilt and curvature), centroids, where a point lies in the
// tank as seen in the picture (left zone, bottom, lower right corner, ...), the
// clearance between the fluid and the walls, and the metrics of one moment of a run.
// Everything here is geometry and statistics on given particles; no physics is solved.
#include <string>
#include <vector>

#include "isph/core/types.hpp"

namespace isph::reproduce {

/// The tank in its own frame (where it stands at t = 0, alpha = 0): an annular sector
/// about the origin from radius R - depth (the tank bottom) to R (the barrel), centred
/// on direction start_angle, opening opening_angle.
struct TankShape {
  Real barrel_radius = 0.1;
  Real tank_depth = 0.05;
  Real opening_angle = 1.0;
  Real start_angle = pi;

  [[nodiscard]] Real bottom_radius() const { return barrel_radius - tank_depth; }
  /// Polar angle of q relative to the mid-line, in (-pi, pi].
  [[nodiscard]] Real angle_from_midline(const Vec2& q) const;
  /// Shortest distance from q (tank frame, inside the tank) to any of the four wall
  /// lines: the two radial side walls, the bottom arc and the barrel arc.
  [[nodiscard]] Real distance_to_walls(const Vec2& q) const;
};

/// y = a (u - u_mid)^2 + b (u - u_mid) + c, fitted by least squares. Because u is
/// measured from the middle of the points' u range, b is the slope at the middle:
/// tilt = atan(b), curvature = 2a / (1 + b^2)^(3/2) (signed: > 0 bowed down, a valley).
struct QuadraticFit {
  bool valid = false;       ///< false with fewer than 3 points or all at one u
  std::size_t points = 0;
  Real a = 0, b = 0, c = 0;
  Real u_mid = 0, u_min = 0, u_max = 0;
  Real tilt = 0;            ///< [rad], counter-clockwise positive (rising to the right)
  Real curvature = 0;       ///< [1/m]
  Real bow = 0;             ///< a (half span)^2: how far the parabola leaves its chord at the middle [m]
  Real rms = 0;             ///< rms of the residuals [m]
  [[nodiscard]] Real at(Real u) const { return a * (u - u_mid) * (u - u_mid) + b * (u - u_mid) + c; }
};

QuadraticFit fit_quadratic(const std::vector<Vec2>& points);

/// Mean of the points (zero for none).
Vec2 centroid(const std::vector<Vec2>& points);

/// Where a point lies in the tank as the picture shows it (lab orientation).
/// across: fraction of the opening angle from the picture-left side wall (0) to the
/// picture-right one (1); left/right are decided by the lab x of the walls' middles.
/// height: distance from the lower arc (the tank bottom when the tank is above the
/// barrel's centre, the barrel when below) as a fraction of the fluid's extent from that
/// arc. The zone: across < 1/3 left, > 2/3 right, else middle; height < 1/3 lower.
/// Lower + left/middle/right: "lower left corner", "bottom", "lower right corner";
/// above that: "left zone", "middle", "right zone".
struct ZonePosition {
  Real across = 0, height = 0;
  std::string zone;
};

/// Distance of q (tank frame) from the lower arc at lab angle `lab_angle` (the tank's
/// rotation from its start, counter-clockwise positive).
Real height_above_lower_arc(const TankShape& tank, const Vec2& q, Real lab_angle);

ZonePosition classify(const TankShape& tank, const Vec2& q, Real lab_angle, Real fluid_extent);

/// Clearance along one wall line. Samples at dx/2 along the wall that lie below the
/// fitted free surface (lab vertical, by more than dx) should touch the fluid; for each
/// the distance d to its nearest fluid particle is taken. At rest d <= dx/sqrt(2)
/// (particles sit dx/2 off the wall, dx apart).
struct WallGap {
  std::string wall;       ///< "trailing side wall", "leading side wall", "tank bottom", "barrel"
  std::size_t samples = 0;  ///< submerged samples
  Real largest = 0;       ///< largest d over the submerged samples [m]
  Real area = 0;          ///< sum over them of max(0, d - dx) * (dx/2): empty area between wall and fluid [m^2]
};

/// leading: the side wall that leads in the turn (at start_angle - opening/2 for a
/// clockwise turn). Points are fluid positions in the tank frame.
std::vector<WallGap> wall_gaps(const TankShape& tank, const std::vector<Vec2>& fluid_tank, const QuadraticFit& surface,
                               Real lab_angle, bool clockwise, Real dx);

/// The fluid at one moment, frame-independent: positions in the lab and in the tank
/// frame, velocities in the lab and relative to the tank (in the tank frame).
struct FluidState {
  Real alpha = 0;       ///< turn angle since the start [rad], positive in the sense of turning
  Real lab_angle = 0;   ///< the tank's rotation, counter-clockwise positive (-alpha for a clockwise turn)
  std::vector<Vec2> x_lab, x_tank, v_lab, v_rel;
  std::vector<Real> p;
  std::vector<std::uint8_t> surface;  ///< free-surface flag of the scheme (Eq. 8 density below threshold)
};

struct MomentMetrics {
  Real alpha = 0;
  QuadraticFit surface;     ///< fit to the free-surface particles in lab coordinates, > 2 dx from every wall
  Real barrel_tip = 0;      ///< mean height above the fit of free-surface particles within 3 dx of the barrel [m]
  std::size_t tip_points = 0;
  Real mean_speed = 0;      ///< mean |v| in the lab [m/s]
  Real mean_relative_speed = 0;  ///< mean |v - omega x r| (relative to the tank) [m/s]
  Real p_min = 0, p_max = 0;
  Vec2 p_max_tank = Vec2::Zero();   ///< where the smoothed pressure is largest (tank frame)
  Real p_max_smoothed = 0;          ///< that smoothed value [Pa]
  ZonePosition p_max_zone;
  Real fluid_extent = 0;            ///< the fluid's largest distance from the lower arc [m]
  Vec2 centroid_tank = Vec2::Zero();
  Real mean_speed_bottom = 0, mean_speed_right = 0;  ///< lab speed in the "bottom" zone and in the right third
  std::vector<WallGap> gaps;
};

/// Pressure smoothing for locating the maximum: the mean over the fluid particles within
/// 2.5 dx (itself included), so that one particle's noise does not pick the place.
MomentMetrics measure_moment(const TankShape& tank, const FluidState& s, bool clockwise, Real dx);

}  // namespace isph::reproduce
