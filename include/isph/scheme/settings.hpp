#pragma once
// Every numerical choice of the scheme, as plain data. The case reader fills it from
// the case file; the defaults are the paper's.
#include "isph/boundary/motion.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/linalg/solver.hpp"
#include "isph/neighbors/periodic.hpp"
#include "isph/rheology/rheology.hpp"

namespace isph {

/// Right-hand side of the pressure Poisson equation (paper section 2.2; Xu, Stansby &
/// Laurence 2009): the divergence of the intermediate velocity (the paper's choice),
/// the density-invariant form of Shao & Lo (2003), or the divergence plus the density
/// error relaxed by a coefficient gamma (Asai et al. 2012, J. Appl. Math. 2012:139583):
/// div((1/rho) grad p) = div v* / dt + gamma (rho0 - rho) / (rho0 dt^2), rho the
/// summation density of Eq. 8 at the step's start.
enum class SourceTerm { divergence_free, density_invariant, mixed };

/// When the pressure solve stops: at a normalised residual |b - Ax| / |b| (the solver's
/// own test), or when the density error that the residual leaves after the correction,
/// in the RMS over the unknowns, is below a fraction of rho0 (the measure DFSPH and IISPH
/// stop on; Bender & Koschier 2015, Ihmsen et al. 2014).
enum class PressureStopping { residual, density_error };

/// The density the operators Eq. 10-13 use: the reference density of the
/// incompressible fluid, or the summation density of Eq. 8.
enum class OperatorDensity { reference, summation };

/// A domain without free surface fixes the pressure only up to a constant (a pure
/// Neumann problem). `mean`: the source is projected onto the range of the matrix and
/// the solution's fluid-volume mean is set to zero; `pin`: the fluid unknown of the smallest
/// id is held at p = 0.
enum class ClosedDomain { mean, pin };

/// The position update after the projection: the paper's Eq. 7, r += dt (v^{n+1} + v^n)/2,
/// or Cummins & Rudman's (1999) r += dt v^{n+1}, which moves the particles with the
/// velocity that the projection has just made divergence-free. With water at rest the
/// first lets an interior mode grow (docs/numerics.md); the glycerol of the paper damps it.
enum class PositionUpdate { trapezoidal, euler };

/// The velocity a boundary particle shows the viscous term (Eq. 12): its wall's own
/// velocity (the paper's dummy particles), or the fluid's velocity extrapolated through
/// the wall line so that it vanishes, relative to the wall, on the line itself (Morris,
/// Fox & Zhu 1997): v_i - v_j = beta (v_i - v_wall), beta = min(beta_max, 1 + d_j / d_i),
/// with d_i and d_j the distances of the fluid and the boundary particle from the wall line.
/// On a turning wall it is the velocity relative to the body's rigid motion that is
/// extrapolated: v_i - v_j = (V(x_i) - V(x_j)) + beta (v_i - V(x_i)), V the body's velocity
/// field, so that a fluid turning with the body sees no shear from it.
enum class ViscousWall { wall_velocity, extrapolated };

/// The pressure of a dummy particle d with wall particle w (paper section 5.1): a copy of
/// p_w (the paper's homogeneous Neumann condition, dp/dn = 0), or the pressure the
/// momentum equation asks for at a wall that moves with its body, p_d = p_w + rho0
/// (F - a_w) . (x_d - x_w), with F the body force at the wall (gravity and the frame's
/// terms) and a_w the wall's acceleration (Adami, Hu & Adams 2012, Eq. 27).
enum class DummyPressure { copy, hydrostatic };

/// The pressure of a dry wall group (one whose fluid neighbours are all on the free
/// surface): p = 0 like the surface, or the fluid's pressure extrapolated onto the wall
/// particle after the solve (Adami, Hu & Adams 2012, Eq. 27), with the body force less
/// the wall's acceleration (`extrapolated`) or with the fluid's predicted acceleration
/// relative to the wall, (v*_f - v_w) / dt (`projected`: the projection's own Neumann
/// condition dp/dn = rho (v* - v_w) . n / dt, which also holds off fluid that lags behind
/// a wall moving into it).
enum class DryWalls { zero, extrapolated, projected };

/// A free-surface particle that touches a wall (a wall particle's line within one
/// spacing): `dirichlet`, p = 0 like every surface particle (the paper's); or
/// `unilateral`, the contact of a liquid with a wall, which can push but not pull. It
/// then takes the projection's equation, so that the wall's pressure can stop it, and
/// the pressure it gets must be p >= 0: the contacts that come out in tension are put
/// back to p = 0 and the system is solved again, until none is (an active set for the
/// linear complementarity problem 0 <= p  _|_  A p - b >= 0 on the contacts).
enum class SurfaceContact { dirichlet, unilateral };

/// The discrete viscous term. `morris`: the paper's Eq. 12 (Morris 1997), a pair force
/// along v_i - v_j. It conserves linear momentum but not angular momentum: the torque its
/// pairs carry across a line is that of the flux mu grad v, not of the stress
/// mu (grad v + grad v^T), so the torque it puts on a turning wall is not the fluid's
/// (docs/numerics.md, "The viscous operator and torques"). `monaghan`: the central pair force
///   2 (d + 2) mu sum_j m_j / (rho_i rho_j) (v_ij . r_ij) / (|r_ij|^2 + 0.01 h^2) grad_i W_ij
/// (Monaghan 2005, with the factor 2(d + 2) of its equivalent viscosity), along r_ij: it
/// conserves angular momentum and vanishes pair by pair in a rigid rotation. Both tend to
/// (mu / rho) lap v for a divergence-free field (the second adds 2 (mu / rho) grad div v).
enum class ViscousOperator { morris, monaghan };

/// The viscous term of the prediction (Eq. 4, 12): the paper's explicit step, or the
/// implicit (backward Euler) step of scheme/implicit_viscosity.hpp, which has no viscous
/// time-step limit. `automatic`: the explicit step for a Newtonian fluid, the implicit one
/// for a generalized-Newtonian fluid (resolved_viscous_scheme), whose explicit step is
/// refused: at polymer-melt viscosities its limit h^2 / nu is nanoseconds.
enum class ViscousScheme { forward_euler, backward_euler, automatic };

/// The step `automatic` stands for, for a fluid that is Newtonian or not; the others as given.
[[nodiscard]] inline ViscousScheme resolved_viscous_scheme(ViscousScheme s, bool newtonian) {
  if (s != ViscousScheme::automatic) return s;
  return newtonian ? ViscousScheme::forward_euler : ViscousScheme::backward_euler;
}

/// How the implicit step of a generalized-Newtonian fluid takes the viscosity eta(v) of its
/// own solution (generalized_viscosity.hpp): Picard iterations (a linear solve with the last
/// iterate's viscosity), or Newton's method on the whole nonlinear residual, Jacobian-free
/// with flexible GMRES preconditioned by the Picard matrix (generalized_newton.cpp).
enum class NonlinearMethod { picard, newton };

/// Particle shifting at the free surface (Lind et al. 2012). `skip`: free-surface
/// particles are not shifted. `tangential`: a free-surface particle is shifted with the
/// normal component removed, dr = (I - n n) dr, n = grad C / |grad C| the normal of the
/// kernel sum C = sum_j V_j W_ij; every other fluid particle as with `skip`.
enum class SurfaceShifting { skip, tangential };

/// The frame the equations are solved in. In the frame turning with `rotation`,
/// gravity turns, and the centrifugal, Coriolis and Euler forces are body forces.
template <int D>
struct FrameSettingsOf {
  bool rotating = false;
  MotionLawOf<D> rotation;
  bool centrifugal = true;
  bool coriolis = true;
  bool euler = true;
};

/// Gravity along the last axis, downward.
template <int D>
Vec<D> standard_gravity() {
  Vec<D> g = Vec<D>::Zero();
  g[D - 1] = -9.81;
  return g;
}

template <int D>
struct SchemeSettingsOf {
  Real rho0 = 1260.0;   ///< reference density [kg/m^3]
  Real mu = 0.974;      ///< dynamic viscosity [Pa s] (of the Newtonian rheology)
  rheology::RheologySettings rheology;  ///< [fluid] rheology and its parameters
  Vec<D> gravity = standard_gravity<D>();  ///< in the inertial frame [m/s^2]
  /// A mean pressure gradient G imposed along periodic axes [Pa/m], zero along the others:
  /// the fluid is driven by -G / rho0, which a periodic pressure cannot balance (the
  /// pressure rise over one lead of a conveying element; extrusion.md section 4). Unlike
  /// a body force it enters the implicit viscous steps inside the solve,
  /// (I - dt L) v~ = v^n - dt G / rho0, so that their steady state is the steady flow for
  /// any dt (docs/numerics.md, "Implicit viscosity"); the explicit steps add it to F.
  Vec<D> pressure_gradient = Vec<D>::Zero();
  Real dx = 0.001;      ///< particle spacing [m]
  Real h_over_dx = 1.3;
  /// Verlet skin of the neighbour search, in spacings: the candidates within 2h + skin
  /// are found once and kept while no particle has moved half the skin; each step keeps
  /// those within 2h. 0 = a fresh cell search every step.
  Real neighbour_skin = 0.0;
  KernelType kernel = KernelType::cubic_spline;
  SourceTerm source = SourceTerm::divergence_free;
  /// gamma of the mixed source: the fraction of the density error the step is to remove.
  Real density_relaxation = 0.1;
  OperatorDensity operator_density = OperatorDensity::reference;
  ClosedDomain closed_domain = ClosedDomain::mean;
  PositionUpdate position_update = PositionUpdate::trapezoidal;
  Real free_surface_threshold = 0.95;  ///< fraction of rho0 below which a particle is on the free surface
  /// Particle shifting (Lind et al. 2012): off in the paper's scheme.
  bool shifting = false;
  Real shifting_coefficient = 2.0;  ///< A in D = A h |v| dt
  /// D = A h |v| dt at most 1 / lambda_max, the shift's own stability limit on the lattice
  /// (shifting_stability.hpp): off by default, which keeps every case's figures.
  bool shifting_stability_limit = false;
  SurfaceShifting shifting_surface = SurfaceShifting::skip;
  /// Closest approach of a fluid particle to a wall line, in dx (0: no safeguard).
  Real wall_clearance = 0.25;
  DummyPressure dummy_pressure = DummyPressure::copy;
  DryWalls dry_walls = DryWalls::zero;
  SurfaceContact surface_contact = SurfaceContact::dirichlet;
  int contact_passes = 4;  ///< the most solves of one step with unilateral contacts
  /// Unilateral contacts: the fraction of a contact's gap deficit (its distance to the
  /// wall line below dx/2) that the projection is to open in one step.
  Real contact_relaxation = 0.2;
  /// Unilateral contacts with pressure.source = mixed: whether a contact's row takes the
  /// density error term too (true) or Eq. 5's divergence-free source alone (false).
  bool contact_density_relaxation = true;
  ViscousOperator viscous_operator = ViscousOperator::morris;
  ViscousWall viscous_wall = ViscousWall::wall_velocity;
  /// The cap on the extrapolated wall's beta = 1 + d_boundary / d_fluid. Morris, Fox & Zhu
  /// (1997) cap it at 1.5 against fluid particles that come close to the wall; on the
  /// lattice the first fluid row stands dx/2 from the wall line, where the nearest dummies
  /// need beta = 2 and the next 4, so a cap of 1.5 shortens every one of that row's wall
  /// pairs and the wall slips (docs/numerics.md, "beta_max"). 4 is the least cap
  /// that leaves the first row's kernel (2h = 2.6 dx) linear.
  Real viscous_wall_beta_max = 4.0;
  /// Renormalise the pressure gradient on free-surface particles (see correct()).
  bool surface_gradient_correction = true;
  /// The correction is skipped where det M is below this (too few neighbours to trust M).
  Real surface_correction_min_det = 0.05;
  bool background_pressure = false;    ///< Hu & Adams (2009), section 2.5 (off by default, see docs/numerics.md)
  linalg::SolverSettings solver;
  PressureStopping pressure_stopping = PressureStopping::residual;
  Real density_error = 1e-3;  ///< with PressureStopping::density_error: the RMS |rho - rho0| / rho0 left
  Real cfl = 0.25;            ///< Eq. 14, velocity term
  Real force_factor = 0.25;   ///< Eq. 14, body-force term
  Real viscous_factor = 0.125;  ///< Morris (1997): dt <= factor h^2 / nu (explicit viscous step only)
  /// dt <= factor h / sqrt(|F| L), the hydrostatic pressure scale p / rho = |F| L (L the
  /// fluid's extent along the strongest body force F): the particle-scale oscillation that
  /// the pressure drives through Eq. 10 (Simulation::time_step_limits). 0, the paper's Eq. 14
  /// alone, by default; deep water at fine spacing needs it (cases/dam-break-bench sets 0.5).
  Real pressure_factor = 0.0;
  ViscousScheme viscous_scheme = ViscousScheme::automatic;
  /// The implicit viscous solve: conjugate gradients + Jacobi (or AMG), relative residual 1e-6.
  linalg::SolverSettings viscous_solver{linalg::SolverType::cg, linalg::Preconditioner::jacobi, 1e-6, 1000};
  /// The Picard iterations of the implicit step with a shear-dependent viscosity
  /// (generalized_viscosity.hpp): stop when no particle's viscosity changes by more than this
  /// fraction from one iterate to the next, or after this many solves.
  Real picard_tolerance = 1e-3;
  int max_picard_iterations = 50;
  /// Picard or Newton iterations for eta (NonlinearMethod); both stop on the same test above.
  NonlinearMethod nonlinear = NonlinearMethod::picard;
  /// The same step: add [(grad v)^T - (div v) I] grad eta, the part of div(2 eta D) that the
  /// Morris form div(eta grad v) lacks (up to a gradient), explicitly from each Picard iterate
  /// (operators/stress_transpose.hpp). Off: div(eta grad v) alone.
  bool stress_transpose = true;
  Real max_dt = 1.0;          ///< upper bound on the step [s]
  FrameSettingsOf<D> frame;
  /// Periodic axes of the domain (none by default).
  Periodicity<D> periodic;
  /// Every this many steps the particles are renumbered along a space-filling curve over
  /// the neighbour cells (Simulation::reorder_particles); 0 = never. Not physics: it
  /// changes only the order of sums, so results agree to round-off (docs/numerics.md).
  int reorder_interval = 50;

  [[nodiscard]] Real h() const { return h_over_dx * dx; }
  [[nodiscard]] Real nu() const { return mu / rho0; }
  /// The acceleration of the imposed pressure gradient, -G / rho0.
  [[nodiscard]] Vec<D> imposed_acceleration() const { return -pressure_gradient / rho0; }
};

// The case layer is two-dimensional.
using FrameSettings = FrameSettingsOf<2>;
using SchemeSettings = SchemeSettingsOf<2>;

}  // namespace isph
