#include "isph/reproduce/reproduce.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/io/atomic_file.hpp"
#include "isph/render/gif.hpp"
#include "isph/render/picture.hpp"
#include "isph/run/runner.hpp"

namespace isph::reproduce {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int moments_per_turn = 8;  // alpha = k pi/4, k = 1..8

/// The fluid and the boundary at one alpha, kept for the pictures.
struct Snapshot {
  Real t = 0, omega_z = 0;
  FluidState fluid;
  std::vector<Vec2> boundary_lab;  ///< dummy particles (the wall lines are drawn as outlines)
};

Vec2 perp(const Vec2& x) { return {-x.y(), x.x()}; }

Snapshot take_snapshot(const Simulation<2>& sim, const CaseSetup& c, bool rotating, Real alpha) {
  Snapshot s;
  s.t = sim.time();
  const Real th = c.turn.angle(s.t);
  s.omega_z = c.turn.angular_velocity(s.t);
  s.fluid.alpha = alpha;
  s.fluid.lab_angle = th;
  const auto& p = sim.particles();
  // In id order: the simulation renumbers its particles now and then
  // (Simulation::reorder_particles); the snapshot's lists stay in one order.
  for (const std::size_t i : p.by_id()) {
    if (p.kind[i] == Kind::dummy) s.boundary_lab.push_back(rotating ? rotate(p.x[i], th) : p.x[i]);
    if (p.kind[i] != Kind::fluid) continue;
    if (rotating) {
      // Solved in the frame turning with the tank: positions are the tank frame's.
      const Vec2 xl = rotate(p.x[i], th);
      s.fluid.x_tank.push_back(p.x[i]);
      s.fluid.x_lab.push_back(xl);
      s.fluid.v_rel.push_back(p.v[i]);
      s.fluid.v_lab.push_back(rotate(p.v[i], th) + s.omega_z * perp(xl));
    } else {
      s.fluid.x_lab.push_back(p.x[i]);
      s.fluid.x_tank.push_back(rotate(p.x[i], -th));
      s.fluid.v_lab.push_back(p.v[i]);
      s.fluid.v_rel.push_back(rotate(p.v[i] - s.omega_z * perp(p.x[i]), -th));
    }
    s.fluid.p.push_back(p.p[i]);
    s.fluid.surface.push_back(p.free_surface[i]);
  }
  return s;
}

// ---------------------------------------------------------------------------
// Pictures

enum class Field { speed, pressure };

std::vector<io::Polyline> outlines(const TankShape& tank, Real lab_angle) {
  auto e = [](Real a) { return Vec2(std::cos(a), std::sin(a)); };
  io::Polyline circle;
  circle.closed = true;
  circle.width_px = 1.5;
  for (int k = 0; k < 360; ++k) {
    const Vec2 q = tank.barrel_radius * e(2.0 * pi * k / 360.0);
    circle.points.push_back({q.x(), q.y()});
  }
  io::Polyline t;
  t.width_px = 1.5;
  const Real th1 = tank.start_angle - 0.5 * tank.opening_angle, th2 = tank.start_angle + 0.5 * tank.opening_angle;
  const Real rb = tank.bottom_radius(), R = tank.barrel_radius;
  auto add = [&](const Vec2& q) {
    const Vec2 l = rotate(q, lab_angle);
    t.points.push_back({l.x(), l.y()});
  };
  add(R * e(th2));
  for (int k = 0; k <= 60; ++k) add(rb * e(th2 + (th1 - th2) * k / 60.0));
  add(R * e(th1));
  return {circle, t};
}

/// The lab-frame box around the tank at lab_angle, with room for its dummy layers.
std::array<double, 4> tank_box(const TankShape& tank, Real lab_angle, Real margin) {
  std::array<double, 4> b{1e300, -1e300, 1e300, -1e300};
  const Real th1 = tank.start_angle - 0.5 * tank.opening_angle;
  for (int k = 0; k <= 40; ++k) {
    for (const Real r : {tank.bottom_radius(), tank.barrel_radius}) {
      const Real a = th1 + tank.opening_angle * k / 40.0 + lab_angle;
      b[0] = std::min(b[0], r * std::cos(a));
      b[1] = std::max(b[1], r * std::cos(a));
      b[2] = std::min(b[2], r * std::sin(a));
      b[3] = std::max(b[3], r * std::sin(a));
    }
  }
  return {b[0] - margin, b[1] + margin, b[2] - margin, b[3] + margin};
}

io::PictureSpec picture(const Snapshot& s, const TankShape& tank, Field field, const std::array<double, 4>& bounds,
                        const std::string& title, Real omega, Real dx, int width, bool arrows) {
  io::PictureSpec spec;
  spec.width_px = width;
  // Height from the box's aspect, plus room for the title and the axis labels.
  const double aspect = (bounds[3] - bounds[2]) / (bounds[1] - bounds[0]);
  spec.height_px = static_cast<int>(width * std::clamp(0.15 + 0.8 * aspect, 0.4, 0.95));
  spec.bounds = bounds;
  spec.title = title;
  spec.particle_radius = 0.5 * dx;
  if (field == Field::speed) {
    spec.colorbar_label = "speed [m/s]";
    // One range for all pictures of a speed: up to 1.25 times the tank's speed at the barrel.
    spec.vmin = 0.0;
    spec.vmax = 1.25 * omega * tank.barrel_radius;
  } else {
    spec.colorbar_label = "pressure [Pa]";
    spec.vmin = spec.vmax = 0.0;  // equal: the range of the values
  }
  for (const auto& q : s.boundary_lab) {
    spec.points.push_back({q.x(), q.y()});
    spec.values.push_back(0.0);
    spec.marks.push_back(io::Mark::grey);
  }
  const auto& f = s.fluid;
  for (std::size_t i = 0; i < f.x_lab.size(); ++i) {
    spec.points.push_back({f.x_lab[i].x(), f.x_lab[i].y()});
    spec.values.push_back(field == Field::speed ? f.v_lab[i].norm() : f.p[i]);
    spec.marks.push_back(f.surface[i] ? io::Mark::outlined : io::Mark::coloured);
  }
  spec.outlines = outlines(tank, f.lab_angle);
  if (arrows) {
    // One arrow per cell of 3 spacings (at least 3 mm), from the first particle in it;
    // the tank's speed at the barrel draws 0.9 cells long.
    const Real cell = std::max<Real>(3.0 * dx, 0.003);
    std::map<std::pair<long, long>, std::size_t> first;
    for (std::size_t i = 0; i < f.x_lab.size(); ++i)
      first.try_emplace({std::lround(std::floor(f.x_lab[i].x() / cell)), std::lround(std::floor(f.x_lab[i].y() / cell))}, i);
    for (const auto& [key, i] : first) spec.arrows.push_back({{f.x_lab[i].x(), f.x_lab[i].y()}, {f.v_lab[i].x(), f.v_lab[i].y()}});
    spec.arrow_scale = 0.9 * cell / (omega * tank.barrel_radius);
  }
  return spec;
}

std::string fmt(double v, int digits = 3) {
  std::ostringstream o;
  o << std::setprecision(digits) << std::fixed << v;
  return o.str();
}
std::string fmt_g(double v, int digits = 4) {
  std::ostringstream o;
  o << std::setprecision(digits) << v;
  return o.str();
}
std::string deg(Real rad) { return fmt(rad * 180.0 / pi, 1); }
std::string alpha_name(int k) {
  static const char* names[] = {"", "pi/4", "pi/2", "3pi/4", "pi", "5pi/4", "3pi/2", "7pi/4", "2pi"};
  return names[k];
}
std::string omega_str(Real w) { return fmt(w, 1); }

// ---------------------------------------------------------------------------
// One run

struct RunOutput {
  RunRecord record;
  std::vector<std::optional<Snapshot>> snapshots;  ///< index k = 1..8
};

RunOutput run_one(const PaperRun& r, const Options& opt, std::size_t index, std::size_t count, bool step_progress) {
  std::vector<std::string> sets = {
      "revolving_tank.angular_velocity=" + fmt_g(r.omega, 17),
      std::string("revolving_tank.frame=") + (r.rotating ? "rotating" : "inertial"),
      std::string("revolving_tank.centrifugal=") + (r.centrifugal ? "true" : "false"),
      "revolving_tank.turns=" + fmt_g(opt.turns, 17),
      "output.pictures=false",
  };
  if (opt.coarse) sets.push_back("discretisation.spacing=" + fmt_g(coarse_spacing, 17));
  sets.insert(sets.end(), opt.overrides.begin(), opt.overrides.end());
  const auto params = load_case("revolving-tank", sets);
  const auto setup = build_case(params);
  TankShape tank;
  tank.barrel_radius = params.real("revolving_tank.barrel_radius");
  tank.tank_depth = params.real("revolving_tank.tank_depth");
  tank.opening_angle = params.real("revolving_tank.opening_angle");
  tank.start_angle = params.real("revolving_tank.start_angle");
  const bool clockwise = setup.turn.omega < 0.0;
  const Real dx = setup.scheme.dx;

  RunOutput out;
  out.record.run = r;
  out.record.dx = dx;
  out.snapshots.resize(moments_per_turn + 1);
  const Real T = setup.end_time;
  const Real eps = 1e-9 * std::max<Real>(T, 1.0);
  std::size_t next_moment = 0;
  std::optional<io::GifAnimation> gif;
  int next_frame = 0;
  const bool animate = opt.animations && !opt.out_dir.empty();
  if (animate) {
    const int w = opt.animation_width;
    gif.emplace(w, static_cast<int>(w * 0.95), 10);
  }
  const Real view = tank.barrel_radius + 5.0 * dx;
  double sum_speed = 0, sum_rel = 0, sum_tq = 0, sum_pw = 0, sum_tq2 = 0, sum_dt = 0;
  RunOptions ro;
  ro.progress = step_progress;
  ro.on_step = [&](const Simulation<2>& sim, const CaseSetup& c) {
    const Real t = sim.time();
    const Real dt = sim.last_report().dt;
    const Real wz = c.turn.angular_velocity(t);
    const auto& p = sim.particles();
    double sv = 0, sr = 0;
    std::size_t nf = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != Kind::fluid) continue;
      const Vec2 rigid = wz * perp(p.x[i]);
      // Inertial frame: v is the lab velocity; turning frame: v is relative to the tank.
      sv += (r.rotating ? Vec2(p.v[i] + rigid) : p.v[i]).norm();
      sr += (r.rotating ? p.v[i] : Vec2(p.v[i] - rigid)).norm();
      ++nf;
    }
    sum_speed += dt * sv / static_cast<double>(nf);
    sum_rel += dt * sr / static_cast<double>(nf);
    const auto load = sim.load_on_body(geometry::tank_body, Vec2::Zero());
    LoadSample ls;
    ls.t = t;
    ls.alpha = turn_angle(c.turn, t);
    ls.torque = -load.torque;  // what the motor gives; the fluid's torque on the tank is load.torque
    ls.power = ls.torque * wz;
    out.record.loads.push_back(ls);
    sum_tq += dt * ls.torque;
    sum_tq2 += dt * ls.torque * ls.torque;
    sum_pw += dt * ls.power;
    sum_dt += dt;
    while (next_moment < std::min<std::size_t>(moments_per_turn, c.output.picture_times.size()) &&
           t >= c.output.picture_times[next_moment] - eps) {
      const int k = static_cast<int>(next_moment) + 1;
      out.snapshots[static_cast<std::size_t>(k)] = take_snapshot(sim, c, r.rotating, k * pi / 4.0);
      ++next_moment;
    }
    if (gif && t >= T * next_frame / opt.animation_frames - eps) {
      while (t >= T * next_frame / opt.animation_frames - eps) ++next_frame;
      const Snapshot s = take_snapshot(sim, c, r.rotating, turn_angle(c.turn, t));
      std::ostringstream title;
      title << r.name << ": alpha = " << std::lround(turn_angle(c.turn, t) * 180.0 / pi) << " deg";
      gif->add(io::render(picture(s, tank, Field::speed, {-view, view, -view, view}, title.str(), r.omega, dx,
                                  opt.animation_width, false)));
    }
  };
  const auto sum = run_case(setup, params, ro);
  auto& rec = out.record;
  rec.particles = sum.particles;
  rec.fluid = sum.fluid;
  rec.steps = sum.steps;
  rec.wall_seconds = sum.wall_seconds;
  rec.mean_iterations = sum.mean_iterations;
  if (sum_dt > 0) {
    rec.mean_speed = sum_speed / sum_dt;
    rec.mean_relative_speed = sum_rel / sum_dt;
    rec.mean_torque = sum_tq / sum_dt;
    rec.mean_power = sum_pw / sum_dt;
    rec.rms_torque = std::sqrt(sum_tq2 / sum_dt);
  }
  for (int k = 1; k <= moments_per_turn; ++k) {
    const auto& s = out.snapshots[static_cast<std::size_t>(k)];
    if (s) rec.moments.push_back(measure_moment(tank, s->fluid, clockwise, dx));
  }
  if (opt.progress)
    std::fprintf(stderr, "isph reproduce: run %zu/%zu %s: %zu particles (%zu fluid), %lld steps, %.1f s\n", index + 1,
                 count, r.name.c_str(), rec.particles, rec.fluid, static_cast<long long>(rec.steps), rec.wall_seconds);
  if (animate) {
    gif->write(opt.out_dir / "animations" / (r.name + ".gif"));
  }
  return out;
}

void check_overrides(const std::vector<std::string>& overrides) {
  static const char* fixed[] = {"revolving_tank.angular_velocity", "revolving_tank.frame", "revolving_tank.centrifugal",
                                "revolving_tank.turns", "case.geometry"};
  for (const auto& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    for (const char* f : fixed) {
      std::string k = key;
      while (!k.empty() && k.back() == ' ') k.pop_back();
      if (k == f)
        throw InputError("--set " + o + ": isph reproduce sets '" + f +
                         "' itself for each of its seven runs (omega = 0.5, 1.5, 2.5 rad/s, inertial and turning "
                         "frame, with and without the centrifugal force, one turn); every other setting may be set");
    }
  }
}

// ---------------------------------------------------------------------------
// Statements

struct Stats {
  Real max_tilt = 0, max_curv = 0, max_bow = 0, mean_tip = 0, max_gap = 0;
  Real mean_tilt = 0, mean_curv = 0;  ///< means of |tilt| and |curvature| over the alpha with a valid fit
  std::string gap_where;
};

Stats stats(const RunRecord& r) {
  Stats s;
  int tips = 0, fits = 0;
  for (const auto& m : r.moments) {
    if (m.surface.valid) {
      s.mean_tilt += std::abs(m.surface.tilt);
      s.mean_curv += std::abs(m.surface.curvature);
      ++fits;
      s.max_tilt = std::max(s.max_tilt, std::abs(m.surface.tilt));
      s.max_curv = std::max(s.max_curv, std::abs(m.surface.curvature));
      s.max_bow = std::max(s.max_bow, std::abs(m.surface.bow));
    }
    if (m.tip_points) {
      s.mean_tip += m.barrel_tip;
      ++tips;
    }
    for (const auto& g : m.gaps)
      if (g.largest > s.max_gap) {
        s.max_gap = g.largest;
        s.gap_where = g.wall + " at alpha = " + deg(m.alpha) + " deg";
      }
  }
  if (tips) s.mean_tip /= tips;
  if (fits) {
    s.mean_tilt /= fits;
    s.mean_curv /= fits;
  }
  return s;
}

std::string mm(Real v) { return fmt(1000.0 * v, 2) + " mm"; }

/// The barrel-tip measure at each of the eight moments of a run, "-" where none was taken.
std::string tips_per_alpha(const RunRecord& r) {
  std::string out;
  for (int k = 1; k <= moments_per_turn; ++k) {
    const MomentMetrics* m = r.at(k);
    out += (k > 1 ? ", " : "") + (m && m->tip_points ? mm(m->barrel_tip) : std::string("-"));
  }
  return out;
}

/// Where the notes' explanations are written out, with what was found at dx = 1 mm.
const std::string see_docs = "(docs/reproduction.md, \"Statements that do not hold\")";

/// The paper's Reynolds number rho0 omega R D / mu (R the barrel's radius, D the tank's depth).
Real reynolds(const Result& res, Real omega) {
  return res.density * omega * res.tank.barrel_radius * res.tank.tank_depth / res.viscosity;
}

/// Mean barrel-tip measure over alpha = pi/4 ... pi, where the tank stands above the barrel's centre.
Real mean_tip_above(const RunRecord& r) {
  Real sum = 0;
  int n = 0;
  for (int k = 1; k <= moments_per_turn / 2; ++k) {
    const MomentMetrics* m = r.at(k);
    if (m && m->tip_points) {
      sum += m->barrel_tip;
      ++n;
    }
  }
  return n ? sum / n : 0.0;
}

/// The centrifugal bow of a surface at rest in the turning frame, omega^2 S^2 / (8 g), over
/// the span S of the surface fitted at pi/2 in the run without the centrifugal force.
Real centrifugal_bow(const Result& res, Real omega) {
  const MomentMetrics* m = res.run("rotating-" + fmt(omega, 1) + "-no-centrifugal").at(2);
  const Real span = m && m->surface.valid ? m->surface.u_max - m->surface.u_min : 0.0;
  return omega * omega * span * span / (8.0 * res.gravity);
}

/// Why the 0.5 rad/s surface may miss "almost horizontal": the fit's points at the moment
/// of the largest |tilt|, and the free-surface particles near the barrel then.
std::string flat_surface_note(const RunRecord& r) {
  const MomentMetrics* worst = nullptr;
  for (const auto& m : r.moments)
    if (m.surface.valid && (!worst || std::abs(m.surface.tilt) > std::abs(worst->surface.tilt))) worst = &m;
  std::string out =
      "The fit takes the free-surface particles more than 2 dx from the walls; fluid that the stationary barrel drags "
      "up along itself can enter it";
  if (worst)
    out += " (at alpha = " + deg(worst->alpha) + " deg, the largest |tilt|: " + std::to_string(worst->surface.points) +
           " points in the fit, " + std::to_string(worst->tip_points) + " free-surface particles within 3 dx of the barrel)";
  return out + ". " + see_docs;
}

std::vector<Statement> statements(const Result& res) {
  std::vector<Statement> out;
  const Real dx = res.dx;
  const auto& a = res.run("inertial-0.5");
  const auto& b = res.run("inertial-1.5");
  const auto& c = res.run("inertial-2.5");
  const Stats sa = stats(a), sb = stats(b), sc = stats(c);
  const RunRecord* runs[] = {&a, &b, &c};
  auto need = [](const MomentMetrics* m) -> const MomentMetrics& {
    if (!m) throw std::runtime_error("a run did not reach alpha = pi/2 or 3pi/2");
    return *m;
  };

  out.push_back({"Figs. 5, 6", "At 0.5 rad/s the free surface stays almost a horizontal line.",
                 "largest |tilt| over the eight alpha " + deg(sa.max_tilt) + " deg (limit 5 deg), largest |bow| " +
                     mm(sa.max_bow) + " (limit 2 mm)",
                 sa.max_tilt <= 5.0 * pi / 180.0 && sa.max_bow <= 0.002, flat_surface_note(a)});
  out.push_back({"Figs. 5, 6", "At 2.5 rad/s the free surface curves (pushed by the tank, sheared by the barrel).",
                 "mean over the eight alpha of |tilt| " + deg(sc.mean_tilt) + " deg against " + deg(sa.mean_tilt) +
                     " deg at 0.5, of |curvature| " + fmt(sc.mean_curv, 2) + " 1/m against " + fmt(sa.mean_curv, 2) +
                     " 1/m (largest: " + deg(sc.max_tilt) + " against " + deg(sa.max_tilt) + " deg, " + fmt(sc.max_curv, 2) +
                     " against " + fmt(sa.max_curv, 2) + " 1/m; largest |bow| " + mm(sc.max_bow) + " against " +
                     mm(sa.max_bow) + ")",
                 sc.mean_tilt > sa.mean_tilt && sc.mean_curv > sa.mean_curv, ""});
  out.push_back({"Figs. 5, 6", "At 2.5 rad/s a small convex tip forms on the barrel side.",
                 "mean height of the free-surface particles within 3 dx of the barrel above the fitted surface, over the "
                 "eight alpha: " + mm(sc.mean_tip) + " at 2.5 against " + mm(sa.mean_tip) + " at 0.5; per alpha (pi/4 "
                 "... 2pi) at 2.5: " + tips_per_alpha(c) + "; at 0.5: " + tips_per_alpha(a),
                 sc.mean_tip > 0.0 && sc.mean_tip > sa.mean_tip,
                 "The mean mixes the moments with the tank above the barrel's centre (alpha = pi/4 ... pi, where the "
                 "measure is the tip the paper means) with those below it, where the barrel is the tank's floor; over "
                 "pi/4 ... pi alone: " + mm(mean_tip_above(c)) + " at 2.5 against " + mm(mean_tip_above(a)) +
                     " at 0.5. " + see_docs});
  out.push_back({"Figs. 5, 6", "At 2.5 rad/s a clearance appears between the fluid and a wall.",
                 "largest distance from a submerged wall sample to the fluid: " + mm(sc.max_gap) + " (" + sc.gap_where +
                     ") at 2.5 against " + mm(sa.max_gap) + " at 0.5; a clearance = more than 2 dx = " + mm(2 * dx),
                 sc.max_gap > 2.0 * dx && sc.max_gap > sa.max_gap,
                 "The measure counts only wall below the fitted free surface; a clearance above it (fluid lifted off "
                 "a wall it leaves) is not counted: see the pictures. " + see_docs});
  {
    std::string m;
    bool holds = true;
    for (int k : {2, 6}) {
      const Real v0 = need(a.at(k)).mean_speed, v1 = need(b.at(k)).mean_speed, v2 = need(c.at(k)).mean_speed;
      m += "alpha = " + alpha_name(k) + ": " + fmt(v0) + ", " + fmt(v1) + ", " + fmt(v2) + " m/s; ";
      holds = holds && v0 < v1 && v1 < v2;
    }
    m += "turn mean: " + fmt(a.mean_speed) + ", " + fmt(b.mean_speed) + ", " + fmt(c.mean_speed) + " m/s (omega = 0.5, 1.5, 2.5)";
    holds = holds && a.mean_speed < b.mean_speed && b.mean_speed < c.mean_speed;
    out.push_back({"Figs. 7, 8", "The average velocity grows with omega.", m, holds, ""});
  }
  {
    std::string m = "at alpha = 3pi/2, mean speed in the right third / in the bottom zone: ";
    bool holds = true;
    Real last = 0;
    for (const RunRecord* r : runs) {
      const auto& mo = need(r->at(6));
      const Real ratio = mo.mean_speed_bottom > 0 ? mo.mean_speed_right / mo.mean_speed_bottom : 0.0;
      m += fmt(mo.mean_speed_right) + " / " + fmt(mo.mean_speed_bottom) + " m/s = " + fmt(ratio, 2) + " at " +
           omega_str(r->run.omega) + "; ";
      holds = holds && ratio > 1.0 && ratio > last;
      last = ratio;
    }
    out.push_back({"Figs. 7, 8",
                   "At 3pi/2 the particles at the bottom (sheared by the barrel) are slow, those near the right side wall "
                   "faster, the more so at higher omega.",
                   m, holds,
                   "At Re = rho0 omega R D / mu = " + fmt(reynolds(res, a.run.omega), 1) + " to " +
                       fmt(reynolds(res, c.run.omega), 1) +
                       " (R the barrel's radius, D the tank's depth) the flow is close to Stokes flow, whose velocity "
                       "field scales with omega as a whole, so the ratio need not grow. " + see_docs});
  }
  const Real s05 = res.centrifugal_shift(0.5, 2), s25 = res.centrifugal_shift(2.5, 2);
  out.push_back({"Fig. 9", "At the top (alpha = pi/2) the centrifugal force visibly changes the particles at 2.5 rad/s.",
                 "centroid shift with against without centrifugal force at pi/2: " + mm(s25) + " = " + fmt(s25 / dx, 2) +
                     " dx (visible = at least half a spacing)",
                 s25 >= 0.5 * dx,
                 "For fluid at rest in the turning frame the free surface follows g y - omega^2 r^2/2 = const, which "
                 "bows it across the fitted surface's span S by omega^2 S^2/(8 g) = " + mm(centrifugal_bow(res, 2.5)) +
                     " at 2.5 rad/s; at the barrel omega^2 R is " +
                     fmt(100.0 * 2.5 * 2.5 * res.tank.barrel_radius / res.gravity, 1) + " % of g. " + see_docs});
  out.push_back({"Fig. 9", "... and negligibly at 0.5 rad/s.",
                 "centroid shift at pi/2: " + mm(s05) + " = " + fmt(s05 / dx, 2) + " dx (negligible = below half a spacing)",
                 s05 < 0.5 * dx, ""});
  {
    std::string m;
    bool widen = true, wider = true;
    for (int k : {2, 6}) {
      m += "range at " + alpha_name(k) + ": ";
      Real last = -1;
      for (const RunRecord* r : runs) {
        const auto& mo = need(r->at(k));
        const Real range = mo.p_max - mo.p_min;
        m += fmt(range, 0) + " Pa (" + omega_str(r->run.omega) + ") ";
        widen = widen && range > last;
        last = range;
      }
      m += "; ";
    }
    for (const RunRecord* r : runs)
      wider = wider && need(r->at(6)).p_max - need(r->at(6)).p_min > need(r->at(2)).p_max - need(r->at(2)).p_min;
    out.push_back({"Figs. 10, 11", "The pressure range widens with omega.", m, widen, ""});
    const Real rho_g = res.density * res.gravity;
    const Real h2 = need(a.at(2)).fluid_extent, h6 = need(a.at(6)).fluid_extent;
    out.push_back({"Figs. 10, 11", "The pressure range is wider at 3pi/2 than at pi/2.", m, wider,
                   "The range is mostly hydrostatic: at 0.5 rad/s the fluid reaches " + mm(h2) +
                       " above the lower arc at pi/2 (rho0 g h = " + fmt(rho_g * h2, 0) + " Pa) and " + mm(h6) +
                       " at 3pi/2 (" + fmt(rho_g * h6, 0) + " Pa); the dynamic pressure does not make up the "
                       "difference. " + see_docs});
  }
  {
    const auto& z = need(a.at(2)).p_max_zone;
    out.push_back({"Figs. 10, 11", "At pi/2 and 0.5 rad/s the largest pressure is in the left zone (pushed by the left side wall).",
                   "largest smoothed pressure at across = " + fmt(z.across, 2) + ", height = " + fmt(z.height, 2) + ": " +
                       z.zone + " (left zone = across < 1/3)",
                   z.across < 1.0 / 3.0, ""});
  }
  {
    const auto& z = need(a.at(6)).p_max_zone;
    out.push_back({"Figs. 10, 11", "At 3pi/2 and 0.5 rad/s the largest pressure is at the bottom.",
                   "across = " + fmt(z.across, 2) + ", height = " + fmt(z.height, 2) + ": " + z.zone, z.zone == "bottom", ""});
  }
  {
    const auto& z = need(c.at(6)).p_max_zone;
    const auto& z0 = need(a.at(6)).p_max_zone;
    const Real sag = res.tank.barrel_radius * (1.0 - std::cos(0.5 * res.tank.opening_angle));
    out.push_back({"Figs. 10, 11", "At 3pi/2 and 2.5 rad/s the largest pressure is in the lower right corner.",
                   "across = " + fmt(z.across, 2) + ", height = " + fmt(z.height, 2) + ": " + z.zone +
                       " (at 0.5: across = " + fmt(z0.across, 2) + ")",
                   z.zone == "lower right corner",
                   std::string(z.across > z0.across ? "The place moves toward the right wall as omega grows"
                                                    : "The place does not move toward the right wall") +
                       " (across " + fmt(z0.across, 2) + " -> " + fmt(z.across, 2) +
                       "), and not into the corner: the barrel arc's middle lies lower than its ends "
                       "by R (1 - cos(opening/2)) = " + mm(sag) + " (rho0 g times it: " +
                       fmt(res.density * res.gravity * sag, 0) +
                       " Pa), against the pressure the pushing wall builds in a layer a few particles thick, which a "
                       "coarse spacing resolves poorly. " + see_docs});
  }
  for (auto& st : out)
    if (st.holds) st.note.clear();
  return out;
}

// ---------------------------------------------------------------------------
// Files

std::string json_escape(const std::string& s) {
  std::string o;
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '\n') {
      o += "\\n";
      continue;
    }
    o += ch;
  }
  return o;
}
std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}
std::string jstr(const std::string& s) { return "\"" + json_escape(s) + "\""; }

}  // namespace

// Methods, shared by report.md and metrics.json.
namespace {
const std::map<std::string, std::string>& methods() {
  static const std::map<std::string, std::string> m = {
      {"free_surface",
       "Least-squares fit y = a (x - x_mid)^2 + b (x - x_mid) + c to the fluid particles the scheme flags as free "
       "surface (summation density below 95 % of rho0, Eq. 8), in lab-oriented coordinates (the tank's frame turned "
       "back by the turn angle, so x is horizontal), leaving out particles closer than 2 dx to any of the tank's four "
       "wall lines; x_mid is the middle of their x range. tilt = atan(b), the angle of the slope at the middle against "
       "the horizontal (counter-clockwise positive); curvature = 2a / (1 + b^2)^1.5 [1/m] (positive: bowed down); "
       "bow = a (half span)^2, how far the parabola leaves its chord at the middle [m]."},
      {"barrel_tip",
       "Mean height above the fitted surface of the free-surface particles within 3 dx of the barrel arc [m]; positive "
       "means a convex tip on the barrel side."},
      {"mean_speed",
       "Mean over the fluid particles of |v| in the lab (inertial) frame at each alpha; the turn mean is its time "
       "average over the run, sampled every step. The relative speed uses v - omega x r (relative to the tank)."},
      {"pressure",
       "p_min, p_max: smallest and largest particle pressure of the fluid; range = p_max - p_min. The place of the "
       "largest pressure is that of the largest smoothed pressure (mean over the fluid particles within 2.5 dx), so "
       "that one particle's noise does not pick it. It is classified in the tank as the picture shows it: across = "
       "fraction of the opening angle from the picture-left side wall (0) to the picture-right one (1); height = "
       "distance from the lower arc (the tank bottom when the tank is above the barrel's centre, the barrel when "
       "below) as a fraction of the fluid's largest distance from it. across < 1/3 left, > 2/3 right, else middle; "
       "height < 1/3 lower. Lower: lower left corner / bottom / lower right corner; above: left zone / middle / right zone."},
      {"zone_speeds",
       "Mean lab speed of the fluid particles in the 'bottom' zone and in the right third (across > 2/3), classified "
       "as for the pressure."},
      {"wall_gap",
       "Each wall line (trailing and leading side walls, tank bottom, barrel arc) is sampled every dx/2. Samples "
       "more than dx below the fitted free surface (lab vertical, the fit held constant beyond its ends) should touch "
       "the fluid; for each the distance d to its nearest fluid particle is taken. largest = the largest d [m] (at "
       "rest about dx/2 to dx/sqrt(2)); area = sum of max(0, d - dx) dx/2 over the samples [m^2], the empty clearance."},
      {"centrifugal_shift",
       "Distance between the fluid centroids (tank frame) of the turning-frame runs with and without the centrifugal "
       "force, at the same alpha [m]."},
      {"torque",
       "Torque to turn the tank = minus the z torque about the barrel's centre of the pressure and viscous pair forces "
       "(Eq. 10, 12) that the fluid exerts on the tank's wall and dummy particles, with the viscous traction "
       "mu (grad v)^T n that Eq. 12's pairs do not carry along the turning wall (Simulation::load_on_body, "
       "docs/numerics.md), per metre of depth [N m/m]; power = torque x omega_z [W/m], positive when the motor works on the fluid. Time "
       "means over the turn, sampled every step."},
  };
  return m;
}
}  // namespace

const MomentMetrics* RunRecord::at(int k) const {
  for (const auto& m : moments)
    if (std::abs(m.alpha - k * pi / 4.0) < 1e-9) return &m;
  return nullptr;
}

bool Result::has(const std::string& name) const {
  for (const auto& r : runs)
    if (r.run.name == name) return true;
  return false;
}

const RunRecord& Result::run(const std::string& name) const {
  for (const auto& r : runs)
    if (r.run.name == name) return r;
  throw std::out_of_range("no run named " + name);
}

Real Result::centrifugal_shift(Real omega, int k) const {
  const std::string w = fmt(omega, 1);
  const auto* a = run("rotating-" + w + "-centrifugal").at(k);
  const auto* b = run("rotating-" + w + "-no-centrifugal").at(k);
  if (!a || !b) throw std::out_of_range("a turning-frame run did not reach alpha = k pi/4");
  return (a->centroid_tank - b->centroid_tank).norm();
}

std::vector<PaperRun> paper_runs() {
  return {
      {"inertial-0.5", 0.5, false, true},
      {"inertial-1.5", 1.5, false, true},
      {"inertial-2.5", 2.5, false, true},
      {"rotating-0.5-centrifugal", 0.5, true, true},
      {"rotating-0.5-no-centrifugal", 0.5, true, false},
      {"rotating-2.5-centrifugal", 2.5, true, true},
      {"rotating-2.5-no-centrifugal", 2.5, true, false},
  };
}

namespace {

void write_outputs(const Options& opt, const Result& res, const std::vector<RunOutput>& outs, const TankShape& tank) {
  const auto& dir = opt.out_dir;
  const Real dx = res.dx;
  const int pw = opt.panel_width;
  auto find = [&](const std::string& name) -> const RunOutput& {
    for (const auto& o : outs)
      if (o.record.run.name == name) return o;
    throw std::out_of_range(name);
  };
  auto snap = [&](const std::string& name, int k) -> const Snapshot& {
    const auto& s = find(name).snapshots.at(static_cast<std::size_t>(k));
    if (!s) throw std::runtime_error("run " + name + " did not reach alpha = " + alpha_name(k));
    return *s;
  };
  const Real view = tank.barrel_radius + 5.0 * dx;
  std::vector<std::string> figures;
  // Figs. 5, 6: eight panels per speed.
  for (const char* w : {"0.5", "1.5", "2.5"}) {
    std::vector<io::RgbImage> panels;
    const std::string name = std::string("inertial-") + w;
    if (!res.has(name)) continue;
    for (int k = 1; k <= moments_per_turn; ++k)
      panels.push_back(io::render(picture(snap(name, k), tank, Field::speed, {-view, view, -view, view},
                                          std::string("omega = ") + w + " rad/s, alpha = " + alpha_name(k), std::stod(w),
                                          dx, pw, false)));
    const std::string file = std::string("fig5-6-particles-omega-") + w + ".png";
    io::write_png(dir / "figures" / file, io::tile(panels, 4));
    figures.push_back(file);
  }
  // Figs. 7, 8 (velocity) and 10, 11 (pressure) at pi/2 and 3pi/2.
  for (const auto& [k, vel, pres] : {std::tuple<int, const char*, const char*>{2, "fig7-velocity-alpha-pi2.png", "fig10-pressure-alpha-pi2.png"},
                                     {6, "fig8-velocity-alpha-3pi2.png", "fig11-pressure-alpha-3pi2.png"}}) {
    std::vector<io::RgbImage> vp, pp;
    for (const char* w : {"0.5", "1.5", "2.5"}) {
      if (!res.has(std::string("inertial-") + w)) continue;
      const auto& s = snap(std::string("inertial-") + w, k);
      const auto box = tank_box(tank, s.fluid.lab_angle, 6.0 * dx);
      const std::string t = std::string("omega = ") + w + " rad/s, alpha = " + alpha_name(k);
      vp.push_back(io::render(picture(s, tank, Field::speed, box, t, std::stod(w), dx, pw, true)));
      pp.push_back(io::render(picture(s, tank, Field::pressure, box, t, std::stod(w), dx, pw, false)));
    }
    if (vp.empty()) continue;
    io::write_png(dir / "figures" / vel, io::tile(vp, 3));
    io::write_png(dir / "figures" / pres, io::tile(pp, 3));
    figures.push_back(vel);
    figures.push_back(pres);
  }
  // Fig. 9: the turning-frame runs at pi/2, enlarged on the tank, without and with the centrifugal force; each
  // panel also draws both runs' fitted free surfaces (red: with, blue: without).
  for (const char* w : {"0.5", "2.5"}) {
    std::vector<io::RgbImage> panels;
    if (!res.has(std::string("rotating-") + w + "-centrifugal") || !res.has(std::string("rotating-") + w + "-no-centrifugal"))
      continue;
    const auto& with = snap(std::string("rotating-") + w + "-centrifugal", 2);
    const auto& without = snap(std::string("rotating-") + w + "-no-centrifugal", 2);
    const auto box = tank_box(tank, with.fluid.lab_angle, 3.0 * dx);
    const auto* mw = find(std::string("rotating-") + w + "-centrifugal").record.at(2);
    const auto* mo = find(std::string("rotating-") + w + "-no-centrifugal").record.at(2);
    for (const auto& [s, label] : {std::pair<const Snapshot*, const char*>{&without, "without"}, {&with, "with"}}) {
      auto spec = picture(*s, tank, Field::speed, box, std::string("omega = ") + w + " rad/s, alpha = pi/2, " + label +
                                                        " centrifugal force", std::stod(w), dx, pw, false);
      for (const auto& [m, rgb] : {std::pair<const MomentMetrics*, std::array<double, 3>>{mw, {0.85, 0.1, 0.1}},
                                   {mo, {0.1, 0.3, 0.9}}}) {
        if (!m || !m->surface.valid) continue;
        io::Polyline line;
        line.rgb = rgb;
        line.width_px = 2.0;
        for (int q = 0; q <= 50; ++q) {
          const Real u = m->surface.u_min + (m->surface.u_max - m->surface.u_min) * q / 50.0;
          line.points.push_back({u, m->surface.at(u)});
        }
        spec.outlines.push_back(line);
      }
      panels.push_back(io::render(spec));
    }
    const std::string file = std::string("fig9-centrifugal-omega-") + w + ".png";
    io::write_png(dir / "figures" / file, io::tile(panels, 2));
    figures.push_back(file);
  }
  // Loads.
  for (const auto& r : res.runs) {
    std::ostringstream csv;
    csv << "t,alpha,torque,power\n" << std::setprecision(10);
    for (const auto& l : r.loads) csv << l.t << ',' << l.alpha << ',' << l.torque << ',' << l.power << '\n';
    io::write_file_atomic(dir / "loads" / (r.run.name + ".csv"), csv.str());
  }

  // metrics.json
  std::ostringstream j;
  j << "{\n  \"spacing\": " << jnum(dx) << ",\n  \"total_wall_seconds\": " << jnum(res.total_seconds) << ",\n";
  j << "  \"concurrent_runs\": " << res.concurrent_runs << ",\n  \"threads_per_run\": " << res.threads_per_run << ",\n";
  j << "  \"overrides\": [";
  for (std::size_t i = 0; i < opt.overrides.size(); ++i) j << (i ? ", " : "") << jstr(opt.overrides[i]);
  j << "],\n  \"methods\": {\n";
  {
    std::size_t i = 0;
    for (const auto& [k, v] : methods()) j << "    " << jstr(k) << ": " << jstr(v) << (++i < methods().size() ? ",\n" : "\n");
  }
  j << "  },\n  \"runs\": [\n";
  for (std::size_t ri = 0; ri < res.runs.size(); ++ri) {
    const auto& r = res.runs[ri];
    j << "    {\"name\": " << jstr(r.run.name) << ", \"omega\": " << jnum(r.run.omega)
      << ", \"frame\": " << jstr(r.run.rotating ? "rotating" : "inertial") << ", \"centrifugal\": "
      << (r.run.centrifugal ? "true" : "false") << ", \"particles\": " << r.particles << ", \"fluid\": " << r.fluid
      << ", \"steps\": " << r.steps << ", \"wall_seconds\": " << jnum(r.wall_seconds)
      << ", \"mean_solver_iterations\": " << jnum(r.mean_iterations) << ",\n     \"mean_speed\": " << jnum(r.mean_speed)
      << ", \"mean_relative_speed\": " << jnum(r.mean_relative_speed) << ", \"mean_torque\": " << jnum(r.mean_torque)
      << ", \"rms_torque\": " << jnum(r.rms_torque) << ", \"mean_power\": " << jnum(r.mean_power)
      << ", \"loads_csv\": " << jstr("loads/" + r.run.name + ".csv") << ",\n     \"moments\": [\n";
    for (std::size_t mi = 0; mi < r.moments.size(); ++mi) {
      const auto& m = r.moments[mi];
      j << "       {\"alpha\": " << jnum(m.alpha) << ", \"alpha_deg\": " << jnum(m.alpha * 180 / pi)
        << ", \"surface\": {\"valid\": " << (m.surface.valid ? "true" : "false") << ", \"points\": " << m.surface.points
        << ", \"tilt_deg\": " << jnum(m.surface.tilt * 180 / pi) << ", \"curvature\": " << jnum(m.surface.curvature)
        << ", \"bow\": " << jnum(m.surface.bow) << ", \"rms\": " << jnum(m.surface.rms) << "}, \"barrel_tip\": "
        << jnum(m.barrel_tip) << ", \"mean_speed\": " << jnum(m.mean_speed) << ", \"mean_relative_speed\": "
        << jnum(m.mean_relative_speed) << ", \"p_min\": " << jnum(m.p_min) << ", \"p_max\": " << jnum(m.p_max)
        << ", \"p_range\": " << jnum(m.p_max - m.p_min) << ", \"p_max_smoothed\": " << jnum(m.p_max_smoothed)
        << ", \"p_max_place\": {\"x_tank\": " << jnum(m.p_max_tank.x()) << ", \"y_tank\": " << jnum(m.p_max_tank.y())
        << ", \"across\": " << jnum(m.p_max_zone.across) << ", \"height\": " << jnum(m.p_max_zone.height)
        << ", \"zone\": " << jstr(m.p_max_zone.zone) << "}, \"fluid_extent\": " << jnum(m.fluid_extent)
        << ", \"centroid_tank\": [" << jnum(m.centroid_tank.x()) << ", "
        << jnum(m.centroid_tank.y()) << "], \"mean_speed_bottom\": " << jnum(m.mean_speed_bottom)
        << ", \"mean_speed_right\": " << jnum(m.mean_speed_right) << ", \"wall_gaps\": [";
      for (std::size_t g = 0; g < m.gaps.size(); ++g)
        j << (g ? ", " : "") << "{\"wall\": " << jstr(m.gaps[g].wall) << ", \"samples\": " << m.gaps[g].samples
          << ", \"largest\": " << jnum(m.gaps[g].largest) << ", \"area\": " << jnum(m.gaps[g].area) << "}";
      j << "]}" << (mi + 1 < r.moments.size() ? ",\n" : "\n");
    }
    j << "     ]}" << (ri + 1 < res.runs.size() ? ",\n" : "\n");
  }
  j << "  ],\n  \"centrifugal_shift\": [";
  {
    bool first = true;
    for (const Real w : {0.5, 2.5})
      for (int k = 1; k <= moments_per_turn && res.has("rotating-" + fmt(w, 1) + "-centrifugal") &&
                      res.has("rotating-" + fmt(w, 1) + "-no-centrifugal");
           ++k) {
        j << (first ? "\n" : ",\n") << "    {\"omega\": " << jnum(w) << ", \"alpha\": " << jnum(k * pi / 4)
          << ", \"shift\": " << jnum(res.centrifugal_shift(w, k)) << "}";
        first = false;
      }
  }
  j << "\n  ],\n  \"statements\": [\n";
  for (std::size_t i = 0; i < res.statements.size(); ++i) {
    const auto& s = res.statements[i];
    j << "    {\"figure\": " << jstr(s.figure) << ", \"claim\": " << jstr(s.claim) << ", \"measure\": " << jstr(s.measure)
      << ", \"holds\": " << (s.holds ? "true" : "false") << ", \"note\": " << jstr(s.note) << "}"
      << (i + 1 < res.statements.size() ? ",\n" : "\n");
  }
  j << "  ]\n}\n";
  io::write_file_atomic(dir / "metrics.json", j.str());

  // report.md
  std::ostringstream md;
  md << "# The paper's section 6, reproduced\n\n"
     << "Dong et al. (CMES 2013), Figs. 5-11: the revolving tank for one full turn at omega = 0.5, 1.5 and 2.5 rad/s "
        "(inertial frame), and at 0.5 and 2.5 rad/s in the frame turning with the tank with and without the "
        "centrifugal force (Coriolis force on in both). Written by `isph reproduce`.\n\n"
     << "- particle spacing dx = " << mm(dx) << (opt.coarse ? " (--coarse)" : "") << "\n- overrides applied to every run: ";
  if (opt.overrides.empty()) md << "none";
  for (const auto& o : opt.overrides) md << "`" << o << "` ";
  md << "\n- numbers: `metrics.json`; torque and power at every step: `loads/RUN.csv`; animations: `animations/RUN.gif`\n\n";
  md << "## The paper's statements and the numbers that test them\n\n";
  if (res.statements.empty()) md << "Not set beside the paper: that needs all seven runs, and this reproduction ran " << res.runs.size() << ".\n\n";
  else md << "| figures | the paper | measured | holds |\n|---|---|---|---|\n";
  for (const auto& s : res.statements)
    md << "| " << s.figure << " | " << s.claim << " | " << s.measure << (s.note.empty() ? "" : "<br>*" + s.note + "*")
       << " | " << (s.holds ? "yes" : "**no**") << " |\n";
  md << "\nWhere a statement does not hold nothing was tuned; the numbers are what the runs gave.\n\n";
  md << "## Run times\n\n| run | particles (fluid) | steps | mean solver iterations | wall time [s] |\n|---|---|---|---|---|\n";
  for (const auto& r : res.runs)
    md << "| " << r.run.name << " | " << r.particles << " (" << r.fluid << ") | " << r.steps << " | "
       << fmt(r.mean_iterations, 1) << " | " << fmt(r.wall_seconds, 1) << " |\n";
  md << "| **total**, start to the figures (the runs, measuring, animations) | | | | " << fmt(res.total_seconds, 1) << " |\n\n";
  md << "Runs done " << res.concurrent_runs << " at a time, on " << res.threads_per_run
     << " OpenMP thread(s) each (a run's wall time counts while it shares the machine).\n\n";
  md << "## Figs. 5, 6: particles at alpha = pi/4 ... 2pi\n\nColoured by lab speed, free-surface particles ringed, "
        "dummy particles grey, the barrel circle and the tank drawn.\n\n";
  for (const char* w : {"0.5", "1.5", "2.5"})
    if (res.has(std::string("inertial-") + w)) md << "![omega = " << w << "](figures/fig5-6-particles-omega-" << w << ".png)\n\n";
  md << "Free surface (method: " << methods().at("free_surface") << ")\n\n| omega | alpha | points | tilt [deg] | "
        "curvature [1/m] | bow [mm] | barrel tip [mm] | largest wall gap [mm] (wall) |\n|---|---|---|---|---|---|---|---|\n";
  for (const char* w : {"0.5", "1.5", "2.5"}) {
    if (!res.has(std::string("inertial-") + w)) continue;
    const auto& r = res.run(std::string("inertial-") + w);
    for (const auto& m : r.moments) {
      const WallGap* g = nullptr;
      for (const auto& q : m.gaps)
        if (!g || q.largest > g->largest) g = &q;
      md << "| " << w << " | " << deg(m.alpha) << " | " << m.surface.points << " | " << deg(m.surface.tilt) << " | "
         << fmt(m.surface.curvature, 2) << " | " << fmt(1000 * m.surface.bow, 2) << " | " << fmt(1000 * m.barrel_tip, 2)
         << " | " << (g ? fmt(1000 * g->largest, 2) + " (" + g->wall + ")" : "-") << " |\n";
    }
  }
  md << "\nBarrel tip: " << methods().at("barrel_tip") << "\n\nWall gap: " << methods().at("wall_gap") << "\n\n";
  md << "## Figs. 7, 8: velocity at alpha = pi/2 and 3pi/2\n\nColoured by lab speed, arrows: lab velocity.\n\n![pi/2](figures/fig7-velocity-alpha-pi2.png)\n\n"
        "![3pi/2](figures/fig8-velocity-alpha-3pi2.png)\n\n";
  md << "| omega | mean speed, turn [m/s] | relative to the tank [m/s] | at pi/2 | at 3pi/2 | 3pi/2: bottom zone | 3pi/2: "
        "right third |\n|---|---|---|---|---|---|---|\n";
  for (const char* w : {"0.5", "1.5", "2.5"}) {
    if (!res.has(std::string("inertial-") + w)) continue;
    const auto& r = res.run(std::string("inertial-") + w);
    const auto* m2 = r.at(2);
    const auto* m6 = r.at(6);
    md << "| " << w << " | " << fmt(r.mean_speed) << " | " << fmt(r.mean_relative_speed) << " | "
       << (m2 ? fmt(m2->mean_speed) : "-") << " | " << (m6 ? fmt(m6->mean_speed) : "-") << " | "
       << (m6 ? fmt(m6->mean_speed_bottom) : "-") << " | " << (m6 ? fmt(m6->mean_speed_right) : "-") << " |\n";
  }
  md << "\nMethod: " << methods().at("mean_speed") << " " << methods().at("zone_speeds") << "\n\n";
  md << "## Fig. 9: with and without the centrifugal force (turning frame, alpha = pi/2)\n\n";
  for (const char* w : {"0.5", "2.5"})
    if (res.has(std::string("rotating-") + w + "-centrifugal") && res.has(std::string("rotating-") + w + "-no-centrifugal"))
      md << "![omega = " << w << "](figures/fig9-centrifugal-omega-" << w << ".png)\n\n";
  md << "Red: the fitted free surface with the centrifugal force; blue: without.\n\n| omega | ";
  for (int k = 1; k <= moments_per_turn; ++k) md << alpha_name(k) << " | ";
  md << "\n|---|";
  for (int k = 1; k <= moments_per_turn; ++k) md << "---|";
  md << "\n";
  for (const Real w : {0.5, 2.5}) {
    if (!res.has("rotating-" + fmt(w, 1) + "-centrifugal") || !res.has("rotating-" + fmt(w, 1) + "-no-centrifugal")) continue;
    md << "| " << fmt(w, 1) << " | ";
    for (int k = 1; k <= moments_per_turn; ++k) md << mm(res.centrifugal_shift(w, k)) << " | ";
    md << "\n";
  }
  md << "\nCentroid shift: " << methods().at("centrifugal_shift")
     << " For scale: at rest in the turning frame the free surface would follow g y - omega^2 r^2 / 2 = const; across "
        "the span S of the surface fitted at pi/2 without the centrifugal force that bows it by omega^2 S^2 / (8 g)";
  {
    std::string sep = " = ";
    for (const Real w : {0.5, 2.5})
      if (res.has("rotating-" + fmt(w, 1) + "-no-centrifugal")) {
        md << sep << mm(centrifugal_bow(res, w)) << " at " << fmt(w, 1) << " rad/s";
        sep = " and ";
      }
  }
  md << ".\n\n";
  md << "## Figs. 10, 11: pressure at alpha = pi/2 and 3pi/2\n\n![pi/2](figures/fig10-pressure-alpha-pi2.png)\n\n"
        "![3pi/2](figures/fig11-pressure-alpha-3pi2.png)\n\n";
  md << "| omega | alpha | p_min [Pa] | p_max [Pa] | range [Pa] | largest smoothed [Pa] | across | height | place |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const char* w : {"0.5", "1.5", "2.5"})
    for (int k : {2, 6}) {
      if (!res.has(std::string("inertial-") + w)) continue;
      const auto* m = res.run(std::string("inertial-") + w).at(k);
      if (!m) continue;
      md << "| " << w << " | " << alpha_name(k) << " | " << fmt(m->p_min, 1) << " | " << fmt(m->p_max, 1) << " | "
         << fmt(m->p_max - m->p_min, 1) << " | " << fmt(m->p_max_smoothed, 1) << " | " << fmt(m->p_max_zone.across, 2)
         << " | " << fmt(m->p_max_zone.height, 2) << " | " << m->p_max_zone.zone << " |\n";
    }
  md << "\nMethod: " << methods().at("pressure") << "\n\n";
  md << "## Torque and power to turn the tank\n\n| run | mean torque [N m/m] | rms torque [N m/m] | mean power [W/m] |\n"
        "|---|---|---|---|\n";
  for (const auto& r : res.runs)
    md << "| " << r.run.name << " | " << fmt_g(r.mean_torque) << " | " << fmt_g(r.rms_torque) << " | "
       << fmt_g(r.mean_power) << " |\n";
  md << "\nMethod: " << methods().at("torque")
     << " Over a whole turn the fluid's potential and kinetic energy come back, so the mean power should be the "
        "viscous dissipation, which is positive; it is a small difference of the gravity torque's swings (compare the "
        "rms torque), so a negative or scattered mean says the load measurement does not resolve it (possible "
        "causes, not checked: the wall safeguard and particle shifting move fluid without a force that "
        "load_on_body sees, and the pair forces of single steps are noisy).\n\n";
  md << "## Animations\n\n";
  if (opt.animations)
    for (const auto& r : res.runs) md << "- [" << r.run.name << "](animations/" << r.run.name << ".gif)\n";
  else
    md << "(not written)\n";
  io::write_file_atomic(dir / "report.md", md.str());
}

}  // namespace

Result reproduce(const Options& opt) {
  check_overrides(opt.overrides);
  const auto t0 = Clock::now();
  if (!opt.out_dir.empty()) {
    for (const char* d : {"", "figures", "loads", "animations"}) io::ensure_writable_directory(opt.out_dir / d);
  }
  Result res;
  std::vector<RunOutput> outs;
  std::vector<PaperRun> runs;
  for (const auto& r : paper_runs())
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), r.name) != opt.only.end()) runs.push_back(r);
  for (const auto& name : opt.only) {
    bool known = false;
    std::string names;
    for (const auto& r : paper_runs()) {
      known = known || r.name == name;
      names += (names.empty() ? "" : ", ") + r.name;
    }
    if (!known) throw InputError("--runs: no run named '" + name + "'; the runs are " + names);
  }
  TankShape tank;
  {
    const int threads = std::max(1, omp_get_max_threads());
    const int workers = static_cast<int>(std::min<std::size_t>(
        runs.size(), static_cast<std::size_t>(opt.concurrent_runs > 0 ? opt.concurrent_runs : threads)));
    outs.resize(runs.size());
    res.concurrent_runs = std::max(1, workers);
    res.threads_per_run = workers <= 1 ? threads : std::max(1, threads / workers);
    if (workers <= 1) {
      for (std::size_t i = 0; i < runs.size(); ++i) outs[i] = run_one(runs[i], opt, i, runs.size(), opt.progress);
    } else {
      // The longest runs first (a turn at omega takes steps in proportion to 1/omega, the
      // step being set by the viscous limit), so the last to finish are short ones.
      std::vector<std::size_t> order(runs.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return runs[a].omega < runs[b].omega; });
      std::atomic<std::size_t> next{0};
      std::vector<std::exception_ptr> errors(runs.size());
      const int per_run = std::max(1, threads / workers);
      std::vector<std::thread> pool;
      for (int w = 0; w < workers; ++w)
        pool.emplace_back([&] {
          omp_set_num_threads(per_run);  // this thread's own parallel regions
          for (std::size_t k = next++; k < order.size(); k = next++) {
            const std::size_t i = order[k];
            try {
              // Per-step progress lines of two runs would overwrite each other: each run
              // reports when it ends.
              outs[i] = run_one(runs[i], opt, i, runs.size(), false);
            } catch (...) {
              errors[i] = std::current_exception();
            }
          }
        });
      for (auto& t : pool) t.join();
      for (const auto& e : errors)
        if (e) std::rethrow_exception(e);
    }
    for (const auto& o : outs) res.runs.push_back(o.record);
  }
  {
    // The tank's shape as the runs had it (the overrides apply to all runs alike).
    std::vector<std::string> sets = opt.overrides;
    if (opt.coarse) sets.insert(sets.begin(), "discretisation.spacing=" + fmt_g(coarse_spacing, 17));
    const auto params = load_case("revolving-tank", sets);
    tank.barrel_radius = params.real("revolving_tank.barrel_radius");
    tank.tank_depth = params.real("revolving_tank.tank_depth");
    tank.opening_angle = params.real("revolving_tank.opening_angle");
    tank.start_angle = params.real("revolving_tank.start_angle");
    res.tank = tank;
    res.density = params.real("fluid.density");
    const auto& g = params.reals("fluid.gravity");
    res.gravity = std::sqrt(g[0] * g[0] + g[1] * g[1]);
    res.viscosity = params.real("fluid.viscosity");
  }
  res.dx = res.runs.front().dx;
  if (runs.size() == paper_runs().size() && opt.turns >= 1.0) res.statements = statements(res);
  if (!opt.out_dir.empty()) {
    res.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();  // the report states it
    write_outputs(opt, res, outs, tank);
  }
  res.total_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

}  // namespace isph::reproduce
