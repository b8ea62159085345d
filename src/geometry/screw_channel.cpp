#include "isph/geometry/screw_channel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "isph/geometry/extrude.hpp"
#include "isph/geometry/fill.hpp"
#include "isph/geometry/wall_chain.hpp"

namespace isph::geometry {

namespace {

void whole_spacings(const char* field, Real v, Real dx, int at_least) {
  const long n = std::lround(v / dx);
  if (!(v > 0.0) || !std::isfinite(v) || n < at_least || std::abs(static_cast<Real>(n) * dx - v) > 1e-9 * v)
    throw std::invalid_argument(std::string("screw_channel: ") + field + " must be a whole multiple of dx, at least " +
                                std::to_string(at_least) + " spacings (got " + std::to_string(v) + ")");
}

}  // namespace

Scene3 screw_channel(const ScrewChannelSpec& s) {
  if (!(s.dx > 0.0) || !std::isfinite(s.dx)) throw std::invalid_argument("screw_channel: dx must be positive and finite");
  whole_spacings("width", s.width, s.dx, 4);
  whole_spacings("depth", s.depth, s.dx, 4);
  whole_spacings("length", s.length, s.dx, 2);
  if (!std::isfinite(s.barrel_speed)) throw std::invalid_argument("screw_channel: barrel_speed must be finite");
  if (!(std::abs(s.helix_angle) < 0.5 * pi))
    throw std::invalid_argument("screw_channel: helix_angle must lie in (-pi/2, pi/2)");
  if (!(s.rho0 > 0.0)) throw std::invalid_argument("screw_channel: rho0 must be positive");
  if (s.dummy_layers < 1) throw std::invalid_argument("screw_channel: dummy_layers must be 1 or more");

  // The cross-section: the 2D box with its lid, whose velocity the 3D body sets.
  const Real W = s.width, H = s.depth;
  Scene plane;
  plane.bodies = {Body{"screw", MotionLaw{}, {}}, Body{"barrel", MotionLaw{}, {}}};
  plane.bodies[1].velocity.kind = VelocityLaw::Kind::constant;
  // Counter-clockwise round the fluid: root, flight, barrel (rank 1, so that the flights
  // own the corners), flight.
  const std::vector<Piece> chain = {
      Piece::segment({0.0, 0.0}, {W, 0.0}, screw_body),
      Piece::segment({W, 0.0}, {W, H}, screw_body),
      Piece::segment({W, H}, {0.0, H}, screw_barrel_body, 1),
      Piece::segment({0.0, H}, {0.0, 0.0}, screw_body),
  };
  for (const auto& b : generate_walls(chain, true, {s.dx, s.dummy_layers})) {
    const auto mirror = static_cast<std::int32_t>(b.mirror);
    plane.particles.add(b.x, Vec2::Zero(), s.rho0 * b.volume, s.rho0, b.is_wall ? Kind::wall : Kind::dummy, b.body,
                        mirror, b.normal);
  }
  for (const auto& f : lattice_fill(Vec2::Zero(), W, H, s.dx))
    plane.particles.add(f.x, Vec2::Zero(), s.rho0 * f.volume, s.rho0, Kind::fluid);
  plane.container.kind = Container::Kind::box;
  plane.container.lo = {0.0, 0.0};
  plane.container.hi = {W, H};

  Scene3 scene = extrude(plane, s.dx, s.length);
  auto& barrel = scene.bodies[screw_barrel_body].velocity;
  barrel.constant = Vec3(s.barrel_speed * std::sin(s.helix_angle), 0.0, s.barrel_speed * std::cos(s.helix_angle));
  return scene;
}

}  // namespace isph::geometry
