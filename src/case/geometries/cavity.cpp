// A lid-driven square cavity.
#include "isph/case/geometry_registry.hpp"
#include "isph/core/error.hpp"

namespace isph::case_geometry {
namespace {

struct Params {
  geometry::CavitySpec cavity;
  Real reynolds = 100.0;  ///< U L / nu
  Real end_time = 100.0;  ///< [s]
};

io::Settings<Params> settings() {
  using io::member;
  using Spec = geometry::CavitySpec;
  io::Settings<Params> k;
  k.add({.key = "cavity.size", .unit = "m", .range = "> 0", .doc = "side L of the square cavity"},
        member(&Params::cavity, &Spec::size));
  k.add({.key = "cavity.lid_speed", .unit = "m/s", .range = "> 0", .doc = "speed U of the lid, sliding to +x"},
        member(&Params::cavity, &Spec::lid_speed));
  k.add({.key = "cavity.reynolds", .range = "(0, 1e4]",
         .doc = "Reynolds number U L / nu; sets the viscosity mu = rho0 U L / Re (fluid.viscosity is not used)"},
        &Params::reynolds);
  k.add({.key = "cavity.end_time", .unit = "s", .range = "> 0", .doc = "simulated time"}, &Params::end_time);
  return k;
}

void build(const Params& prm, GeometryBuild& b) {
  CaseSetup& c = b.setup;
  SchemeSettings& s = c.scheme;
  geometry::CavitySpec g = prm.cavity;
  g.rho0 = s.rho0;
  g.dx = s.dx;
  g.dummy_layers = c.dummy_layers;
  // The Reynolds number is the setting; the viscosity follows from it.
  s.mu = s.rho0 * g.lid_speed * g.size / prm.reynolds;
  if (s.dx > g.size / 16.0)
    throw InputError(b.where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                     " is too coarse: at least 16 particles must fit across the cavity (spacing <= " +
                     std::to_string(g.size / 16.0) + ")");
  b.check_count(g.size * g.size, "cavity");
  c.scene = geometry::cavity(g);
  c.end_time = prm.end_time;
}

}  // namespace

Geometry cavity() { return make_geometry<Params>("cavity", "a lid-driven square cavity", settings(), build); }

}  // namespace isph::case_geometry
