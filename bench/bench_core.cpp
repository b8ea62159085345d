// Micro-benchmarks of the pieces of a step, on a tank of fluid at rest with N fluid
// particles: `build/bench/isph_bench --benchmark_filter=Neighbors`, for example.
#include <benchmark/benchmark.h>

#include <cmath>

#include "isph/geometry/scenes.hpp"
#include "isph/operators/operators.hpp"
#include "isph/scheme/simulation.hpp"

namespace {

isph::geometry::Scene tank(std::int64_t fluid) {
  isph::geometry::RectangularTankSpec s;
  const auto side = static_cast<double>(std::lround(std::sqrt(static_cast<double>(fluid))));
  s.dx = 0.001;
  s.width = s.fill_width = side * s.dx;
  s.fill_height = side * s.dx;
  s.height = 1.5 * s.fill_height;
  s.rho0 = 1260.0;
  return isph::geometry::rectangular_tank(s);
}

isph::SchemeSettings glycerol() {
  isph::SchemeSettings s;
  s.dx = 0.001;
  return s;
}

void Neighbors(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  isph::CellList<2> cells;
  isph::NeighborList nl;
  for (auto _ : state) {
    cells.build(scene.particles.x, 2.6e-3);
    cells.neighbors(scene.particles.x, nl);
    benchmark::DoNotOptimize(nl.indices.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
}

void SummationDensity(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  isph::CellList<2> cells;
  isph::NeighborList nl;
  cells.build(scene.particles.x, 2.6e-3);
  cells.neighbors(scene.particles.x, nl);
  const isph::CubicSpline<2> k{1.3e-3};
  std::vector<double> rho;
  for (auto _ : state) {
    isph::ops::summation_density<2>(k, scene.particles.x, scene.particles.m, nl, rho);
    benchmark::DoNotOptimize(rho.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
}

void Step(benchmark::State& state) {
  const auto scene = tank(state.range(0));
  isph::Simulation<2> sim(scene.particles, scene.bodies, glycerol());
  for (auto _ : state) sim.advance(2e-4);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scene.particles.size()));
  state.counters["iterations"] = sim.last_report().iterations;
}

}  // namespace

BENCHMARK(Neighbors)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(SummationDensity)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(Step)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
