#include "isph/run/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "isph/core/error.hpp"
#include "isph/diagnostics/contour_area.hpp"
#include "isph/io/append_file.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/io/checkpoint.hpp"
#include "isph/io/run_lock.hpp"
#include "isph/io/vtk.hpp"
#include "isph/render/picture.hpp"

namespace isph {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Diagnostics {
  Real ke = 0, vmax = 0, pmin = 0, pmax = 0, volume = 0;
};

Diagnostics measure(const Particles<2>& p) {
  Diagnostics d;
  d.pmin = std::numeric_limits<Real>::max();
  d.pmax = std::numeric_limits<Real>::lowest();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::fluid) continue;
    const Real v2 = p.v[i].squaredNorm();
    d.ke += 0.5 * p.m[i] * v2;
    d.vmax = std::max(d.vmax, std::sqrt(v2));
    d.pmin = std::min(d.pmin, p.p[i]);
    d.pmax = std::max(d.pmax, p.p[i]);
    d.volume += p.m[i] / p.rho[i];
  }
  return d;
}

/// A picture of the particles coloured by their speed, or (viscosity = true) by log10 of
/// their viscosity: a melt's spans decades between the walls and the slow core, which a
/// linear scale would show as one colour. The viscosity needs a generalized-Newtonian
/// fluid's per-particle field (build_case refuses output.picture_field otherwise).
void write_picture(const std::filesystem::path& file, const Simulation<2>& sim, const CaseSetup& c, int width,
                   const std::string& title, bool viscosity = false) {
  const auto& p = sim.particles();
  const std::vector<Real>* eta = viscosity ? sim.viscous_term().local_viscosity() : nullptr;
  if (viscosity && (eta == nullptr || eta->size() != p.size()))
    throw std::logic_error("write_picture: no viscosity per particle to draw");
  io::PictureSpec spec;
  spec.width_px = width;
  spec.height_px = static_cast<int>(0.9 * width);
  spec.bounds = {c.scene.view[0], c.scene.view[1], c.scene.view[2], c.scene.view[3]};
  spec.title = title;
  spec.colorbar_label = "speed [m/s]";
  // A fixed colour range for a turning tank (0 to twice the wall speed at the barrel), so
  // that the pictures of a run, and of runs at other speeds, compare at a glance.
  if (c.turn.kind == MotionLaw::Kind::rotation) spec.vmax = 2.0 * std::abs(c.turn.omega) * c.scene.view[1];
  // A periodic box has no wall speed to scale by and its flow decays (Taylor-Green: a
  // few cm/s, well below the default 1 m/s): the range is taken from the picture's speeds.
  else if (c.scheme.periodic.any()) spec.vmax = spec.vmin;
  if (viscosity) {
    spec.colorbar_label = "log10 viscosity [Pa s]";
    spec.vmin = spec.vmax = 0.0;  // the range of the picture's own values
  }
  spec.particle_radius = 0.5 * c.scheme.dx;
  // Drawn in id order, so that where discs overlap the picture does not depend on the
  // simulation's numbering of the particles.
  for (const std::size_t i : p.by_id()) {
    if (p.kind[i] == Kind::wall) continue;  // the outlines draw the wall lines
    spec.points.push_back({p.x[i].x(), p.x[i].y()});
    // A boundary particle is drawn grey, whatever its value.
    spec.values.push_back(!viscosity ? p.v[i].norm() : p.kind[i] == Kind::fluid ? std::log10((*eta)[i]) : 0.0);
    spec.marks.push_back(p.kind[i] != Kind::fluid ? io::Mark::grey
                         : p.free_surface[i]      ? io::Mark::outlined
                                                  : io::Mark::coloured);
  }
  for (const auto& o : c.scene.outlines) {
    io::Polyline line;
    line.closed = o.closed;
    line.width_px = 1.5;
    for (const auto& q : o.points) {
      const Vec2 x = o.body < 0 ? q : sim.bodies()[o.body].position_at(q, sim.time());
      line.points.push_back({x.x(), x.y()});
    }
    spec.outlines.push_back(std::move(line));
  }
  io::write_png(file, spec);
}

std::string format_duration(double s) {
  std::ostringstream o;
  if (s >= 3600) o << static_cast<int>(s / 3600) << "h" << std::setw(2) << std::setfill('0') << static_cast<int>(std::fmod(s, 3600) / 60) << "m";
  else if (s >= 60) o << static_cast<int>(s / 60) << "m" << std::setw(2) << std::setfill('0') << static_cast<int>(std::fmod(s, 60)) << "s";
  else o << std::fixed << std::setprecision(1) << s << "s";
  return o.str();
}

}  // namespace

ContainerCheck check_container(const Particles<2>& p, const geometry::Container::TestAt& inside, Real slack) {
  const auto n = static_cast<std::int64_t>(p.size());
  std::int64_t count = 0, lost = n;
#pragma omp parallel for schedule(static) reduction(+ : count) reduction(min : lost)
  for (std::int64_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (p.kind[i] != Kind::fluid || inside(p.x[i])) continue;
    ++count;
    // Lost only if no shift by the slack along an axis brings it back in.
    bool far_out = true;
    for (const Vec2& d : {Vec2(slack, 0), Vec2(-slack, 0), Vec2(0, slack), Vec2(0, -slack)})
      if (far_out && inside(p.x[i] + d)) far_out = false;
    if (far_out) lost = std::min(lost, k);
  }
  return {static_cast<std::size_t>(count), static_cast<std::size_t>(lost)};
}

Real fluid_volume(const Particles<2>& p) {
  Real v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::fluid) v += p.m[i] / p.rho[i];
  return v;
}

// A frame lists the particles in increasing id, whatever their order in the simulation
// (Simulation::reorder_particles renumbers them): point k of every frame of a run is the
// same particle, as in a run without reordering.
template <int D>
void write_frame(const std::filesystem::path& file, const Simulation<D>& sim) {
  const Particles<D>& p = sim.particles();
  const std::size_t n = p.size();
  const auto by_id = p.by_id();
  std::vector<std::array<double, 3>> pts(n);
  io::VtkRealArray speed{"speed", 1, std::vector<double>(n)};
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    pts[k] = {p.x[i].x(), p.x[i].y(), D == 3 ? p.x[i][D - 1] : 0.0};
    speed.values[k] = p.v[i].norm();
  }
  // The particles' fields with the output role (Particles::for_each_field), and the
  // derived speed right after the velocity, where frames have always had it.
  std::vector<io::VtkRealArray> reals;
  std::vector<io::VtkIntArray> ints;
  io::append_point_data(p, by_id, reals, ints);
  auto after = std::find_if(reals.begin(), reals.end(), [](const auto& a) { return a.name == "velocity"; });
  reals.insert(after == reals.end() ? after : after + 1, std::move(speed));
  // Then the viscous stage's (a generalized-Newtonian fluid's viscosity and shear rate).
  io::append_point_data(sim.viscous_term(), by_id, reals, ints);
  io::write_vtp(file, pts, reals, ints);
}

template void write_frame(const std::filesystem::path&, const Simulation<2>&);
template void write_frame(const std::filesystem::path&, const Simulation<3>&);

void write_surface(const std::filesystem::path& file, const geometry::Surface3& surface,
                   const std::vector<BodyOf<3>>& bodies, Real t) {
  if (surface.body >= static_cast<int>(bodies.size()))
    throw std::invalid_argument("write_surface: the surface's body " + std::to_string(surface.body) +
                                " is not one of the scene's " + std::to_string(bodies.size()));
  std::vector<std::array<double, 3>> pts;
  pts.reserve(surface.points.size());
  for (const auto& x0 : surface.points) {
    const Vec3 x = surface.body < 0 ? x0 : bodies[static_cast<std::size_t>(surface.body)].position_at(x0, t);
    pts.push_back({x.x(), x.y(), x.z()});
  }
  std::vector<std::vector<std::int64_t>> polys;
  polys.reserve(surface.polygons.size());
  for (const auto& poly : surface.polygons) polys.emplace_back(poly.begin(), poly.end());
  io::write_polygons_vtp(file, pts, polys);
}

namespace {

RunSummary run_case_with(const CaseSetup& c, Particles<2> particles, const io::Parameters& params,
                         const RunOptions& opt) {
  // One run per output folder: locked before anything in it is read, made or removed.
  io::RunLock folder_lock;
  if (!opt.out_dir.empty()) folder_lock = io::RunLock(opt.out_dir);
  const auto t_start = Clock::now();
  Simulation<2> sim(std::move(particles), c.scene.bodies, c.scheme);
  const std::clock_t cpu_start = std::clock();
  const Real end = opt.end_time >= 0.0 ? opt.end_time : c.end_time;
  const bool files = !opt.out_dir.empty();
  RunSummary sum;
  sum.particles = sim.particles().size();
  sum.fluid = sim.particles().count(Kind::fluid);

  io::LineAppender diag;
  std::optional<io::PvdSeries> series;
  int frame = 0;
  double output_s = 0.0;
  const auto checkpoint_path = opt.out_dir / "checkpoint.bin";
  const std::string resolved_case = io::to_toml(params, case_schema());
  if (opt.restart) {
    if (!files) throw InputError("a restart needs the output directory of the run");
    const auto ck = io::read_checkpoint(checkpoint_path, sim.particles().size(), io::state_layout(sim.particles()));
    std::string why;
    if (ck.resolved_case != resolved_case && !io::same_settings(ck.resolved_case, params, case_schema(), &why))
      throw InputError("checkpoint '" + checkpoint_path.string() + "' was written by a run of another case (" + why +
                       "): the case to continue must be the resolved case of that run, unchanged (" +
                       (opt.out_dir / "case.toml").string() + ", with no --set)");
    // The checkpoint holds the particles in the order the run had then (with their ids):
    // that order back first, so that the run goes on bit for bit.
    try {
      sim.restore_order(io::state_values<std::int64_t>(ck, "id"));
    } catch (const std::invalid_argument&) {
      throw InputError("checkpoint '" + checkpoint_path.string() + "': its particle ids are not those of the case");
    }
    io::load_state(sim.particles(), ck);  // every field with the state role
    sim.restore_verlet(ck.x_verlet);
    sim.set_clock(ck.time, ck.step);
    frame = static_cast<int>(ck.frame);
  }
  if (files && opt.restart) {
    series.emplace(opt.out_dir / "frames.pvd");
    series->load_existing(sim.time());
    // Keep the diagnostics up to the checkpoint; rows of the interrupted part go.
    std::ifstream old(opt.out_dir / "diagnostics.csv");
    std::string line, kept;
    for (bool header = true; std::getline(old, line); header = false)
      if (header || std::stoll(line.substr(0, line.find(','))) <= sim.steps()) kept += line + '\n';
    io::write_file_atomic(opt.out_dir / "diagnostics.csv", kept);
    diag = io::LineAppender(opt.out_dir / "diagnostics.csv", false);
  } else if (files) {
    io::ensure_writable_directory(opt.out_dir);
    io::ensure_writable_directory(opt.out_dir / "frames");
    if (c.output.pictures) io::ensure_writable_directory(opt.out_dir / "pictures");
    io::write_file_atomic(opt.out_dir / "case.toml",
                          "# The resolved case: every setting of this run. Rerun with: isph run " +
                              (opt.out_dir / "case.toml").string() + "\n" + resolved_case);
    series.emplace(opt.out_dir / "frames.pvd");
    diag = io::LineAppender(opt.out_dir / "diagnostics.csv", true);
    diag.line("step,t,alpha,dt,iterations,residual,converged,kinetic_energy,max_speed,min_pressure,max_pressure,"
              "fluid_volume,contour_area,free_surface_particles,wall_contacts,wall_crossings,viscous_iterations,"
              "viscous_residual,picard_iterations,picard_change,surface_contacts,pressure_passes,wall_time,"
              "residual_evaluations");
  }
  std::int64_t checkpoint_k = 1;
  auto last_checkpoint = Clock::now();
  Real last_frame_time = -1.0;
  auto write_checkpoint = [&]() {
    io::write_checkpoint(checkpoint_path, {sim.time(), sim.steps(), frame, io::save_state(sim.particles()),
                                           sim.verlet_positions(), resolved_case});
    last_checkpoint = Clock::now();
  };
  // Frames at their times; a checkpoint with a frame when one is due (by simulated or
  // wall time), or always (force: the end, a stop, a failure).
  auto save_frame = [&](bool force_checkpoint = false) {
    if (!files) return;
    const auto t0 = Clock::now();
    char name[32];
    std::snprintf(name, sizeof name, "frames/%05d.vtp", frame++);
    write_frame(opt.out_dir / name, sim);
    series->add(sim.time(), name);
    last_frame_time = sim.time();
    // The state at this frame, to go on from: written after the frame it belongs to.
    const Real ci = c.output.checkpoint_interval;
    const bool by_time = ci <= 0.0 || sim.time() >= static_cast<Real>(checkpoint_k) * ci * (1.0 - 1e-12);
    const bool by_wall = c.output.checkpoint_wall_interval > 0.0 &&
                         seconds_since(last_checkpoint) >= c.output.checkpoint_wall_interval;
    if (force_checkpoint || by_time || by_wall) {
      write_checkpoint();
      if (ci > 0.0)
        while (static_cast<Real>(checkpoint_k) * ci <= sim.time() * (1.0 + 1e-12)) ++checkpoint_k;
    }
    output_s += seconds_since(t0);
  };
  // The state now as a frame with a checkpoint, without a second frame at a time that
  // already has one (the end, a stop, a failure).
  auto save_state = [&]() {
    if (!files) return;
    if (last_frame_time == sim.time()) {
      write_checkpoint();
    } else {
      save_frame(true);
    }
  };
  if (!opt.restart) save_frame();
  const std::int64_t first_step = sim.steps();  // a restarted run counts its own steps
  const Real first_time = sim.time();

  // Output events: frame times k * interval (from an integer, so that a restarted run
  // aims at the very same times) and picture times; steps are shortened to land on them.
  const Real eps = 1e-9 * std::max<Real>(end, 1.0);
  std::int64_t frame_k = 1;
  while (static_cast<Real>(frame_k) * c.output.frame_interval <= sim.time() + eps) ++frame_k;
  Real next_frame = static_cast<Real>(frame_k) * c.output.frame_interval;
  std::size_t next_picture = 0;
  while (next_picture < c.output.picture_times.size() && c.output.picture_times[next_picture] <= sim.time() + eps)
    ++next_picture;
  int failed_in_row = 0;
  long long iter_total = 0, viscous_total = 0;
  auto last_progress = Clock::now() - std::chrono::seconds(10);

  // A fixed step above the stability limits is refused before any work.
  auto check_fixed_step = [&](bool at_start) {
    if (!(c.fixed_step > 0.0)) return;
    const auto l = sim.time_step_limits();
    const Real limit = sim.stable_time_step(l);
    if (c.fixed_step <= limit * (1.0 + 1e-12)) return;
    std::ostringstream msg;
    msg << c.fixed_step_origin << " = " << c.fixed_step << " s is above the stability limit " << limit
        << " s (velocity term 0.25 h/v_max: " << l[0] << " s, force term 0.25 sqrt(h/|F|): " << l[1] << " s, "
        << (sim.settings().viscous_scheme == ViscousScheme::backward_euler
                ? std::string("no viscous term (implicit)")
                : "viscous term 0.125 h^2/nu: " + std::to_string(l[2]) + " s")
        << ", pressure term " << c.scheme.pressure_factor << " h/sqrt(|F| L): " << l[3]
        << " s, time.max_step: " << c.scheme.max_dt << " s)";
    if (at_start) throw InputError(msg.str());
    msg << " at t = " << sim.time() << " s";
    save_state();  // the state now is the last good one
    throw DivergenceError(msg.str());
  };
  check_fixed_step(true);
  // The state before each step, written as the last good state if the step fails.
  // The step may renumber the particles (Simulation::reorder_particles): the ids of the
  // good state put its order back before its values.
  std::vector<Vec2> good_x, good_v;
  std::vector<Real> good_p;
  std::vector<std::int64_t> good_id;
  Real good_t = sim.time();
  std::int64_t good_step = sim.steps();
  auto write_last_good_state = [&]() {
    sim.restore_order(good_id);
    sim.particles().x = good_x;
    sim.particles().v = good_v;
    sim.particles().p = good_p;
    sim.set_clock(good_t, good_step);
    save_state();
  };
  // The contour area every output.contour_interval steps, at the case's first step and at
  // its end: by the step count, so that a restarted run measures at the same steps as the
  // run that never stopped.
  ContourArea<2> contour(make_kernel<2>(c.scheme.kernel, c.scheme.h()), c.scheme.dx);
  const std::int64_t contour_k = c.output.contour_interval;
  Real first_dt = 0.0;
  constexpr Real collapse_factor = 1e-6;  // an impulsive start may cut the step by 1e-3 for a while
  while (sim.time() < end - eps) {
    Real target = std::min(end, next_frame);
    if (next_picture < c.output.picture_times.size()) target = std::min(target, c.output.picture_times[next_picture]);
    check_fixed_step(false);
    const Real dt_stable = c.fixed_step > 0.0 ? c.fixed_step : sim.stable_time_step();
    // A velocity that blows up shows first as a stable step that collapses: stop while
    // the state is still finite, rather than crawl on with ever smaller steps.
    if (first_dt <= 0.0) first_dt = dt_stable;
    if (c.fixed_step <= 0.0 && dt_stable < collapse_factor * first_dt) {
      const auto l = sim.time_step_limits();
      std::ostringstream msg;
      msg << "the run is blowing up: at step " << sim.steps() << ", t = " << sim.time()
          << " s, the stable time step has fallen to " << dt_stable << " s from " << first_dt
          << " s at the start (velocity term " << l[0] << " s, force term " << l[1]
          << " s, pressure term " << l[3]
          << " s); the state is written as the last frame and checkpoint. Try a smaller time step (time.cfl, "
             "time.force_factor, time.pressure_factor), time.position_update = \"euler\", or a finer spacing";
      save_state();
      throw DivergenceError(msg.str());
    }
    const Real remaining = target - sim.time();
    const Real nsteps = std::ceil(remaining / dt_stable - 1e-9);
    const Real dt = c.fixed_step > 0.0 ? std::min(c.fixed_step, remaining) : remaining / std::max<Real>(1.0, nsteps);
    good_x = sim.particles().x;
    good_v = sim.particles().v;
    good_p = sim.particles().p;
    good_id = sim.particles().id;
    good_t = sim.time();
    good_step = sim.steps();
    StepReport r;
    try {
      r = sim.advance(dt);
    } catch (const DivergenceError& e) {
      write_last_good_state();
      throw DivergenceError(std::string(e.what()) + "; the last good state (step " + std::to_string(good_step) +
                            ") is written as the last frame and checkpoint");
    }
    if (sim.steps() == first_step + 1) sum.initial_volume = fluid_volume(sim.particles());  // first summation density
    iter_total += r.iterations;
    sum.amg_setups += r.setups;
    sum.wall_contacts += r.wall_contacts;
    sum.max_iterations = std::max(sum.max_iterations, r.iterations);
    viscous_total += r.viscous_iterations;
    sum.max_viscous_iterations = std::max(sum.max_viscous_iterations, r.viscous_iterations);
    if (!r.converged || !r.viscous_converged || !r.picard_converged) {
      ++sum.failed_solves;
      if (++failed_in_row >= c.max_failed_solves) {
        write_last_good_state();
        // The implicit viscous solve and its Picard iterations count like the pressure
        // solve; the message names the one that failed.
        std::ostringstream msg;
        if (r.converged && r.viscous_converged) {
          msg << "the Picard iterations of the viscosity missed viscosity.picard_tolerance " << failed_in_row
              << " steps in a row (step " << sim.steps() << ", t = " << sim.time() << " s, relative change "
              << r.picard_change << " after " << r.picard_iterations
              << " iterations); the state before that step is written as the last frame and checkpoint. "
                 "Try a larger viscosity.max_picard_iterations or a smaller time step";
          throw DivergenceError(msg.str());
        }
        const bool pressure = !r.converged;
        msg << "the " << (pressure ? "pressure" : "implicit viscous") << " solve missed its tolerance "
            << failed_in_row << " steps in a row (step " << sim.steps() << ", t = " << sim.time() << " s, residual "
            << (pressure ? r.residual : r.viscous_residual) << " after "
            << (pressure ? r.iterations : r.viscous_iterations)
            << " iterations); the state before that step is written as the last frame and checkpoint. "
               "Try a larger pressure.max_iterations or a smaller time step";
        throw DivergenceError(msg.str());
      }
    } else {
      failed_in_row = 0;
    }
    // Every fluid particle must stay inside its container.
    const auto& p = sim.particles();
    const Real tol = 0.5 * c.scheme.dx;
    // The container at this time, with one cos and sin for all particles.
    const auto inside = c.scene.container.test_at(sim.time());
    // The fluid particles beyond a wall line, and the first one outside by more than half a
    // spacing of slack across a wall line, if any: that one counts as lost.
    const auto np = static_cast<std::int64_t>(p.size());
    const ContainerCheck check = check_container(p, inside, tol);
    const auto lost = static_cast<std::int64_t>(check.first_lost);
    const auto crossings = static_cast<std::int64_t>(check.crossings);
    sum.wall_crossings += crossings;
    sum.max_wall_crossings = std::max(sum.max_wall_crossings, crossings);
    if (lost < np) {
      const auto i = static_cast<std::size_t>(lost);
      std::ostringstream msg;
      msg << "fluid particle " << p.id[i] << " left the container at step " << sim.steps() << ", t = " << sim.time()
          << " s, at x = (" << p.x[i].x() << ", " << p.x[i].y() << "); the state before that step is written as "
          << "the last frame and checkpoint";
      write_last_good_state();
      throw DivergenceError(msg.str());
    }

    if (opt.on_step) opt.on_step(sim, c);
    Real area = -1.0;  // not measured at this step
    // A diagnostics column: measured only for a run that writes diagnostics.csv.
    if (files && contour_k > 0 && (sim.steps() == 1 || sim.steps() % contour_k == 0 || sim.time() >= end - eps)) {
      area = contour.measure(sim.particles(), c.scheme.rho0, c.scheme.periodic);
      if (!(sum.initial_contour_area > 0.0)) sum.initial_contour_area = area;
      sum.final_contour_area = area;
    }
    if (files) {
      const auto d = measure(sim.particles());
      std::ostringstream row;
      row.precision(10);
      row << sim.steps() << ',' << sim.time() << ',' << turn_angle(c.turn, sim.time()) << ',' << r.dt << ','
           << r.iterations << ',' << r.residual << ',' << (r.converged ? 1 : 0) << ',' << d.ke << ',' << d.vmax << ','
           << d.pmin << ',' << d.pmax << ',' << d.volume << ',';
      // An empty cell between measures: pandas reads it as NaN (dropna() keeps the measures).
      if (area >= 0.0) row << area;
      row << ',' << r.free_surface << ',' << r.wall_contacts << ',' << crossings << ','
           << r.viscous_iterations << ',' << r.viscous_residual << ',' << r.picard_iterations << ','
           << r.picard_change << ',' << r.surface_contacts << ',' << r.pressure_passes << ','
           << seconds_since(t_start) << ',' << r.residual_evaluations;
      diag.line(row.str());
    }
    const bool at_frame = sim.time() >= next_frame - eps;
    if (at_frame) {
      while (static_cast<Real>(frame_k) * c.output.frame_interval <= sim.time() + eps) ++frame_k;
      next_frame = static_cast<Real>(frame_k) * c.output.frame_interval;
    }
    bool at_picture = false;
    std::string picture_name;
    if (next_picture < c.output.picture_times.size() && sim.time() >= c.output.picture_times[next_picture] - eps) {
      at_picture = true;
      picture_name = c.output.picture_names[next_picture++];
    }
    if (at_frame || at_picture) save_frame();
    if (files && at_picture && c.output.pictures) {
      const auto t0 = Clock::now();
      std::ostringstream title;
      title << c.name << ": t = " << std::fixed << std::setprecision(3) << sim.time() << " s";
      if (c.turn.kind == MotionLaw::Kind::rotation)
        title << ", alpha = " << std::setprecision(0) << turn_angle(c.turn, sim.time()) * 180.0 / pi << " deg";
      const PictureField field = c.output.picture_field;
      if (field != PictureField::viscosity)
        write_picture(opt.out_dir / "pictures" / (picture_name + ".png"), sim, c, c.output.picture_width, title.str());
      if (field != PictureField::speed)
        write_picture(opt.out_dir / "pictures" / (picture_name + "-viscosity.png"), sim, c, c.output.picture_width,
                      title.str(), true);
      output_s += seconds_since(t0);
    }
    if (opt.stop_requested && opt.stop_requested()) {
      save_state();
      sum.stopped = true;
      break;
    }
    if (opt.max_steps > 0 && sim.steps() - first_step >= opt.max_steps) {
      save_state();
      break;
    }
    if (opt.progress && (seconds_since(last_progress) > 0.5 || sim.time() >= end - eps)) {
      last_progress = Clock::now();
      const double el = seconds_since(t_start);
      const double rate =
          static_cast<double>(sim.steps() - first_step) * static_cast<double>(sum.particles) / std::max(el, 1e-9);
      const double left = el / std::max<double>(sim.time() - first_time, 1e-12) * (end - sim.time());
      std::fprintf(stderr, "\r  t = %.4f s  alpha = %6.1f deg  step %lld  iter %3d  %.3g particle-steps/s  left %s   ",
                   sim.time(), turn_angle(c.turn, sim.time()) * 180.0 / pi, static_cast<long long>(sim.steps()),
                   r.iterations, rate, format_duration(left).c_str());
    }
  }
  if (opt.progress) std::fprintf(stderr, "\n");
  // The final state is always a frame, with a checkpoint.
  if (!sum.stopped) save_state();
  sum.steps = sim.steps() - first_step;
  sum.end_time = sim.time();
  sum.wall_seconds = seconds_since(t_start);
  sum.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  sum.output_seconds = output_s;
  sum.stages = sim.stage_times();
  sum.particle_steps_per_second =
      static_cast<double>(sum.steps) * static_cast<double>(sum.particles) / std::max(sum.wall_seconds, 1e-9);
  sum.mean_iterations = sum.steps ? static_cast<double>(iter_total) / static_cast<double>(sum.steps) : 0.0;
  sum.mean_viscous_iterations = sum.steps ? static_cast<double>(viscous_total) / static_cast<double>(sum.steps) : 0.0;
  sum.final_volume = fluid_volume(sim.particles());
  return sum;
}

}  // namespace

RunSummary run_case(const CaseSetup& c, const io::Parameters& params, const RunOptions& opt) {
  return run_case_with(c, c.scene.particles, params, opt);
}

RunSummary run_case(CaseSetup&& c, const io::Parameters& params, const RunOptions& opt) {
  Particles<2> particles = std::move(c.scene.particles);
  c.scene.particles = Particles<2>{};
  particles.shrink_to_fit();
  return run_case_with(c, std::move(particles), params, opt);
}

}  // namespace isph
