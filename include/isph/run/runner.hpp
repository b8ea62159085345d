#pragma once
// Runs a case to its end time: the time loop, output at the planned times, the
// diagnostics of every step, a progress line, and the checks that stop a run that
// has gone wrong.
#include <filesystem>
#include <functional>
#include <string>

#include "isph/case/case.hpp"
#include "isph/geometry/box.hpp"
#include "isph/io/parameters.hpp"
#include "isph/scheme/simulation.hpp"

namespace isph {

struct RunOptions {
  std::filesystem::path out_dir;  ///< empty: no files written (tests, benchmarks)
  bool progress = true;           ///< a progress line on stderr
  Real end_time = -1.0;           ///< < 0: the case's own end time
  std::int64_t max_steps = 0;     ///< > 0: stop after this many steps (benchmarks)
  /// Called after every step (tests use it to check invariants at every frame).
  std::function<void(const Simulation<2>&, const CaseSetup&)> on_step;
  /// Asked after every step; when it returns true the run writes its state as a frame
  /// and stops (the command-line tool wires it to SIGINT and SIGTERM).
  std::function<bool()> stop_requested;
  /// Continue the run in out_dir from its checkpoint.bin (written at every frame).
  bool restart = false;
};

struct RunSummary {
  std::int64_t steps = 0;
  std::size_t particles = 0;
  std::size_t fluid = 0;
  double wall_seconds = 0.0;
  /// CPU time (all threads) of the steps and the output, the simulation's construction
  /// left out: on a shared machine the fair measure of a single-thread run.
  double cpu_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  StageTimes stages;
  double output_seconds = 0.0;
  int max_iterations = 0;
  double mean_iterations = 0.0;
  std::int64_t amg_setups = 0;  ///< multigrid set-ups of the pressure solves (pressure.preconditioner = amg)
  /// The implicit viscous solve (both components together per step); 0 with the explicit step.
  int max_viscous_iterations = 0;
  double mean_viscous_iterations = 0.0;
  int failed_solves = 0;  ///< steps in which the pressure or the implicit viscous solve missed its tolerance
  std::int64_t wall_contacts = 0;  ///< particle-steps in which the wall safeguard acted
  /// Fluid particles beyond a wall line (outside the container, the exact test) after a
  /// step: summed over the steps, and the most in one step.
  std::int64_t wall_crossings = 0, max_wall_crossings = 0;
  Real initial_volume = 0.0, final_volume = 0.0;  ///< sum m / rho over the fluid
  /// The fluid's contour area (diagnostics/contour_area.hpp): the first and the last of
  /// the run's measures (output.contour_interval; 0 with 0, or for a run without output files).
  Real initial_contour_area = 0.0, final_contour_area = 0.0;
  bool stopped = false;  ///< stopped on request before the end time
  Real end_time = 0.0;   ///< simulated time reached
};

/// Runs the case. Throws DivergenceError (NaN, a fluid particle outside the
/// container, too many failed solves) after writing the last state as a frame.
RunSummary run_case(const CaseSetup& setup, const io::Parameters& params, const RunOptions& options);
/// The same for a setup whose particles the caller has no more use for: they are moved
/// into the run instead of copied (a copy of every per-particle array would otherwise stay
/// allocated beside the run's own), and setup.scene.particles is left empty; the rest of
/// the setup is unchanged.
RunSummary run_case(CaseSetup&& setup, const io::Parameters& params, const RunOptions& options);

/// The fluid particles outside the container at the time `inside` was taken for, in one
/// pass: `crossings` by the exact test (beyond a wall line; a point on the line is
/// inside), and `first_lost` the smallest index of a fluid particle outside by more than
/// `slack` along both axes (the particle count when there is none: the same for any
/// thread count).
struct ContainerCheck {
  std::size_t crossings = 0;
  std::size_t first_lost = 0;
};
ContainerCheck check_container(const Particles<2>& p, const geometry::Container::TestAt& inside, Real slack);

/// Fluid volume sum m/rho with the summation density (0 before the first step).
Real fluid_volume(const Particles<2>& p);

/// One frame of run_case's output (a .vtp file, particles in id order): the particles'
/// output fields with the speed after the velocity, then the viscous stage's (a
/// shear-dependent viscosity's `viscosity` and `shear_rate`). D = 2 or 3 (a 2D run's points
/// have z = 0). Throws isph::OutputError.
template <int D>
void write_frame(const std::filesystem::path& file, const Simulation<D>& sim);

/// A body's surface (geometry::Surface3) at time t, turned and moved to the pose its
/// body's position law gives it then, as a .vtp file of polygons. Throws
/// std::invalid_argument for a body the scene lacks, isph::OutputError when the file
/// cannot be written.
void write_surface(const std::filesystem::path& file, const geometry::Surface3& surface,
                   const std::vector<BodyOf<3>>& bodies, Real t);

}  // namespace isph
