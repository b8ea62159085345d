#pragma once
// Fluid fills: particles on concentric rings (Monaghan 2006, as the paper's section
// 5.1 does) or on a square lattice.
#include <vector>

#include "isph/core/types.hpp"

namespace isph::geometry {

struct FluidPoint {
  Vec2 x;
  Real volume;
};

/// An annular sector about `centre`: radii r_in..r_out, angles theta1..theta2 (theta1 < theta2).
struct AnnularSector {
  Vec2 centre = Vec2::Zero();
  Real r_in = 0.05, r_out = 0.1;
  Real theta1 = 0.0, theta2 = 1.0;

  /// The membership test with its trigonometry done once, for a loop over many points.
  struct Test {
    Vec2 centre;
    Real r_in, r_out;
    Vec2 mid;       ///< unit vector along the sector's mid-line
    Real cos_half;  ///< cosine of half the opening
    bool full;      ///< an opening of 2 pi or more
    [[nodiscard]] bool operator()(const Vec2& p) const;
  };
  [[nodiscard]] Test test() const;

  [[nodiscard]] Real area() const { return 0.5 * (theta2 - theta1) * (r_out * r_out - r_in * r_in); }
  [[nodiscard]] bool contains(const Vec2& p) const { return test()(p); }
};

/// The height y_s of a horizontal free surface below which the sector holds the
/// fraction `fill` (0 < fill < 1) of its area (bisection on a polar quadrature).
Real sector_fill_level(const AnnularSector& s, Real fill);

/// Rings at radii r_in + (k + 1/2) dr, dr ~ dx, each with particles at equal angular
/// intervals ~ dx / r, keeping those strictly below y = level.
std::vector<FluidPoint> ring_fill(const AnnularSector& s, Real dx, Real level);

/// Square lattice at (i + 1/2) dx over [x0, x0 + width] x [y0, y0 + height].
std::vector<FluidPoint> lattice_fill(Vec2 lower_left, Real width, Real height, Real dx);

}  // namespace isph::geometry
