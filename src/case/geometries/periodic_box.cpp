// A box of fluid periodic along both axes, no walls: the Taylor-Green vortex, or rest.
#include <cmath>
#include <utility>

#include "isph/case/geometry_registry.hpp"
#include "isph/core/error.hpp"

namespace isph::case_geometry {
namespace {

using Spec = geometry::PeriodicBoxSpec;

struct Params {
  Spec box;
  Real end_time = 1.0;  ///< [s]
};

const NameTable<Spec::Initial>& initial_names() {
  static const NameTable<Spec::Initial> t{{Spec::Initial::taylor_green, "taylor-green"}, {Spec::Initial::rest, "rest"}};
  return t;
}

io::Settings<Params> settings() {
  using io::member;
  io::Settings<Params> k;
  k.add({.key = "periodic_box.width", .unit = "m", .range = "> 0", .doc = "period W along x",
         .note = " (a whole number of spacings)"},
        member(&Params::box, &Spec::width));
  k.add({.key = "periodic_box.height", .unit = "m", .range = "> 0", .doc = "period H along y",
         .note = " (a whole number of spacings)"},
        member(&Params::box, &Spec::height));
  k.add({.key = "periodic_box.initial",
         .doc = "initial velocity: the Taylor-Green vortex u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky), k = 2 pi / W "
                "(a square box), or rest"},
        member(&Params::box, &Spec::initial), initial_names());
  k.add({.key = "periodic_box.velocity", .unit = "m/s", .range = ">= 0",
         .doc = "velocity amplitude U of the initial vortex"},
        member(&Params::box, &Spec::velocity));
  k.add({.key = "periodic_box.end_time", .unit = "s", .range = "> 0", .doc = "simulated time"}, &Params::end_time);
  return k;
}

void build(const Params& prm, GeometryBuild& b) {
  CaseSetup& c = b.setup;
  SchemeSettings& s = c.scheme;
  Spec g = prm.box;
  g.rho0 = s.rho0;
  g.dx = s.dx;
  // The lattice must close on itself across each period, or the particles at the seam
  // would sit closer or further apart than dx.
  for (const auto& [key, len] : {std::pair<const char*, Real>{"periodic_box.width", g.width},
                                 std::pair<const char*, Real>{"periodic_box.height", g.height}}) {
    const Real n = len / s.dx;
    if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 8.0)
      throw InputError(b.where(key) + " = " + std::to_string(len) + " must be a whole number (at least 8) of "
                       "discretisation.spacing = " + std::to_string(s.dx));
  }
  if (g.initial == Spec::Initial::taylor_green && std::abs(g.width - g.height) > 1e-9 * g.width)
    throw InputError(b.where("periodic_box.initial") + " = \"taylor-green\" needs a square box: periodic_box.width = " +
                     std::to_string(g.width) + " and periodic_box.height = " + std::to_string(g.height) + " differ");
  b.check_count(g.width * g.height, "box");
  c.scene = geometry::periodic_box(g);
  s.periodic.axis = {true, true};
  s.periodic.lo = Vec2::Zero();
  s.periodic.hi = Vec2(g.width, g.height);
  c.end_time = prm.end_time;
}

}  // namespace

Geometry periodic_box() {
  return make_geometry<Params>("periodic-box", "a box of fluid periodic along both axes (no walls)", settings(), build);
}

}  // namespace isph::case_geometry
