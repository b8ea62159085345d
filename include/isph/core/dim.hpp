#pragma once
// The operations that differ between two and three dimensions, in one place: the
// angular velocity (a scalar about e_z in 2D, a vector in 3D), its cross products, the
// moment of a force, and a rigid rotation. Everything below the case layer that turns,
// spins or takes a torque goes through Dim<D>, so that the scheme is one template.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Geometry>
#pragma GCC diagnostic pop

#include "isph/core/types.hpp"

namespace isph {

template <int D>
struct Dim;

template <>
struct Dim<2> {
  /// An angular velocity (or acceleration): its component along e_z.
  using Spin = Real;
  /// The moment r x f of a force: its z component.
  using Moment = Real;
  static Spin zero_spin() { return 0.0; }
  static bool is_zero(Spin w) { return w == 0.0; }
  /// The spin about the rotation axis at rate w (the axis is e_z in 2D).
  static Spin spin(const Vec2& /*axis*/, Real w) { return w; }
  /// Omega x r.
  static Vec2 cross(Spin w, const Vec2& r) { return {-w * r.y(), w * r.x()}; }
  /// a x b.
  static Moment moment(const Vec2& a, const Vec2& b) { return cross2(a, b); }
  /// -Omega x (Omega x r), the centrifugal acceleration.
  static Vec2 centrifugal(Spin w, const Vec2& r) { return w * w * r; }
  /// -2 Omega x v, the Coriolis acceleration.
  static Vec2 coriolis(Spin w, const Vec2& v) { return 2.0 * w * Vec2(v.y(), -v.x()); }
  /// dOmega/dt x r (the Euler acceleration is its opposite).
  static Vec2 euler(Spin dw, const Vec2& r) { return dw * Vec2(-r.y(), r.x()); }

  /// A rigid rotation by an angle about an axis (e_z in 2D), its cosine and sine kept so
  /// that many vectors turn by one evaluation of them.
  struct Rotation {
    Real c = 1.0, s = 0.0;
    Rotation() = default;
    Rotation(const Vec2& /*axis*/, Real theta) : c(std::cos(theta)), s(std::sin(theta)) {}
    [[nodiscard]] Vec2 operator()(const Vec2& v) const { return rotate(v, c, s); }
  };
};

template <>
struct Dim<3> {
  using Spin = Vec3;
  using Moment = Vec3;
  static Spin zero_spin() { return Vec3::Zero(); }
  static bool is_zero(const Spin& w) { return w == Vec3::Zero(); }
  static Spin spin(const Vec3& axis, Real w) { return w * axis; }
  static Vec3 cross(const Spin& w, const Vec3& r) { return w.cross(r); }
  static Moment moment(const Vec3& a, const Vec3& b) { return a.cross(b); }
  static Vec3 centrifugal(const Spin& w, const Vec3& r) { return -w.cross(w.cross(r)); }
  static Vec3 coriolis(const Spin& w, const Vec3& v) { return -2.0 * w.cross(v); }
  static Vec3 euler(const Spin& dw, const Vec3& r) { return dw.cross(r); }

  /// Rotation by theta about the unit vector `axis` (right-handed).
  struct Rotation {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Rotation() = default;
    Rotation(const Vec3& axis, Real theta) : R(Eigen::AngleAxisd(theta, axis).toRotationMatrix()) {}
    [[nodiscard]] Vec3 operator()(const Vec3& v) const { return R * v; }
  };
};

template <int D>
using Spin = typename Dim<D>::Spin;

}  // namespace isph
