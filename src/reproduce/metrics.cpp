#include "isph/reproduce/metrics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace isph::reproduce {

namespace {

Vec2 unit(Real th) { return {std::cos(th), std::sin(th)}; }

Real segment_distance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const Real s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - (a + s * ab)).norm();
}

Real wrap(Real a) {
  while (a > pi) a -= 2.0 * pi;
  while (a <= -pi) a += 2.0 * pi;
  return a;
}

}  // namespace

Real TankShape::angle_from_midline(const Vec2& q) const { return wrap(std::atan2(q.y(), q.x()) - start_angle); }

Real TankShape::distance_to_walls(const Vec2& q) const {
  const Real rb = bottom_radius(), R = barrel_radius, half = 0.5 * opening_angle;
  const Real r = q.norm();
  const Real psi = angle_from_midline(q);
  Real d = std::numeric_limits<Real>::infinity();
  for (const Real side : {-half, half}) {
    const Vec2 e = unit(start_angle + side);
    d = std::min(d, segment_distance(q, rb * e, R * e));
  }
  // Arcs: the radial distance where q is within the opening, else to the arc's ends
  // (which the side walls' segments already cover).
  if (std::abs(psi) <= half) d = std::min({d, std::abs(r - rb), std::abs(R - r)});
  return d;
}

QuadraticFit fit_quadratic(const std::vector<Vec2>& points) {
  QuadraticFit f;
  f.points = points.size();
  if (points.size() < 3) return f;
  f.u_min = std::numeric_limits<Real>::infinity();
  f.u_max = -f.u_min;
  for (const auto& q : points) {
    f.u_min = std::min(f.u_min, q.x());
    f.u_max = std::max(f.u_max, q.x());
  }
  if (!(f.u_max > f.u_min)) return f;
  f.u_mid = 0.5 * (f.u_min + f.u_max);
  // Normal equations in the centred (and scaled, for conditioning) variable s = (u - u_mid) / half.
  const Real half = 0.5 * (f.u_max - f.u_min);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const auto& q : points) {
    const Real s = (q.x() - f.u_mid) / half;
    const Eigen::Vector3d phi(s * s, s, 1.0);
    M += phi * phi.transpose();
    r += phi * q.y();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  if (lu.rank() < 3) return f;
  const Eigen::Vector3d k = lu.solve(r);
  f.a = k[0] / (half * half);
  f.b = k[1] / half;
  f.c = k[2];
  f.valid = true;
  f.tilt = std::atan(f.b);
  f.curvature = 2.0 * f.a / std::pow(1.0 + f.b * f.b, 1.5);
  f.bow = f.a * half * half;
  Real ss = 0.0;
  for (const auto& q : points) ss += (q.y() - f.at(q.x())) * (q.y() - f.at(q.x()));
  f.rms = std::sqrt(ss / static_cast<Real>(points.size()));
  return f;
}

Vec2 centroid(const std::vector<Vec2>& points) {
  Vec2 c = Vec2::Zero();
  for (const auto& q : points) c += q;
  return points.empty() ? c : Vec2(c / static_cast<Real>(points.size()));
}

Real height_above_lower_arc(const TankShape& tank, const Vec2& q, Real lab_angle) {
  // The tank above the barrel's centre rests on its bottom arc, below it on the barrel.
  const bool above = std::sin(tank.start_angle + lab_angle) >= 0.0;
  const Real r = q.norm();
  return above ? r - tank.bottom_radius() : tank.barrel_radius - r;
}

ZonePosition classify(const TankShape& tank, const Vec2& q, Real lab_angle, Real fluid_extent) {
  const Real half = 0.5 * tank.opening_angle;
  const Real rm = 0.5 * (tank.bottom_radius() + tank.barrel_radius);
  const Real x_minus = rotate(rm * unit(tank.start_angle - half), lab_angle).x();
  const Real x_plus = rotate(rm * unit(tank.start_angle + half), lab_angle).x();
  const Real psi_left = x_minus <= x_plus ? -half : half;
  ZonePosition z;
  z.across = (tank.angle_from_midline(q) - psi_left) / (-2.0 * psi_left);
  z.height = height_above_lower_arc(tank, q, lab_angle) / std::max(fluid_extent, 1e-300);
  const int col = z.across < 1.0 / 3.0 ? 0 : z.across > 2.0 / 3.0 ? 2 : 1;
  const bool lower = z.height < 1.0 / 3.0;
  static constexpr const char* lower_names[] = {"lower left corner", "bottom", "lower right corner"};
  static constexpr const char* upper_names[] = {"left zone", "middle", "right zone"};
  z.zone = lower ? lower_names[col] : upper_names[col];
  return z;
}

std::vector<WallGap> wall_gaps(const TankShape& tank, const std::vector<Vec2>& fluid_tank, const QuadraticFit& surface,
                               Real lab_angle, bool clockwise, Real dx) {
  const Real rb = tank.bottom_radius(), R = tank.barrel_radius, half = 0.5 * tank.opening_angle;
  const Real ds = 0.5 * dx;
  struct Line {
    std::string name;
    std::vector<Vec2> samples;
  };
  std::vector<Line> lines(4);
  // The side wall at start - half leads a clockwise turn, the one at start + half trails.
  const Real lead = clockwise ? -half : half;
  lines[0].name = "trailing side wall";
  lines[1].name = "leading side wall";
  lines[2].name = "tank bottom";
  lines[3].name = "barrel";
  const auto radial_n = static_cast<int>(std::ceil(tank.tank_depth / ds));
  for (int k = 0; k <= radial_n; ++k) {
    const Real r = rb + tank.tank_depth * k / radial_n;
    lines[0].samples.push_back(r * unit(tank.start_angle - lead));
    lines[1].samples.push_back(r * unit(tank.start_angle + lead));
  }
  for (const auto& [idx, radius] : {std::pair<int, Real>{2, rb}, std::pair<int, Real>{3, R}}) {
    const auto n = static_cast<int>(std::ceil(tank.opening_angle * radius / ds));
    for (int k = 0; k <= n; ++k)
      lines[idx].samples.push_back(radius * unit(tank.start_angle - half + tank.opening_angle * k / n));
  }
  std::vector<WallGap> out;
  for (const auto& line : lines) {
    WallGap g;
    g.wall = line.name;
    if (surface.valid && !fluid_tank.empty()) {
      for (const auto& w : line.samples) {
        const Vec2 wl = rotate(w, lab_angle);
        const Real ys = surface.at(std::clamp(wl.x(), surface.u_min, surface.u_max));
        if (!(wl.y() < ys - dx)) continue;
        Real d2 = std::numeric_limits<Real>::infinity();
        for (const auto& q : fluid_tank) d2 = std::min(d2, (q - w).squaredNorm());
        const Real d = std::sqrt(d2);
        ++g.samples;
        g.largest = std::max(g.largest, d);
        g.area += std::max<Real>(0.0, d - dx) * ds;
      }
    }
    out.push_back(g);
  }
  return out;
}

MomentMetrics measure_moment(const TankShape& tank, const FluidState& s, bool clockwise, Real dx) {
  MomentMetrics m;
  m.alpha = s.alpha;
  const std::size_t n = s.x_lab.size();
  if (n == 0) return m;
  std::vector<Vec2> fit_points;
  for (std::size_t i = 0; i < n; ++i)
    if (s.surface[i] && tank.distance_to_walls(s.x_tank[i]) > 2.0 * dx) fit_points.push_back(s.x_lab[i]);
  m.surface = fit_quadratic(fit_points);
  if (m.surface.valid) {
    Real sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!s.surface[i] || tank.barrel_radius - s.x_tank[i].norm() > 3.0 * dx) continue;
      sum += s.x_lab[i].y() - m.surface.at(s.x_lab[i].x());
      ++m.tip_points;
    }
    if (m.tip_points) m.barrel_tip = sum / static_cast<Real>(m.tip_points);
  }
  m.p_min = std::numeric_limits<Real>::infinity();
  m.p_max = -m.p_min;
  for (std::size_t i = 0; i < n; ++i) {
    m.mean_speed += s.v_lab[i].norm();
    m.mean_relative_speed += s.v_rel[i].norm();
    m.p_min = std::min(m.p_min, s.p[i]);
    m.p_max = std::max(m.p_max, s.p[i]);
  }
  m.mean_speed /= static_cast<Real>(n);
  m.mean_relative_speed /= static_cast<Real>(n);
  // The smoothed pressure's largest value and its place.
  const Real r2 = (2.5 * dx) * (2.5 * dx);
  m.p_max_smoothed = -std::numeric_limits<Real>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    Real sum = 0.0;
    int k = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if ((s.x_tank[j] - s.x_tank[i]).squaredNorm() > r2) continue;
      sum += s.p[j];
      ++k;
    }
    const Real ps = sum / k;
    if (ps > m.p_max_smoothed) {
      m.p_max_smoothed = ps;
      m.p_max_tank = s.x_tank[i];
    }
  }
  Real extent = 0.0;
  for (std::size_t i = 0; i < n; ++i) extent = std::max(extent, height_above_lower_arc(tank, s.x_tank[i], s.lab_angle));
  m.fluid_extent = extent;
  m.p_max_zone = classify(tank, m.p_max_tank, s.lab_angle, extent);
  m.centroid_tank = centroid(s.x_tank);
  Real sb = 0.0, sr = 0.0;
  int nb = 0, nr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto z = classify(tank, s.x_tank[i], s.lab_angle, extent);
    if (z.zone == "bottom") {
      sb += s.v_lab[i].norm();
      ++nb;
    }
    if (z.across > 2.0 / 3.0) {
      sr += s.v_lab[i].norm();
      ++nr;
    }
  }
  m.mean_speed_bottom = nb ? sb / nb : 0.0;
  m.mean_speed_right = nr ? sr / nr : 0.0;
  m.gaps = wall_gaps(tank, s.x_tank, m.surface, s.lab_angle, clockwise, dx);
  return m;
}

}  // namespace isph::reproduce
