// The time loop allocates nothing once the sizes of its arrays have settled: every stage
// keeps its storage from one step to the next (the neighbour list, the pair cache, the
// matrix and its builder, the solver's vectors, the renumbering's scratch). This
// executable replaces the global operator new, so it counts every allocation made
// through it, the C++ standard library's included, while a test asks it to. hypre and the
// OpenMP runtime allocate through malloc and are not counted: for the multigrid solve this
// shows that the project's side of it (the row space, the vectors it hands over) keeps
// its storage, not that hypre does.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/scheme/simulation.hpp"

namespace {

std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void* allocate(std::size_t size, std::size_t align) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) size = 1;
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (size + align - 1) / align * align)
                                              : std::malloc(size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t size) { return allocate(size, 0); }
void* operator new[](std::size_t size) { return allocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocate(size, static_cast<std::size_t>(a)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size, 0);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace {

/// The state a run goes on from, as a checkpoint holds it.
struct Saved {
  std::vector<isph::Vec2> x, v;
  std::vector<isph::Real> p;
  std::vector<std::int64_t> id;
  isph::Real t = 0.0;
  std::int64_t step = 0;
};

Saved save(const isph::Simulation<2>& sim) {
  return {sim.particles().x, sim.particles().v, sim.particles().p, sim.particles().id, sim.time(), sim.steps()};
}

void restore(isph::Simulation<2>& sim, const Saved& s) {
  sim.restore_order(s.id);
  sim.particles().x = s.x;
  sim.particles().v = s.v;
  sim.particles().p = s.p;
  sim.set_clock(s.t, s.step);
}

/// Allocations made by `steps` steps of `sim`, each at its stable step, from a saved state
/// after the same steps from it have been run twice: the second time takes the very
/// steps the counted run takes (the neighbour data, which a restore drops, is rebuilt the
/// same way), so every array has already grown to the largest size these steps need and
/// an allocation left in the window is one the step makes every time.
long allocations_of_steps(isph::Simulation<2>& sim, int steps) {
  const Saved start = save(sim);
  auto run = [&] {
    for (int k = 0; k < steps; ++k) sim.advance(sim.stable_time_step());
  };
  run();
  restore(sim, start);
  run();
  const Saved end_of_second = save(sim);
  restore(sim, start);
  allocations = 0;
  counting = true;
  run();
  counting = false;
  // The counted steps are the second run's steps: the same state at the end.
  EXPECT_EQ(sim.particles().x, end_of_second.x);
  EXPECT_EQ(sim.particles().p, end_of_second.p);
  return allocations.load();
}

/// Allocations of 20 steps (allocations_of_steps) of a built-in case at a coarse spacing,
/// renumbered every 5 steps so that the window holds four renumberings, after 30 steps.
long allocations_of_case(const std::string& name, const std::vector<std::string>& overrides) {
  auto c = isph::build_case(isph::load_case(name, overrides));
  c.scheme.reorder_interval = 5;
  isph::Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
  for (int k = 0; k < 30; ++k) sim.advance(sim.stable_time_step());
  return allocations_of_steps(sim, 20);
}

}  // namespace

// The counter counts: a vector that grows in the window is seen.
TEST(TimeLoopAllocation, TheCounterSeesAnAllocation) {
  allocations = 0;
  counting = true;
  std::vector<double> grown(1000);
  counting = false;
  EXPECT_GE(allocations.load(), 1);
  EXPECT_EQ(grown.size(), 1000u);
}

// The dam break: a fresh neighbour search every step.
TEST(TimeLoopAllocation, TheDamBreakStepAllocatesNothing) {
  EXPECT_EQ(allocations_of_case("dam-break-bench", {"discretisation.spacing=0.04"}), 0);
}

// The paper's case: a Verlet list, particle shifting, the wall safeguard, the revolving
// tank's pressure groups.
TEST(TimeLoopAllocation, ThePaperCaseStepAllocatesNothing) {
  EXPECT_EQ(allocations_of_case("revolving-tank", {"discretisation.spacing=0.004"}), 0);
}

// The dam break with conjugate gradients and BoomerAMG, the set-up kept for up to 10 steps.
TEST(TimeLoopAllocation, TheMultigridStepAllocatesNothingOnOurSide) {
  EXPECT_EQ(allocations_of_case("dam-break-bench", {"discretisation.spacing=0.04", "pressure.solver=cg",
                                                    "pressure.preconditioner=amg"}),
            0);
}

// The paper's case with the implicit viscous step (its own matrix and CG solve).
TEST(TimeLoopAllocation, TheImplicitViscousStepAllocatesNothing) {
  EXPECT_EQ(allocations_of_case("revolving-tank", {"discretisation.spacing=0.004", "time.viscous_scheme=implicit"}),
            0);
}
