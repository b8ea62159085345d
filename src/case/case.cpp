#include "isph/case/case.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <utility>

#include "isph/core/error.hpp"
#include "isph/io/builtin_cases.hpp"

namespace isph {

namespace {

using io::ParamSpec;
using io::ParamType;

ParamSpec real(std::string key, std::string def, std::string doc, std::optional<double> min = {},
               std::optional<double> max = {}, bool min_excl = false, bool max_excl = false, std::string cond = {}) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::real;
  s.default_toml = std::move(def);
  s.doc = std::move(doc);
  s.min = min;
  s.max = max;
  s.min_exclusive = min_excl;
  s.max_exclusive = max_excl;
  s.applies_if = std::move(cond);
  return s;
}

ParamSpec word(std::string key, std::string def, std::vector<std::string> allowed, std::string doc,
               std::string cond = {}) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::string;
  s.default_toml = "\"" + def + "\"";
  s.allowed = std::move(allowed);
  s.doc = std::move(doc);
  s.applies_if = std::move(cond);
  return s;
}

ParamSpec flag(std::string key, bool def, std::string doc, std::string cond = {}) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::boolean;
  s.default_toml = def ? "true" : "false";
  s.doc = std::move(doc);
  s.applies_if = std::move(cond);
  return s;
}

ParamSpec integer(std::string key, long long def, std::string doc, double min, double max) {
  ParamSpec s;
  s.key = std::move(key);
  s.type = ParamType::integer;
  s.default_toml = std::to_string(def);
  s.doc = std::move(doc);
  s.min = min;
  s.max = max;
  return s;
}

io::Schema make_schema() {
  const std::string rt = "case.geometry=revolving-tank", rect = "case.geometry=rectangular-tank";
  const std::string circ = "case.geometry=circular-container", ann = "case.geometry=annulus", cav = "case.geometry=cavity";
  const std::string box = "case.geometry=periodic-box", chan = "case.geometry=periodic-channel";
  io::Schema s;
  s.add(word("case.name", "revolving-tank", {}, "name of the case; the default output directory is out/<name>"));
  s.add(word("case.geometry", "revolving-tank", {"revolving-tank", "rectangular-tank", "circular-container", "annulus",
                                                 "cavity", "periodic-box", "periodic-channel"},
             "the geometry: the paper's turning tank, an open rectangular tank, a filled circular container that "
             "starts to turn, a filled annulus with a turning inner cylinder, a lid-driven square cavity, a box of "
             "fluid periodic along both axes (no walls), or a channel between two walls, periodic along it"));

  s.add(real("fluid.density", "1260.0", "reference density rho0 [kg/m^3] (glycerol)", 0.0, {}, true));
  s.add(real("fluid.viscosity", "0.974",
             "dynamic viscosity mu [Pa s]; 0.974 gives Re = rho omega R Rr / mu = 9.7 at 1.5 rad/s", 0.0));
  {
    ParamSpec g;
    g.key = "fluid.gravity";
    g.type = ParamType::real_vector;
    g.vector_size = 2;
    g.default_toml = "[0.0, -9.81]";
    g.doc = "gravity in the inertial frame [m/s^2]";
    s.add(g);
  }

  s.add(real("revolving_tank.barrel_radius", "0.1", "inner radius R of the stationary barrel [m]", 0.0, {}, true,
             false, rt));
  s.add(real("revolving_tank.tank_depth", "0.05", "radial depth Rr of the fan-shaped tank [m]", 0.0, {}, true, false,
             rt));
  s.add(real("revolving_tank.opening_angle", "1.0", "opening angle of the tank [rad]", 0.0, 3.0, true, false, rt));
  s.add(real("revolving_tank.start_angle", "3.141592653589793",
             "direction of the tank's mid-line at t = 0 [rad from +x, counter-clockwise]; pi = 9 o'clock", -7.0, 7.0,
             false, false, rt));
  s.add(real("revolving_tank.fill_fraction", "0.5", "fraction of the tank's area filled, below a horizontal surface",
             0.0, 1.0, true, true, rt));
  s.add(real("revolving_tank.angular_velocity", "1.5", "angular speed of the tank [rad/s]", 0.0, 100.0, false, false,
             rt));
  s.add(word("revolving_tank.direction", "clockwise", {"clockwise", "counter-clockwise"}, "sense of turning", rt));
  s.add(real("revolving_tank.ramp_time", "0.0", "time over which the speed rises linearly from 0 [s]; 0 = impulsive",
             0.0, {}, false, false, rt));
  s.add(real("revolving_tank.turns", "1.0", "length of the run, in turns of the tank", 0.0, 100.0, true, false, rt));
  s.add(word("revolving_tank.frame", "inertial", {"inertial", "rotating"},
             "frame of the equations: inertial, or turning with the tank (gravity turns, the barrel slides)", rt));
  s.add(flag("revolving_tank.centrifugal", true, "centrifugal force in the turning frame", rt));
  s.add(flag("revolving_tank.coriolis", true, "Coriolis force in the turning frame", rt));

  s.add(real("rectangular_tank.width", "0.1", "inner width of the tank [m]", 0.0, {}, true, false, rect));
  s.add(real("rectangular_tank.height", "0.1", "height of the tank walls [m]", 0.0, {}, true, false, rect));
  s.add(real("rectangular_tank.fill_width", "0.1", "width of the fluid block at the left wall [m]", 0.0, {}, true,
             false, rect));
  s.add(real("rectangular_tank.fill_height", "0.05", "height of the fluid block [m]", 0.0, {}, true, false, rect));
  s.add(real("rectangular_tank.end_time", "1.0", "simulated time [s]", 0.0, {}, true, false, rect));

  s.add(real("circular_container.radius", "0.05", "radius R of the container [m]", 0.0, {}, true, false, circ));
  s.add(real("circular_container.angular_velocity", "1.0",
             "angular velocity the wall turns with [rad/s], counter-clockwise positive", -100.0, 100.0, false, false,
             circ));
  s.add(real("circular_container.ramp_time", "0.0", "time over which the wall's speed rises linearly [s]; 0 = impulsive",
             0.0, {}, false, false, circ));
  s.add(real("circular_container.end_time", "8.5", "simulated time [s]", 0.0, {}, true, false, circ));

  s.add(real("annulus.inner_radius", "0.025", "radius R1 of the turning inner cylinder [m]", 0.0, {}, true, false, ann));
  s.add(real("annulus.outer_radius", "0.05", "radius R2 of the fixed outer wall [m]", 0.0, {}, true, false, ann));
  s.add(real("annulus.inner_angular_velocity", "1.0",
             "angular velocity of the inner cylinder [rad/s], counter-clockwise positive", -100.0, 100.0, false, false,
             ann));
  s.add(real("annulus.ramp_time", "0.0", "time over which the inner cylinder's speed rises linearly [s]; 0 = impulsive",
             0.0, {}, false, false, ann));
  s.add(real("annulus.end_time", "4.0", "simulated time [s]", 0.0, {}, true, false, ann));

  s.add(real("cavity.size", "0.1", "side L of the square cavity [m]", 0.0, {}, true, false, cav));
  s.add(real("cavity.lid_speed", "0.01", "speed U of the lid, sliding to +x [m/s]", 0.0, {}, true, false, cav));
  s.add(real("cavity.reynolds", "100.0",
             "Reynolds number U L / nu; sets the viscosity mu = rho0 U L / Re (fluid.viscosity is not used)", 0.0, 1e4,
             true, false, cav));
  s.add(real("cavity.end_time", "100.0", "simulated time [s]", 0.0, {}, true, false, cav));
  s.add(real("periodic_channel.length", "0.0005", "period along the channel (x) [m], a whole number of spacings",
             0.0, {}, true, false, chan));
  s.add(real("periodic_channel.height", "0.001", "distance between the walls [m], a whole number of spacings", 0.0,
             {}, true, false, chan));
  s.add(real("periodic_channel.top_velocity", "0.0",
             "speed of the upper wall along x from t = 0 [m/s] (plane Couette); 0 = at rest", {}, {}, false, false,
             chan));
  s.add(real("periodic_channel.end_time", "0.5", "simulated time [s]", 0.0, {}, true, false, chan));

  s.add(real("periodic_box.width", "0.1", "period W along x [m] (a whole number of spacings)", 0.0, {}, true, false,
             box));
  s.add(real("periodic_box.height", "0.1", "period H along y [m] (a whole number of spacings)", 0.0, {}, true, false,
             box));
  s.add(word("periodic_box.initial", "taylor-green", {"taylor-green", "rest"},
             "initial velocity: the Taylor-Green vortex u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky), k = 2 pi / W "
             "(a square box), or rest",
             box));
  s.add(real("periodic_box.velocity", "0.01", "velocity amplitude U of the initial vortex [m/s]", 0.0, {}, false,
             false, box));
  s.add(real("periodic_box.end_time", "1.0", "simulated time [s]", 0.0, {}, true, false, box));

  s.add(real("discretisation.spacing", "0.001", "particle spacing dx [m] (the paper's 0.02 x tank depth)", 0.0, {},
             true));
  s.add(real("discretisation.smoothing_ratio", "1.3", "h / dx; the kernel support is 2h", 1.0, 2.5));
  s.add(word("discretisation.kernel", "cubic-spline", {"cubic-spline", "wendland-c2"},
             "smoothing kernel: the cubic spline of Shao & Lo (2003), or Wendland C2"));
  s.add(integer("discretisation.dummy_layers", 4, "layers of dummy particles outside each wall", 1, 8));
  s.add(real("discretisation.neighbour_skin", "0",
             "Verlet skin of the neighbour search [spacings]: candidates within 2h + skin are kept until a particle "
             "has moved half of it, and each step keeps those within 2h (for slow flows); 0 = a cell search every step",
             0.0, 2.0));
  s.add(integer("discretisation.reorder_interval", 50,
                "renumber the particles along a space-filling (Morton) curve over the neighbour cells every this "
                "many steps, so that neighbours lie near in memory; 0 = never. Not physics: only the order of sums "
                "changes (docs/numerics.md, docs/performance.md)",
                0, 1000000));

  s.add(word("pressure.source", "divergence-free", {"divergence-free", "density-invariant"},
             "source of the pressure Poisson equation (Eq. 5): the paper's divergence-free form, or Shao & Lo's"));
  s.add(word("pressure.solver", "bicgstab", {"bicgstab", "eigen-bicgstab", "cg", "eigen-cg"},
             "iterative solver: the paper's BiCGSTAB (own, parallel), the same from Eigen, conjugate gradients "
             "(own, parallel; symmetric positive definite systems), or the same from Eigen"));
  s.add(word("pressure.preconditioner", "jacobi", {"jacobi", "amg"},
             "preconditioner: the paper's Jacobi (diagonal), or algebraic multigrid (one hypre BoomerAMG V-cycle; "
             "for large cases, and with pressure.solver = cg where the matrix is symmetric positive definite)"));
  s.add(integer("pressure.amg_setup_interval", 10,
                "with pressure.preconditioner = amg: one multigrid set-up serves up to this many steps (until the "
                "particles are renumbered, or sooner when the iteration count doubles); 1 = a set-up every step",
                1, 1000000));
  s.add(real("pressure.tolerance", "0.001", "stop at this normalised residual |b - Ax| / |b|", 0.0, 0.5, true));
  s.add(integer("pressure.max_iterations", 1000, "iteration limit of one solve", 1, 1000000));
  s.add(integer("pressure.max_failed_solves", 5, "solves in a row that may miss the tolerance before the run stops",
                1, 1000000));
  s.add(real("pressure.free_surface_threshold", "0.95",
             "a fluid particle whose summation density is below this fraction of rho0 is on the free surface; 0 = "
             "no free surface (a closed domain, see pressure.closed_domain)",
             0.0, 1.0, false, true));
  s.add(flag("pressure.background_pressure", false,
             "Hu & Adams (2009), section 2.5: |most negative pressure| as a background pressure in Eq. 10; off by "
             "default: with it the paper's case diverges (docs/numerics.md)"));
  s.add(flag("pressure.surface_gradient_correction", true,
             "renormalise the pressure gradient (Eq. 10) on free-surface particles, whose kernel is one-sided "
             "(docs/numerics.md)"));
  s.add(real("pressure.surface_correction_min_det", "0.05",
             "the free-surface correction is skipped where det M is below this (a particle with too few "
             "neighbours)",
             0.0, 1.0));
  s.add(flag("shifting.enabled", false,
             "particle shifting (Lind et al. 2012); not part of the paper's scheme (docs/numerics.md)"));
  s.add(real("shifting.coefficient", "2.0", "A in the shifting diffusion D = A h |v| dt", 0.0, 10.0));
  s.add(word("discretisation.viscous_operator", "morris", {"morris", "monaghan"},
             "the viscous term: Eq. 12 (Morris 1997, the paper's), a pair force along v_i - v_j that does not "
             "conserve angular momentum, or Monaghan's (2005) central pair force along r_ij, which does and gives "
             "the right torque on a turning wall (explicit viscous step only; docs/numerics.md)"));
  s.add(word("boundary.viscous_wall", "wall-velocity", {"wall-velocity", "extrapolated"},
             "the velocity boundary particles show the viscous term (Eq. 12): their wall's own (the paper's), or "
             "the fluid's extrapolated through the wall line (Morris, Fox & Zhu 1997), a sharper no-slip wall"));
  s.add(real("boundary.viscous_wall_beta_max", "1.5",
             "extrapolated walls (boundary.viscous_wall): the largest factor beta = 1 + d_boundary / d_fluid", 1.0,
             10.0));
  s.add(real("boundary.wall_clearance", "0.25",
             "safeguard: closest approach of a fluid particle to a wall line, in spacings; 0 = off (docs/numerics.md)",
             0.0, 0.5));
  s.add(word("pressure.operator_density", "reference", {"reference", "summation"},
             "density in the operators Eq. 10-13: rho0, or the summation density of Eq. 8"));

  s.add(word("pressure.closed_domain", "mean", {"mean", "pin"},
             "a domain with no free surface fixes the pressure only up to a constant: \"mean\" projects the "
             "source onto the matrix's range and gives the fluid's pressure zero mean, \"pin\" holds the fluid "
             "particle of the smallest id (the first of the case) at p = 0"));

  s.add(real("time.cfl", "0.25", "Eq. 14 velocity factor: dt <= cfl h / v_max", 0.0, 1.0, true));
  s.add(real("time.force_factor", "0.25", "Eq. 14 force factor: dt <= f sqrt(h / |F|)", 0.0, 1.0, true));
  s.add(real("time.viscous_factor", "0.125",
             "viscous limit (Morris 1997): dt <= v h^2 / nu; with the implicit viscous step there is none", 0.0, 0.5,
             true));
  s.add(real("time.pressure_factor", "0.0",
             "pressure limit: dt <= f h / sqrt(|F| L), |F| L the hydrostatic pressure over rho (L the fluid's "
             "extent along the body force F), for the particle-scale oscillation that the pressure drives through "
             "Eq. 10 (deep water at fine spacing blows up without it; docs/numerics.md); 0 = none, the paper's Eq. 14",
             0.0, 1.5));
  s.add(word("time.viscous_scheme", "explicit", {"explicit", "implicit"},
             "viscous term of the prediction (Eq. 4, 12): the paper's explicit step, limited by "
             "time.viscous_factor, or backward Euler (conjugate gradients), with no viscous limit on the stable "
             "step nor on time.fixed_step (docs/numerics.md)"));
  s.add(real("time.viscous_tolerance", "1e-6",
             "implicit viscous step: stop at this normalised residual |b - Ax| / |b| (iteration limit "
             "pressure.max_iterations); unused with the explicit step",
             0.0, 0.5, true));
  s.add(word("time.position_update", "trapezoidal", {"trapezoidal", "euler"},
             "position update: the paper's Eq. 7, r += dt (v_new + v_old) / 2, or r += dt v_new (Cummins & Rudman "
             "1999), stable for low-viscosity fluids where Eq. 7 is not (docs/numerics.md)"));
  s.add(real("time.max_step", "0.01", "largest time step [s]", 0.0, {}, true));
  s.add(real("time.fixed_step", "0.0",
             "a fixed time step [s]; 0 = the stable step of Eq. 14 and the viscous limit (explicit viscous step "
             "only), every step",
             0.0));

  s.add(real("output.frame_interval", "0.1", "simulated time between VTK frames [s]", 0.0, {}, true));
  s.add(real("output.checkpoint_interval", "0.0",
             "simulated time between checkpoints [s]; 0 = with every frame", 0.0));
  s.add(real("output.checkpoint_wall_interval", "0.0",
             "wall-clock time between checkpoints [s]; 0 = none on wall time", 0.0));
  s.add(flag("output.pictures", true, "draw a PNG at each eighth of a turn (and at the end)"));
  s.add(integer("output.picture_width", 1000, "width of the pictures [px]", 200, 8000));
  return s;
}

Real parse_turn_sign(const std::string& dir) { return dir == "clockwise" ? -1.0 : 1.0; }

}  // namespace

const io::Schema& case_schema() {
  static const io::Schema schema = make_schema();  // immutable after construction
  return schema;
}

Real turn_angle(const MotionLaw& turn, Real t) { return std::abs(turn.angle(t)); }

io::Parameters load_case(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  for (const auto& c : io::builtin_cases())
    if (c.name == name_or_path) return io::read_case_text(c.toml, "built-in case " + c.name, case_schema(), overrides);
  if (std::filesystem::exists(name_or_path) || name_or_path.find('/') != std::string::npos ||
      name_or_path.ends_with(".toml"))
    return io::read_case_file(name_or_path, case_schema(), overrides);
  std::ostringstream msg;
  msg << "unknown case '" << name_or_path << "': not a built-in case and no such file; built-in cases:";
  for (const auto& c : io::builtin_cases()) msg << ' ' << c.name;
  throw InputError(msg.str());
}

CaseSetup build_case(const io::Parameters& p) {
  // Where a setting came from, for messages about combinations of settings.
  auto where = [&](const std::string& key) {
    const std::string& o = p.origin(key);
    return (o == "default" ? p.source() : o) + ": key '" + key + "'";
  };
  CaseSetup c;
  c.name = p.string("case.name");
  c.geometry = p.string("case.geometry");
  SchemeSettings& s = c.scheme;
  s.rho0 = p.real("fluid.density");
  s.mu = p.real("fluid.viscosity");
  s.gravity = Vec2(p.reals("fluid.gravity")[0], p.reals("fluid.gravity")[1]);
  s.dx = p.real("discretisation.spacing");
  s.h_over_dx = p.real("discretisation.smoothing_ratio");
  s.neighbour_skin = p.real("discretisation.neighbour_skin");
  s.kernel = kernel_from_name(p.string("discretisation.kernel"));
  const int layers = static_cast<int>(p.integer("discretisation.dummy_layers"));
  s.source = p.string("pressure.source") == "density-invariant" ? SourceTerm::density_invariant
                                                                 : SourceTerm::divergence_free;
  {
    const std::string solver = p.string("pressure.solver");
    s.solver.type = solver == "cg"               ? linalg::SolverType::cg
                    : solver == "eigen-cg"       ? linalg::SolverType::eigen_cg
                    : solver == "eigen-bicgstab" ? linalg::SolverType::eigen_bicgstab
                                                 : linalg::SolverType::bicgstab;
  }
  s.solver.preconditioner =
      p.string("pressure.preconditioner") == "amg" ? linalg::Preconditioner::amg : linalg::Preconditioner::jacobi;
  s.solver.tolerance = p.real("pressure.tolerance");
  s.solver.amg_setup_interval = static_cast<int>(p.integer("pressure.amg_setup_interval"));
  s.solver.max_iterations = static_cast<int>(p.integer("pressure.max_iterations"));
  c.max_failed_solves = static_cast<int>(p.integer("pressure.max_failed_solves"));
  s.free_surface_threshold = p.real("pressure.free_surface_threshold");
  s.background_pressure = p.boolean("pressure.background_pressure");
  s.surface_gradient_correction = p.boolean("pressure.surface_gradient_correction");
  s.surface_correction_min_det = p.real("pressure.surface_correction_min_det");
  s.wall_clearance = p.real("boundary.wall_clearance");
  s.viscous_wall = p.string("boundary.viscous_wall") == "extrapolated" ? ViscousWall::extrapolated
                                                                       : ViscousWall::wall_velocity;
  s.viscous_wall_beta_max = p.real("boundary.viscous_wall_beta_max");
  s.viscous_operator = p.string("discretisation.viscous_operator") == "monaghan" ? ViscousOperator::monaghan
                                                                                 : ViscousOperator::morris;
  s.shifting = p.boolean("shifting.enabled");
  s.shifting_coefficient = p.real("shifting.coefficient");
  s.operator_density =
      p.string("pressure.operator_density") == "summation" ? OperatorDensity::summation : OperatorDensity::reference;
  s.closed_domain = p.string("pressure.closed_domain") == "pin" ? ClosedDomain::pin : ClosedDomain::mean;
  s.position_update =
      p.string("time.position_update") == "euler" ? PositionUpdate::euler : PositionUpdate::trapezoidal;
  s.cfl = p.real("time.cfl");
  s.force_factor = p.real("time.force_factor");
  s.viscous_factor = p.real("time.viscous_factor");
  s.pressure_factor = p.real("time.pressure_factor");
  s.viscous_scheme =
      p.string("time.viscous_scheme") == "implicit" ? ViscousScheme::backward_euler : ViscousScheme::forward_euler;
  s.viscous_solver.tolerance = p.real("time.viscous_tolerance");
  s.viscous_solver.max_iterations = s.solver.max_iterations;
  s.max_dt = p.real("time.max_step");
  s.reorder_interval = static_cast<int>(p.integer("discretisation.reorder_interval"));
  c.fixed_step = p.real("time.fixed_step");
  c.fixed_step_origin = where("time.fixed_step");
  if (s.viscous_operator == ViscousOperator::monaghan && s.viscous_scheme == ViscousScheme::backward_euler)
    throw InputError(where("discretisation.viscous_operator") + " = \"monaghan\" needs the explicit viscous step, but " +
                     where("time.viscous_scheme") +
                     " is \"implicit\" (whose matrix is built for Eq. 12); use \"morris\" or \"explicit\"");
  c.output.frame_interval = p.real("output.frame_interval");
  c.output.checkpoint_interval = p.real("output.checkpoint_interval");
  c.output.checkpoint_wall_interval = p.real("output.checkpoint_wall_interval");
  c.output.pictures = p.boolean("output.pictures");
  c.output.picture_width = static_cast<int>(p.integer("output.picture_width"));

  // Refuse runs that could not fit in memory before generating anything: a particle
  // costs well under 1 KB, so 2e7 particles is already ~10 GB with solver and output.
  auto check_count = [&](Real area, const char* what) {
    const Real n = area / (s.dx * s.dx);
    if (n > 2e7) {
      std::ostringstream msg;
      msg << where("discretisation.spacing") << " = " << s.dx << " gives about " << n << " particles in the "
          << what << ", more than the 20 million this machine can hold; use a larger spacing";
      throw InputError(msg.str());
    }
  };

  if (c.geometry == "revolving-tank") {
    geometry::RevolvingTankSpec g;
    g.barrel_radius = p.real("revolving_tank.barrel_radius");
    g.tank_depth = p.real("revolving_tank.tank_depth");
    g.opening_angle = p.real("revolving_tank.opening_angle");
    g.start_angle = p.real("revolving_tank.start_angle");
    g.fill_fraction = p.real("revolving_tank.fill_fraction");
    const Real w = p.real("revolving_tank.angular_velocity");
    g.omega = parse_turn_sign(p.string("revolving_tank.direction")) * w;
    g.ramp_time = p.real("revolving_tank.ramp_time");
    g.rotating_frame = p.string("revolving_tank.frame") == "rotating";
    g.rho0 = s.rho0;
    g.dx = s.dx;
    g.dummy_layers = layers;
    if (!(g.tank_depth < g.barrel_radius))
      throw InputError(where("revolving_tank.tank_depth") + " = " + std::to_string(g.tank_depth) +
                       " must be smaller than revolving_tank.barrel_radius = " + std::to_string(g.barrel_radius));
    if (s.dx > g.tank_depth / 8.0)
      throw InputError(where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                       " is too coarse: at least 8 particles must fit across the tank depth (spacing <= " +
                       std::to_string(g.tank_depth / 8.0) + ")");
    check_count(0.5 * g.opening_angle * (g.barrel_radius * g.barrel_radius -
                                         (g.barrel_radius - g.tank_depth) * (g.barrel_radius - g.tank_depth)),
                "tank");
    if (w == 0.0) throw InputError(where("revolving_tank.angular_velocity") + " must be > 0 for a turning tank");
    c.scene = geometry::revolving_tank(g);
    c.turn.kind = MotionLaw::Kind::rotation;
    c.turn.omega = g.omega;
    c.turn.ramp_time = g.ramp_time;
    const Real turns = p.real("revolving_tank.turns");
    // Time at which the tank has turned by angle a (inverse of MotionLaw::angle).
    auto time_at = [&](Real a) {
      const Real T = g.ramp_time;
      if (T > 0.0 && a < 0.5 * w * T) return std::sqrt(2.0 * T * a / w);
      return a / w + 0.5 * T;
    };
    c.end_time = time_at(turns * 2.0 * pi);
    for (int k = 1; k <= static_cast<int>(std::floor(turns * 8.0 + 1e-9)); ++k) {
      c.output.picture_times.push_back(time_at(k * pi / 4.0));
      char name[64];
      std::snprintf(name, sizeof name, "alpha-%03d", k * 45);
      c.output.picture_names.emplace_back(name);
    }
    if (g.rotating_frame) {
      s.frame.rotating = true;
      s.frame.rotation = c.turn;
      s.frame.centrifugal = p.boolean("revolving_tank.centrifugal");
      s.frame.coriolis = p.boolean("revolving_tank.coriolis");
    }
  } else if (c.geometry == "circular-container") {
    geometry::CircularContainerSpec g;
    g.radius = p.real("circular_container.radius");
    g.omega = p.real("circular_container.angular_velocity");
    g.ramp_time = p.real("circular_container.ramp_time");
    g.rho0 = s.rho0;
    g.dx = s.dx;
    g.dummy_layers = layers;
    if (s.dx > g.radius / 8.0)
      throw InputError(where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                       " is too coarse: at least 8 particles must fit across the radius (spacing <= " +
                       std::to_string(g.radius / 8.0) + ")");
    check_count(pi * g.radius * g.radius, "container");
    c.scene = geometry::circular_container(g);
    c.turn = c.scene.bodies[0].position;
    c.end_time = p.real("circular_container.end_time");
  } else if (c.geometry == "annulus") {
    geometry::AnnulusSpec g;
    g.inner_radius = p.real("annulus.inner_radius");
    g.outer_radius = p.real("annulus.outer_radius");
    g.inner_omega = p.real("annulus.inner_angular_velocity");
    g.ramp_time = p.real("annulus.ramp_time");
    g.rho0 = s.rho0;
    g.dx = s.dx;
    g.dummy_layers = layers;
    if (!(g.inner_radius < g.outer_radius))
      throw InputError(where("annulus.inner_radius") + " = " + std::to_string(g.inner_radius) +
                       " must be smaller than annulus.outer_radius = " + std::to_string(g.outer_radius));
    if (s.dx > (g.outer_radius - g.inner_radius) / 8.0)
      throw InputError(where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                       " is too coarse: at least 8 particles must fit across the gap (spacing <= " +
                       std::to_string((g.outer_radius - g.inner_radius) / 8.0) + ")");
    if (g.inner_radius <= (layers + 1) * s.dx)
      throw InputError(where("annulus.inner_radius") + " = " + std::to_string(g.inner_radius) +
                       " leaves no room for the inner cylinder's dummy layers: it must exceed (dummy_layers + 1) x "
                       "spacing = " + std::to_string((layers + 1) * s.dx));
    check_count(pi * (g.outer_radius * g.outer_radius - g.inner_radius * g.inner_radius), "annulus");
    c.scene = geometry::annulus(g);
    c.turn = c.scene.bodies[geometry::inner_body].position;
    c.end_time = p.real("annulus.end_time");
  } else if (c.geometry == "cavity") {
    geometry::CavitySpec g;
    g.size = p.real("cavity.size");
    g.lid_speed = p.real("cavity.lid_speed");
    g.rho0 = s.rho0;
    g.dx = s.dx;
    g.dummy_layers = layers;
    // The Reynolds number is the setting; the viscosity follows from it.
    s.mu = s.rho0 * g.lid_speed * g.size / p.real("cavity.reynolds");
    if (s.dx > g.size / 16.0)
      throw InputError(where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                       " is too coarse: at least 16 particles must fit across the cavity (spacing <= " +
                       std::to_string(g.size / 16.0) + ")");
    check_count(g.size * g.size, "cavity");
    c.scene = geometry::cavity(g);
    c.end_time = p.real("cavity.end_time");
  } else if (c.geometry == "periodic-box") {
    geometry::PeriodicBoxSpec g;
    g.width = p.real("periodic_box.width");
    g.height = p.real("periodic_box.height");
    g.initial = p.string("periodic_box.initial") == "rest" ? geometry::PeriodicBoxSpec::Initial::rest
                                                           : geometry::PeriodicBoxSpec::Initial::taylor_green;
    g.velocity = p.real("periodic_box.velocity");
    g.rho0 = s.rho0;
    g.dx = s.dx;
    // The lattice must close on itself across each period, or the particles at the seam
    // would sit closer or further apart than dx.
    for (const auto& [key, len] : {std::pair<const char*, Real>{"periodic_box.width", g.width},
                                   std::pair<const char*, Real>{"periodic_box.height", g.height}}) {
      const Real n = len / s.dx;
      if (std::abs(n - std::round(n)) > 1e-6 * n || std::round(n) < 8.0)
        throw InputError(where(key) + " = " + std::to_string(len) + " must be a whole number (at least 8) of "
                         "discretisation.spacing = " + std::to_string(s.dx));
    }
    if (g.initial == geometry::PeriodicBoxSpec::Initial::taylor_green && std::abs(g.width - g.height) > 1e-9 * g.width)
      throw InputError(where("periodic_box.initial") + " = \"taylor-green\" needs a square box: periodic_box.width = " +
                       std::to_string(g.width) + " and periodic_box.height = " + std::to_string(g.height) + " differ");
    check_count(g.width * g.height, "box");
    c.scene = geometry::periodic_box(g);
    s.periodic.axis = {true, true};
    s.periodic.lo = Vec2::Zero();
    s.periodic.hi = Vec2(g.width, g.height);
    c.end_time = p.real("periodic_box.end_time");
  } else if (c.geometry == "periodic-channel") {
    geometry::PeriodicChannelSpec g;
    g.length = p.real("periodic_channel.length");
    g.height = p.real("periodic_channel.height");
    g.top_velocity = p.real("periodic_channel.top_velocity");
    g.rho0 = s.rho0;
    g.dx = s.dx;
    g.dummy_layers = layers;
    auto whole = [&](const char* key, Real v) {
      const Real n = std::round(v / s.dx);
      if (n < 1.0 || std::abs(n * s.dx - v) > 1e-9 * v)
        throw InputError(where(key) + " = " + std::to_string(v) + " must be a whole number of spacings (" +
                         where("discretisation.spacing") + " = " + std::to_string(s.dx) + ")");
    };
    whole("periodic_channel.length", g.length);
    whole("periodic_channel.height", g.height);
    if (g.length < 3.0 * 2.0 * s.h())
      throw InputError(where("periodic_channel.length") + " = " + std::to_string(g.length) +
                       " is too short: a period must hold three kernel supports (>= " +
                       std::to_string(6.0 * s.h()) + " m at this spacing)");
    if (g.height < 8.0 * s.dx)
      throw InputError(where("periodic_channel.height") + " = " + std::to_string(g.height) +
                       " is too low: at least 8 particles must fit between the walls");
    check_count(g.length * g.height, "periodic channel");
    c.scene = geometry::periodic_channel(g);
    s.periodic.axis = {true, false};
    s.periodic.lo = Vec2::Zero();
    s.periodic.hi = Vec2(g.length, g.height);
    c.end_time = p.real("periodic_channel.end_time");
  } else {
    geometry::RectangularTankSpec g;
    g.width = p.real("rectangular_tank.width");
    g.height = p.real("rectangular_tank.height");
    g.fill_width = p.real("rectangular_tank.fill_width");
    g.fill_height = p.real("rectangular_tank.fill_height");
    g.rho0 = s.rho0;
    g.dx = s.dx;
    g.dummy_layers = layers;
    if (g.fill_width > g.width + 1e-12 || g.fill_height > g.height + 1e-12)
      throw InputError(where("rectangular_tank.fill_width") + ": the fluid block (rectangular_tank.fill_width x fill_height) must fit inside "
                       "the tank (width x height)");
    if (s.dx > std::min(g.fill_width, g.fill_height) / 4.0)
      throw InputError(where("discretisation.spacing") + " = " + std::to_string(s.dx) +
                       " is too coarse: at least 4 particles must fit across the fluid block");
    check_count(g.fill_width * g.fill_height, "fluid block");
    c.scene = geometry::rectangular_tank(g);
    c.end_time = p.real("rectangular_tank.end_time");
  }
  c.output.picture_times.push_back(c.end_time);
  c.output.picture_names.emplace_back("final");
  return c;
}

}  // namespace isph
