// Micro-benchmarks of the pieces of a step, on a tank of glycerol at rest with N fluid
// particles (N = 10k, 100k, 1M): `build/bench/isph_bench --benchmark_filter=Neighbors`,
// for example. The 1M runs take one iteration each (setting the tank up costs seconds).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "isph/geometry/scenes.hpp"
#include "isph/linalg/solver.hpp"
#include "isph/operators/operators.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/scheme/simulation.hpp"

namespace {

constexpr double dx = 0.001;
constexpr double support = 2.6e-3;  // 2h with h = 1.3 dx
constexpr double dt = 2e-4;

isph::geometry::Scene tank(std::int64_t fluid) {
  isph::geometry::RectangularTankSpec s;
  const auto side = static_cast<double>(std::lround(std::sqrt(static_cast<double>(fluid))));
  s.dx = dx;
  s.width = s.fill_width = side * s.dx;
  s.fill_height = side * s.dx;
  s.height = 1.5 * s.fill_height;
  s.rho0 = 1260.0;
  return isph::geometry::rectangular_tank(s);
}

isph::SchemeSettings glycerol() {
  isph::SchemeSettings s;
  s.dx = dx;
  return s;
}

// The positions, neighbour list and pair cache of the tank, and a velocity field with a
// non-zero divergence and Laplacian (a shear and a swirl), for the operators.
struct Pairs {
  isph::geometry::Scene scene;
  isph::NeighborList nl;
  isph::PairCache<2> pc;
  std::vector<isph::Vec<2>> v;
  std::vector<double> rho, p;
  std::vector<std::uint8_t> all;
  isph::CubicSpline<2> k{1.3e-3};

  explicit Pairs(std::int64_t fluid) : scene(tank(fluid)) {
    isph::CellList<2> cells;
    cells.build(scene.particles.x, support);
    cells.neighbors(scene.particles.x, nl);
    isph::compute_pairs<2>(k, scene.particles.x, nl, isph::Periodicity<2>{}, scene.particles.m, pc, rho);
    const std::size_t n = scene.particles.size();
    v.resize(n);
    p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& x = scene.particles.x[i];
      v[i] = isph::Vec<2>(std::sin(40.0 * x.y()), x.x() * x.y());
      p[i] = 1260.0 * 9.81 * (1.0 - x.y());
    }
    all.assign(n, 1);
  }
  [[nodiscard]] std::int64_t particles() const { return static_cast<std::int64_t>(scene.particles.size()); }
};

void Neighbors(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  isph::CellList<2> cells;
  isph::NeighborList nl;
  // One call outside the timing, so that the storage is allocated and touched as in a
  // time loop (the 1M runs time one call, which would otherwise count the page faults).
  cells.build(scene.particles.x, support);
  cells.neighbors(scene.particles.x, nl);
  for (auto _ : state) {
    cells.build(scene.particles.x, support);
    cells.neighbors(scene.particles.x, nl);
    benchmark::DoNotOptimize(nl.indices.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
  state.counters["pairs"] = static_cast<double>(nl.pairs());
}

// Kernel values, gradients and the Eq. 12/13 factor of every pair, once per step, with
// the summation density of Eq. 8 (the step's form of it).
void PairKernels(benchmark::State& state) {
  Pairs s(state.range(0));
  std::vector<double> rho;
  isph::compute_pairs<2>(s.k, s.scene.particles.x, s.nl, isph::Periodicity<2>{}, s.scene.particles.m, s.pc, rho);
  for (auto _ : state) {
    isph::compute_pairs<2>(s.k, s.scene.particles.x, s.nl, isph::Periodicity<2>{}, s.scene.particles.m, s.pc, rho);
    benchmark::DoNotOptimize(s.pc.f.data());
    benchmark::DoNotOptimize(rho.data());
  }
  state.SetItemsProcessed(state.iterations() * s.particles());
}

// Eq. 8 evaluated directly from the kernel (the probes' form).
void SummationDensity(benchmark::State& state) {
  Pairs s(state.range(0));
  std::vector<double> rho;
  isph::ops::summation_density<2>(s.k, s.scene.particles.x, s.scene.particles.m, s.nl, rho);
  for (auto _ : state) {
    isph::ops::summation_density<2>(s.k, s.scene.particles.x, s.scene.particles.m, s.nl, rho);
    benchmark::DoNotOptimize(rho.data());
  }
  state.SetItemsProcessed(state.iterations() * s.particles());
}

// Eq. 11.
void VelocityDivergence(benchmark::State& state) {
  Pairs s(state.range(0));
  std::vector<double> div;
  isph::ops::velocity_divergence<2>(s.pc, s.v, s.scene.particles.m, s.rho, s.nl, s.all, div);
  for (auto _ : state) {
    isph::ops::velocity_divergence<2>(s.pc, s.v, s.scene.particles.m, s.rho, s.nl, s.all, div);
    benchmark::DoNotOptimize(div.data());
  }
  state.SetItemsProcessed(state.iterations() * s.particles());
}

// Eq. 12.
void ViscousAcceleration(benchmark::State& state) {
  Pairs s(state.range(0));
  std::vector<isph::Vec<2>> acc(s.scene.particles.size(), isph::Vec<2>::Zero());
  isph::ops::viscous_acceleration<2>(s.pc, 1.0, s.v, s.scene.particles.m, s.rho, s.nl, s.all, acc);
  for (auto _ : state) {
    isph::ops::viscous_acceleration<2>(s.pc, 1.0, s.v, s.scene.particles.m, s.rho, s.nl, s.all, acc);
    benchmark::DoNotOptimize(acc.data());
  }
  state.SetItemsProcessed(state.iterations() * s.particles());
}

// Eq. 10.
void PressureGradient(benchmark::State& state) {
  Pairs s(state.range(0));
  std::vector<isph::Vec<2>> g;
  isph::ops::pressure_gradient<2>(s.pc, s.p, 0.0, s.scene.particles.m, s.rho, s.nl, s.all, g);
  for (auto _ : state) {
    isph::ops::pressure_gradient<2>(s.pc, s.p, 0.0, s.scene.particles.m, s.rho, s.nl, s.all, g);
    benchmark::DoNotOptimize(g.data());
  }
  state.SetItemsProcessed(state.iterations() * s.particles());
}

// Eq. 13 applied to a field, evaluated directly from the kernel.
void Laplacian(benchmark::State& state) {
  Pairs s(state.range(0));
  std::vector<double> out;
  isph::ops::laplacian<2>(s.k, s.scene.particles.x, s.p, s.scene.particles.m, s.rho, s.nl, s.all, out);
  for (auto _ : state) {
    isph::ops::laplacian<2>(s.k, s.scene.particles.x, s.p, s.scene.particles.m, s.rho, s.nl, s.all, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * s.particles());
}

// A simulation of the tank one step in (the pressure hydrostatic), with the stages of the
// next step up to the pressure system done. The set-up step solves with AMG-CG, which is
// fast at every size; afterwards the solver is BiCGSTAB + Jacobi held to `iterations`
// (the benchmarks of the solve choose their own).
struct SteppedTank {
  isph::geometry::Scene scene;
  isph::Simulation<2> sim;
  SteppedTank(std::int64_t fluid, int iterations) : scene(tank(fluid)), sim(scene.particles, scene.bodies, amg()) {
    sim.advance(dt);
    auto s = glycerol();
    s.solver.max_iterations = iterations;
    sim = isph::Simulation<2>(sim.particles(), scene.bodies, s);
    sim.move_boundaries(dt);
    sim.update_neighbors();
    sim.detect_free_surface();
    sim.predict(dt);
  }
  static isph::SchemeSettings amg() {
    auto s = glycerol();
    s.solver.type = isph::linalg::SolverType::cg;
    s.solver.preconditioner = isph::linalg::Preconditioner::amg;
    return s;
  }
};

// The assembly of the pressure system (Eq. 5, 11, 13; the row weighting and the wall
// groups of Simulation::solve_pressure). solve_pressure also solves: here the solve is
// held to one BiCGSTAB + Jacobi iteration (with the residual checks, four or five
// products with the matrix), so the time is mostly the assembly's; the counter
// assembly_share is the assembly stage's part of the wall time of solve_pressure.
void PressureAssembly(benchmark::State& state) {
  SteppedTank t(state.range(0), 1);
  t.sim.solve_pressure(dt);  // the storage allocated and touched, as in a time loop
  double assembly = 0.0, total = 0.0;
  for (auto _ : state) {
    const double a0 = t.sim.stage_times().assembly, s0 = t.sim.stage_times().solve;
    t.sim.solve_pressure(dt);
    assembly += t.sim.stage_times().assembly - a0;
    total += t.sim.stage_times().assembly - a0 + t.sim.stage_times().solve - s0;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(t.scene.particles.size()));
  state.counters["unknowns"] = static_cast<double>(t.sim.pressure_matrix().rows());
  state.counters["nnz"] = static_cast<double>(t.sim.pressure_matrix().nonZeros());
  state.counters["assembly_share"] = total > 0.0 ? assembly / total : 0.0;
}

// One pressure solve of that system from zero to the default tolerance (1e-3), with
// range(1) choosing the solver: 0 BiCGSTAB + Jacobi (the paper's), 1 CG + Jacobi,
// 2 CG + AMG, 3 BiCGSTAB + AMG. The AMG set-up is part of each solve.
void PressureSolve(benchmark::State& state) {
  SteppedTank t(state.range(0), 1);
  t.sim.solve_pressure(dt);
  const auto& A = t.sim.pressure_matrix();
  const auto& b = t.sim.pressure_rhs();
  isph::linalg::SolverSettings s;
  const auto which = state.range(1);
  s.type = which == 1 || which == 2 ? isph::linalg::SolverType::cg : isph::linalg::SolverType::bicgstab;
  s.preconditioner = which >= 2 ? isph::linalg::Preconditioner::amg : isph::linalg::Preconditioner::jacobi;
  const char* names[] = {"bicgstab+jacobi", "cg+jacobi", "cg+amg", "bicgstab+amg"};
  state.SetLabel(names[which]);
  isph::linalg::SolveResult r;
  for (auto _ : state) {
    isph::linalg::Vector x = isph::linalg::Vector::Zero(b.size());
    r = isph::linalg::solve(A, b, x, s);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["iterations"] = r.iterations;
  state.counters["converged"] = r.converged ? 1 : 0;
  state.counters["unknowns"] = static_cast<double>(A.rows());
}

void Step(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  isph::Simulation<2> sim(scene.particles, scene.bodies, glycerol());
  for (auto _ : state) sim.advance(dt);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
  state.counters["iterations"] = sim.last_report().iterations;
}

// One step (CG + AMG; the unknowns go in cell order, so the pressure system depends on
// the particles' numbering only through their order within a cell) with the particles
// numbered in the scene's order (order 0: row by row, as the tank is filled), in a random
// order (1: where a long run drifts without reordering, its particles mixed), in the
// Morton order of Simulation::reorder_particles from that random one (2: within a cell
// the random order stays), or in the Morton order from the scene's (3: what a run gets at
// its first step). No reordering inside the timing (discretisation.reorder_interval = 0).
// Counters: wall ms per step of the neighbour stage (search and pair cache), of the
// pressure solve, and of the rest; the last step's solver iterations.
void StepOrder(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  auto s = SteppedTank::amg();
  s.reorder_interval = 0;
  isph::Simulation<2> sim(scene.particles, scene.bodies, s);
  const auto which = state.range(1);
  if (which == 1 || which == 2) {
    std::vector<std::int64_t> ids = sim.particles().id;
    std::mt19937_64 gen(20261214);
    std::shuffle(ids.begin(), ids.end(), gen);
    sim.restore_order(ids);
  }
  if (which >= 2) sim.reorder_particles();
  const char* names[] = {"scene", "random", "morton (from random)", "morton (from scene)"};
  state.SetLabel(names[which]);
  sim.advance(dt);  // the storage allocated and touched, as in a time loop
  const auto t0 = sim.stage_times();
  for (auto _ : state) sim.advance(dt);
  const auto t1 = sim.stage_times();
  const auto steps = static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
  state.counters["neighbours_ms"] = 1e3 * (t1.neighbors - t0.neighbors) / steps;
  state.counters["solve_ms"] = 1e3 * (t1.solve - t0.solve) / steps;
  state.counters["rest_ms"] = 1e3 * ((t1.total() - t1.neighbors - t1.solve) - (t0.total() - t0.neighbors - t0.solve)) / steps;
  state.counters["iterations"] = sim.last_report().iterations;
}

// Simulation::reorder_particles from a random order (the cell list, the Morton sort and
// the permutation of every per-particle array): its cost next to a step's, which sets how
// often discretisation.reorder_interval may call it.
void Reorder(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  auto s = glycerol();
  s.reorder_interval = 0;
  isph::Simulation<2> sim(scene.particles, scene.bodies, s);
  std::vector<std::int64_t> ids = sim.particles().id;
  std::mt19937_64 gen(20261214);
  std::shuffle(ids.begin(), ids.end(), gen);
  for (auto _ : state) {
    state.PauseTiming();
    sim.restore_order(ids);
    state.ResumeTiming();
    sim.reorder_particles();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
}

// 10k and 100k as Google Benchmark chooses the iteration count; 1M once.
void sizes(benchmark::internal::Benchmark* b) { b->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond); }
void million(benchmark::internal::Benchmark* b) { b->Arg(1000000)->Iterations(1)->Unit(benchmark::kMillisecond); }

}  // namespace

BENCHMARK(Neighbors)->Apply(sizes);
BENCHMARK(Neighbors)->Apply(million);
BENCHMARK(PairKernels)->Apply(sizes);
BENCHMARK(PairKernels)->Apply(million);
BENCHMARK(SummationDensity)->Apply(sizes);
BENCHMARK(SummationDensity)->Apply(million);
BENCHMARK(VelocityDivergence)->Apply(sizes);
BENCHMARK(VelocityDivergence)->Apply(million);
BENCHMARK(ViscousAcceleration)->Apply(sizes);
BENCHMARK(ViscousAcceleration)->Apply(million);
BENCHMARK(PressureGradient)->Apply(sizes);
BENCHMARK(PressureGradient)->Apply(million);
BENCHMARK(Laplacian)->Apply(sizes);
BENCHMARK(Laplacian)->Apply(million);
BENCHMARK(PressureAssembly)->Apply(sizes);
BENCHMARK(PressureAssembly)->Apply(million);
BENCHMARK(PressureSolve)
    ->ArgsProduct({{10000, 100000}, {0, 1, 2, 3}})
    ->ArgNames({"N", "solver"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(PressureSolve)
    ->ArgsProduct({{1000000}, {0, 1, 2, 3}})
    ->ArgNames({"N", "solver"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(Step)->Apply(sizes);
BENCHMARK(Step)->Apply(million);
BENCHMARK(Reorder)->Apply(sizes);
BENCHMARK(Reorder)->Apply(million);
BENCHMARK(StepOrder)
    ->ArgsProduct({{10000, 100000}, {0, 1, 2, 3}})
    ->ArgNames({"N", "order"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(StepOrder)
    ->ArgsProduct({{1000000}, {0, 1, 2, 3}})
    ->ArgNames({"N", "order"})
    ->Iterations(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
