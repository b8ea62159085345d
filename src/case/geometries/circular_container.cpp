// A filled circular container whose wall starts to turn (spin-up).
#include "isph/case/geometry_registry.hpp"
#include "isph/core/error.hpp"

namespace isph::case_geometry {
namespace {

struct Params {
  geometry::CircularContainerSpec container;
  Real end_time = 8.5;  ///< [s]
};

io::Settings<Params> settings() {
  using io::member;
  using Spec = geometry::CircularContainerSpec;
  io::Settings<Params> k;
  k.add({.key = "circular_container.radius", .unit = "m", .range = "> 0", .doc = "radius R of the container"},
        member(&Params::container, &Spec::radius));
  k.add({.key = "circular_container.angular_velocity", .unit = "rad/s", .range = "[-100, 100]",
         .doc = "angular velocity the wall turns with", .note = ", counter-clockwise positive"},
        member(&Params::container, &Spec::omega));
  k.add({.key = "circular_container.ramp_time", .unit = "s", .range = ">= 0",
         .doc = "time over which the wall's speed rises linearly", .note = "; 0 = impulsive"},
        member(&Params::container, &Spec::ramp_time));
  k.add({.key = "circular_container.end_time", .unit = "s", .range = "> 0", .doc = "simulated time"},
        &Params::end_time);
  return k;
}

void build(const Params& prm, GeometryBuild& b) {
  CaseSetup& c = b.setup;
  const SchemeSettings& s = c.scheme;
  geometry::CircularContainerSpec g = prm.container;
  g.rho0 = s.rho0;
  g.dx = s.dx;
  g.dummy_layers = c.dummy_layers;
  if (s.dx > g.radius / 8.0)
    throw InputError(b.where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                     " is too coarse: at least 8 particles must fit across the radius (spacing <= " +
                     std::to_string(g.radius / 8.0) + ")");
  b.check_count(pi * g.radius * g.radius, "container");
  c.scene = geometry::circular_container(g);
  c.turn = c.scene.bodies[0].position;
  c.end_time = prm.end_time;
}

}  // namespace

Geometry circular_container() {
  return make_geometry<Params>("circular-container", "a filled circular container that starts to turn", settings(),
                               build);
}

}  // namespace isph::case_geometry
