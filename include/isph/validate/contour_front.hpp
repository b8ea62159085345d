#pragma once
// The farthest reach, along +x, of a fluid's kernel-sum region joined to a seed point
// (cases/dam-break/README.md, "How it is compared"): the surge front of a collapsing column
// read where the SPH fluid itself ends, C = 1/2, rather than at a particle.
#include "isph/diagnostics/contour_area.hpp"

namespace isph::validate {

/// After contour.measure(...): the nodes of its grid with C >= 1/2 that are joined to the
/// node nearest `seed` through nodes with C >= 1/2 (each to its four grid neighbours) form
/// the body. Returns the largest x over the body, each node's x carried on along +x to
/// where C, linear between it and its neighbour, falls to 1/2. NaN where the node at the
/// seed (or, failing it, the best of its eight neighbours) has C < 1/2.
[[nodiscard]] Real contour_front(const ContourArea<2>& contour, const Vec2& seed);

}  // namespace isph::validate
