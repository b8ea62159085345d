#include "isph/case/scheme_settings_schema.hpp"

#include <vector>

#include "isph/rheology/rheology.hpp"

namespace isph {

const NameTable<SourceTerm>& source_term_names() {
  static const NameTable<SourceTerm> t{{SourceTerm::divergence_free, "divergence-free"},
                                       {SourceTerm::density_invariant, "density-invariant"},
                                       {SourceTerm::mixed, "mixed"}};
  return t;
}

const NameTable<PressureStopping>& pressure_stopping_names() {
  static const NameTable<PressureStopping> t{{PressureStopping::residual, "residual"},
                                             {PressureStopping::density_error, "density-error"}};
  return t;
}

const NameTable<linalg::SolverType>& solver_type_names() {
  static const NameTable<linalg::SolverType> t{{linalg::SolverType::bicgstab, "bicgstab"},
                                               {linalg::SolverType::eigen_bicgstab, "eigen-bicgstab"},
                                               {linalg::SolverType::cg, "cg"},
                                               {linalg::SolverType::eigen_cg, "eigen-cg"}};
  return t;
}

const NameTable<linalg::Preconditioner>& preconditioner_names() {
  static const NameTable<linalg::Preconditioner> t{{linalg::Preconditioner::jacobi, "jacobi"},
                                                   {linalg::Preconditioner::amg, "amg"}};
  return t;
}

const NameTable<OperatorDensity>& operator_density_names() {
  static const NameTable<OperatorDensity> t{{OperatorDensity::reference, "reference"},
                                            {OperatorDensity::summation, "summation"}};
  return t;
}

const NameTable<ClosedDomain>& closed_domain_names() {
  static const NameTable<ClosedDomain> t{{ClosedDomain::mean, "mean"}, {ClosedDomain::pin, "pin"}};
  return t;
}

const NameTable<PositionUpdate>& position_update_names() {
  static const NameTable<PositionUpdate> t{{PositionUpdate::trapezoidal, "trapezoidal"},
                                           {PositionUpdate::euler, "euler"}};
  return t;
}

const NameTable<ViscousWall>& viscous_wall_names() {
  static const NameTable<ViscousWall> t{{ViscousWall::wall_velocity, "wall-velocity"},
                                        {ViscousWall::extrapolated, "extrapolated"}};
  return t;
}

const NameTable<DummyPressure>& dummy_pressure_names() {
  static const NameTable<DummyPressure> t{{DummyPressure::copy, "copy"}, {DummyPressure::hydrostatic, "hydrostatic"}};
  return t;
}

const NameTable<DryWalls>& dry_walls_names() {
  static const NameTable<DryWalls> t{{DryWalls::zero, "zero"}, {DryWalls::extrapolated, "extrapolated"},
                                     {DryWalls::projected, "projected"}};
  return t;
}

const NameTable<SurfaceContact>& surface_contact_names() {
  static const NameTable<SurfaceContact> t{{SurfaceContact::dirichlet, "dirichlet"},
                                           {SurfaceContact::unilateral, "unilateral"}};
  return t;
}

const NameTable<ViscousOperator>& viscous_operator_names() {
  static const NameTable<ViscousOperator> t{{ViscousOperator::morris, "morris"},
                                            {ViscousOperator::monaghan, "monaghan"}};
  return t;
}

const NameTable<ViscousScheme>& viscous_scheme_names() {
  static const NameTable<ViscousScheme> t{{ViscousScheme::forward_euler, "explicit"},
                                          {ViscousScheme::backward_euler, "implicit"},
                                          {ViscousScheme::automatic, "auto"}};
  return t;
}

const NameTable<SurfaceShifting>& surface_shifting_names() {
  static const NameTable<SurfaceShifting> t{{SurfaceShifting::skip, "skip"},
                                            {SurfaceShifting::tangential, "tangential"}};
  return t;
}

const NameTable<NonlinearMethod>& nonlinear_method_names() {
  static const NameTable<NonlinearMethod> t{{NonlinearMethod::picard, "picard"}, {NonlinearMethod::newton, "newton"}};
  return t;
}

SchemeSettings case_scheme_defaults() {
  SchemeSettings s;
  // The two defaults where a case file differs from a program that fills SchemeSettings
  // in code: a case bounds the step to 10 ms (SchemeSettings{} to 1 s), and one multigrid
  // set-up serves up to ten steps (linalg::SolverSettings{} sets one up for every solve).
  s.max_dt = 0.01;
  s.solver.amg_setup_interval = 10;
  return s;
}

void complete_scheme_settings(SchemeSettings& s) { s.viscous_solver.max_iterations = s.solver.max_iterations; }

namespace {

using S = SchemeSettings;
using io::member;
using linalg::SolverSettings;
using rheology::RheologySettings;

/// fluid.temperature_regions: each row [xmin, ymin, xmax, ymax, T] of a 2D case.
io::Binding<S, std::vector<std::vector<double>>> temperature_regions() {
  return {[](const S& s) {
            std::vector<std::vector<double>> rows;
            for (const rheology::TemperatureRegion& r : s.rheology.temperature_regions)
              rows.push_back({r.lower[0], r.lower[1], r.upper[0], r.upper[1], r.temperature});
            return rows;
          },
          [](S& s, const std::vector<std::vector<double>>& rows) {
            s.rheology.temperature_regions.clear();
            for (const std::vector<double>& r : rows)
              s.rheology.temperature_regions.push_back({{r[0], r[1], 0.0}, {r[2], r[3], 0.0}, r[4]});
          }};
}

/// The generalized-Newtonian keys of [fluid]: each optional (left out, the member keeps its
/// "not given" value), so that a Newtonian case reads and prints as it did before them. The
/// cross-key rules (which parameters a model needs, clamps that cross, a shift without its
/// temperature) are make_rheology's, which the case reader calls (src/case/case.cpp).
void declare_rheology(io::Settings<S>& k) {
  const auto fluid = [](auto m) { return member(&S::rheology, m); };
  k.add({.key = "fluid.rheology",
         .doc = "the viscosity as a function of the shear rate gamma = sqrt(2 D:D) (Bird, Armstrong & Hassager, "
                "Dynamics of Polymeric Liquids vol. 1, ch. 4): newtonian (fluid.viscosity), power-law "
                "K gamma^(n-1), carreau-yasuda eta_inf + (eta0 - eta_inf) [1 + (lambda gamma)^a]^((n-1)/a), cross "
                "eta_inf + (eta0 - eta_inf) / (1 + (lambda gamma)^m), or herschel-bulkley tau_y (1 - exp(-m_p "
                "gamma)) / gamma + K gamma^(n-1) (Papanastasiou 1987); each model takes its own keys below and "
                "refuses the others (docs/rheology.md)",
         .note = "; left out: newtonian",
         .optional = true},
        fluid(&RheologySettings::model), rheology::model_names());
  k.add({.key = "fluid.consistency", .unit = "Pa s^n", .range = "> 0",
         .doc = "K of power-law and herschel-bulkley", .optional = true},
        fluid(&RheologySettings::consistency));
  k.add({.key = "fluid.flow_index", .range = "> 0",
         .doc = "n of power-law, carreau-yasuda and herschel-bulkley (< 1: shear-thinning; 1: Newtonian)",
         .optional = true},
        fluid(&RheologySettings::flow_index));
  k.add({.key = "fluid.zero_shear_viscosity", .unit = "Pa s", .range = "> 0",
         .doc = "eta0 of carreau-yasuda and cross", .optional = true},
        fluid(&RheologySettings::zero_shear_viscosity));
  k.add({.key = "fluid.infinite_shear_viscosity", .unit = "Pa s", .range = ">= 0",
         .doc = "eta_inf of carreau-yasuda and cross, <= fluid.zero_shear_viscosity", .optional = true},
        fluid(&RheologySettings::infinite_shear_viscosity));
  k.add({.key = "fluid.relaxation_time", .unit = "s", .range = "> 0",
         .doc = "lambda of carreau-yasuda and cross", .optional = true},
        fluid(&RheologySettings::relaxation_time));
  k.add({.key = "fluid.yasuda_exponent", .range = "> 0", .doc = "a of carreau-yasuda (2: Carreau)", .optional = true},
        fluid(&RheologySettings::yasuda_exponent));
  k.add({.key = "fluid.cross_exponent", .range = "(0, 1]",
         .doc = "m of cross (1 - m: the power-law index of its shear-thinning region)", .optional = true},
        fluid(&RheologySettings::cross_exponent));
  k.add({.key = "fluid.yield_stress", .unit = "Pa", .range = ">= 0", .doc = "tau_y of herschel-bulkley",
         .optional = true},
        fluid(&RheologySettings::yield_stress));
  k.add({.key = "fluid.regularisation", .unit = "s", .range = "> 0",
         .doc = "m_p of herschel-bulkley (Papanastasiou 1987): the viscosity tends to tau_y m_p + K gamma^(n-1) at "
                "rest and to the unregularised model as m_p grows",
         .optional = true},
        fluid(&RheologySettings::regularisation));
  k.add({.key = "fluid.min_shear_rate", .unit = "1/s", .range = ">= 0",
         .doc = "every model but newtonian sees the shear rate clamped to [min_shear_rate, max_shear_rate]; > 0 "
                "for power-law and herschel-bulkley with n < 1, whose viscosity is infinite at rest",
         .note = "; left out: 0",
         .optional = true},
        fluid(&RheologySettings::min_shear_rate));
  k.add({.key = "fluid.max_shear_rate", .unit = "1/s", .range = "> 0",
         .doc = "the upper clamp of the shear rate", .note = "; left out: none", .optional = true},
        fluid(&RheologySettings::max_shear_rate));
  k.add({.key = "fluid.temperature_shift",
         .doc = "time-temperature superposition eta(gamma, T) = a_T eta_ref(a_T gamma): none (a_T = 1), arrhenius "
                "a_T = exp[(E_a / R)(1/T - 1/T_ref)], or wlf log10 a_T = -C1 (T - T_ref) / (C2 + T - T_ref)",
         .note = "; left out: none",
         .optional = true},
        fluid(&RheologySettings::temperature_shift), rheology::temperature_shift_names());
  k.add({.key = "fluid.temperature", .unit = "K", .range = "> 0",
         .doc = "the fluid's initial temperature, with a temperature shift", .optional = true},
        fluid(&RheologySettings::temperature));
  k.add({.key = "fluid.reference_temperature", .unit = "K", .range = "> 0",
         .doc = "T_ref of the temperature shift, where a_T = 1", .optional = true},
        fluid(&RheologySettings::reference_temperature));
  k.add({.key = "fluid.activation_energy", .unit = "J/mol", .range = ">= 0",
         .doc = "E_a of the arrhenius shift (R = 8.314 J/(mol K))", .optional = true},
        fluid(&RheologySettings::activation_energy));
  k.add({.key = "fluid.wlf_c1", .range = "> 0", .doc = "C1 of the wlf shift", .optional = true},
        fluid(&RheologySettings::wlf_c1));
  k.add({.key = "fluid.wlf_c2", .unit = "K", .range = "> 0", .doc = "C2 of the wlf shift", .optional = true},
        fluid(&RheologySettings::wlf_c2));
  k.add({.key = "fluid.temperature_regions",
         .unit = "m, K",
         .doc = "boxes of another initial temperature, one row [xmin, ymin, xmax, ymax, T] each; a particle in "
                "several takes the last one's, one in none fluid.temperature",
         .optional = true,
         .row_size = 5},
        temperature_regions());
}

io::Settings<S> declare() {
  io::Settings<S> k;
  k.add({.key = "fluid.density", .unit = "kg/m^3", .range = "> 0", .doc = "reference density rho0",
         .note = " (glycerol)"},
        &S::rho0);
  k.add({.key = "fluid.viscosity", .unit = "Pa s", .range = ">= 0", .doc = "dynamic viscosity mu",
         .note = "; 0.974 gives Re = rho omega R Rr / mu = 9.7 at 1.5 rad/s"},
        &S::mu);
  k.add({.key = "fluid.gravity", .unit = "m/s^2", .doc = "gravity in the inertial frame"}, &S::gravity);
  k.add({.key = "fluid.pressure_gradient", .unit = "Pa/m",
         .doc = "mean pressure gradient imposed along the periodic axes (zero along the others)"},
        &S::pressure_gradient);
  declare_rheology(k);

  k.add({.key = "discretisation.spacing", .unit = "m", .range = "> 0", .doc = "particle spacing dx",
         .note = " (the paper's 0.02 x tank depth)"},
        &S::dx);
  k.add({.key = "discretisation.smoothing_ratio", .range = "[1, 2.5]", .doc = "h / dx; the kernel support is 2h"},
        &S::h_over_dx);
  k.add({.key = "discretisation.kernel",
         .doc = "smoothing kernel: the cubic spline of Shao & Lo (2003), or Wendland C2"},
        &S::kernel, kernel_names());
  k.add({.key = "discretisation.neighbour_skin",
         .unit = "spacings",
         .range = "[0, 2]",
         .doc = "Verlet skin of the neighbour search",
         .note = ": candidates within 2h + skin are kept until a particle has moved half of it, and each step "
                 "keeps those within 2h (for slow flows); 0 = a cell search every step"},
        &S::neighbour_skin);
  k.add({.key = "discretisation.reorder_interval",
         .range = "[0, 1e6]",
         .doc = "renumber the particles along a space-filling (Morton) curve over the neighbour cells every this "
                "many steps, so that neighbours lie near in memory; 0 = never. Not physics: only the order of sums "
                "changes (docs/numerics.md, docs/performance.md)"},
        &S::reorder_interval);

  k.add({.key = "pressure.source",
         .doc = "source of the pressure Poisson equation (Eq. 5): the paper's divergence-free form, Shao & Lo's "
                "density-invariant one, or the divergence-free one plus the density error relaxed by "
                "pressure.density_relaxation (Asai et al. 2012; docs/free-surface.md)"},
        &S::source, source_term_names());
  k.add({.key = "pressure.density_relaxation",
         .range = "(0, 1]",
         .doc = "with pressure.source = mixed: gamma in div((1/rho) grad p) = div v* / dt + gamma (rho0 - rho) / (rho0 "
                "dt^2), the fraction of the summation density's error (Eq. 8) that one step is to remove; unused "
                "otherwise"},
        &S::density_relaxation);
  k.add({.key = "pressure.solver",
         .doc = "iterative solver: the paper's BiCGSTAB (own, parallel), the same from Eigen, conjugate gradients "
                "(own, parallel; symmetric positive definite systems), or the same from Eigen"},
        member(&S::solver, &SolverSettings::type), solver_type_names());
  k.add({.key = "pressure.preconditioner",
         .doc = "preconditioner: the paper's Jacobi (diagonal), or algebraic multigrid (one hypre BoomerAMG V-cycle; "
                "for large cases, and with pressure.solver = cg where the matrix is symmetric positive definite)"},
        member(&S::solver, &SolverSettings::preconditioner), preconditioner_names());
  k.add({.key = "pressure.amg_setup_interval",
         .range = "[1, 1e6]",
         .doc = "with pressure.preconditioner = amg: one multigrid set-up serves up to this many steps (until the "
                "particles are renumbered, or sooner when the iteration count doubles); 1 = a set-up every step"},
        member(&S::solver, &SolverSettings::amg_setup_interval));
  k.add({.key = "pressure.tolerance", .range = "(0, 0.5]", .doc = "stop at this normalised residual |b - Ax| / |b|"},
        member(&S::solver, &SolverSettings::tolerance));
  k.add({.key = "pressure.stopping",
         .doc = "when the solve stops: at pressure.tolerance on |b - Ax| / |b|, or when the RMS density error that "
                "the residual leaves after the correction, dt^2 |r_i| / V_i, is below pressure.density_error (the "
                "test of DFSPH and IISPH; docs/performance.md)"},
        &S::pressure_stopping, pressure_stopping_names());
  k.add({.key = "pressure.density_error",
         .range = "(0, 0.5]",
         .doc = "with pressure.stopping = density-error: the RMS |rho - rho0| / rho0 that the solve may leave; "
                "unused otherwise"},
        &S::density_error);
  k.add({.key = "pressure.max_iterations", .range = "[1, 1e6]", .doc = "iteration limit of one solve"},
        member(&S::solver, &SolverSettings::max_iterations));
  k.add({.key = "pressure.free_surface_threshold",
         .range = "[0, 1)",
         .doc = "a fluid particle whose summation density is below this fraction of rho0 is on the free surface; 0 = "
                "no free surface (a closed domain, see pressure.closed_domain)"},
        &S::free_surface_threshold);
  k.add({.key = "pressure.background_pressure",
         .doc = "Hu & Adams (2009), section 2.5: |most negative pressure| as a background pressure in Eq. 10; off by "
                "default: with it the paper's case diverges (docs/numerics.md)"},
        &S::background_pressure);
  k.add({.key = "pressure.surface_gradient_correction",
         .doc = "renormalise the pressure gradient (Eq. 10) on free-surface particles, whose kernel is one-sided "
                "(docs/numerics.md)"},
        &S::surface_gradient_correction);
  k.add({.key = "pressure.surface_correction_min_det",
         .range = "[0, 1]",
         .doc = "the free-surface correction is skipped where det M is below this (a particle with too few "
                "neighbours)"},
        &S::surface_correction_min_det);
  k.add({.key = "shifting.enabled",
         .doc = "particle shifting (Lind et al. 2012); not part of the paper's scheme (docs/numerics.md)"},
        &S::shifting);
  k.add({.key = "shifting.coefficient", .range = "[0, 10]", .doc = "A in the shifting diffusion D = A h |v| dt"},
        &S::shifting_coefficient);
  k.add({.key = "shifting.stability_limit",
         .doc = "bound the shift's D = A h |v| dt by 1 / lambda_max, lambda_max the largest eigenvalue of the "
                "shift's linearisation on the square lattice of spacing dx (von Neumann): above 2 / lambda_max a "
                "lattice mode grows through the shift itself, above 1 / lambda_max the shortest ones overshoot; "
                "D grows with |v| dt / h, so a coefficient that holds the lattice at one spacing tears it at a "
                "finer one (docs/numerics.md)"},
        &S::shifting_stability_limit);
  k.add({.key = "shifting.surface",
         .doc = "free-surface particles: not shifted (skip), or shifted along the surface, the component along the "
                "normal of the kernel sum removed (tangential; Lind et al. 2012; docs/free-surface.md)"},
        &S::shifting_surface, surface_shifting_names());
  k.add({.key = "discretisation.viscous_operator",
         .doc = "the viscous term: Eq. 12 (Morris 1997, the paper's), a pair force along v_i - v_j that does not "
                "conserve angular momentum, or Monaghan's (2005) central pair force along r_ij, which does and gives "
                "the right torque on a turning wall (explicit viscous step only; docs/numerics.md)"},
        &S::viscous_operator, viscous_operator_names());
  k.add({.key = "boundary.viscous_wall",
         .doc = "the velocity boundary particles show the viscous term (Eq. 12): their wall's own (the paper's), or "
                "the fluid's extrapolated through the wall line (Morris, Fox & Zhu 1997), a sharper no-slip wall"},
        &S::viscous_wall, viscous_wall_names());
  k.add({.key = "boundary.viscous_wall_beta_max",
         .range = "[1, 10]",
         .doc = "extrapolated walls (boundary.viscous_wall): the largest factor beta = 1 + d_boundary / d_fluid"},
        &S::viscous_wall_beta_max);
  k.add({.key = "boundary.wall_clearance",
         .range = "[0, 0.5]",
         .doc = "safeguard: closest approach of a fluid particle to a wall line, in spacings; 0 = off "
                "(docs/numerics.md)"},
        &S::wall_clearance);
  k.add({.key = "boundary.dummy_pressure",
         .doc = "the pressure of a dummy particle: a copy of its wall particle's (the paper's, dp/dn = 0), or "
                "p_w + rho0 (F - a_w) . (x_d - x_w) with the body force F and the wall's acceleration a_w "
                "(Adami, Hu & Adams 2012; docs/numerics.md)"},
        &S::dummy_pressure, dummy_pressure_names());
  k.add({.key = "boundary.dry_walls",
         .doc = "the pressure of a wall whose fluid neighbours are all on the free surface: 0, or the fluid's "
                "extrapolated onto it after the solve (Adami, Hu & Adams 2012, Eq. 27) with the body force less the "
                "wall's acceleration, or with the fluid's predicted acceleration relative to the wall "
                "(\"projected\"; docs/numerics.md)"},
        &S::dry_walls, dry_walls_names());
  k.add({.key = "boundary.surface_contact",
         .doc = "a free-surface particle within a spacing of a wall line: p = 0 like the rest of the surface (the "
                "paper's), or a unilateral contact that takes the projection's equation with p >= 0, so that the "
                "wall pushes it back but never pulls (docs/numerics.md)"},
        &S::surface_contact, surface_contact_names());
  k.add({.key = "boundary.contact_passes",
         .range = "[1, 20]",
         .doc = "unilateral contacts: the most solves in one step (each releases the contacts left in tension)"},
        &S::contact_passes);
  k.add({.key = "boundary.contact_relaxation",
         .range = "[0, 1]",
         .doc = "unilateral contacts: the fraction of a contact's gap deficit (its distance to the wall line below "
                "dx/2, where the fluid starts) that the projection opens in one step; 0 = velocities only"},
        &S::contact_relaxation);
  k.add({.key = "boundary.contact_density_relaxation",
         .doc = "unilateral contacts with pressure.source = mixed: a contact's row takes the summation density's "
                "error like an interior particle's (true), or the divergence-free source of Eq. 5 alone (false): "
                "its support is cut by the free surface, so its density is low at rest and the error term pulls it "
                "towards its neighbours, the wall among them (docs/numerics.md)"},
        &S::contact_density_relaxation);
  k.add({.key = "pressure.operator_density",
         .doc = "density in the operators Eq. 10-13: rho0, or the summation density of Eq. 8"},
        &S::operator_density, operator_density_names());
  k.add({.key = "pressure.closed_domain",
         .doc = "a domain with no free surface fixes the pressure only up to a constant: \"mean\" projects the "
                "source onto the matrix's range and gives the fluid's pressure zero mean, \"pin\" holds the fluid "
                "particle of the smallest id (the first of the case) at p = 0"},
        &S::closed_domain, closed_domain_names());

  k.add({.key = "time.cfl", .range = "(0, 1]", .doc = "Eq. 14 velocity factor: dt <= cfl h / v_max"}, &S::cfl);
  k.add({.key = "time.force_factor", .range = "(0, 1]", .doc = "Eq. 14 force factor: dt <= f sqrt(h / |F|)"},
        &S::force_factor);
  k.add({.key = "time.viscous_factor",
         .range = "(0, 0.5]",
         .doc = "viscous limit (Morris 1997): dt <= v h^2 / nu; with the implicit viscous step there is none"},
        &S::viscous_factor);
  k.add({.key = "time.pressure_factor",
         .range = "[0, 1.5]",
         .doc = "pressure limit: dt <= f h / sqrt(|F| L), |F| L the hydrostatic pressure over rho (L the fluid's "
                "extent along the body force F), for the particle-scale oscillation that the pressure drives through "
                "Eq. 10 (deep water at fine spacing blows up without it; docs/numerics.md); 0 = none, the paper's "
                "Eq. 14"},
        &S::pressure_factor);
  k.add({.key = "time.viscous_scheme",
         .doc = "viscous term of the prediction (Eq. 4, 12): the paper's explicit step, limited by "
                "time.viscous_factor, or backward Euler (conjugate gradients), with no viscous limit on the stable "
                "step nor on time.fixed_step; auto = explicit for a Newtonian fluid, implicit for a shear-dependent "
                "viscosity, which the explicit step refuses (docs/numerics.md)"},
        &S::viscous_scheme, viscous_scheme_names());
  k.add({.key = "time.viscous_tolerance",
         .range = "(0, 0.5]",
         .doc = "implicit viscous step: stop at this normalised residual |b - Ax| / |b| (iteration limit "
                "pressure.max_iterations); unused with the explicit step"},
        member(&S::viscous_solver, &SolverSettings::tolerance));
  k.add({.key = "viscosity.preconditioner",
         .doc = "implicit viscous step: the conjugate gradients' preconditioner, Jacobi (diagonal) or algebraic "
                "multigrid (one hypre BoomerAMG V-cycle, set up for every solve); unused with the explicit step"},
        member(&S::viscous_solver, &SolverSettings::preconditioner), preconditioner_names());
  k.add({.key = "viscosity.picard_tolerance",
         .range = "(0, 0.5]",
         .doc = "implicit step with a shear-dependent viscosity: the Picard iterations stop when no particle's "
                "viscosity changes by more than this fraction from one iterate to the next (docs/numerics.md); "
                "unused for a Newtonian fluid"},
        &S::picard_tolerance);
  k.add({.key = "viscosity.max_picard_iterations",
         .range = "[1, 1000]",
         .doc = "implicit step with a shear-dependent viscosity: the most Picard iterations (viscous solves) of a "
                "step; a step that stops short of viscosity.picard_tolerance counts as a failed solve "
                "(pressure.max_failed_solves)"},
        &S::max_picard_iterations);
  k.add({.key = "viscosity.nonlinear",
         .doc = "implicit step with a shear-dependent viscosity: how eta(v) of the step's own solution is taken: "
                "Picard iterations (one linear solve with the last iterate's viscosity each), or Newton's method on "
                "the nonlinear residual A(eta(v)) v - b(v) (transpose term included), Jacobian-free, by flexible "
                "GMRES preconditioned by the Picard matrix, with a backtracking line search and a Picard step where "
                "the residual does not fall; both stop on viscosity.picard_tolerance, the largest relative change "
                "of a particle's viscosity between iterates (Newton also on a residual no larger than Picard's last "
                "iterate leaves), within viscosity.max_picard_iterations (docs/numerics.md, docs/performance.md); "
                "unused for a Newtonian fluid"},
        &S::nonlinear, nonlinear_method_names());
  k.add({.key = "viscosity.stress_transpose",
         .doc = "implicit step with a shear-dependent viscosity: add [(grad v)^T - (div v) I] grad eta, the part of "
                "the stress divergence div(2 eta D) that Eq. 12's div(eta grad v) lacks, from each Picard iterate's "
                "kernel-corrected gradients (docs/numerics.md); false: div(eta grad v) alone; unused for a "
                "Newtonian fluid"},
        &S::stress_transpose);
  k.add({.key = "time.position_update",
         .doc = "position update: the paper's Eq. 7, r += dt (v_new + v_old) / 2, or r += dt v_new (Cummins & Rudman "
                "1999), stable for low-viscosity fluids where Eq. 7 is not (docs/numerics.md)"},
        &S::position_update, position_update_names());
  k.add({.key = "time.max_step", .unit = "s", .range = "> 0", .doc = "largest time step"}, &S::max_dt);
  return k;
}

}  // namespace

const io::Settings<SchemeSettings>& scheme_settings() {
  static const io::Settings<SchemeSettings> settings = declare();
  return settings;
}

}  // namespace isph
