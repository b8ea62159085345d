#pragma once
// Particle storage as a structure of arrays.
#include <algorithm>
#include <string>
#include <vector>

#include "isph/core/types.hpp"

namespace isph {

/// What a particle is. Fluid particles move by the scheme; wall particles sit on a
/// wall line and carry an unknown pressure; dummy particles sit outside the wall and
/// copy the pressure of their wall particle (paper section 5.1).
enum class Kind : std::uint8_t { fluid = 0, wall = 1, dummy = 2 };

inline const char* to_string(Kind k) {
  switch (k) {
    case Kind::fluid: return "fluid";
    case Kind::wall: return "wall";
    case Kind::dummy: return "dummy";
  }
  return "?";
}

/// All particles of a simulation. Boundary particles keep their reference position
/// x0 (at t = 0) so that each body's motion law sets positions as a pure function of
/// time and nothing drifts.
template <int D>
struct Particles {
  std::vector<Vec<D>> x;    ///< position [m]
  std::vector<Vec<D>> v;    ///< velocity [m/s]
  std::vector<Vec<D>> x0;   ///< reference position at t = 0 (boundary particles)
  std::vector<Real> m;      ///< mass [kg] (2D: per unit depth)
  std::vector<Real> rho;    ///< summation density, Eq. 8 [kg/m^3]
  std::vector<Real> p;      ///< pressure [Pa]
  std::vector<Kind> kind;
  std::vector<std::int32_t> body;    ///< body index, -1 for fluid
  std::vector<std::int32_t> mirror;  ///< dummy: the wall particle whose pressure it copies; else -1
  std::vector<std::uint8_t> free_surface;  ///< 1 if on the free surface (p = 0 Dirichlet)
  std::vector<std::int64_t> id;      ///< stable particle id (the index may change: Simulation::reorder_particles)
  std::vector<Vec<D>> n0;   ///< wall particles: unit outward normal at t = 0 (zero otherwise)
  std::vector<Vec<D>> n;    ///< wall particles: the normal now

  [[nodiscard]] std::size_t size() const { return x.size(); }

  /// Gives back the storage that add()'s growth left unused (up to half of every array).
  void shrink_to_fit() {
    x.shrink_to_fit();
    v.shrink_to_fit();
    x0.shrink_to_fit();
    m.shrink_to_fit();
    rho.shrink_to_fit();
    p.shrink_to_fit();
    kind.shrink_to_fit();
    body.shrink_to_fit();
    mirror.shrink_to_fit();
    free_surface.shrink_to_fit();
    id.shrink_to_fit();
    n0.shrink_to_fit();
    n.shrink_to_fit();
  }

  /// Appends one particle and returns its index.
  std::size_t add(const Vec<D>& pos, const Vec<D>& vel, Real mass, Real density, Kind k,
                  std::int32_t body_index = -1, std::int32_t mirror_index = -1,
                  const Vec<D>& normal = Vec<D>::Zero()) {
    const std::size_t i = x.size();
    x.push_back(pos);
    v.push_back(vel);
    x0.push_back(pos);
    m.push_back(mass);
    rho.push_back(density);
    p.push_back(0.0);
    kind.push_back(k);
    body.push_back(body_index);
    mirror.push_back(mirror_index);
    free_surface.push_back(0);
    id.push_back(static_cast<std::int64_t>(i));
    n0.push_back(normal);
    n.push_back(normal);
    return i;
  }

  /// The indices in increasing id: a simulation may renumber its particles
  /// (Simulation::reorder_particles), so outputs that promise one order per particle go by id.
  [[nodiscard]] std::vector<std::size_t> by_id() const {
    std::vector<std::size_t> order(size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    if (!std::is_sorted(id.begin(), id.end()))
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    return order;
  }

  [[nodiscard]] std::size_t count(Kind k) const {
    std::size_t c = 0;
    for (Kind q : kind) c += (q == k);
    return c;
  }
};

}  // namespace isph
