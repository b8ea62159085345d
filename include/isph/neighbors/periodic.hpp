#pragma once
// Periodic directions of the domain. A periodic axis wraps positions into [lo, hi) and
// measures every pair separation by its nearest image, so that the neighbour search
// and every operator see a domain without ends along it.
#include <array>
#include <cmath>

#include "isph/core/types.hpp"

namespace isph {

template <int D>
struct Periodicity {
  std::array<bool, D> axis{};  ///< periodic along axis d
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Zero();

  [[nodiscard]] bool any() const {
    for (bool a : axis)
      if (a) return true;
    return false;
  }
  [[nodiscard]] Real length(int d) const { return hi[d] - lo[d]; }

  /// The nearest image of a separation x_i - x_j.
  [[nodiscard]] Vec<D> nearest(Vec<D> r) const {
    for (int d = 0; d < D; ++d)
      if (axis[d]) r[d] -= length(d) * std::round(r[d] / length(d));
    return r;
  }
  /// A position moved into [lo, hi) along the periodic axes.
  [[nodiscard]] Vec<D> wrap(Vec<D> x) const {
    for (int d = 0; d < D; ++d) {
      if (!axis[d]) continue;
      const Real L = length(d);
      x[d] = lo[d] + (x[d] - lo[d]) - L * std::floor((x[d] - lo[d]) / L);
      if (x[d] >= hi[d]) x[d] = lo[d];  // round-off at the upper end
    }
    return x;
  }
};

}  // namespace isph
