// Particle reordering (Simulation::reorder_particles, CellList::space_filling_order): the
// renumbering along a Morton curve over the neighbour cells is a pure permutation of the
// state (every value travels with its id, every stored index follows its particle), and
// a run that reorders agrees with one that does not, particle by particle (by id), to
// round-off: only the order of the sums differs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

/// Everything a particle carries, with its mirror given by id rather than by index.
struct State {
  Vec2 x, v, x0, n0, n;
  Real m = 0, rho = 0, p = 0;
  Kind kind = Kind::fluid;
  std::int32_t body = -1;
  std::int64_t mirror_id = -1;
  std::uint8_t free_surface = 0;
  bool operator==(const State& o) const {
    return x == o.x && v == o.v && x0 == o.x0 && n0 == o.n0 && n == o.n && m == o.m && rho == o.rho && p == o.p &&
           kind == o.kind && body == o.body && mirror_id == o.mirror_id && free_surface == o.free_surface;
  }
};

std::map<std::int64_t, State> by_id(const Particles<2>& P) {
  std::map<std::int64_t, State> out;
  for (std::size_t i = 0; i < P.size(); ++i) {
    State s;
    s.x = P.x[i];
    s.v = P.v[i];
    s.x0 = P.x0[i];
    s.n0 = P.n0[i];
    s.n = P.n[i];
    s.m = P.m[i];
    s.rho = P.rho[i];
    s.p = P.p[i];
    s.kind = P.kind[i];
    s.body = P.body[i];
    s.mirror_id = P.mirror[i] < 0 ? -1 : P.id[static_cast<std::size_t>(P.mirror[i])];
    s.free_surface = P.free_surface[i];
    out.emplace(P.id[i], s);
  }
  return out;
}

/// Mean |i - j| over the neighbour pairs: how far apart in memory neighbours are.
double mean_index_gap(const NeighborList& nl) {
  double sum = 0.0;
  for (std::size_t i = 0; i < nl.particles(); ++i)
    for (auto e = nl.begin(i); e < nl.end(i); ++e)
      sum += std::abs(static_cast<double>(nl.indices[static_cast<std::size_t>(e)]) - static_cast<double>(i));
  return nl.pairs() ? sum / static_cast<double>(nl.pairs()) : 0.0;
}

CaseSetup coarse(const std::string& name, const std::string& spacing, int reorder_interval) {
  auto c = build_case(load_case(name, {"discretisation.spacing=" + spacing}));
  c.scheme.reorder_interval = reorder_interval;
  return c;
}

}  // namespace

// On a 4 x 4 grid of cells with one point per cell, the order is the Z curve: the 2 x 2
// blocks in Z order, each block in Z order.
TEST(SpaceFillingOrder, FollowsTheMortonCurveOnAGrid) {
  std::vector<Vec2> x;
  // Points listed row by row (x fastest), cell size 1 (radius 1, points at cell centres).
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) x.emplace_back(0.5 + i, 0.5 + j);
  CellList<2> cells;
  cells.build(x, 1.0);
  std::vector<std::int32_t> order;
  cells.space_filling_order(order);
  // Cell (i, j) holds point 4 j + i; Morton key bits: i0 j0 i1 j1.
  const std::vector<std::int32_t> expected = {0, 1, 4, 5, 2, 3, 6, 7, 8, 9, 12, 13, 10, 11, 14, 15};
  EXPECT_EQ(order, expected);
}

// Several points per cell keep their index order within the cell; every index comes once.
TEST(SpaceFillingOrder, IsAPermutationKeepingTheOrderWithinACell) {
  std::vector<Vec2> x;
  for (int k = 0; k < 200; ++k) x.emplace_back(std::fmod(0.37 * k, 5.0), std::fmod(0.61 * k, 3.0));
  CellList<2> cells;
  cells.build(x, 1.0);
  std::vector<std::int32_t> order;
  cells.space_filling_order(order);
  ASSERT_EQ(order.size(), x.size());
  std::vector<std::int32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) EXPECT_EQ(sorted[k], static_cast<std::int32_t>(k));
  auto cell = [](const Vec2& p) { return std::make_pair(std::floor(p.x()), std::floor(p.y())); };
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (cell(x[static_cast<std::size_t>(order[k])]) == cell(x[static_cast<std::size_t>(order[k - 1])])) {
      EXPECT_LT(order[k - 1], order[k]);
    }
  }
}

// (1) Reordering after a step: the same set of (id -> every field, mirror by id), the
// order changed, and neighbours nearer in memory.
TEST(Reorder, IsAPermutationOfTheStateById) {
  const auto c = coarse("dam-break-bench", "0.04", 0);
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
  sim.advance(sim.stable_time_step());
  const double gap_before = mean_index_gap(sim.neighbor_list());
  const auto before = by_id(sim.particles());
  const auto ids_before = sim.particles().id;
  sim.reorder_particles();
  EXPECT_NE(sim.particles().id, ids_before) << "the scene's order is not the Morton order";
  const auto after = by_id(sim.particles());
  ASSERT_EQ(after.size(), before.size());
  std::size_t differ = 0;
  for (const auto& [id, s] : before) differ += !(after.at(id) == s);
  EXPECT_EQ(differ, 0u) << "particles whose state changed in the reorder";
  // The next step's neighbour list in the new numbering: pairs closer in memory.
  sim.update_neighbors();
  const double gap_after = mean_index_gap(sim.neighbor_list());
  std::printf("[ reorder  ] mean |i - j| over neighbour pairs: %.1f in the scene's order, %.1f after\n", gap_before,
              gap_after);
  EXPECT_LT(gap_after, 0.5 * gap_before);
  // A second reorder at the same positions changes nothing.
  const auto ids_once = sim.particles().id;
  sim.reorder_particles();
  EXPECT_EQ(sim.particles().id, ids_once);
}

// restore_order puts back the order of a list of ids, and refuses one that is not a
// permutation of the particles' ids.
TEST(Reorder, RestoreOrderUndoesAReorder) {
  const auto c = coarse("dam-break-bench", "0.04", 0);
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
  sim.advance(sim.stable_time_step());
  const auto ids = sim.particles().id;
  const auto x = sim.particles().x;
  const auto mirror = sim.particles().mirror;
  sim.reorder_particles();
  ASSERT_NE(sim.particles().id, ids);
  sim.restore_order(ids);
  EXPECT_EQ(sim.particles().id, ids);
  EXPECT_EQ(sim.particles().x, x);
  EXPECT_EQ(sim.particles().mirror, mirror);
  auto bad = ids;
  bad[0] = bad[1];
  EXPECT_THROW(sim.restore_order(bad), std::invalid_argument);
  EXPECT_THROW(sim.restore_order({}), std::invalid_argument);
}

// (2) A short run that reorders every step against one that never does: particle by
// particle (by id) the same to round-off. The renumbering changes the order of the
// neighbour sums, so the two differ in the last bits. The pressure solve stops at the
// first iteration below its tolerance, and round-off can move that iteration by one:
// at the case's 1e-3 the two runs then differ by about the tolerance (and so at any
// tolerance). Solved to 1e-11 the difference is round-off, and 1e-9 of each field's
// scale is the bound.
TEST(Reorder, EveryStepAgreesWithNeverById) {
  auto run = [](int interval) {
    auto c = coarse("dam-break-bench", "0.04", interval);
    c.scheme.solver.tolerance = 1e-11;
    c.scheme.solver.max_iterations = 20000;
    Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
    const Real dt = sim.stable_time_step();
    for (int k = 0; k < 8; ++k) sim.advance(dt);
    return sim;
  };
  const auto never = run(0);
  const auto every = run(1);
  const auto& A = never.particles();
  const auto& B = every.particles();
  ASSERT_EQ(A.size(), B.size());
  EXPECT_NE(A.id, B.id) << "the run with reordering kept the scene's order";
  std::vector<std::size_t> at(A.size());
  for (std::size_t i = 0; i < B.size(); ++i) at[static_cast<std::size_t>(B.id[i])] = i;
  Real vscale = 0.0, pscale = 0.0, dx_max = 0.0, dv_max = 0.0, dp_max = 0.0;
  for (std::size_t i = 0; i < A.size(); ++i) {
    vscale = std::max(vscale, A.v[i].norm());
    pscale = std::max(pscale, std::abs(A.p[i]));
  }
  const Real xscale = 2.0;  // the column is 1 m x 2 m
  for (std::size_t i = 0; i < A.size(); ++i) {
    const std::size_t j = at[static_cast<std::size_t>(A.id[i])];
    ASSERT_EQ(A.kind[i], B.kind[j]);
    dx_max = std::max(dx_max, (A.x[i] - B.x[j]).norm());
    dv_max = std::max(dv_max, (A.v[i] - B.v[j]).norm());
    dp_max = std::max(dp_max, std::abs(A.p[i] - B.p[j]));
    EXPECT_EQ(A.free_surface[i], B.free_surface[j]) << "id " << A.id[i];
  }
  std::printf("[ reorder  ] after 8 steps, max difference / scale: x %.2e, v %.2e, p %.2e\n", dx_max / xscale,
              dv_max / vscale, dp_max / pscale);
  ASSERT_GT(vscale, 0.0);
  ASSERT_GT(pscale, 1000.0);
  EXPECT_LT(dx_max / xscale, 1e-9);
  EXPECT_LT(dv_max / vscale, 1e-9);
  EXPECT_LT(dp_max / pscale, 1e-9);
}

// (3) Dummies still copy their own wall particle after reordering in a turning tank: each
// dummy's mirror is, by id, the wall particle it had in the scene, of its body, at the
// same offset in the reference frame; it carries that wall particle's pressure.
TEST(Reorder, DummiesKeepTheirWallParticle) {
  const auto c = coarse("revolving-tank", "0.004", 1);
  const auto& S = c.scene.particles;
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
  const Real dt = sim.stable_time_step();
  for (int k = 0; k < 3; ++k) sim.advance(dt);
  const auto& P = sim.particles();
  ASSERT_NE(P.id, S.id);
  std::size_t dummies = 0, wrong = 0;
  bool some_pressure = false;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const auto id = static_cast<std::size_t>(P.id[i]);
    ASSERT_EQ(P.kind[i], S.kind[id]);
    if (P.kind[i] != Kind::dummy) continue;
    ++dummies;
    const auto w = static_cast<std::size_t>(P.mirror[i]);
    const auto w_scene = static_cast<std::size_t>(S.mirror[id]);
    const bool ok = P.id[w] == S.id[w_scene] && P.kind[w] == Kind::wall && P.body[w] == P.body[i] &&
                    (P.x0[i] - P.x0[w]) == (S.x0[id] - S.x0[w_scene]) && P.p[i] == P.p[w];
    wrong += !ok;
    some_pressure = some_pressure || P.p[i] != 0.0;
  }
  EXPECT_GT(dummies, 100u);
  EXPECT_EQ(wrong, 0u) << "dummies whose mirror is not their own wall particle";
  EXPECT_TRUE(some_pressure);
}
