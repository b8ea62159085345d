// The unilateral wall contact of free-surface particles (boundary.surface_contact): a
// film one particle thick on the floor of a tank, which the paper's surface condition
// (p = 0 on every surface particle) lets fall into the floor.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

constexpr Real g = 9.81;

// The hydrostatic case's tank holding one layer of fluid (at y = dx/2 above the floor's
// wall line), with its particles lowered by `sink` spacings; the stages of one step up to
// the correction, without the advection.
Simulation<2> film_step(const std::vector<std::string>& sets, Real sink = 0.0) {
  auto c = build_case(load_case("hydrostatic", sets));
  geometry::RectangularTankSpec spec;
  spec.rho0 = c.scheme.rho0;
  spec.dx = c.scheme.dx;
  spec.fill_height = spec.dx;
  c.scene = geometry::rectangular_tank(spec);
  auto& p = c.scene.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::fluid) p.x[i].y() -= sink * spec.dx;
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
  const Real dt = sim.stable_time_step();
  sim.move_boundaries(dt);
  sim.update_neighbors();
  sim.detect_free_surface();
  sim.predict(dt);
  sim.solve_pressure(dt);
  sim.correct(dt);
  return sim;
}

// The film's particles away from the side walls (the middle half of the floor).
std::vector<std::size_t> middle(const Simulation<2>& sim) {
  const auto& p = sim.particles();
  Real lo = 1e30, hi = -1e30;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::fluid) {
      lo = std::min(lo, p.x[i].x());
      hi = std::max(hi, p.x[i].x());
    }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::fluid && std::abs(p.x[i].x() - 0.5 * (lo + hi)) < 0.25 * (hi - lo)) out.push_back(i);
  return out;
}

}  // namespace

// The paper's condition: the film is all surface, p = 0, and it falls at g dt into the floor.
TEST(SurfaceContact, DirichletFilmFallsIntoTheFloor) {
  const auto sim = film_step({});
  const Real dt = sim.last_report().dt;
  const auto ids = middle(sim);
  ASSERT_GT(ids.size(), 5u);
  for (const auto i : ids) {
    EXPECT_TRUE(sim.particles().free_surface[i]);
    EXPECT_EQ(sim.particles().p[i], 0.0);
    EXPECT_NEAR(sim.particles().v[i].y(), -g * dt, 1e-9 * g * dt);
  }
}

// Over `steps` whole steps without the safeguard: the lowest height above the floor's
// wall line that any film particle reached, in spacings, and the film's mean height at
// the end.
std::pair<Real, Real> film_heights(const std::vector<std::string>& extra, int steps) {
  std::vector<std::string> sets{"boundary.wall_clearance=0"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto sim = film_step(sets);
  const auto& p = sim.particles();
  Real floor = 1e30;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::wall) floor = std::min(floor, p.x[i].y());
  const Real dx = sim.settings().dx;
  Real lowest = 1e30, mean = 0.0;
  for (int k = 0; k < steps; ++k) {
    sim.advance(sim.stable_time_step());
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.kind[i] == Kind::fluid) lowest = std::min(lowest, (p.x[i].y() - floor) / dx);
  }
  const auto ids = middle(sim);
  for (const auto i : ids) mean += (p.x[i].y() - floor) / dx / static_cast<Real>(ids.size());
  return {lowest, mean};
}

// A unilateral contact takes an equation: the floor pushes back with p > 0. One step
// stops the fall (the correction overshoots a little, for the gradient of Eq. 10 is not
// the Laplacian's); over many steps the film stays on the floor, off its wall line.
TEST(SurfaceContact, UnilateralFilmIsHeldByTheFloor) {
  const auto sim = film_step({"boundary.surface_contact=\"unilateral\""});
  const Real dt = sim.last_report().dt;
  const auto ids = middle(sim);
  ASSERT_GT(ids.size(), 5u);
  EXPECT_GT(sim.last_report().surface_contacts, ids.size());
  EXPECT_EQ(sim.last_report().contacts_released, 0u);
  for (const auto i : ids) {
    EXPECT_GT(sim.particles().p[i], 0.0) << "particle " << i;
    EXPECT_GT(sim.particles().v[i].y(), -0.1 * g * dt) << "particle " << i;
  }
  const auto [lowest, mean] = film_heights({"boundary.surface_contact=\"unilateral\""}, 200);
  EXPECT_GT(lowest, 0.25);
  EXPECT_NEAR(mean, 0.5, 0.25);
  // The paper's surface condition lets the same film sink towards the wall line, below
  // the quarter spacing the contacts keep.
  const auto [sunk, unused] = film_heights({}, 200);
  EXPECT_LT(sunk, 0.25);
  (void)unused;
}

// A contact cannot pull. With gravity turned upwards a film at its fill distance moves
// off the floor and is no contact at all. Lowered 0.2 dx, its particles are contacts for
// their gap, but the gap term (relaxation 0.01) asks for less than the g dt that gravity
// gives: every contact comes out in tension and is released, and the film moves off
// freely (p = 0, v = g dt).
TEST(SurfaceContact, ContactsInTensionAreReleased) {
  const std::vector<std::string> up{"boundary.surface_contact=\"unilateral\"", "fluid.gravity=[0.0, 9.81]",
                                    "boundary.contact_relaxation=0.01"};
  const auto off = film_step(up);
  EXPECT_EQ(off.last_report().surface_contacts, 0u);
  EXPECT_EQ(off.last_report().pressure_passes, 1);
  const auto sim = film_step(up, 0.2);
  const Real dt = sim.last_report().dt;
  EXPECT_GT(sim.last_report().contacts_released, middle(sim).size());
  EXPECT_GE(sim.last_report().pressure_passes, 2);
  for (const auto i : middle(sim)) {
    EXPECT_EQ(sim.particles().p[i], 0.0) << "particle " << i;
    EXPECT_NEAR(sim.particles().v[i].y(), g * dt, 1e-9 * g * dt) << "particle " << i;
  }
}

// Without gravity, a film lowered 0.2 dx towards the floor (0.3 dx off the wall line
// instead of the fill's dx/2) is moved back out: the gap source asks for the speed
// contact_relaxation * 0.2 dx / dt off the wall, which the projection gives to within the
// kernel's discretisation of the divergence.
TEST(SurfaceContact, GapBelowTheFillDistanceIsOpened) {
  const Real relaxation = 0.2, sink = 0.2;
  const auto sim = film_step({"boundary.surface_contact=\"unilateral\"", "fluid.gravity=[0.0, 0.0]",
                              "boundary.contact_relaxation=0.2"},
                             sink);
  const Real dt = sim.last_report().dt, dx = sim.settings().dx;
  const Real target = relaxation * sink * dx / dt;
  for (const auto i : middle(sim)) {
    EXPECT_GT(sim.particles().v[i].y(), 0.5 * target) << "particle " << i;
    EXPECT_LT(sim.particles().v[i].y(), 1.5 * target) << "particle " << i;
  }
  // Without the gap term (relaxation 0) nothing moves the film.
  const auto still = film_step({"boundary.surface_contact=\"unilateral\"", "fluid.gravity=[0.0, 0.0]",
                                "boundary.contact_relaxation=0.0"},
                               sink);
  for (const auto i : middle(still)) EXPECT_LT(std::abs(still.particles().v[i].y()), 1e-3 * target);
}

// With the mixed source a contact's row may leave out the density error: a film one
// particle thick is all contacts, and its summation density is low at rest because its
// support is cut by the free surface. With boundary.contact_density_relaxation = false
// every row of the film takes Eq. 5's source, so the step is the divergence-free
// source's exactly; with the error term (the default) the film's pressure differs.
TEST(SurfaceContact, ContactsMayKeepTheDivergenceFreeSource) {
  const std::vector<std::string> base{"boundary.surface_contact=\"unilateral\"", "boundary.wall_clearance=0"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), base.begin(), base.end());
    return film_step(extra);
  };
  const auto eq5 = with({"pressure.source=\"divergence-free\""});
  const auto kept = with({"pressure.source=\"mixed\"", "boundary.contact_density_relaxation=false"});
  const auto relaxed = with({"pressure.source=\"mixed\""});
  const auto& p5 = eq5.particles();
  ASSERT_GT(eq5.last_report().surface_contacts, middle(eq5).size());
  Real differs = 0.0;
  for (std::size_t i = 0; i < p5.size(); ++i) {
    if (p5.kind[i] != Kind::fluid) continue;
    EXPECT_EQ(kept.particles().p[i], p5.p[i]) << "particle " << i;
    EXPECT_EQ(kept.particles().v[i], p5.v[i]) << "particle " << i;
    differs = std::max(differs, std::abs(relaxed.particles().p[i] - p5.p[i]));
  }
  EXPECT_GT(differs, 1e-3 * g * 1000.0 * eq5.settings().dx);
}
