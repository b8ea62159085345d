#include "isph/geometry/extrude.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace isph::geometry {

namespace {

Vec3 lift(const Vec2& v) { return {v.x(), v.y(), 0.0}; }

}  // namespace

MotionLawOf<3> extruded(const MotionLaw& law) {
  MotionLawOf<3> out;
  out.kind = law.kind == MotionLaw::Kind::fixed ? MotionLawOf<3>::Kind::fixed : MotionLawOf<3>::Kind::rotation;
  out.centre = lift(law.centre);
  out.omega = law.omega;
  out.ramp_time = law.ramp_time;
  out.axis = Vec3::UnitZ();
  return out;
}

BodyOf<3> extruded(const Body& b) {
  if (b.velocity.blend.width > 0.0 && !b.velocity.blend.angles.empty())
    throw std::invalid_argument("extrude: body '" + b.name +
                                "' has a corner blend, which is defined in the plane only");
  BodyOf<3> out;
  out.name = b.name;
  out.position = extruded(b.position);
  using K2 = VelocityLaw::Kind;
  using K3 = VelocityLawOf<3>::Kind;
  switch (b.velocity.kind) {
    case K2::follow: out.velocity.kind = K3::follow; break;
    case K2::zero: out.velocity.kind = K3::zero; break;
    case K2::constant: out.velocity.kind = K3::constant; break;
    case K2::rotation: out.velocity.kind = K3::rotation; break;
  }
  out.velocity.constant = lift(b.velocity.constant);
  out.velocity.rotation = extruded(b.velocity.rotation);
  return out;
}

Scene3 extrude(const Scene& plane, Real dx, Real length, const Periodicity<2>& plane_periodic) {
  if (!(dx > 0.0) || !std::isfinite(dx)) throw std::invalid_argument("extrude: dx must be positive and finite");
  const long layers = std::lround(length / dx);
  if (!std::isfinite(length) || layers < 2 || std::abs(static_cast<Real>(layers) * dx - length) > 1e-9 * length)
    throw std::invalid_argument("extrude: length must be a whole multiple of dx, at least 2 dx (got " +
                                std::to_string(length) + " with dx " + std::to_string(dx) + ")");
  const auto& P2 = plane.particles;
  Scene3 scene;
  for (const auto& b : plane.bodies) scene.bodies.push_back(extruded(b));
  auto& P = scene.particles;

  // Wall rows first (2 per spacing along z), so that a dummy can name the wall particle
  // of its own plane: wall_row[i] is the first of 2D wall particle i's row.
  const long wall_rows = 2 * layers;
  std::vector<std::int64_t> wall_row(P2.size(), -1);
  for (std::size_t i = 0; i < P2.size(); ++i) {
    if (P2.kind[i] != Kind::wall) continue;
    wall_row[i] = static_cast<std::int64_t>(P.size());
    for (long k = 0; k < wall_rows; ++k) {
      const Vec3 x(P2.x[i].x(), P2.x[i].y(), 0.5 * dx * static_cast<Real>(k));
      P.add(x, lift(P2.v[i]), 0.0, P2.rho[i], Kind::wall, P2.body[i], -1, lift(P2.n0[i]));
    }
  }
  // Dummies, then fluid: one per spacing, at the fluid lattice's (k + 1/2) dx, which is
  // wall row 2k + 1.
  for (const Kind kind : {Kind::dummy, Kind::fluid})
    for (std::size_t i = 0; i < P2.size(); ++i) {
      if (P2.kind[i] != kind) continue;
      const auto w = kind == Kind::dummy ? P2.mirror[i] : -1;
      if (kind == Kind::dummy && (w < 0 || wall_row[static_cast<std::size_t>(w)] < 0))
        throw std::invalid_argument("extrude: dummy particle " + std::to_string(i) + " copies no wall particle");
      for (long k = 0; k < layers; ++k) {
        const Vec3 x(P2.x[i].x(), P2.x[i].y(), dx * (static_cast<Real>(k) + 0.5));
        const auto mirror =
            w < 0 ? -1 : static_cast<std::int32_t>(wall_row[static_cast<std::size_t>(w)] + 2 * k + 1);
        P.add(x, lift(P2.v[i]), P2.m[i] * dx, P2.rho[i], kind, P2.body[i], mirror);
      }
    }

  // Each outline of the section swept along the period: a band of quads per body.
  for (const auto& o : plane.outlines) {
    Surface3 band;
    band.body = o.body;
    const auto m = static_cast<int>(o.points.size());
    for (const auto& q : o.points) {
      band.points.emplace_back(q.x(), q.y(), 0.0);
      band.points.emplace_back(q.x(), q.y(), length);
    }
    const int quads = o.closed && m > 2 ? m : m - 1;
    for (int k = 0; k < quads; ++k) {
      const int a = k, b = (k + 1) % m;
      band.polygons.push_back({2 * a, 2 * b, 2 * b + 1, 2 * a + 1});
    }
    if (!band.polygons.empty()) scene.surfaces.push_back(std::move(band));
  }
  scene.section = plane.container;
  const Real inf = std::numeric_limits<Real>::infinity();
  scene.container.lo = Vec3(-inf, -inf, 0.0);
  scene.container.hi = Vec3(inf, inf, length);
  scene.periodic.axis = {plane_periodic.axis[0], plane_periodic.axis[1], true};
  scene.periodic.lo = Vec3(plane_periodic.lo.x(), plane_periodic.lo.y(), 0.0);
  scene.periodic.hi = Vec3(plane_periodic.hi.x(), plane_periodic.hi.y(), length);
  return scene;
}

}  // namespace isph::geometry
