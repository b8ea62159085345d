// A run that renumbers its particles (discretisation.reorder_interval) and fails: the
// state before the failing step goes to the checkpoint in the order and with the ids it
// had, not in the order the failing step left (src/run/runner.cpp, Simulation::restore_order).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <numeric>
#include <string>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/io/checkpoint.hpp"
#include "isph/run/runner.hpp"

using namespace isph;

// Every solve is held to one iteration against a tolerance it cannot meet, so the first
// step fails (pressure.max_failed_solves = 1); that step renumbered the particles first
// (reorder_interval = 1, step 0). The checkpoint then holds the state before it: the
// scene's order, ids 0..n-1, the scene's positions and zero pressure.
TEST(ReorderRun, AFailedStepWritesTheStateBeforeItInItsOwnOrder) {
  namespace fs = std::filesystem;
  const auto params = load_case("hydrostatic", {"discretisation.reorder_interval=1", "pressure.max_iterations=1",
                                                "pressure.tolerance=1e-9", "pressure.max_failed_solves=1",
                                                "output.pictures=false"});
  const auto setup = build_case(params);
  const fs::path out = fs::temp_directory_path() / ("isph_reorder_run_" + std::to_string(::getpid()));
  fs::remove_all(out);
  RunOptions opt;
  opt.progress = false;
  opt.out_dir = out;
  opt.end_time = 0.1;
  EXPECT_THROW(run_case(setup, params, opt), DivergenceError);
  const auto& S = setup.scene.particles;
  const auto ck = io::read_checkpoint(out / "checkpoint.bin", S.size(), io::state_layout(S));
  EXPECT_EQ(ck.step, 0);
  std::vector<std::int64_t> ids(S.size());
  std::iota(ids.begin(), ids.end(), 0);
  EXPECT_EQ(io::state_values<std::int64_t>(ck, "id"), ids);
  const auto x = io::state_values<Vec2>(ck, "x");
  const auto p = io::state_values<Real>(ck, "p");
  ASSERT_EQ(x.size(), S.size());
  ASSERT_EQ(p.size(), S.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < S.size(); ++i) differ += !(x[i] == S.x[i] && p[i] == 0.0);
  EXPECT_EQ(differ, 0u) << "particles whose checkpointed state is not the scene's";
  fs::remove_all(out);
}
