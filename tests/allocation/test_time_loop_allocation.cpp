// The time loop's allocations once the sizes of its arrays have settled: every stage keeps
// its storage from one step to the next (the neighbour list, the pair cache, the matrix's
// entries and its builder, the solvers' work vectors, the renumbering's scratch). This
// executable replaces the global operator new and, outside AddressSanitizer builds (whose
// runtime owns malloc), malloc and its kin, and counts the calls made while a test asks.
//
// - operator new (every std::vector, the project's containers): none.
// - malloc: Eigen allocates its dense vectors and a sparse matrix's row index with malloc
//   and has no capacity to keep, so the pressure system's right-hand side, its solution and
//   the matrix's row index are allocated anew whenever the number of unknowns changes
//   (nearly every step: the free surface moves), three a step; the implicit viscous system,
//   whose rows are the fluid particles, keeps its size. The tests hold the count to that.
//   hypre allocates its matrix, its
//   vectors and the Krylov solver at every solve; the multigrid test counts operator new
//   only.
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/scheme/simulation.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define ISPH_COUNT_MALLOC 0
#else
#define ISPH_COUNT_MALLOC 1
#endif

namespace {

std::atomic<bool> counting{false};
std::atomic<long> news{0};     ///< operator new calls while counting
std::atomic<long> mallocs{0};  ///< malloc, calloc, realloc and aligned allocations, not by operator new

void count(std::atomic<long>& c) {
  if (counting.load(std::memory_order_relaxed)) c.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

#if ISPH_COUNT_MALLOC
extern "C" {
// glibc's own entry points, which the replacements forward to.
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t size) {
  count(mallocs);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count(mallocs);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count(mallocs);
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  count(mallocs);
  *out = __libc_memalign(align, size);
  return *out != nullptr ? 0 : ENOMEM;
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  count(mallocs);
  return __libc_memalign(align, size);
}
}
#endif

namespace {

void* allocate(std::size_t size, std::size_t align) {
  count(news);
  if (size == 0) size = 1;
#if ISPH_COUNT_MALLOC
  void* p = align > alignof(std::max_align_t) ? __libc_memalign(align, size) : __libc_malloc(size);
#else
  void* p = align > alignof(std::max_align_t) ? std::aligned_alloc(align, (size + align - 1) / align * align)
                                              : std::malloc(size);
#endif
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

struct Counts {
  long news = 0, mallocs = 0;
};

/// Allocations made by `steps` steps of `sim`, each at its stable step, from a saved state
/// after the same steps from it have been run twice: the second time takes the very
/// steps the counted run takes (the neighbour data, which a restore drops, is rebuilt the
/// same way), so every array has already grown to the largest size these steps need and
/// an allocation left in the window is one the step makes every time.
Counts allocations_of_steps(isph::Simulation<2>& sim, int steps) {
  const Saved start = save(sim);
  auto run = [&] {
    for (int k = 0; k < steps; ++k) sim.advance(sim.stable_time_step());
  };
  run();
  restore(sim, start);
  run();
  const Saved end_of_second = save(sim);
  restore(sim, start);
  news = 0;
  mallocs = 0;
  counting = true;
  run();
  counting = false;
  const Counts c{news.load(), mallocs.load()};
  std::printf("[ alloc    ] %d steps: operator new %ld, malloc %ld%s\n", steps, c.news, c.mallocs,
              ISPH_COUNT_MALLOC ? "" : " (not counted in this build)");
  // The counted steps are the second run's steps: the same state at the end.
  EXPECT_EQ(sim.particles().x, end_of_second.x);
  EXPECT_EQ(sim.particles().p, end_of_second.p);
  return c;
}

/// Allocations of 20 steps (allocations_of_steps) of a built-in case at a coarse spacing,
/// renumbered every 5 steps so that the window holds four renumberings, after 30 steps.
constexpr int window = 20;

Counts allocations_of_case(const std::string& name, const std::vector<std::string>& overrides) {
  auto c = isph::build_case(isph::load_case(name, overrides));
  c.scheme.reorder_interval = 5;
  isph::Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme);
  for (int k = 0; k < 30; ++k) sim.advance(sim.stable_time_step());
  return allocations_of_steps(sim, window);
}

}  // namespace

// The counters count: a vector that grows in the window, and a malloc.
TEST(TimeLoopAllocation, TheCountersSeeAnAllocation) {
  news = 0;
  mallocs = 0;
  counting = true;
  std::vector<double> grown(1000);
  void* raw = std::malloc(64);
  counting = false;
  std::free(raw);
  EXPECT_EQ(news.load(), 1);
  if (ISPH_COUNT_MALLOC) {
    EXPECT_EQ(mallocs.load(), 1);
  }
  EXPECT_EQ(grown.size(), 1000u);
}

// The dam break: a fresh neighbour search every step.
TEST(TimeLoopAllocation, TheDamBreakStep) {
  const auto c = allocations_of_case("dam-break-bench", {"discretisation.spacing=0.04"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}

// The paper's case: a Verlet list, particle shifting, the wall safeguard, the revolving
// tank's pressure groups.
TEST(TimeLoopAllocation, ThePaperCaseStep) {
  const auto c = allocations_of_case("revolving-tank", {"discretisation.spacing=0.004"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}

// The dam break with the project's conjugate gradients and Jacobi.
TEST(TimeLoopAllocation, TheConjugateGradientStep) {
  const auto c = allocations_of_case("dam-break-bench", {"discretisation.spacing=0.04", "pressure.solver=cg"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}

// The paper's case with the implicit viscous step (its own matrix and CG solve).
TEST(TimeLoopAllocation, TheImplicitViscousStep) {
  const auto c = allocations_of_case("revolving-tank", {"discretisation.spacing=0.004", "time.viscous_scheme=implicit"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}

// The dam break with conjugate gradients and BoomerAMG, the set-up kept for up to 10 steps:
// the project's side of the hand-over (hypre allocates through malloc at every solve).
TEST(TimeLoopAllocation, TheMultigridStepOnTheProjectsSide) {
  const auto c = allocations_of_case(
      "dam-break-bench", {"discretisation.spacing=0.04", "pressure.solver=cg", "pressure.preconditioner=amg"});
  EXPECT_EQ(c.news, 0);
}

// The melt tank: a generalized-Newtonian viscosity by Picard iterations, then by Newton's
// (Jacobian-free Newton-Krylov with its GMRES cycles and line search).
TEST(TimeLoopAllocation, TheMeltStepWithPicardIterations) {
  const auto c = allocations_of_case("revolving-tank-melt", {"discretisation.spacing=0.004"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}

TEST(TimeLoopAllocation, TheMeltStepWithNewtonIterations) {
  const auto c =
      allocations_of_case("revolving-tank-melt", {"discretisation.spacing=0.004", "viscosity.nonlinear=newton"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}

// A periodic channel driven by an imposed pressure gradient inside the implicit solve.
TEST(TimeLoopAllocation, TheImposedPressureGradientStep) {
  const auto c = allocations_of_case("poiseuille", {"fluid.gravity=[0.0, 0.0]", "fluid.pressure_gradient=[-0.2, 0.0]",
                                                    "time.viscous_scheme=implicit"});
  EXPECT_EQ(c.news, 0);
  EXPECT_LE(c.mallocs, 3 * window);
}
