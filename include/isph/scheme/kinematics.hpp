#pragma once
// The two per-particle stages of a step that need no data of their own: the free-surface
// detection (with the density the operators use) and the position update.
#include <cstdint>
#include <vector>

#include "isph/particles/particles.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

/// Eq. 8's summation density (p.rho, computed with the pairs) below threshold * rho0
/// flags a fluid particle free surface (p = 0); rho_op is the density of the operators.
template <int D>
void detect_free_surface(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, std::vector<Real>& rho_op,
                         const SchemeSettingsOf<D>& s) {
  const Real limit = s.free_surface_threshold * s.rho0;
  const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    // Only fluid particles can be on the free surface; a wall particle takes its
    // pressure from the fluid next to it (and p = 0 when no fluid is near). Boundary
    // particles carry the reference density (their lists hold only fluid neighbours).
    if (!is_fluid[i]) {
      p.rho[i] = s.rho0;
      rho_op[i] = s.rho0;
      p.free_surface[i] = 0;
      continue;
    }
    rho_op[i] = s.operator_density == OperatorDensity::summation ? p.rho[i] : s.rho0;
    // Section 5.2 (after Shao 2012): the summation density of Eq. 8 has dropped
    // below the threshold.
    p.free_surface[i] = p.rho[i] < limit;
  }
}

/// r^{n+1} = r^n + dt (v^{n+1} + v^n) / 2 (Eq. 7), or r^n + dt v^{n+1}
/// (SchemeSettings::position_update), wrapped along the periodic axes.
template <int D>
void advect(Real dt, Particles<D>& p, const std::vector<Vec<D>>& v_old, const std::vector<std::uint8_t>& is_fluid,
            const SchemeSettingsOf<D>& s) {
  const auto n = static_cast<std::int64_t>(p.size());
  const bool wrap = s.periodic.any();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!is_fluid[i]) continue;
    if (s.position_update == PositionUpdate::trapezoidal)
      p.x[i] += (0.5 * dt) * (p.v[i] + v_old[i]);  // Eq. 7
    else
      p.x[i] += dt * p.v[i];
    if (wrap) p.x[i] = s.periodic.wrap(p.x[i]);
  }
}

}  // namespace isph
