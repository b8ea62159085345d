// The power-law-couette validation case (cases/power-law-couette/README.md): Taylor-Couette
// flow of a power-law fluid, the inner cylinder turning, against the exact
// omega(r) = Omega (r^(-2/n) - R2^(-2/n)) / (R1^(-2/n) - R2^(-2/n)) and torque
// M = 2 pi K [2 Omega / (n (R1^(-2/n) - R2^(-2/n)))]^n (include/isph/rheology/analytic.hpp;
// Bird, Armstrong & Hassager, Dynamics of Polymeric Liquids vol. 1, ch. 4).
#include "case_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "isph/geometry/scenes.hpp"
#include "isph/rheology/analytic.hpp"

namespace isph::validate::detail {

namespace {

/// The steady v_theta(r) of the variable-viscosity step without its transpose term
/// (viscosity.stress_transpose = false): Eq. 12 with 2 eta_ij (docs/numerics.md) is the SPH
/// form of div(eta grad v), whose theta component for v = v(r) e_theta is
/// (1/r) (r eta v')' - eta v / r^2, while the stress divergence div(2 eta D) has in addition
/// (grad v)^T grad eta = -eta' v / r (zero in a unidirectional flow, not in a curved one).
/// The reported distance from it shows the term at work. Conservative central differences on `cells`
/// intervals, eta = eta(|v' - v/r|) (the true shear rate, as the step evaluates it) taken
/// by Picard iterations, each a tridiagonal solve (Thomas), until v changes by 1e-12 Omega R1.
std::vector<Real> laplacian_form_profile(const rheology::Rheology& rh, Real R1, Real R2, Real W1, int cells) {
  const auto N = static_cast<std::size_t>(cells);
  const Real h = (R2 - R1) / cells;
  std::vector<Real> v(N + 1), eta(N, 0.0), a(N + 1), b(N + 1), c(N + 1), d(N + 1);
  for (std::size_t k = 0; k <= N; ++k) v[k] = W1 * R1 * (R2 - (R1 + static_cast<Real>(k) * h)) / (R2 - R1);
  const Real nan = std::numeric_limits<Real>::quiet_NaN();
  for (int it = 0; it < 500; ++it) {
    for (std::size_t k = 0; k < N; ++k) {  // eta at the interval midpoints
      const Real r = R1 + (static_cast<Real>(k) + 0.5) * h;
      eta[k] = rh.viscosity(std::abs((v[k + 1] - v[k]) / h - 0.5 * (v[k] + v[k + 1]) / r), nan);
    }
    for (std::size_t k = 1; k < N; ++k) {
      const Real r = R1 + static_cast<Real>(k) * h, rm = r - 0.5 * h, rp = r + 0.5 * h;
      a[k] = rm * eta[k - 1] / (r * h * h);
      c[k] = rp * eta[k] / (r * h * h);
      b[k] = -a[k] - c[k] - 0.5 * (eta[k - 1] + eta[k]) / (r * r);
      d[k] = 0.0;
    }
    a[0] = c[0] = 0.0, b[0] = 1.0, d[0] = W1 * R1;
    a[N] = c[N] = 0.0, b[N] = 1.0, d[N] = 0.0;
    for (std::size_t k = 1; k <= N; ++k) {  // forward elimination
      const Real m = a[k] / b[k - 1];
      b[k] -= m * c[k - 1];
      d[k] -= m * d[k - 1];
    }
    Real change = 0.0;
    for (std::size_t k = N + 1; k-- > 0;) {
      const Real x = (d[k] - (k < N ? c[k] * v[k + 1] : 0.0)) / b[k];
      change = std::max(change, std::abs(x - v[k]));
      v[k] = x;
    }
    if (change < 1e-12 * W1 * R1) break;
  }
  return v;
}

}  // namespace

CaseResult power_law_couette(const CaseOptions& o) {
  CaseResult res;
  res.name = "power-law-couette";
  res.reference = "power-law circular Couette flow, omega(r) and the torque per unit length (Bird, Armstrong & Hassager "
                  "1987, ch. 4; rheology/analytic.hpp)";
  const auto params = load_case("power-law-couette", {});
  const Real R1 = params.real("annulus.inner_radius"), R2 = params.real("annulus.outer_radius");
  const Real W1 = params.real("annulus.inner_angular_velocity");
  const Real K = params.real("fluid.consistency"), n = params.real("fluid.flow_index");
  const Real gap = R2 - R1;
  const Real dx = spacing(o, gap / 10.0, gap / 24.0, gap / 34.0);
  const Real end = params.real("annulus.end_time");
  auto omega = [&](Real r) { return rheology::power_law_couette_angular_velocity(n, R1, R2, W1, r); };
  // The torque the fluid exerts on the inner cylinder turning at W1 > 0 is against its turn.
  const Real M = -rheology::power_law_couette_torque(K, n, R1, R2, W1);
  std::vector<Real> ts, torque;
  auto on_step = [&](const Simulation<2>& sim, const CaseSetup&) {
    ts.push_back(sim.time());
    torque.push_back(sim.load_on_body(geometry::inner_body, Vec2::Zero()).torque);
  };
  Real l2 = 0.0, l2_laplacian = 0.0;
  std::vector<Real> rp, wp;
  const int cells = 2000;
  std::vector<Real> lap;
  const auto r = run_builtin("power-law-couette", {"discretisation.spacing=" + num(dx)}, end, o, on_step,
                             [&](const Simulation<2>& sim) {
                               // Every fluid particle's own omega = v_theta / r against the exact omega at
                               // its radius, relative to the cylinder's Omega1.
                               const auto& S = sim.settings();
                               lap = laplacian_form_profile(rheology::make_rheology(S.rheology, S.mu), R1, R2, W1,
                                                            cells);
                               auto omega_lap = [&](Real rr) {
                                 const Real q = std::clamp((rr - R1) / (R2 - R1) * cells, 0.0, cells - 1e-9);
                                 const auto k = static_cast<std::size_t>(q);
                                 const Real w = q - static_cast<Real>(k);
                                 return ((1.0 - w) * lap[k] + w * lap[k + 1]) / rr;
                               };
                               const auto& P = sim.particles();
                               Real s2 = 0.0, s2l = 0.0;
                               int np = 0;
                               for (std::size_t i = 0; i < P.size(); ++i) {
                                 if (P.kind[i] != Kind::fluid) continue;
                                 const Real rr = P.x[i].norm();
                                 const Real w = cross2(P.x[i], P.v[i]) / (rr * rr);
                                 s2 += std::pow((w - omega(rr)) / W1, 2);
                                 s2l += std::pow((w - omega_lap(rr)) / W1, 2);
                                 ++np;
                                 rp.push_back(rr);
                                 wp.push_back(w / W1);
                               }
                               l2 = std::sqrt(s2 / std::max(np, 1));
                               l2_laplacian = std::sqrt(s2l / std::max(np, 1));
                             });
  fill_common(res, r);
  // The torque averaged over the last tenth of the run, steady there, as in taylor-couette.
  Real tq = 0.0, tq_prev = 0.0;
  int m = 0, m_prev = 0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    if (ts[k] >= 0.9 * end) {
      tq += torque[k];
      ++m;
    } else if (ts[k] >= 0.8 * end) {
      tq_prev += torque[k];
      ++m_prev;
    }
  }
  tq /= std::max(m, 1);
  tq_prev /= std::max(m_prev, 1);
  res.measures.push_back({"steady omega(r): L2 error / Omega1, every fluid particle at its own radius", 100.0 * l2,
                          tol(o, 1.0, 2.0), "%"});
  res.measures.push_back({"torque on the inner cylinder, relative error (mean of the last tenth)",
                          100.0 * std::abs(tq - M) / std::abs(M), tol(o, 3.0, 6.0), "%"});
  res.measures.push_back({"steady state: change of that mean torque from the tenth before, relative",
                          100.0 * std::abs(tq - tq_prev) / std::abs(M), 0.5, "%"});
  res.measures.push_back({"the same against the steady omega(r) of div(eta grad v) = 0, the step without its "
                          "transpose term (grad v)^T grad eta",
                          100.0 * l2_laplacian, std::numeric_limits<Real>::quiet_NaN(), "%", false});
  res.convergence_error = l2;
  char b[200];
  std::snprintf(b, sizeof b, "torque per unit depth %.5g N (exact %.5g N); %zu steps", tq, M, ts.size());
  res.notes.emplace_back(b);
  {
    // The check of that solver: for a Newtonian fluid div(eta grad v) = div(2 eta D), and its
    // profile must be the exact A r + B/r (data/reference/analytic.md section 3).
    const auto newtonian = laplacian_form_profile(rheology::Rheology(1.0), R1, R2, W1, cells);
    const Real A = -W1 * R1 * R1 / (R2 * R2 - R1 * R1), B = W1 * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);
    Real worst = 0.0;
    for (int k = 0; k <= cells; ++k) {
      const Real rr = R1 + (R2 - R1) * k / cells;
      worst = std::max(worst, std::abs(newtonian[static_cast<std::size_t>(k)] - (A * rr + B / rr)) / (W1 * R1));
    }
    std::snprintf(b, sizeof b,
                  "the div(eta grad v) solver for a Newtonian fluid: largest |v - (A r + B/r)| / (Omega1 R1) = %.1e",
                  worst);
    res.notes.emplace_back(b);
  }
  res.panels.push_back({"steady omega(r)", "r [m]", "omega / Omega1", false});
  res.panels.push_back({"torque on the inner cylinder", "t [s]", "torque / exact", false});
  std::vector<Real> xe, ye, tn;
  for (Real rr : linspace(R1, R2, 101)) {
    xe.push_back(rr);
    ye.push_back(omega(rr) / W1);
  }
  for (Real v : torque) tn.push_back(v / M);
  write(o, res, "particles.csv", rp, wp, "SPH, fluid particles", "points", 0);
  write(o, res, "exact.csv", xe, ye, "exact", "line", 0);
  {
    std::vector<Real> xl, yl;
    for (int k = 0; k <= cells; k += 20) {
      const Real rr = R1 + (R2 - R1) * k / cells;
      xl.push_back(rr);
      yl.push_back(lap[static_cast<std::size_t>(k)] / rr / W1);
    }
    write(o, res, "laplacian_form.csv", xl, yl, "steady div(eta grad v) = 0", "line", 0);
  }
  write(o, res, "torque.csv", ts, tn, "SPH (load_on_body)", "line", 1);
  write(o, res, "torque_exact.csv", {0.0, end}, {1.0, 1.0}, "exact", "line", 1);
  return res;
}

}  // namespace isph::validate::detail
