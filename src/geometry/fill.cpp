#include "isph/geometry/fill.hpp"

#include <cmath>
#include <stdexcept>

namespace isph::geometry {

AnnularSector::Test AnnularSector::test() const {
  const Real half = 0.5 * (theta2 - theta1);
  const Real mid = 0.5 * (theta1 + theta2);
  return {centre, r_in, r_out, Vec2(std::cos(mid), std::sin(mid)), std::cos(half), half >= pi};
}

bool AnnularSector::Test::operator()(const Vec2& p) const {
  const Vec2 r = p - centre;
  const Real rn = r.norm();
  if (rn < r_in || rn > r_out) return false;
  // The angle from the sector's mid-line is at most half the opening: valid for any
  // theta1, and without an atan2 (the runner asks this of every particle every step).
  if (full) return true;
  return r.dot(mid) >= rn * cos_half - 1e-12 * rn;
}

Real sector_fill_level(const AnnularSector& s, Real fill) {
  if (!(fill > 0.0 && fill < 1.0)) throw std::invalid_argument("sector_fill_level: fill must be in (0, 1)");
  constexpr int nr = 400, nt = 400;
  const Real dr = (s.r_out - s.r_in) / nr, dt = (s.theta2 - s.theta1) / nt;
  auto area_below = [&](Real y) {
    Real a = 0.0;
    for (int i = 0; i < nr; ++i) {
      const Real r = s.r_in + (i + 0.5) * dr;
      for (int j = 0; j < nt; ++j) {
        const Real th = s.theta1 + (j + 0.5) * dt;
        if (s.centre.y() + r * std::sin(th) < y) a += r * dr * dt;
      }
    }
    return a;
  };
  const Real total = area_below(std::numeric_limits<Real>::max());
  Real lo = s.centre.y() - s.r_out, hi = s.centre.y() + s.r_out;
  for (int it = 0; it < 60; ++it) {
    const Real mid = 0.5 * (lo + hi);
    (area_below(mid) < fill * total ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<FluidPoint> ring_fill(const AnnularSector& s, Real dx, Real level) {
  if (!(dx > 0.0)) throw std::invalid_argument("ring_fill: dx must be positive");
  std::vector<FluidPoint> out;
  const int nr = std::max(1, static_cast<int>(std::lround((s.r_out - s.r_in) / dx)));
  const Real dr = (s.r_out - s.r_in) / nr;
  // A particle exactly on the surface line (the middle of a ring when the surface runs
  // through the centre) is left out: "strictly below", with a margin far below dx.
  const Real margin = 1e-9 * dx;
  for (int k = 0; k < nr; ++k) {
    const Real r = s.r_in + (k + 0.5) * dr;
    const int nt = std::max(1, static_cast<int>(std::lround(r * (s.theta2 - s.theta1) / dx)));
    const Real dth = (s.theta2 - s.theta1) / nt;
    for (int j = 0; j < nt; ++j) {
      const Real th = s.theta1 + (j + 0.5) * dth;
      const Vec2 p = s.centre + r * Vec2(std::cos(th), std::sin(th));
      if (p.y() < level - margin) out.push_back({p, r * dth * dr});
    }
  }
  return out;
}

std::vector<FluidPoint> lattice_fill(Vec2 lower_left, Real width, Real height, Real dx) {
  if (!(dx > 0.0)) throw std::invalid_argument("lattice_fill: dx must be positive");
  std::vector<FluidPoint> out;
  const int nx = static_cast<int>(std::lround(width / dx)), ny = static_cast<int>(std::lround(height / dx));
  out.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) out.push_back({lower_left + Vec2((i + 0.5) * dx, (j + 0.5) * dx), dx * dx});
  return out;
}

}  // namespace isph::geometry
