#include "isph/validate/contour_front.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace isph::validate {

Real contour_front(const ContourArea<2>& contour, const Vec2& seed) {
  constexpr Real iso = 0.5;  // the edge of a half-plane of fluid, by the kernel's symmetry
  const auto& c = contour.node_values();
  const std::int64_t nx = contour.nodes()[0], ny = contour.nodes()[1];
  const Vec2 o = contour.origin(), g = contour.node_spacing();
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  if (nx < 2 || ny < 2 || static_cast<std::int64_t>(c.size()) != nx * ny) return nan;
  const auto at = [&](std::int64_t i, std::int64_t j) { return c[static_cast<std::size_t>(j * nx + i)]; };
  const auto inside = [&](std::int64_t i, std::int64_t j) { return i >= 0 && i < nx && j >= 0 && j < ny; };
  // The start: the node nearest the seed, or the largest C of its eight neighbours.
  std::int64_t si = std::llround((seed.x() - o.x()) / g.x()), sj = std::llround((seed.y() - o.y()) / g.y());
  if (!inside(si, sj) || at(si, sj) < iso) {
    std::int64_t bi = -1, bj = -1;
    Real best = iso;
    for (std::int64_t dj = -1; dj <= 1; ++dj)
      for (std::int64_t di = -1; di <= 1; ++di)
        if (inside(si + di, sj + dj) && at(si + di, sj + dj) >= best) {
          best = at(si + di, sj + dj);
          bi = si + di;
          bj = sj + dj;
        }
    if (bi < 0) return nan;
    si = bi;
    sj = bj;
  }
  std::vector<std::uint8_t> in(c.size(), 0);
  std::vector<std::int64_t> queue{sj * nx + si};
  in[static_cast<std::size_t>(queue.front())] = 1;
  Real front = -std::numeric_limits<Real>::infinity();
  for (std::size_t q = 0; q < queue.size(); ++q) {  // breadth first
    const std::int64_t i = queue[q] % nx, j = queue[q] / nx;
    // The reach of this node along +x: to the next node if it is in the region too (the
    // search gets there), else to where C falls to 1/2 on the way.
    Real reach = o.x() + static_cast<Real>(i) * g.x();
    if (i + 1 < nx && at(i + 1, j) < iso) reach += g.x() * (at(i, j) - iso) / (at(i, j) - at(i + 1, j));
    front = std::max(front, reach);
    const std::int64_t di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const std::int64_t a = i + di[k], b = j + dj[k];
      if (!inside(a, b) || at(a, b) < iso) continue;
      const auto id = static_cast<std::size_t>(b * nx + a);
      if (in[id]) continue;
      in[id] = 1;
      queue.push_back(b * nx + a);
    }
  }
  return front;
}

}  // namespace isph::validate
