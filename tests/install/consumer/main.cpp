// A program outside isph, linked against the installed package: it evaluates a kernel,
// loads the built-in hydrostatic case, builds it and advances it one step.
#include <cmath>
#include <cstdio>

#include "isph/case/case.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/scheme/simulation.hpp"

int main() {
  // The cubic spline at r = 0 is its normalisation, 10 / (7 pi h^2) in 2D.
  const isph::CubicSpline<2> kernel(0.01);
  if (std::abs(kernel.W(0.0) - kernel.norm()) > 1e-12 * kernel.norm()) {
    std::fprintf(stderr, "consumer: W(0) = %g, expected %g\n", kernel.W(0.0), kernel.norm());
    return 1;
  }

  const auto params = isph::load_case("hydrostatic", {});
  const auto setup = isph::build_case(params);
  isph::Simulation<2> sim(setup.scene.particles, setup.scene.bodies, setup.scheme);
  sim.advance(sim.stable_time_step());
  if (sim.steps() != 1 || !(sim.time() > 0.0)) {
    std::fprintf(stderr, "consumer: %lld steps to t = %g\n", static_cast<long long>(sim.steps()), sim.time());
    return 1;
  }
  std::printf("consumer: %s, %zu particles, one step to t = %.3g s\n", setup.name.c_str(),
              sim.particles().size(), sim.time());
  return 0;
}
