// A channel between two walls, periodic along it (plane Couette or Poiseuille flow).
#include <cmath>

#include "isph/case/geometry_registry.hpp"
#include "isph/core/error.hpp"

namespace isph::case_geometry {
namespace {

struct Params {
  geometry::PeriodicChannelSpec channel;
  Real end_time = 0.5;  ///< [s]
};

io::Settings<Params> settings() {
  using io::member;
  using Spec = geometry::PeriodicChannelSpec;
  io::Settings<Params> k;
  k.add({.key = "periodic_channel.length", .unit = "m", .range = "> 0", .doc = "period along the channel (x)",
         .note = ", a whole number of spacings"},
        member(&Params::channel, &Spec::length));
  k.add({.key = "periodic_channel.height", .unit = "m", .range = "> 0", .doc = "distance between the walls",
         .note = ", a whole number of spacings"},
        member(&Params::channel, &Spec::height));
  k.add({.key = "periodic_channel.top_velocity", .unit = "m/s", .doc = "speed of the upper wall along x from t = 0",
         .note = " (plane Couette); 0 = at rest"},
        member(&Params::channel, &Spec::top_velocity));
  k.add({.key = "periodic_channel.end_time", .unit = "s", .range = "> 0", .doc = "simulated time"},
        &Params::end_time);
  return k;
}

void build(const Params& prm, GeometryBuild& b) {
  CaseSetup& c = b.setup;
  SchemeSettings& s = c.scheme;
  geometry::PeriodicChannelSpec g = prm.channel;
  g.rho0 = s.rho0;
  g.dx = s.dx;
  g.dummy_layers = c.dummy_layers;
  auto whole = [&](const char* key, Real v) {
    const Real n = std::round(v / s.dx);
    if (n < 1.0 || std::abs(n * s.dx - v) > 1e-9 * v)
      throw InputError(b.where(key) + " = " + std::to_string(v) + " must be a whole number of spacings (" +
                       b.where("discretisation.spacing") + " = " + std::to_string(s.dx) + ")");
  };
  whole("periodic_channel.length", g.length);
  whole("periodic_channel.height", g.height);
  if (g.length < 3.0 * 2.0 * s.h())
    throw InputError(b.where("periodic_channel.length") + " = " + std::to_string(g.length) +
                     " is too short: a period must hold three kernel supports (>= " + std::to_string(6.0 * s.h()) +
                     " m at this spacing)");
  if (g.height < 8.0 * s.dx)
    throw InputError(b.where("periodic_channel.height") + " = " + std::to_string(g.height) +
                     " is too low: at least 8 particles must fit between the walls");
  b.check_count(g.length * g.height, "periodic channel");
  c.scene = geometry::periodic_channel(g);
  s.periodic.axis = {true, false};
  s.periodic.lo = Vec2::Zero();
  s.periodic.hi = Vec2(g.length, g.height);
  c.end_time = prm.end_time;
}

}  // namespace

Geometry periodic_channel() {
  return make_geometry<Params>("periodic-channel", "a channel between two walls, periodic along it", settings(),
                               build);
}

}  // namespace isph::case_geometry
