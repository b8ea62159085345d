#pragma once
// Particle shifting (Lind et al. 2012), not part of the paper's scheme: each interior
// fluid particle moves by -D grad C, D = A h |v| dt, with C the kernel sum and its
// tensile correction; particles on the free surface are not shifted, or with
// shifting.surface = "tangential" shifted along the surface (SurfaceShifting). With
// shifting.stability_limit, D is at most 1 / lambda_max (shifting_stability.hpp).
#include <cstdint>
#include <vector>

#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

template <int D>
class ParticleShifting {
 public:
  /// Shifts the fluid particles of p. `work` is a per-particle scratch array of the
  /// step's (the displacements go there first, so every particle sees one configuration).
  void apply(Real dt, Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const NeighborList& nl,
             const SchemeSettingsOf<D>& s, const AnyKernel<D>& kernel, std::vector<Vec<D>>& work);

 private:
  template <bool Limited, class K>
  void apply_with(const K& kernel, Real dt, Real d_max, Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                  const NeighborList& nl, const SchemeSettingsOf<D>& s, std::vector<Vec<D>>& work);
  /// 1 / lambda_max for the kernel's h and the spacing it was computed for (0: not yet).
  [[nodiscard]] Real diffusion_limit(const AnyKernel<D>& kernel, Real dx);
  std::vector<std::vector<Real>> scratch_;  ///< per-thread rows of separations and kernel terms
  Real limit_h_ = 0.0, limit_dx_ = 0.0, limit_ = 0.0;
};

}  // namespace isph
