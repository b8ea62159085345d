// The paper's revolving tank (Dong et al., CMES 2013, sections 3 and 5; cases/revolving-tank)
// extruded along its axis over a periodic length (geometry/extrude.hpp), the tank and the
// barrel turning about e_z, against the 2D case at the same spacing. The flow of the
// extruded tank does not vary along z, so the 3D scheme sees the 2D scene's
// discretisation in every plane: its free surface and its fluid's centroid must follow
// the 2D run's as the tank turns. Both runs take the case file's scheme keys, mirrored on
// SchemeSettingsOf<2> and <3> by one template (the test SettingsAreTheCaseFiles checks
// the 2D half against the case layer key by key), so the two runs are the same scheme.
// The one departure is the neighbour search's Verlet skin (case_settings()), which does
// not change the pairs a step sums over.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/case/scheme_settings_schema.hpp"
#include "isph/geometry/extrude.hpp"
#include "isph/geometry/scenes.hpp"
#include "isph/scheme/simulation.hpp"

using namespace isph;

namespace {

// The case's tank (tank depth Rr = 0.05 m, barrel radius 0.1 m, opening 1 rad, half
// filled) at Rr/25, twice the paper's spacing of Rr/50: a full 3D run to 3 pi / 2 must
// stay short on two threads.
constexpr Real tank_depth = 0.05, dx = tank_depth / 25.0;
// The case's turning speed, clockwise, started impulsively (ramp_time = 0).
constexpr Real omega = -1.5;
// Angular bins across the tank's opening for the surface's level.
constexpr int surface_bins = 8;

/// The scheme keys of cases/revolving-tank/case.toml, with the case layer's departures
/// from a default-constructed struct (case_scheme_defaults(): the step bounded to 10 ms,
/// one multigrid set-up for up to ten steps; complete_scheme_settings(): the viscous
/// solver's iteration limit; the explicit viscous step that `auto` stands for with a
/// Newtonian fluid). Gravity is -9.81 m/s^2 along y in both dimensions: the extruded
/// axis z is the tank's axis, horizontal.
template <int D>
SchemeSettingsOf<D> case_settings() {
  SchemeSettingsOf<D> s;
  s.rho0 = 1260.0;
  s.mu = 0.974;
  s.dx = dx;
  s.gravity = Vec<D>::Zero();
  s.gravity[1] = -9.81;
  s.max_dt = 0.01;
  s.solver.amg_setup_interval = 10;
  s.viscous_solver.max_iterations = s.solver.max_iterations;
  s.viscous_scheme = ViscousScheme::forward_euler;
  // The one key left out: the case's Verlet skin of 0.4 dx widens the neighbour search's
  // cells to 2h + 0.4 dx = 3 dx, and a period of 8 dx holds only two of them (CellList
  // needs three). The skin is not physics: each step keeps exactly the pairs within 2h
  // either way, and only the order of the sums changes. Both runs search afresh.
  s.neighbour_skin = 0.0;
  s.shifting = true;
  s.surface_contact = SurfaceContact::unilateral;
  s.wall_clearance = 0.0;
  s.source = SourceTerm::mixed;
  return s;
}

geometry::RevolvingTankSpec tank_spec() {
  geometry::RevolvingTankSpec g;
  g.barrel_radius = 0.1;
  g.tank_depth = tank_depth;
  g.opening_angle = 1.0;
  g.fill_fraction = 0.5;
  g.omega = omega;
  g.rho0 = 1260.0;
  g.dx = dx;
  return g;
}

/// The free surface and the fluid at one angle, in the plane (z left out in 3D).
struct Shape {
  Vec2 centroid = Vec2::Zero();  ///< mean (x, y) of the fluid particles
  /// The surface's level in each angular bin across the tank's opening (in the tank's own
  /// frame): the distance from the origin of the fluid particle furthest from the floor
  /// (the tank's wall that gravity points to), in 3D the mean over the planes along z of
  /// each plane's; NaN where a bin has none.
  std::vector<Real> level = std::vector<Real>(surface_bins, std::nan(""));
  // The free-surface flag's particles (Particles::free_surface): their centroid and their
  // mean distance from the origin in each bin.
  Vec2 flagged = Vec2::Zero();
  std::vector<Real> flagged_radius = std::vector<Real>(surface_bins, std::nan(""));
  std::size_t fluid = 0, flagged_particles = 0;
  bool on_barrel = false;  ///< the floor is the barrel (else the tank's bottom arc)
};

template <int D>
Shape measure(const Simulation<D>& sim, const geometry::RevolvingTankSpec& g, const MotionLaw& turn) {
  const auto& P = sim.particles();
  constexpr int planes = D == 3 ? 8 : 1;
  Shape s;
  // The tank's own frame: back by the angle it has turned. Its mid-line points along
  // gravity (-y) when the tank is below the axis: the fluid then lies on the barrel, its
  // surface nearer the axis; above the axis on the bottom arc, its surface further out.
  const Real a = turn.angle(sim.time()), c = std::cos(-a), sn = std::sin(-a);
  s.on_barrel = std::sin(g.start_angle + a) < 0.0;
  const Real th1 = g.start_angle - 0.5 * g.opening_angle;
  const Real none = s.on_barrel ? std::numeric_limits<Real>::infinity() : -std::numeric_limits<Real>::infinity();
  std::vector<Real> extreme(static_cast<std::size_t>(surface_bins * planes), none);
  std::vector<Real> sum(surface_bins, 0.0);
  std::vector<int> count(surface_bins, 0);
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != Kind::fluid) continue;
    const Vec2 x(P.x[i][0], P.x[i][1]);
    s.centroid += x;
    ++s.fluid;
    const Vec2 y(c * x.x() - sn * x.y(), sn * x.x() + c * x.y());
    const Real th = std::remainder(std::atan2(y.y(), y.x()) - th1, 2.0 * pi);
    const auto b = static_cast<std::size_t>(
        std::clamp(static_cast<int>(std::floor(th / g.opening_angle * surface_bins)), 0, surface_bins - 1));
    int k = 0;
    if constexpr (D == 3) k = static_cast<int>(std::floor(P.x[i][2] / dx)) % planes;
    Real& e = extreme[b * planes + static_cast<std::size_t>((k + planes) % planes)];
    e = s.on_barrel ? std::min(e, x.norm()) : std::max(e, x.norm());
    if (!P.free_surface[i]) continue;
    s.flagged += x;
    ++s.flagged_particles;
    sum[b] += x.norm();
    ++count[b];
  }
  s.centroid /= static_cast<Real>(s.fluid);
  s.flagged /= static_cast<Real>(std::max<std::size_t>(s.flagged_particles, 1));
  for (std::size_t b = 0; b < sum.size(); ++b) {
    if (count[b] > 0) s.flagged_radius[b] = sum[b] / count[b];
    Real total = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < planes; ++k) {
      const Real e = extreme[b * planes + k];
      if (std::isinf(e)) continue;
      total += e;
      ++n;
    }
    if (n == planes) s.level[b] = total / n;
  }
  return s;
}

struct Track {
  std::vector<Shape> at;  ///< at each of the angles asked
  int steps = 0, failed = 0;
  std::size_t outside = 0;  ///< fluid particle-steps outside the tank
  std::size_t contacts = 0;  ///< unilateral wall contacts of the surface, summed over the steps
  Real depth = 0.0;         ///< the furthest a fluid particle went beyond the tank's walls [m]
  std::size_t particles = 0;
  double seconds = 0.0;
};

/// How far y (in the tank's own frame) lies outside the tank's sector; 0 inside.
Real beyond(const geometry::RevolvingTankSpec& g, const Vec2& y) {
  const Real r = y.norm();
  const Real off = std::abs(std::remainder(std::atan2(y.y(), y.x()) - g.start_angle, 2.0 * pi));
  return std::max({0.0, r - g.barrel_radius, g.barrel_radius - g.tank_depth - r,
                   r * std::sin(std::max(0.0, off - 0.5 * g.opening_angle))});
}

/// Runs sim from rest, measuring at each of `times`, and every step how far a fluid
/// particle is outside the tank.
template <int D>
Track run(Simulation<D>& sim, const std::vector<Real>& times, const geometry::RevolvingTankSpec& g,
          const MotionLaw& turn) {
  const auto start = std::chrono::steady_clock::now();
  Track r;
  r.particles = sim.particles().size();
  for (const Real t_end : times) {
    while (sim.time() < t_end - 1e-12) {
      const auto rep = sim.advance(std::min(sim.stable_time_step(), t_end - sim.time()));
      ++r.steps;
      r.failed += !rep.converged;
      r.contacts += rep.surface_contacts;
      const auto& P = sim.particles();
      const Real a = turn.angle(sim.time()), c = std::cos(-a), sn = std::sin(-a);
      for (std::size_t i = 0; i < P.size(); ++i) {
        if (P.kind[i] != Kind::fluid) continue;
        const Real d = beyond(g, Vec2(c * P.x[i][0] - sn * P.x[i][1], sn * P.x[i][0] + c * P.x[i][1]));
        r.outside += d > 0.0;
        r.depth = std::max(r.depth, d);
      }
    }
    r.at.push_back(measure(sim, g, turn));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

/// Two case-file values the same; an optional number left out is NaN in both.
bool same(const io::ParamValue& a, const io::ParamValue& b) {
  const double *x = std::get_if<double>(&a), *y = std::get_if<double>(&b);
  if (x && y && std::isnan(*x) && std::isnan(*y)) return true;
  return a == b;
}

}  // namespace

// The template above is the case file: every scheme key the case layer reads for
// cases/revolving-tank at this spacing takes the same value in case_settings<2>() but the
// neighbour search's skin, and the case builds the same scene from its keys as
// tank_spec() does.
TEST(RevolvingTank3d, SettingsAreTheCaseFiles) {
  char spacing[64];
  std::snprintf(spacing, sizeof spacing, "discretisation.spacing=%.17g", dx);
  const auto c = build_case(load_case("revolving-tank", {spacing}));
  const auto mine = case_settings<2>();
  for (const auto& e : scheme_settings().entries()) {
    if (e.spec.key == "discretisation.neighbour_skin") {
      EXPECT_EQ(c.scheme.neighbour_skin, 0.4);
      EXPECT_EQ(mine.neighbour_skin, 0.0);
      continue;
    }
    EXPECT_TRUE(same(e.get(mine), e.get(c.scheme))) << e.spec.key;
  }
  EXPECT_EQ(mine.viscous_scheme, c.scheme.viscous_scheme);
  EXPECT_EQ(mine.viscous_solver.max_iterations, c.scheme.viscous_solver.max_iterations);
  EXPECT_EQ(c.turn.omega, omega);
  EXPECT_EQ(c.turn.ramp_time, 0.0);
  const auto plane = geometry::revolving_tank(tank_spec());
  ASSERT_EQ(plane.particles.size(), c.scene.particles.size());
  for (std::size_t i = 0; i < plane.particles.size(); ++i) {
    EXPECT_EQ(plane.particles.kind[i], c.scene.particles.kind[i]);
    EXPECT_TRUE(plane.particles.x[i] == c.scene.particles.x[i]) << "particle " << i;
  }
}

// The surface and the centroid of the extruded tank within 1 dx of the 2D run's at
// alpha = pi/2 (the tank above the axis) and 3 pi/2 (below it): the surface as its level
// in each angular bin across the opening. The free-surface flag's particles are printed
// beside it but not compared: the flag is a threshold on the summation density
// (SchemeSettingsOf::free_surface_threshold), and along much of the surface the top
// row's densities lie close to it, so which of the top two rows it takes differs from
// plane to plane of the 3D run itself (docs/validation.md, "3D: the paper's tank
// extruded along its axis").
TEST(LongRevolvingTank3d, SurfaceAndCentroidFollowThe2dRun) {
  const auto g = tank_spec();
  const auto plane = geometry::revolving_tank(g);
  const auto scene = geometry::extrude(plane, dx, 8 * dx);  // three kernel supports of period
  const MotionLaw turn = plane.bodies[geometry::tank_body].position;
  const std::vector<Real> alphas{0.5 * pi, 1.5 * pi};
  std::vector<Real> times;
  for (const Real a : alphas) times.push_back(a / std::abs(omega));

  Simulation<2> sim2(plane.particles, plane.bodies, case_settings<2>());
  const Track r2 = run(sim2, times, g, turn);
  auto s3 = case_settings<3>();
  s3.periodic = scene.periodic;
  Simulation<3> sim3(scene.particles, scene.bodies, s3);
  const Track r3 = run(sim3, times, g, turn);

  for (const auto& [name, r] : {std::pair{"2D", &r2}, std::pair{"3D", &r3}})
    std::printf("[ tank3d ] %s, dx = Rr/%.0f: %zu fluid of %zu particles, %d steps, %d failed solves, %zu "
                "surface contacts; fluid particle-steps outside the tank %zu, the furthest %.4f dx; %.1f s\n",
                name, tank_depth / dx, r->at.front().fluid, r->particles, r->steps, r->failed, r->contacts, r->outside,
                r->depth / dx, r->seconds);
  EXPECT_EQ(r2.failed, 0);
  EXPECT_EQ(r3.failed, 0);
  // The case's unilateral wall contacts act in both runs.
  EXPECT_GT(r2.contacts, 0u);
  EXPECT_GT(r3.contacts, 0u);
  ASSERT_EQ(r3.at.front().fluid, 8 * r2.at.front().fluid);  // each plane holds the 2D fluid

  for (std::size_t k = 0; k < alphas.size(); ++k) {
    const Shape &a2 = r2.at[k], &a3 = r3.at[k];
    const Real centroid = (a3.centroid - a2.centroid).norm() / dx;
    const Real flagged = (a3.flagged - a2.flagged).norm() / dx;
    std::printf("[ tank3d ] alpha = %.2f pi (t = %.4f s), floor %s: fluid centroid 2D (%.5f, %.5f), 3D (%.5f, %.5f), "
                "apart %.3f dx\n",
                alphas[k] / pi, times[k], a2.on_barrel ? "the barrel" : "the bottom arc", a2.centroid.x(),
                a2.centroid.y(), a3.centroid.x(), a3.centroid.y(), centroid);
    std::printf("[ tank3d ]   flagged surface particles %zu (2D), %.2f a plane (3D), their centroids apart %.3f dx\n",
                a2.flagged_particles, static_cast<double>(a3.flagged_particles) / 8.0, flagged);
    Real worst = 0.0, worst_flagged = 0.0;
    int common = 0;
    for (std::size_t b = 0; b < surface_bins; ++b) {
      const Real q2 = a2.level[b], q3 = a3.level[b];
      const bool both = std::isfinite(q2) && std::isfinite(q3);
      std::printf("[ tank3d ]   bin %zu: level 2D %.5f, 3D %.5f, apart %.3f dx; flagged particles' mean radius 2D "
                  "%.5f, 3D %.5f, apart %.3f dx\n",
                  b, q2, q3, std::abs(q3 - q2) / dx, a2.flagged_radius[b], a3.flagged_radius[b],
                  std::abs(a3.flagged_radius[b] - a2.flagged_radius[b]) / dx);
      if (std::isfinite(a2.flagged_radius[b]) && std::isfinite(a3.flagged_radius[b]))
        worst_flagged = std::max(worst_flagged, std::abs(a3.flagged_radius[b] - a2.flagged_radius[b]) / dx);
      if (!both) continue;
      ++common;
      worst = std::max(worst, std::abs(q3 - q2) / dx);
    }
    std::printf("[ tank3d ]   largest level difference %.3f dx over %d bins (flagged particles' radius %.3f dx)\n",
                worst, common, worst_flagged);
    EXPECT_EQ(a2.on_barrel, k == 1);
    EXPECT_LT(centroid, 1.0) << "alpha = " << alphas[k];
    EXPECT_EQ(common, surface_bins) << "alpha = " << alphas[k];
    EXPECT_LT(worst, 1.0) << "alpha = " << alphas[k];
  }
}
