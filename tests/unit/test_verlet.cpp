// The Verlet list of the neighbour search (settings.neighbour_skin): each step's pairs
// are exactly those a fresh cell search finds (as sets, particle by particle), the list
// is rebuilt only when a particle has moved half the skin, and a run with it follows the
// run without it to round-off (only the order of the sums differs).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;
using namespace isph::geometry;

namespace {

SchemeSettings paper_settings(Real dx, Real skin) {
  SchemeSettings st;
  st.dx = dx;
  st.rho0 = 1260.0;
  st.mu = 0.974;
  st.shifting = true;
  st.neighbour_skin = skin;
  return st;
}

Scene paper_tank(Real dx) {
  RevolvingTankSpec spec;
  spec.dx = dx;
  spec.omega = -2.5;
  return revolving_tank(spec);
}

/// Each particle's neighbours, sorted: the set the scheme sums over.
std::vector<std::vector<std::int32_t>> sets(const NeighborList& nl) {
  std::vector<std::vector<std::int32_t>> out(nl.particles());
  for (std::size_t i = 0; i < nl.particles(); ++i) {
    out[i].assign(nl.indices.begin() + nl.begin(i), nl.indices.begin() + nl.end(i));
    std::sort(out[i].begin(), out[i].end());
  }
  return out;
}

}  // namespace

TEST(VerletList, GivesTheCellSearchsPairsAtEveryStepAndRebuildsRarely) {
  const Real dx = 0.0025, dt = 2e-4;
  const auto scene = paper_tank(dx);
  Simulation<2> with(scene.particles, scene.bodies, paper_settings(dx, 0.4));
  const int steps = 40;
  for (int k = 0; k < steps; ++k) {
    with.advance(dt);
    // The list at the step's end positions (what the next step filters), against a fresh
    // cell search on the same positions with the same rule (boundary particles see fluid
    // particles only).
    with.update_neighbors();
    std::vector<std::uint8_t> fluid(with.particles().size());
    for (std::size_t i = 0; i < fluid.size(); ++i) fluid[i] = with.particles().kind[i] == Kind::fluid;
    CellList<2> cells;
    cells.build(with.particles().x, 2.0 * 1.3 * dx);
    NeighborList fresh;
    cells.neighbors(with.particles().x, fresh, &fluid);
    ASSERT_EQ(sets(with.neighbor_list()), sets(fresh)) << "step " << k + 1;
  }
  // At 2.5 rad/s the tank's rim moves 0.25 m/s x 2e-4 s = 0.02 dx per step: half the
  // 0.4 dx skin lasts several steps.
  EXPECT_GE(with.verlet_builds(), 2);
  EXPECT_LE(with.verlet_builds(), steps / 4);
}

TEST(VerletList, FollowsTheRunWithoutItToRoundOff) {
  const Real dx = 0.0025, dt = 2e-4;
  const auto scene = paper_tank(dx);
  Simulation<2> a(scene.particles, scene.bodies, paper_settings(dx, 0.0));
  Simulation<2> b(scene.particles, scene.bodies, paper_settings(dx, 0.4));
  for (int k = 0; k < 20; ++k) {
    a.advance(dt);
    b.advance(dt);
  }
  Real dxmax = 0.0, dvmax = 0.0, vmax = 0.0;
  for (std::size_t i = 0; i < a.particles().size(); ++i) {
    dxmax = std::max(dxmax, (a.particles().x[i] - b.particles().x[i]).norm());
    dvmax = std::max(dvmax, (a.particles().v[i] - b.particles().v[i]).norm());
    vmax = std::max(vmax, a.particles().v[i].norm());
  }
  // The order of the sums differs, so the solver (stopped at a residual of 1e-3) may stop
  // an iteration sooner or later: its pressure differs within that tolerance, not at
  // round-off. A pair missing from the list would change the velocities by percents.
  std::printf("Verlet against cell search after 20 steps: |dx| %.3g dx, |dv| %.3g of v_max\n", dxmax / dx, dvmax / vmax);
  EXPECT_LT(dxmax, 1e-4 * dx);
  EXPECT_LT(dvmax, 1e-3 * vmax);
}
