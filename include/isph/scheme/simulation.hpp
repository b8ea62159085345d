#pragma once
// The projection ISPH scheme of the paper's section 2 (Cummins & Rudman 1999). The
// class's methods are the stages of one time step, in the order advance() calls them.
#include <vector>

#include "isph/boundary/motion.hpp"
#include "isph/linalg/solver.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/implicit_viscosity.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

/// What one step did, for diagnostics.
struct StepReport {
  Real dt = 0.0;
  int iterations = 0;
  Real residual = 0.0;
  bool converged = true;
  int setups = 0;  ///< AMG set-ups of the pressure solve (0 when it kept the last one's)
  std::size_t unknowns = 0;
  std::size_t free_surface = 0;  ///< fluid particles flagged free surface
  Real p_background = 0.0;
  std::size_t wall_contacts = 0;  ///< fluid particles put back off a wall line this step
  // The implicit viscous solve (viscous_scheme = backward_euler; zeros otherwise).
  int viscous_iterations = 0;  ///< both components together
  Real viscous_residual = 0.0;
  bool viscous_converged = true;
};

/// Wall-clock seconds spent in each stage, summed over steps.
struct StageTimes {
  double boundaries = 0, neighbors = 0, free_surface = 0, predict = 0, assembly = 0, solve = 0, correct = 0,
         advect = 0;
  [[nodiscard]] double total() const {
    return boundaries + neighbors + free_surface + predict + assembly + solve + correct + advect;
  }
};

template <int D>
class Simulation {
  static_assert(D == 2, "boundary motion laws are two-dimensional for now");

 public:
  Simulation(Particles<D> particles, std::vector<Body> bodies, SchemeSettings settings);

  /// The stable step (Eq. 14, the viscous and the pressure limits) for the present state.
  [[nodiscard]] Real stable_time_step() const { return stable_time_step(time_step_limits()); }
  /// The stable step from limits already computed by time_step_limits() (and time.max_step).
  [[nodiscard]] Real stable_time_step(const std::array<Real, 4>& limits) const;
  /// The four limits of stable_time_step, for messages: {velocity, force, viscous,
  /// pressure} (the viscous one is infinite with the implicit viscous step, the pressure
  /// one before the first solve, where p = 0, and with time.pressure_factor = 0).
  [[nodiscard]] std::array<Real, 4> time_step_limits() const;

  /// Advances the state by dt. Throws DivergenceError on NaN or Inf.
  StepReport advance(Real dt);

  // The stages of advance(), public so that tests can drive them one by one.
  void move_boundaries(Real t);  ///< positions and velocities of every body's particles from its law
  void update_neighbors();
  void detect_free_surface();      ///< Eq. 8 summation density; below threshold * rho0 -> p = 0
  void predict(Real dt);           ///< v* = v^n + dt (F + (1/rho) div tau), Eq. 3-4, 12 (or backward Euler)
  void solve_pressure(Real dt);    ///< div((1/rho) grad p) = div v* / dt, Eq. 5, 11, 13
  void correct(Real dt);           ///< v^{n+1} = v* - dt (1/rho) grad p, Eq. 6, 10
  void advect(Real dt);            ///< r^{n+1} = r^n + dt (v^{n+1} + v^n) / 2, Eq. 7
  /// A safeguard, not part of the paper's scheme: a fluid particle that has come closer
  /// than wall_clearance * dx to a wall line (or crossed it) is put back at that
  /// distance and loses its velocity into the wall, relative to the wall. Particles at
  /// their normal distance (dx/2 and more) are untouched; every use is counted.
  void keep_off_walls();
  /// Particle shifting (Lind et al. 2012), not part of the paper's scheme: each interior
  /// fluid particle moves by -D grad C, D = A h |v| dt, with C the kernel sum and its
  /// tensile correction; particles on the free surface are not shifted.
  void shift_particles(Real dt);

  /// Renumbers the particles in the order of a Morton curve over the cells of the
  /// neighbour search (CellList::space_filling_order; within a cell the present order
  /// stays), so that a particle's neighbours lie near it in memory. advance() calls it
  /// every settings.reorder_interval steps, before the neighbour search. Every
  /// per-particle array is permuted and every stored particle index (dummy mirrors, wall
  /// groups, the between-wall weights) remapped; the ids go along with their particles.
  void reorder_particles();
  /// Puts the particles in the order of `ids` (a permutation of the present ids), as a
  /// checkpoint or a saved state recorded it. Throws std::invalid_argument otherwise.
  /// The neighbour list is dropped (until the next step; load_on_body is zero meanwhile).
  void restore_order(const std::vector<std::int64_t>& ids);

  [[nodiscard]] Real time() const { return t_; }
  [[nodiscard]] std::int64_t steps() const { return step_; }
  [[nodiscard]] const Particles<D>& particles() const { return p_; }
  [[nodiscard]] Particles<D>& particles() { return p_; }
  [[nodiscard]] const std::vector<Body>& bodies() const { return bodies_; }
  [[nodiscard]] const SchemeSettings& settings() const { return s_; }
  [[nodiscard]] const NeighborList& neighbor_list() const { return nl_; }
  [[nodiscard]] const PairCache<D>& pairs() const { return pc_; }
  /// Searches done for the Verlet list so far (settings.neighbour_skin > 0).
  [[nodiscard]] std::int64_t verlet_builds() const { return verlet_builds_; }
  /// The positions the Verlet list was last built at (empty without one), for a checkpoint.
  [[nodiscard]] const std::vector<Vec<D>>& verlet_positions() const { return x_verlet_; }
  /// A restart: the next neighbour search builds the Verlet list at these positions (a
  /// checkpoint's), the list the run that wrote it had; empty: none, a fresh one.
  void restore_verlet(const std::vector<Vec<D>>& x) {
    x_verlet_ = x;
    verlet_from_saved_ = !x.empty();
  }
  [[nodiscard]] const StageTimes& stage_times() const { return times_; }
  [[nodiscard]] const StepReport& last_report() const { return report_; }
  /// The last pressure system: matrix, right-hand side, and the particle of each row.
  /// The matrix is a copy with each row sorted by column, so that Eigen's sparse
  /// expressions (A - B, transposes) apply to it; the solver's own keeps each row in
  /// the order the assembly met its columns.
  [[nodiscard]] linalg::SparseMatrix pressure_matrix() const {
    return linalg::SparseMatrix(Eigen::SparseMatrix<Real, Eigen::ColMajor, int>(A_));
  }
  [[nodiscard]] const linalg::Vector& pressure_rhs() const { return b_; }
  [[nodiscard]] const std::vector<int>& unknown_index() const { return unknown_of_; }
  /// True if the last pressure solve had no free surface (see SchemeSettings::closed_domain).
  [[nodiscard]] bool closed_domain() const { return closed_; }
  /// The last implicit viscous system (viscous_scheme = backward_euler).
  [[nodiscard]] const ImplicitViscosity<D>& implicit_viscosity() const { return viscous_; }

  /// Body force per unit mass on a fluid particle at x with velocity v at time t:
  /// gravity, plus the fictitious forces in a turning frame.
  [[nodiscard]] Vec<D> body_force(const Vec<D>& x, const Vec<D>& v, Real t) const {
    return frame_at(t).body_force(x, v);
  }
  /// The parts of the body force that depend on time alone, for a loop over particles:
  /// the frame's angle, rate and acceleration once, not once per particle.
  struct FrameAt {
    Vec<D> gravity;  ///< in the solving frame
    Vec<D> centre;
    Real w = 0.0, dw = 0.0;
    bool centrifugal = false, coriolis = false, euler = false;
    [[nodiscard]] Vec<D> body_force(const Vec<D>& x, const Vec<D>& v) const {
      Vec<D> a = gravity;
      const Vec<D> r = x - centre;
      if (centrifugal) a += w * w * r;                              // -Omega x (Omega x r)
      if (coriolis) a += 2.0 * w * Vec<D>(v.y(), -v.x());           // -2 Omega x v
      if (euler) a -= dw * Vec<D>(-r.y(), r.x());                   // -dOmega/dt x r
      return a;
    }
  };
  [[nodiscard]] FrameAt frame_at(Real t) const;
  /// The pressure force and viscous force (per unit depth in 2D) that the fluid
  /// exerts on one body, and the torque about `centre` (z component): the pair forces
  /// of the last step, on its pair geometry, with the present pressure and velocities
  /// (zero before the first step).
  struct Load {
    Vec<D> force = Vec<D>::Zero();
    Real torque = 0.0;
    Real viscous_torque = 0.0;  ///< the part of torque from the viscous pair forces
  };
  [[nodiscard]] Load load_on_body(int body, const Vec<D>& centre) const;

  /// The factor beta of an extrapolated no-slip wall (settings.viscous_wall) for fluid
  /// particle i and boundary particle j; 1 for two fluid particles or with wall_velocity.
  [[nodiscard]] Real wall_beta(std::size_t i, std::size_t j) const;
  /// The rigid-motion correction of an extrapolated wall for fluid particle i and boundary
  /// particle j: the pair's velocity difference in the viscous term is
  /// beta (v_i - v_j - offset) = (V(x_i) - V(x_j)) + beta (v_i - V(x_i)), V the velocity
  /// field of j's body, so that offset = (1 - 1/beta) (V(x_i) - v_j). Zero for a wall in
  /// translation (V uniform), for two fluid particles and with wall_velocity.
  [[nodiscard]] Vec<D> wall_offset(std::size_t i, std::size_t j) const;
  /// The viscous force (per unit depth in 2D) on fluid particle i from neighbour j, with
  /// the settings' operator and wall treatment, at the present positions and velocities.
  [[nodiscard]] Vec<D> viscous_pair_force(std::size_t i, std::size_t j) const;
  /// The same from the pair's geometry (r_ij, grad_i W_ij, the factor f of Eq. 12 and 13)
  /// and its wall factor and offset: one formula for the direct and the cached pairs.
  [[nodiscard]] Vec<D> viscous_pair(std::size_t i, std::size_t j, const Vec<D>& rij, const Vec<D>& g, Real f,
                                    Real beta, const Vec<D>& offset) const;

  /// Restores time and step counters (restart).
  void set_clock(Real t, std::int64_t step) {
    t_ = t;
    step_ = step;
  }

 private:
  /// load_on_body with Eq. 12: the part of the viscous traction, mu (grad v)^T n, that its
  /// pair forces do not carry, from the body's rigid motion along its wetted wall.
  void add_transpose_traction(int body, const Vec<D>& centre, Load& load) const;
  /// Makes the pressure system of a domain without free surface (closed_) solvable (settings.closed_domain).
  void fix_closed_domain();
  /// nl_ for the present positions: a cell search, or the Verlet list filtered to 2h.
  void find_neighbors();
  template <class K>
  void shift_with(const K& kernel, Real dt);
  std::vector<std::vector<Real>> shift_scratch_;  ///< per-thread scratch of shift_with
  /// Renumbers the particles: new index k is old index order[k] (a permutation).
  void permute(const std::vector<std::int32_t>& order);
  std::vector<std::int32_t> order_;  ///< scratch of reorder_particles()
  // Scratch of permute(): old index -> new, the cycles already moved, the pressure groups'
  // next CSR (swapped with the present one).
  std::vector<std::int32_t> new_of_;
  std::vector<std::uint8_t> permute_done_;
  std::vector<std::int64_t> group_offsets_spare_;
  std::vector<std::int32_t> group_members_spare_;

  Particles<D> p_;
  std::vector<Body> bodies_;
  SchemeSettings s_;
  AnyKernel<D> kernel_;
  CellList<D> cells_;
  NeighborList nl_;
  // The Verlet list (settings.neighbour_skin > 0): the candidates within 2h + skin and the
  // positions they were found at; nl_ is taken from it each step.
  NeighborList verlet_;
  std::vector<Vec<D>> x_verlet_;
  std::vector<std::int64_t> verlet_keep_;  ///< scratch: pairs kept per particle
  std::int64_t verlet_builds_ = 0;         ///< searches done for the Verlet list
  bool verlet_from_saved_ = false;         ///< build the next list at x_verlet_ (restore_verlet)
  PairCache<D> pc_;  ///< kernel values of the pairs of nl_, at the positions of update_neighbors()
  std::vector<Real> beta_;  ///< wall_beta of every pair of nl_ (extrapolated walls only)
  std::vector<Vec<D>> offset_;  ///< wall_offset of every pair of nl_ (extrapolated walls only)
  Real t_ = 0.0;
  Real t_bodies_ = 0.0;  ///< the time the boundary particles were last moved to
  std::int64_t step_ = 0;

  // Scratch arrays of the scheme, kept here and reused so that the time loop does not
  // allocate once sizes settle.
  std::vector<Vec<D>> v_old_, v_star_, acc_;
  // Per-particle parts of load_on_body (a query between steps, so its scratch is mutable).
  mutable std::vector<Vec<D>> load_f_;
  mutable std::vector<Real> load_tq_, load_tqv_;
  std::vector<std::pair<Real, Real>> pose_;  ///< cos and sin of each body's angle, this step
  std::vector<Real> rho_op_, div_;
  std::vector<std::uint8_t> is_fluid_, is_unknown_, want_div_;
  std::vector<std::uint8_t> near_wall_;  ///< keep_off_walls: fluid particles with a wall neighbour
  // Wall particles between dummy columns: their pressure sources and fixed weights (CSR).
  std::vector<std::int32_t> between_walls_, between_sources_;
  std::vector<std::int64_t> between_offsets_;
  std::vector<Real> between_weights_;
  // Pressure groups: a wall particle (member 0) and the dummies that copy its pressure.
  std::vector<std::int64_t> group_offsets_;
  std::vector<std::int32_t> group_members_;
  [[nodiscard]] std::int64_t group_begin(std::size_t) const { return -1; }
  [[nodiscard]] std::int64_t group_end(std::size_t i) const { return group_offsets_[i + 1] - group_offsets_[i]; }
  /// g = -1 is the particle itself, g >= 0 its g-th dummy.
  [[nodiscard]] std::size_t group_member(std::size_t i, std::int64_t g) const {
    return g < 0 ? i : static_cast<std::size_t>(group_members_[group_offsets_[i] + g]);
  }
  std::vector<int> unknown_of_, column_, capacity_;  ///< column_: unknown_of_ of the particle's pressure group
  std::vector<std::uint8_t> row_isolated_;  ///< rows with no coupling (p = 0)
  bool closed_ = false;                     ///< no free surface in the last solve
  linalg::CsrBuilder csr_;
  /// Per-thread column -> slot map of the row being assembled (-1: no entry yet), so a
  /// column that several members of a wall group couple to is summed in place.
  std::vector<std::vector<int>> slots_;
  linalg::SparseMatrix A_;  ///< rows in assembly order, not sorted: no sparse-sparse expressions on it
  linalg::Solver solver_;  ///< keeps its work vectors (and an AMG hierarchy) from step to step
  /// The particle of each unknown, and a counter that permute() advances: the numbering in
  /// which a kept AMG hierarchy stays valid (pressure.amg_setup_interval).
  std::vector<int> row_place_;
  std::uint64_t numbering_ = 0;
  [[nodiscard]] bool keep_amg() const {
    return s_.solver.preconditioner == linalg::Preconditioner::amg && s_.solver.amg_setup_interval > 1;
  }
  linalg::Vector b_, x_;
  ImplicitViscosity<D> viscous_;
  StepReport report_;
  StageTimes times_;
};

}  // namespace isph
