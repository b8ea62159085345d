#include "isph/geometry/screw_channel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "isph/geometry/extrude.hpp"
#include "isph/geometry/scenes.hpp"

namespace isph::geometry {

namespace {

void whole_spacings(const char* field, Real v, Real dx, int at_least) {
  const long n = std::lround(v / dx);
  if (!(v > 0.0) || !std::isfinite(v) || n < at_least || std::abs(static_cast<Real>(n) * dx - v) > 1e-9 * v)
    throw std::invalid_argument(std::string("screw_channel: ") + field + " must be a whole multiple of dx, at least " +
                                std::to_string(at_least) + " spacings (got " + std::to_string(v) + ")");
}

// The section's bodies are the cavity's: its fixed box, the flights and root; its lid, the barrel.
static_assert(screw_body == 0 && screw_barrel_body == lid_body);

}  // namespace

Scene3 screw_channel(const ScrewChannelSpec& s) {
  if (!(s.dx > 0.0) || !std::isfinite(s.dx)) throw std::invalid_argument("screw_channel: dx must be positive and finite");
  whole_spacings("width", s.width, s.dx, 9);
  whole_spacings("depth", s.depth, s.dx, 9);
  whole_spacings("length", s.length, s.dx, 2);
  if (!std::isfinite(s.barrel_speed)) throw std::invalid_argument("screw_channel: barrel_speed must be finite");
  if (!(std::abs(s.helix_angle) < 0.5 * pi))
    throw std::invalid_argument("screw_channel: helix_angle must lie in (-pi/2, pi/2)");
  if (!(s.rho0 > 0.0)) throw std::invalid_argument("screw_channel: rho0 must be positive");
  if (s.dummy_layers < 1) throw std::invalid_argument("screw_channel: dummy_layers must be 1 or more");

  // The cross-section is the cavity's box, its lid the barrel; the 3D body sets the
  // barrel's velocity.
  CavitySpec section;
  section.size = s.depth;
  section.width = s.width;
  section.lid_speed = 0.0;
  section.rho0 = s.rho0;
  section.dx = s.dx;
  section.dummy_layers = s.dummy_layers;
  Scene plane = cavity(section);
  plane.bodies[screw_body].name = "screw";
  plane.bodies[screw_barrel_body].name = "barrel";
  Scene3 scene = extrude(plane, s.dx, s.length);
  auto& barrel = scene.bodies[screw_barrel_body].velocity;
  barrel.constant = Vec3(s.barrel_speed * std::sin(s.helix_angle), 0.0, s.barrel_speed * std::cos(s.helix_angle));
  return scene;
}

}  // namespace isph::geometry
