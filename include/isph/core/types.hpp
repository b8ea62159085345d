#pragma once
// Basic numeric types shared by every part of the solver.
// GCC 12 reports a false -Wmaybe-uninitialized inside its own AVX-512 intrinsics
// (avx512fintrin.h, _mm256_undefined_pd; GCC bug 105593) wherever Eigen's AVX-512 code is
// inlined, that is in every -march=native build on such a machine. The warning is turned
// off for the lines of these headers only; the pragma's state is recorded by location.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#pragma GCC diagnostic pop
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace isph {

using Real = double;
using Index = std::int64_t;

/// A spatial vector; the dimension D is a template parameter everywhere so that
/// 3D is an instantiation, not a rewrite.
template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;

using Vec2 = Vec<2>;
using Vec3 = Vec<3>;

inline constexpr Real pi = std::numbers::pi_v<Real>;

/// z-component of the 2D cross product (a x b).
inline Real cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Counter-clockwise rotation of a 2D vector by the angle whose cosine and sine are c, s
/// (for loops that turn many vectors by one angle).
inline Vec2 rotate(const Vec2& v, Real c, Real s) { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }

/// Counter-clockwise rotation of a 2D vector by angle theta.
inline Vec2 rotate(const Vec2& v, Real theta) { return rotate(v, std::cos(theta), std::sin(theta)); }

}  // namespace isph
