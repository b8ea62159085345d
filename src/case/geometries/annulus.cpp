// A filled annulus whose inner cylinder turns (circular Couette flow).
#include "isph/case/geometry_registry.hpp"
#include "isph/core/error.hpp"

namespace isph::case_geometry {
namespace {

struct Params {
  geometry::AnnulusSpec annulus;
  Real end_time = 4.0;  ///< [s]
};

io::Settings<Params> settings() {
  using io::member;
  using Spec = geometry::AnnulusSpec;
  io::Settings<Params> k;
  k.add({.key = "annulus.inner_radius", .unit = "m", .range = "> 0",
         .doc = "radius R1 of the turning inner cylinder"},
        member(&Params::annulus, &Spec::inner_radius));
  k.add({.key = "annulus.outer_radius", .unit = "m", .range = "> 0", .doc = "radius R2 of the fixed outer wall"},
        member(&Params::annulus, &Spec::outer_radius));
  k.add({.key = "annulus.inner_angular_velocity", .unit = "rad/s", .range = "[-100, 100]",
         .doc = "angular velocity of the inner cylinder", .note = ", counter-clockwise positive"},
        member(&Params::annulus, &Spec::inner_omega));
  k.add({.key = "annulus.ramp_time", .unit = "s", .range = ">= 0",
         .doc = "time over which the inner cylinder's speed rises linearly", .note = "; 0 = impulsive"},
        member(&Params::annulus, &Spec::ramp_time));
  k.add({.key = "annulus.end_time", .unit = "s", .range = "> 0", .doc = "simulated time"}, &Params::end_time);
  return k;
}

void build(const Params& prm, GeometryBuild& b) {
  CaseSetup& c = b.setup;
  const SchemeSettings& s = c.scheme;
  const int layers = c.dummy_layers;
  geometry::AnnulusSpec g = prm.annulus;
  g.rho0 = s.rho0;
  g.dx = s.dx;
  g.dummy_layers = layers;
  if (!(g.inner_radius < g.outer_radius))
    throw InputError(b.where("annulus.inner_radius") + " = " + std::to_string(g.inner_radius) +
                     " must be smaller than annulus.outer_radius = " + std::to_string(g.outer_radius));
  if (s.dx > (g.outer_radius - g.inner_radius) / 8.0)
    throw InputError(b.where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                     " is too coarse: at least 8 particles must fit across the gap (spacing <= " +
                     std::to_string((g.outer_radius - g.inner_radius) / 8.0) + ")");
  if (g.inner_radius <= (layers + 1) * s.dx)
    throw InputError(b.where("annulus.inner_radius") + " = " + std::to_string(g.inner_radius) +
                     " leaves no room for the inner cylinder's dummy layers: it must exceed (dummy_layers + 1) x "
                     "spacing = " + std::to_string((layers + 1) * s.dx));
  b.check_count(pi * (g.outer_radius * g.outer_radius - g.inner_radius * g.inner_radius), "annulus");
  c.scene = geometry::annulus(g);
  c.turn = c.scene.bodies[geometry::inner_body].position;
  c.end_time = prm.end_time;
}

}  // namespace

Geometry annulus() {
  return make_geometry<Params>("annulus", "a filled annulus with a turning inner cylinder", settings(), build);
}

}  // namespace isph::case_geometry
