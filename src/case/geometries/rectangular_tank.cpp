// An open rectangular tank with a block of fluid at its left wall (a tank at rest, or a
// dam break).
#include <algorithm>

#include "isph/case/geometry_registry.hpp"
#include "isph/core/error.hpp"

namespace isph::case_geometry {
namespace {

struct Params {
  geometry::RectangularTankSpec tank;
  Real end_time = 1.0;  ///< [s]
};

io::Settings<Params> settings() {
  using io::member;
  using Spec = geometry::RectangularTankSpec;
  io::Settings<Params> k;
  k.add({.key = "rectangular_tank.width", .unit = "m", .range = "> 0", .doc = "inner width of the tank"},
        member(&Params::tank, &Spec::width));
  k.add({.key = "rectangular_tank.height", .unit = "m", .range = "> 0", .doc = "height of the tank walls"},
        member(&Params::tank, &Spec::height));
  k.add({.key = "rectangular_tank.fill_width", .unit = "m", .range = "> 0",
         .doc = "width of the fluid block at the left wall"},
        member(&Params::tank, &Spec::fill_width));
  k.add({.key = "rectangular_tank.fill_height", .unit = "m", .range = "> 0", .doc = "height of the fluid block"},
        member(&Params::tank, &Spec::fill_height));
  k.add({.key = "rectangular_tank.end_time", .unit = "s", .range = "> 0", .doc = "simulated time"},
        &Params::end_time);
  return k;
}

void build(const Params& prm, GeometryBuild& b) {
  CaseSetup& c = b.setup;
  const SchemeSettings& s = c.scheme;
  geometry::RectangularTankSpec g = prm.tank;
  g.rho0 = s.rho0;
  g.dx = s.dx;
  g.dummy_layers = c.dummy_layers;
  if (g.fill_width > g.width + 1e-12 || g.fill_height > g.height + 1e-12)
    throw InputError(b.where("rectangular_tank.fill_width") +
                     ": the fluid block (rectangular_tank.fill_width x fill_height) must fit inside "
                     "the tank (width x height)");
  if (s.dx > std::min(g.fill_width, g.fill_height) / 4.0)
    throw InputError(b.where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                     " is too coarse: at least 4 particles must fit across the fluid block");
  b.check_count(g.fill_width * g.fill_height, "fluid block");
  c.scene = geometry::rectangular_tank(g);
  c.end_time = prm.end_time;
}

}  // namespace

Geometry rectangular_tank() {
  return make_geometry<Params>("rectangular-tank", "an open rectangular tank", settings(), build);
}

}  // namespace isph::case_geometry
