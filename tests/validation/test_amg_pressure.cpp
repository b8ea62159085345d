// The multigrid-preconditioned pressure solve inside a step (pressure.solver = "cg",
// pressure.preconditioner = "amg") against the paper's BiCGSTAB + Jacobi, on the first
// step of the dam break at a coarse spacing. With a free surface the assembled matrix
// (Simulation::solve_pressure: rows weighted by volume, Dirichlet p = 0 at the surface)
// is symmetric positive definite, which is what CG needs; both solvers then give the same
// pressure to within what their common tolerance allows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

// 25 x 50 fluid particles (dx = 0.04 m) of the 1 m x 2 m water column.
CaseSetup dam_break() { return build_case(load_case("dam-break-bench", {"discretisation.spacing=0.04"})); }

Simulation<2> first_step(const CaseSetup& c, linalg::SolverType type, linalg::Preconditioner pc, Real dt) {
  auto s = c.scheme;
  s.solver.type = type;
  s.solver.preconditioner = pc;
  s.solver.tolerance = 1e-10;
  s.solver.max_iterations = 20000;
  Simulation<2> sim(c.scene.particles, c.scene.bodies, s);
  sim.advance(dt);
  return sim;
}

}  // namespace

TEST(AmgPressure, SameFirstStepAsBicgstabJacobi) {
  const auto c = dam_break();
  const Real dt = Simulation<2>(c.scene.particles, c.scene.bodies, c.scheme).stable_time_step();
  auto ref = first_step(c, linalg::SolverType::bicgstab, linalg::Preconditioner::jacobi, dt);
  auto amg = first_step(c, linalg::SolverType::cg, linalg::Preconditioner::amg, dt);
  const auto& A = amg.pressure_matrix();
  ASSERT_GT(A.rows(), 1000);
  ASSERT_GT(amg.last_report().free_surface, 0u);
  // The same state gives the same system whatever the solver.
  EXPECT_EQ((A - ref.pressure_matrix()).norm(), 0.0);
  // Symmetric up to round-off: each pair term V_i a_ij is computed from both sides.
  const Real asym = (A - linalg::SparseMatrix(A.transpose())).norm() / A.norm();
  // Positive diagonal, non-positive couplings: an M-matrix, definite through the
  // Dirichlet rows.
  Real min_diag = 1e300, max_off = -1e300;
  for (int r = 0; r < A.outerSize(); ++r)
    for (linalg::SparseMatrix::InnerIterator it(A, r); it; ++it) {
      if (it.col() == r)
        min_diag = std::min(min_diag, it.value());
      else
        max_off = std::max(max_off, it.value());
    }
  std::printf("[ amg      ] %ld unknowns, |A - A^T| / |A| = %.2e, min diagonal %.3e, max coupling %.3e\n",
              static_cast<long>(A.rows()), asym, min_diag, max_off);
  EXPECT_LT(asym, 1e-14);
  EXPECT_GT(min_diag, 0.0);
  EXPECT_LE(max_off, 0.0);

  const auto& rr = ref.last_report();
  const auto& ra = amg.last_report();
  std::printf("[ amg      ] first step to 1e-10: bicgstab+jacobi %d iterations, cg+amg %d\n", rr.iterations,
              ra.iterations);
  ASSERT_TRUE(rr.converged);
  ASSERT_TRUE(ra.converged);
  EXPECT_LT(3 * ra.iterations, rr.iterations);
  // Both solve the same system: |x - x*| / |x*| <= cond(A) |r| / |b| for each, with
  // cond(A) = 738 (measured once with a dense symmetric eigen-solver: eigenvalues
  // 4.54e-6 to 3.35e-3). In the max norm over the particles (every unknown is one
  // particle's pressure; dummy and surface particles copy one or are 0):
  //   max |p_amg - p_ref| <= cond (res_amg + res_ref) sqrt(unknowns) max |p|.
  Real pmax = 0.0, dmax = 0.0;
  const auto& pa = amg.particles().p;
  const auto& pr = ref.particles().p;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    pmax = std::max(pmax, std::abs(pr[i]));
    dmax = std::max(dmax, std::abs(pa[i] - pr[i]));
  }
  const Real bound = 738.0 * (ra.residual + rr.residual) * std::sqrt(static_cast<Real>(A.rows())) * pmax * 1.01;
  std::printf("[ amg      ] max |p_amg - p_ref| = %.3e Pa (bound %.3e) of max |p| = %.4g Pa\n", dmax, bound, pmax);
  EXPECT_GT(pmax, 1000.0);  // a pressure field, not two zeros
  EXPECT_LE(dmax, bound);
}

TEST(AmgPressure, AKeptHierarchyServesTheStepsBetweenRenumberings) {
  // pressure.amg_setup_interval = 10 against a set-up every step, 60 steps of the coarse
  // dam break with the particles renumbered every 25 steps. The kept hierarchy serves up
  // to ten steps but never across a renumbering (steps 25 and 50 set up anew), every
  // solve meets the tolerance, and the two runs stay the same flow: each solve is within
  // cond(A) tol = 738 x 1e-8 = 7.4e-6 of the exact pressure (relative), and over 60 steps
  // the runs may part by a few times that, far below 1e-4.
  const auto c = dam_break();
  auto run = [&](int interval, std::int64_t* setups) {
    auto s = c.scheme;
    s.solver.type = linalg::SolverType::cg;
    s.solver.preconditioner = linalg::Preconditioner::amg;
    s.solver.tolerance = 1e-8;
    s.solver.amg_setup_interval = interval;
    s.reorder_interval = 25;
    Simulation<2> sim(c.scene.particles, c.scene.bodies, s);
    std::vector<int> setup_steps;
    for (int k = 0; k < 60; ++k) {
      const auto r = sim.advance(sim.stable_time_step());
      EXPECT_TRUE(r.converged) << "step " << k;
      *setups += r.setups;
      if (r.setups > 0) setup_steps.push_back(k);
    }
    return std::make_pair(std::move(sim), setup_steps);
  };
  std::int64_t kept_setups = 0, every_setups = 0;
  auto [kept, steps] = run(10, &kept_setups);
  auto [every, all_steps] = run(1, &every_setups);
  std::printf("[ amg      ] 60 steps: %lld set-ups with interval 10, %lld with interval 1\n",
              static_cast<long long>(kept_setups), static_cast<long long>(every_setups));
  EXPECT_EQ(every_setups, static_cast<std::int64_t>(all_steps.size()));
  EXPECT_GE(kept_setups, 6);
  EXPECT_LE(kept_setups, 15);
  EXPECT_LT(3 * kept_setups, every_setups);
  // Renumbered before steps 25 and 50 (reorder_particles runs at the start of the step).
  for (const int k : {25, 50}) EXPECT_NE(std::find(steps.begin(), steps.end(), k), steps.end()) << "step " << k;
  // Between set-ups no more than ten steps.
  for (std::size_t a = 1; a < steps.size(); ++a) EXPECT_LE(steps[a] - steps[a - 1], 10);
  ASSERT_EQ(kept.particles().size(), every.particles().size());
  // Particle by particle through the ids (the two runs' renumberings may order them apart).
  const auto& P = kept.particles();
  const auto& Q = every.particles();
  std::vector<std::size_t> at(Q.size());
  for (std::size_t i = 0; i < Q.size(); ++i) at[static_cast<std::size_t>(Q.id[i])] = i;
  Real pmax = 0.0, dp = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const std::size_t j = at[static_cast<std::size_t>(P.id[i])];
    pmax = std::max(pmax, std::abs(Q.p[j]));
    dp = std::max(dp, std::abs(P.p[i] - Q.p[j]));
  }
  std::printf("[ amg      ] after 60 steps: max |p| %.4g Pa, largest difference %.3g Pa (%.2e)\n", pmax, dp, dp / pmax);
  EXPECT_LT(dp, 1e-4 * pmax);
}
