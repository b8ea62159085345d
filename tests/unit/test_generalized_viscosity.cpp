// The implicit viscous step of a generalized-Newtonian fluid
// (include/isph/scheme/generalized_viscosity.hpp), in the periodic channel of the poiseuille
// case (H = 1 mm, 20 particles across, extrapolated walls, driven by a body force):
//  - a constant viscosity passed as a non-Newtonian model reproduces the Newtonian implicit
//    step to round-off;
//  - a power-law fluid K gamma^(n-1), n = 0.5, reaches the exact steady profile
//    u(y) = n/(n+1) (G/K)^(1/n) [(H/2)^(1+1/n) - |y|^(1+1/n)], G = rho F, y from the centre
//    line, with the Picard iterations converged at every step (Jacobi and AMG alike);
//  - the stage's viscosity and shear rate follow their particles and reach the frames;
//  - the settings and the explicit step with a shear-dependent viscosity are refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "../support/temp_dir.hpp"
#include "isph/case/case.hpp"
#include "isph/core/error.hpp"
#include "isph/rheology/rheology.hpp"
#include "isph/run/runner.hpp"
#include "isph/scheme/simulation.hpp"

namespace {

using isph::Real;
using isph::Simulation;
using isph::Vec2;
using isph::rheology::Rheology;
using isph::rheology::ViscosityModel;

/// eta = mu at every shear rate, but not declared Newtonian: the variable-viscosity path.
class Constant final : public ViscosityModel {
 public:
  explicit Constant(Real mu) : mu_(mu) {}
  [[nodiscard]] Real viscosity(Real) const override { return mu_; }

 private:
  Real mu_;
};

/// The power law eta = K max(gamma, gamma_min)^(n-1) (Ostwald-de Waele).
class PowerLaw final : public ViscosityModel {
 public:
  PowerLaw(Real k, Real n, Real gamma_min) : k_(k), n_(n), gamma_min_(gamma_min) {}
  [[nodiscard]] Real viscosity(Real gamma) const override {
    return k_ * std::pow(std::max(gamma, gamma_min_), n_ - 1.0);
  }

 private:
  Real k_, n_, gamma_min_;
};

isph::CaseSetup channel(std::vector<std::string> sets) {
  sets.emplace_back("output.pictures=false");
  return isph::build_case(isph::load_case("poiseuille", sets));
}

Rheology rheology_of(std::shared_ptr<const ViscosityModel> m) { return Rheology(std::move(m)); }

// (a) The Newtonian implicit step and the variable path with eta = mu everywhere: the pair
// viscosity 2 mu mu / (mu + mu) is mu to an ulp, so the two agree to round-off, and the
// Picard loop stops after one solve (the viscosity does not change).
TEST(GeneralizedViscosity, ConstantViscosityReproducesTheNewtonianImplicitStep) {
  const auto c = channel({"time.viscous_scheme=implicit"});
  Simulation<2> newtonian(c.scene.particles, c.scene.bodies, c.scheme);
  Simulation<2> variable(c.scene.particles, c.scene.bodies, c.scheme,
                         rheology_of(std::make_shared<Constant>(c.scheme.mu)));
  ASSERT_EQ(newtonian.viscous_term().generalized(), nullptr);
  ASSERT_NE(variable.viscous_term().generalized(), nullptr);
  const Real dt = newtonian.stable_time_step();  // 10 ms: 19 times the explicit limit h^2 / (8 nu)
  Real vmax = 0.0, dv = 0.0, dxmax = 0.0;
  for (int step = 0; step < 5; ++step) {
    newtonian.advance(dt);
    const auto r = variable.advance(dt);
    EXPECT_EQ(r.picard_iterations, 1);
    EXPECT_TRUE(r.picard_converged);
    EXPECT_TRUE(r.viscous_converged);
    if (step > 0) {
      EXPECT_GT(r.viscous_iterations, 0);  // from rest the first solve is v~ = 0
    }
    const auto& a = newtonian.particles();
    const auto& b = variable.particles();
    const auto ia = a.by_id(), ib = b.by_id();
    for (std::size_t k = 0; k < ia.size(); ++k) {
      vmax = std::max(vmax, a.v[ia[k]].norm());
      dv = std::max(dv, (a.v[ia[k]] - b.v[ib[k]]).norm());
      dxmax = std::max(dxmax, (a.x[ia[k]] - b.x[ib[k]]).norm());
    }
  }
  std::printf("[ constant eta ] 5 steps of %.3g s: max |v| %.3g m/s, max |dv| %.2e m/s, max |dx| %.2e m\n", dt, vmax,
              dv, dxmax);
  ASSERT_GT(vmax, 0.0);
  EXPECT_LE(dv, 1e-10 * vmax);
  EXPECT_LE(dxmax, 1e-12 * c.scheme.dx);
}

struct Steady {
  Real error = 0.0;         ///< max |u - exact| / exact u_max over the fluid particles
  Real parabola = 0.0;      ///< the same for the parabola of the same centre speed
  Real last_change = 0.0;   ///< max |u^(n+1) - u^n| / exact u_max of the last step
  int first_picard = 0, max_picard = 0, steps = 0, picard_total = 0;
  Real max_picard_change = 0.0, max_residual = 0.0;
  bool all_converged = true;
  std::vector<Real> u_by_id;
};

// The channel with the power law (K, n) run to steady state, against the exact profile.
// The step adds the body force after the implicit sub-step (v* = v~ + dt F, docs/numerics.md),
// so at steady state it is v~ = v - dt F, the solve's unknown, that satisfies the steady
// discrete equations L[eta(v~)] v~ = -F with no slip at the walls (v itself slips by dt F):
// v~ is compared with the exact profile.
Steady run_power_law(Real k, Real n, const std::string& preconditioner) {
  const auto c = channel({"time.viscous_scheme=implicit", "time.max_step=0.05", "viscosity.picard_tolerance=1e-6",
                          "viscosity.preconditioner=" + preconditioner});
  const Real H = 1e-3, G = c.scheme.rho0 * c.scheme.gravity.x();
  const Real wall_rate = std::pow(G * 0.5 * H / k, 1.0 / n);
  // The floor is far below the shear rate of the particles next to the centre line
  // (wall_rate (dx / H)^(1/n)): it only keeps eta finite at rest.
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme,
                    rheology_of(std::make_shared<PowerLaw>(k, n, 1e-4 * wall_rate)));
  const auto exact = [&](Real y) {
    const Real e = 1.0 + 1.0 / n, yc = std::abs(y - 0.5 * H);
    return n / (n + 1.0) * std::pow(G / k, 1.0 / n) * (std::pow(0.5 * H, e) - std::pow(yc, e));
  };
  const Real umax = exact(0.5 * H);
  Steady out;
  std::vector<Real> before;
  Real dt = 0.0;
  for (int step = 0; step < 100; ++step) {
    const auto& p = sim.particles();
    before.assign(p.size(), 0.0);
    for (const auto i : p.by_id()) before[static_cast<std::size_t>(p.id[i])] = p.v[i].x();
    dt = sim.stable_time_step();
    const auto r = sim.advance(dt);
    ++out.steps;
    if (step == 1) out.first_picard = r.picard_iterations;
    out.max_picard = std::max(out.max_picard, r.picard_iterations);
    out.picard_total += r.picard_iterations;
    out.max_picard_change = std::max(out.max_picard_change, r.picard_change);
    out.max_residual = std::max(out.max_residual, r.viscous_residual);
    out.all_converged = out.all_converged && r.picard_converged && r.viscous_converged && r.converged;
    out.last_change = 0.0;
    for (const auto i : p.by_id())
      if (p.kind[i] == isph::Kind::fluid)
        out.last_change =
            std::max(out.last_change, std::abs(p.v[i].x() - before[static_cast<std::size_t>(p.id[i])]) / umax);
    if (out.last_change < 1e-4) break;
  }
  const auto& p = sim.particles();
  out.u_by_id.assign(p.size(), 0.0);
  for (const auto i : p.by_id()) {
    if (p.kind[i] != isph::Kind::fluid) continue;
    const Real y = p.x[i].y(), yc = (y - 0.5 * H) / (0.5 * H);
    const Real u = p.v[i].x() - dt * c.scheme.gravity.x();  // v~
    out.u_by_id[static_cast<std::size_t>(p.id[i])] = u;
    out.error = std::max(out.error, std::abs(u - exact(y)) / umax);
    out.parabola = std::max(out.parabola, std::abs(umax * (1.0 - yc * yc) - exact(y)) / umax);
  }
  std::printf("[ power law n = %.2g, %s ] %d steps (last change %.1e u_max), Picard %d at the second step, %d in all "
              "(largest final change %.1e, largest residual %.1e); max |u - exact| = %.4f u_max (u_max %.3g m/s); the "
              "parabola of the same u_max misses by %.4f u_max\n",
              n, preconditioner.c_str(), out.steps, out.last_change, out.first_picard, out.picard_total,
              out.max_picard_change, out.max_residual, out.error, umax, out.parabola);
  return out;
}

// (b), (c) The power law n = 0.5 against its exact profile, and the Newtonian n = 1 through
// the same path against the parabola, at the same resolution, each run until no particle's
// speed changes by 1e-4 u_max in a step. The tolerance, 5 % of u_max, is the poiseuille
// validation case's at this resolution, the size of the first-order error of the extrapolated
// wall at 20 particles across (its Newtonian start-up profiles: 3.84 % L2 at L/20,
// docs/validation.md; the largest error of the Newtonian run here is of that size too). The parabola of the same centre speed misses the
// n = 0.5 profile by three times the tolerance, so a fluid with n = 1 physics cannot pass;
// the Picard loop has converged at every step.
TEST(GeneralizedViscosity, PowerLawPoiseuilleReachesTheExactProfile) {
  constexpr Real tolerance = 0.05;
  const Steady newtonian = run_power_law(1e-2, 1.0, "jacobi");
  EXPECT_LT(newtonian.last_change, 1e-4) << "not steady";
  EXPECT_LT(newtonian.error, tolerance);
  EXPECT_EQ(newtonian.max_picard, 1) << "a constant viscosity needs one solve";

  const Steady shear_thinning = run_power_law(1e-3, 0.5, "jacobi");
  EXPECT_LT(shear_thinning.last_change, 1e-4) << "not steady";
  EXPECT_LT(shear_thinning.error, tolerance);
  EXPECT_GT(shear_thinning.parabola, 2.5 * tolerance);
  // (c) Picard: many iterations on the first step that moves the fluid (from eta at rest to
  // the flowing one), each step converged below both tolerances.
  EXPECT_TRUE(shear_thinning.all_converged);
  EXPECT_GT(shear_thinning.first_picard, 3);
  EXPECT_LE(shear_thinning.max_picard_change, 1e-6);
  EXPECT_LE(shear_thinning.max_residual, 1e-6);
}

// (c) The viscous solve with the AMG preconditioner reaches the same steady profile.
TEST(GeneralizedViscosity, AmgPreconditionerGivesTheSameSteadyProfile) {
  const Steady jacobi = run_power_law(1e-3, 0.5, "jacobi");
  const Steady amg = run_power_law(1e-3, 0.5, "amg");
  EXPECT_TRUE(amg.all_converged);
  Real umax = 0.0, diff = 0.0;
  for (std::size_t k = 0; k < jacobi.u_by_id.size(); ++k) {
    umax = std::max(umax, std::abs(jacobi.u_by_id[k]));
    diff = std::max(diff, std::abs(jacobi.u_by_id[k] - amg.u_by_id[k]));
  }
  std::printf("[ power law ] Jacobi and AMG steady profiles differ by %.1e u_max\n", diff / umax);
  EXPECT_LT(diff, 1e-4 * umax);
}

// The loads (item of WallModel::load_on_body): a steady plane Couette flow of the power law
// n = 0.5 (upper wall at U = 1e-5 m/s, no body force) has the uniform shear rate U / H and
// the uniform stress K (U / H)^n, ten times the water's mu U / H of the case's fluid.viscosity:
// the upper wall's load per unit depth is -K (U / H)^n L over the period L, and the shear
// rate field is U / H away from the walls. The tolerance, 2.5 %, is the couette validation
// case's at this resolution (L/20, where its Newtonian profile error is 1.65 %, first order
// in dx from the extrapolated wall: docs/validation.md).
TEST(GeneralizedViscosity, CouetteLoadTakesTheLocalViscosity) {
  constexpr Real tolerance = 0.025;
  const Real U = 1e-5, H = 1e-3, L = 5e-4, k = 1e-3, n = 0.5;
  const auto c = channel({"time.viscous_scheme=implicit", "time.max_step=0.05", "fluid.gravity=[0.0, 0.0]",
                          "periodic_channel.top_velocity=1e-5"});
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme,
                    rheology_of(std::make_shared<PowerLaw>(k, n, 1e-6)));
  for (int step = 0; step < 20; ++step) sim.advance(sim.stable_time_step());
  const Real rate = U / H, tau = k * std::pow(rate, n);
  const auto load = sim.load_on_body(1, Vec2(0.5 * L, H));
  const auto* g = sim.viscous_term().generalized();
  ASSERT_NE(g, nullptr);
  const auto& p = sim.particles();
  Real worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == isph::Kind::fluid && std::abs(p.x[i].y() - 0.5 * H) < 0.5 * H - 2.0 * c.scheme.h())
      worst = std::max(worst, std::abs(g->shear_rate()[i] - rate) / rate);
  std::printf("[ couette n = 0.5 ] upper wall's load %.4g N/m against -tau L = %.4g N/m (the water's mu U / H L: "
              "%.3g); largest shear-rate error away from the walls %.1e\n",
              load.force.x(), -tau * L, c.scheme.mu * rate * L, worst);
  EXPECT_NEAR(load.force.x(), -tau * L, tolerance * tau * L);
  EXPECT_LT(worst, tolerance);
}

// (c) Picard's rate in a stress-driven flow is about 1 - n: the more the fluid thins, the
// more solves a step takes. With the default tolerance (1e-3) and iteration limit (50) every
// step of the channel from rest converges for n = 0.5, 0.3 and 0.2. The iteration of eta
// alone: the channel's flow is unidirectional, where the transpose term of the stress
// (operators/stress_transpose.hpp) is zero, so it is left out here (and checked below).
void check_picard(const std::vector<std::string>& sets, const std::vector<Real>& indices) {
  auto all = sets;
  all.emplace_back("time.viscous_scheme=implicit");
  all.emplace_back("time.max_step=0.05");
  const auto c = channel(all);
  int previous = 0;
  for (const Real n : indices) {
    Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme,
                      rheology_of(std::make_shared<PowerLaw>(1e-3, n, 1e-8)));
    int total = 0, most = 0;
    for (int step = 0; step < 20; ++step) {
      const auto r = sim.advance(sim.stable_time_step());
      EXPECT_TRUE(r.picard_converged) << "n = " << n << ", step " << step << ": change " << r.picard_change;
      EXPECT_LE(r.picard_change, c.scheme.picard_tolerance);
      total += r.picard_iterations;
      most = std::max(most, r.picard_iterations);
    }
    std::printf("[ Picard n = %.1f ] 20 steps of 0.05 s from rest: %d solves in all, at most %d a step\n", n, total,
                most);
    EXPECT_GT(total, previous) << "a fluid that thins more takes more solves";
    previous = total;
  }
}

TEST(GeneralizedViscosity, PicardConvergesForStronglyShearThinningFluids) {
  check_picard({"viscosity.stress_transpose=false"}, {0.5, 0.3, 0.2});
}

// With the transpose term (the default) the same channel converges at every step for n = 0.5
// and 0.3. At n = 0.2 with the floor 1e-8 1/s the centre line's shear rate is the noise of a
// vanishing gradient and the viscosity there follows the noise of the term's gradients, so the
// relative criterion is not met (docs/numerics.md, "The transpose term"); not checked.
TEST(GeneralizedViscosity, PicardConvergesWithTheTransposeTerm) { check_picard({}, {0.5, 0.3}); }

// (e) The viscosity and the shear rate are point data of the frames (of a generalized-
// Newtonian fluid only), and they follow their particles through a renumbering.
class GeneralizedViscosityOutput : public isph::test::TempDirTest {};

TEST_F(GeneralizedViscosityOutput, FieldsAreWrittenAndRenumbered) {
  const auto c = channel({"time.viscous_scheme=implicit", "time.max_step=1"});
  Simulation<2> sim(c.scene.particles, c.scene.bodies, c.scheme,
                    rheology_of(std::make_shared<PowerLaw>(1e-3, 0.5, 1e-6)));
  sim.advance(sim.stable_time_step());
  sim.advance(sim.stable_time_step());
  const auto* g = sim.viscous_term().generalized();
  ASSERT_NE(g, nullptr);
  // The implicit step has no viscous limit: Eq. 14's velocity and force terms bound the step.
  EXPECT_TRUE(std::isinf(sim.time_step_limits()[2]));
  EXPECT_FALSE(sim.viscous_term().limits_step());
  const auto& p = sim.particles();
  std::vector<Real> eta_by_id(p.size()), gamma_by_id(p.size());
  Real lo = 1e300, hi = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    eta_by_id[static_cast<std::size_t>(p.id[i])] = g->viscosity()[i];
    gamma_by_id[static_cast<std::size_t>(p.id[i])] = g->shear_rate()[i];
    if (p.kind[i] == isph::Kind::fluid) {
      lo = std::min(lo, g->viscosity()[i]);
      hi = std::max(hi, g->viscosity()[i]);
    }
  }
  EXPECT_GT(hi, 2.0 * lo) << "a shear-thinning channel has a viscosity that varies across it";
  // Reversed order: every field of the stage goes with its particle.
  std::vector<std::int64_t> ids(p.id.rbegin(), p.id.rend());
  sim.restore_order(ids);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(g->viscosity()[i], eta_by_id[static_cast<std::size_t>(p.id[i])]);
    EXPECT_EQ(g->shear_rate()[i], gamma_by_id[static_cast<std::size_t>(p.id[i])]);
  }

  const auto file = dir_ / "frame.vtp";
  isph::write_frame(file, sim);
  const std::string text = isph::test::read_all(file);
  EXPECT_NE(text.find("Name=\"viscosity\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"shear_rate\""), std::string::npos);
  EXPECT_EQ(text.find("Name=\"temperature\""), std::string::npos);

  Simulation<2> plain(c.scene.particles, c.scene.bodies, c.scheme);
  plain.advance(plain.stable_time_step());
  const auto plain_file = dir_ / "plain.vtp";
  isph::write_frame(plain_file, plain);
  const std::string plain_text = isph::test::read_all(plain_file);
  EXPECT_EQ(plain_text.find("Name=\"viscosity\""), std::string::npos);
  EXPECT_NE(plain_text.find("Name=\"velocity\""), std::string::npos);
}

// The explicit step with a shear-dependent viscosity, a Newtonian model that contradicts
// the settings, and bad Picard or preconditioner settings are refused; auto resolves to
// explicit for the (Newtonian) case.
TEST(GeneralizedViscosity, RefusesTheExplicitStepAndBadSettings) {
  const auto c = channel({"time.viscous_scheme=explicit"});
  EXPECT_EQ(c.scheme.viscous_scheme, isph::ViscousScheme::forward_euler);
  EXPECT_THROW(Simulation<2>(c.scene.particles, c.scene.bodies, c.scheme,
                             rheology_of(std::make_shared<PowerLaw>(1e-3, 0.5, 1e-6))),
               std::invalid_argument);
  EXPECT_EQ(channel({}).scheme.viscous_scheme, isph::ViscousScheme::forward_euler);
  // A Newtonian model of another viscosity than the settings' mu, which the Newtonian paths read.
  EXPECT_THROW(Simulation<2>(c.scene.particles, c.scene.bodies, c.scheme, Rheology(2.0 * c.scheme.mu)),
               std::invalid_argument);
  for (const std::string bad : {"viscosity.picard_tolerance=0", "viscosity.picard_tolerance=2",
                                "viscosity.max_picard_iterations=0", "viscosity.preconditioner=ilu",
                                "time.viscous_scheme=sometimes"}) {
    const std::string key = bad.substr(0, bad.find('='));
    try {
      (void)channel({bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const isph::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
