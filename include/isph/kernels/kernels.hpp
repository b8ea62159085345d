#pragma once
// Smoothing kernels: small value types with h as data, support radius 2h.
// A hot loop is templated on the kernel type, so the kernel is chosen once when the
// simulation is built and every call inlines (no virtual call per pair).
#include <algorithm>
#include <cmath>
#include <string_view>
#include <variant>

#include "isph/core/name_table.hpp"
#include "isph/core/types.hpp"

namespace isph {

/// max(t, 0) as (t + |t|) / 2, exact in floating point (t + t = 2t and t + (-t) = 0): a
/// compiler turns std::max(t, 0.0) in the kernels into a branch that skips the powers
/// when t <= 0, and that branch goes either way at random from pair to pair.
[[nodiscard]] inline Real positive_part(Real t) { return 0.5 * (t + std::abs(t)); }

/// W(r) and dW/dr together: the hot loops need both for every pair, and one call shares
/// q = r/h and the branch between them.
struct KernelValue {
  Real w;   ///< W(r)
  Real dw;  ///< dW/dr (non-positive)
};

/// The cubic spline in the form used by Shao & Lo (2003) (Monaghan's M4), paper
/// section 2.3: W = sigma_D / h^D * { 1 - 3/2 q^2 + 3/4 q^3  (0 <= q < 1),
/// 1/4 (2 - q)^3  (1 <= q < 2), 0 }, q = r/h, sigma = 2/3, 10/(7 pi), 1/pi.
template <int D>
struct CubicSpline {
  Real h;

  explicit CubicSpline(Real smoothing_length)
      : h(smoothing_length),
        norm_(sigma() / std::pow(h, D)),
        inv_h_(1.0 / h),
        dnorm_(norm_ / h),
        support_(support_factor * h) {}

  static constexpr Real support_factor = 2.0;
  [[nodiscard]] static constexpr Real sigma() {
    if constexpr (D == 1) return 2.0 / 3.0;
    if constexpr (D == 2) return 10.0 / (7.0 * pi);
    return 1.0 / pi;
  }
  [[nodiscard]] Real support() const { return support_factor * h; }
  [[nodiscard]] Real norm() const { return norm_; }

  [[nodiscard]] Real W(Real r) const { return eval(r).w; }
  /// dW/dr (non-positive).
  [[nodiscard]] Real dW(Real r) const { return eval(r).dw; }
  [[nodiscard]] KernelValue eval(Real r) const {
    // The support test on r itself, so that W is exactly zero from r = 2h on (q = r / h
    // through the rounded 1/h can fall an ulp short of 2 there).
    if (!(r < support_)) return {0.0, 0.0};
    return eval_branchless(r);
  }
  /// eval without a branch (the support as a factor 0 or 1), for loops over many pairs
  /// that the compiler turns into vector instructions; the same values as eval.
  [[nodiscard]] KernelValue eval_branchless(Real r) const {
    // The two pieces as one sum, W = sigma/h^D (1/4 (2-q)+^3 - (1-q)+^3), with
    // (x)+ = max(x, 0): for q < 1 it expands to 1 - 3/2 q^2 + 3/4 q^3. No branch
    // between the pieces, which half the pairs of a step would mispredict.
    const Real in = r < support_ ? 1.0 : 0.0;
    const Real q = r * inv_h_;
    const Real a = positive_part(2.0 - q);
    const Real b = positive_part(1.0 - q);
    return {in * (norm_ * (0.25 * a * a * a - b * b * b)), in * (dnorm_ * (3.0 * b * b - 0.75 * a * a))};
  }

 private:
  Real norm_;     ///< sigma_D / h^D, computed once
  Real inv_h_;    ///< 1/h: a multiplication per pair instead of a division
  Real dnorm_;    ///< sigma_D / h^(D+1)
  Real support_;  ///< 2h
};

/// Wendland C2 (Wendland 1995) scaled to support 2h:
/// W = sigma_D / h^D (1 - q/2)^4 (2q + 1), sigma = 7/(4 pi) in 2D, 21/(16 pi) in 3D.
template <int D>
struct WendlandC2 {
  static_assert(D == 2 || D == 3, "Wendland C2 is defined here for 2D and 3D");
  Real h;

  explicit WendlandC2(Real smoothing_length)
      : h(smoothing_length),
        norm_(sigma() / std::pow(h, D)),
        inv_h_(1.0 / h),
        dnorm_(norm_ / h),
        support_(support_factor * h) {}

  static constexpr Real support_factor = 2.0;
  [[nodiscard]] static constexpr Real sigma() {
    if constexpr (D == 2) return 7.0 / (4.0 * pi);
    return 21.0 / (16.0 * pi);
  }
  [[nodiscard]] Real support() const { return support_factor * h; }
  [[nodiscard]] Real norm() const { return norm_; }

  [[nodiscard]] Real W(Real r) const { return eval(r).w; }
  [[nodiscard]] Real dW(Real r) const { return eval(r).dw; }
  [[nodiscard]] KernelValue eval(Real r) const {
    if (!(r < support_)) return {0.0, 0.0};  // exactly zero from r = 2h on
    return eval_branchless(r);
  }
  [[nodiscard]] KernelValue eval_branchless(Real r) const {
    const Real in = r < support_ ? 1.0 : 0.0;
    const Real q = r * inv_h_;
    const Real a = positive_part(1.0 - 0.5 * q);
    const Real a3 = a * a * a;
    return {in * (norm_ * a3 * a * (2.0 * q + 1.0)), in * (dnorm_ * (-5.0 * q) * a3)};
  }

 private:
  Real norm_;     ///< sigma_D / h^D, computed once
  Real inv_h_;    ///< 1/h
  Real dnorm_;    ///< sigma_D / h^(D+1)
  Real support_;  ///< 2h
};

/// grad_i W(r_i - r_j) = dW/dr * r_ij / |r_ij|; zero at r = 0.
template <class K, int D>
[[nodiscard]] inline Vec<D> grad_W(const K& k, const Vec<D>& rij, Real r) {
  if (r <= 0.0) return Vec<D>::Zero();
  return (k.dW(r) / r) * rij;
}

enum class KernelType { cubic_spline, wendland_c2 };

/// The kernels' names in case files: the only place they are written.
inline const NameTable<KernelType>& kernel_names() {
  static const NameTable<KernelType> names{{KernelType::cubic_spline, "cubic-spline"},
                                           {KernelType::wendland_c2, "wendland-c2"}};
  return names;
}

/// std::logic_error for a name that is not in kernel_names().
inline KernelType kernel_from_name(std::string_view s) { return kernel_names().parse(s); }

template <int D>
using AnyKernel = std::variant<CubicSpline<D>, WendlandC2<D>>;

template <int D>
AnyKernel<D> make_kernel(KernelType t, Real h) {
  if (t == KernelType::wendland_c2) return WendlandC2<D>{h};
  return CubicSpline<D>{h};
}

}  // namespace isph
