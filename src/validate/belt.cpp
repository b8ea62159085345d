// belt: a floor sliding at U under a shallow free-surface layer of depth h, the end
// walls at rest (cases/belt/README.md). Far from the ends the flow is the thin-film
// (lubrication) solution with zero net flux: mu u'' = dp/dx = rho g dh/dx with u(0) = U,
// u'(h) = 0 and the integral of u over the depth zero gives
//   u(y) = U (1 - 3 eta + 3/2 eta^2), eta = y / h,   dh/dx = 3 mu U / (rho g h^2),
// so that d(h^3)/dx = 9 mu U / (rho g) over the whole film.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "case_common.hpp"
#include "isph/validate/probes.hpp"

namespace isph::validate::detail {

namespace {

constexpr Real nan_v = std::numeric_limits<Real>::quiet_NaN();

/// The thin-film profile u / U at eta = y / h.
Real film_profile(Real eta) { return 1.0 - 3.0 * eta + 1.5 * eta * eta; }

/// The least-squares line y = a + b (x - xc) through the points whose y is a number.
struct Line {
  Real a = nan_v, b = nan_v;
  int used = 0;
};
Line fit_line(const std::vector<Real>& x, const std::vector<Real>& y, Real xc) {
  Real n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (std::isnan(y[k])) continue;
    const Real d = x[k] - xc;
    n += 1.0;
    sx += d;
    sy += y[k];
    sxx += d * d;
    sxy += d * y[k];
  }
  Line l;
  l.used = static_cast<int>(n);
  const Real det = n * sxx - sx * sx;
  if (n < 2.0 || !(det > 0.0)) return l;
  l.b = (n * sxy - sx * sy) / det;
  l.a = (sy - l.b * sx) / n;
  return l;
}

/// The least-squares plane f = a + b (x - xc) + c y: the normal equations accumulated
/// point by point, solved by Cramer's rule (NaN where the points do not span a plane).
struct PlaneFit {
  std::array<Real, 6> m{};  // the symmetric 3x3 matrix: 11, 12, 13, 22, 23, 33
  std::array<Real, 3> r{};
  void add(Real d, Real y, Real f) {
    m[0] += 1.0, m[1] += d, m[2] += y, m[3] += d * d, m[4] += d * y, m[5] += y * y;
    r[0] += f, r[1] += d * f, r[2] += y * f;
  }
  /// The coefficients b (along x) and c (along y).
  [[nodiscard]] std::array<Real, 2> slopes() const {
    const Real a11 = m[0], a12 = m[1], a13 = m[2], a22 = m[3], a23 = m[4], a33 = m[5];
    const Real det = a11 * (a22 * a33 - a23 * a23) - a12 * (a12 * a33 - a23 * a13) + a13 * (a12 * a23 - a22 * a13);
    if (!(std::abs(det) > 0.0) || m[0] < 4.0) return {nan_v, nan_v};
    const Real b = (a11 * (r[1] * a33 - a23 * r[2]) - r[0] * (a12 * a33 - a23 * a13) + a13 * (a12 * r[2] - r[1] * a13)) / det;
    const Real c = (a11 * (a22 * r[2] - r[1] * a23) - a12 * (a12 * r[2] - r[1] * a13) + r[0] * (a12 * a23 - a22 * a13)) / det;
    return {b, c};
  }
};

/// The thin-film surface h(x) = cbrt(hm^3 + 9 mu U (x - xc) / (rho g)) whose mean over the
/// points xs is `mean`: the film through the measured surface, to which the measured
/// slopes are compared with the same fit (so that the surface's curvature over the middle
/// third, h^2 dh/dx being constant and not dh/dx, is in the reference and not the error).
struct Film {
  Real k9 = 0.0, xc = 0.0, hm = nan_v;  // k9 = 9 mu U / (rho g)
  [[nodiscard]] Real depth(Real x) const { return std::cbrt(hm * hm * hm + k9 * (x - xc)); }
};
Film film_through(Real k9, Real xc, const std::vector<Real>& xs, Real mean) {
  Film f{k9, xc, mean};
  if (std::isnan(mean) || xs.empty()) return f;
  // The mean of a nearly linear h(x) is close to h(xc): a few fixed-point steps converge.
  for (int it = 0; it < 8; ++it) {
    Real s = 0.0;
    for (Real x : xs) s += f.depth(x);
    f.hm += mean - s / static_cast<Real>(xs.size());
  }
  return f;
}

/// What one window of the run accumulates (sums over its samples): the slopes of the two
/// measures and of their references, the mid-length depths, the particles' velocity
/// errors against the film profile, the flux, the probe profile.
struct Window {
  int samples = 0, p_samples = 0;
  Real slope = 0.0, slope_ref = 0.0, depth = 0.0;  // the kernel-sum surface's line fit
  Real p_slope = 0.0, p_ref = 0.0, p_vertical = 0.0;  // the pressure's plane fit, over rho g
  Real mass_depth = 0.0;                             // fluid volume over the middle third / (L/3)
  Real density = 0.0, density_n = 0.0;               // summation density below the surface rows
  Real e2 = 0.0, count = 0.0;  // sum of (u_i/U - f(eta_i))^2 over particles and samples
  Real flux = 0.0;             // sum over the samples of the mean flux over the middle third
  std::vector<Real> probe_u, bin_u, bin_n;
};

}  // namespace

CaseResult belt(const CaseOptions& o) {
  CaseResult res;
  res.name = "belt";
  res.reference = "thin-film (lubrication) flow over a sliding floor with zero net flux: u = U (1 - 3 eta + 1.5 eta^2), "
                  "dh/dx = 3 mu U / (rho g h^2) (cases/belt/README.md)";
  const auto params = load_case("belt", o.overrides);
  const Real L = params.real("belt.length"), h = params.real("belt.depth"), U = params.real("belt.belt_speed");
  const Real rho = params.real("fluid.density"), mu = params.real("fluid.viscosity");
  const Real g = -params.reals("fluid.gravity")[1];
  const Real end = params.real("belt.end_time");
  // A whole number of rows across the depth (a convergence study asks for ratios of sqrt 2).
  // The test resolution is the standard one, with its tolerances: at h/10 the lower half of
  // the film is five rows, and there the pressure slope drifts away from the surface's late
  // in the run (docs/validation.md, "belt").
  const Real dx_case = h / std::round(h / spacing(o, h / 16.0, h / 16.0, h / 24.0));
  // The run's own spacing: an override of discretisation.spacing (applied after the case's)
  // counts, so that the surface lines and the rows of eta follow it.
  std::vector<std::string> sets = {"discretisation.spacing=" + num(dx_case)};
  sets.insert(sets.end(), o.overrides.begin(), o.overrides.end());
  const Real dx = load_case("belt", sets).real("discretisation.spacing");
  const int rows = static_cast<int>(std::lround(h / dx));
  const int columns = static_cast<int>(std::lround(L / dx));
  const Real x_lo = L / 3.0, x_hi = 2.0 * L / 3.0, xc = 0.5 * L;  // the middle third
  const Real slope_exact_h = 3.0 * mu * U / (rho * g);            // dh/dx times h^2
  const Real k9 = 3.0 * slope_exact_h;                            // d(h^3)/dx

  // The surface lines: one per spacing across the middle third, each sampled every dx/10
  // over +-8 dx about the filled depth (the film's surface there stays within a few
  // spacings of it).
  std::vector<Real> line_x;
  const int n_lines = std::max(4, static_cast<int>(std::lround((x_hi - x_lo) / dx)));
  for (int k = 0; k < n_lines; ++k) line_x.push_back(x_lo + (k + 0.5) * (x_hi - x_lo) / n_lines);
  // The probe profile: 20 points at eta = (m + 1/2) / 20 on 11 verticals across the middle
  // third, each scaled by its own local depth from the fitted surface.
  const int n_eta = 20, n_vert = 11;
  const Real sample_dt = end / 300.0;
  const Real t_a = 0.5 * end, t_b = 0.75 * end;
  Window wa, wb;
  for (Window* w : {&wa, &wb}) {
    w->probe_u.assign(n_eta, 0.0);
    w->bin_u.assign(static_cast<std::size_t>(rows), 0.0);
    w->bin_n.assign(static_cast<std::size_t>(rows), 0.0);
  }
  std::vector<Real> ts, slopes, p_slopes;  // both slopes over their references, per sample
  std::vector<Real> depth_ks, depth_vol;  // the middle third's mean depth: kernel-sum surface, fluid volume
  int lost_lines = 0;
  Real next_sample = 0.0;
  // The surface of the latest sample: the local depth that selects the lower half, and the
  // film through it for the pressure's reference.
  Line surf;
  Film film;
  // The pressure's fit at every step (its particle-scale noise is large next to the slope
  // over the middle third, and averages out over steps): sums since the last sample.
  Real p_sum = 0.0, p_ref_sum = 0.0, p_vert_sum = 0.0;
  int p_n = 0;
  auto pressure_fit = [&](const Simulation<2>& sim) {
    if (std::isnan(surf.b)) return;
    // The pressure's slope: in the film the pressure is hydrostatic across the depth,
    // p = rho g (h(x) - y), so dp/dx = rho g dh/dx. A plane a + b (x - xc) + c y fitted to
    // the fluid particles of the middle third in the lower half of the local depth (not on
    // the free surface), and the same fit of the film's rho g (h_film(x) - y) at the same
    // particles as the reference. In the lower half the rows of particles at the surface
    // are not seen: the pressure field is harmonic to leading order, and a surface step
    // repeating every dx / (dh/dx) along x decays like exp(-2 pi (dh/dx) depth / dx).
    const auto& P = sim.particles();
    PlaneFit pf, pr;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != Kind::fluid || P.free_surface[i] || P.x[i].x() < x_lo || P.x[i].x() > x_hi) continue;
      const Real d = P.x[i].x() - xc, y = P.x[i].y();
      if (y > 0.5 * (surf.a + surf.b * d)) continue;
      pf.add(d, y, P.p[i] / (rho * g));
      pr.add(d, y, film.depth(P.x[i].x()) - y);
    }
    const auto bp = pf.slopes(), br = pr.slopes();
    if (std::isnan(bp[0]) || std::isnan(br[0])) return;
    p_sum += bp[0];
    p_ref_sum += br[0];
    p_vert_sum += bp[1];
    ++p_n;
  };
  auto on_step = [&](const Simulation<2>& sim, const CaseSetup&) {
    const bool early = sim.time() < t_a;
    Window& w = sim.time() < t_b ? wa : wb;
    pressure_fit(sim);
    if (sim.time() < next_sample - 1e-12) return;
    // Before the windows the slopes alone, less often, for the plot of their approach.
    next_sample = sim.time() + (early ? 4.0 * sample_dt : sample_dt);
    if (p_n > 0) {
      // The pressure's steps since the last sample, into the window they fell in.
      p_slopes.push_back(p_sum / p_ref_sum);
      if (!early) {
        w.p_samples += p_n;
        w.p_slope += p_sum;
        w.p_ref += p_ref_sum;
        w.p_vertical += p_vert_sum;
      }
    } else {
      p_slopes.push_back(nan_v);
    }
    p_sum = p_ref_sum = p_vert_sum = 0.0;
    p_n = 0;
    std::vector<Real> ys;
    for (Real x : line_x) {
      const Vec2 c = surface_crossing(sim, {x, h - 8.0 * dx}, {x, h + 8.0 * dx}, 161);
      ys.push_back(c.y());
      if (std::isnan(c.y())) ++lost_lines;
    }
    const Line s = fit_line(line_x, ys, xc);
    if (std::isnan(s.b)) {
      p_slopes.pop_back();
      return;
    }
    surf = s;
    film = film_through(k9, xc, line_x, s.a);
    std::vector<Real> fy;
    for (Real x : line_x) fy.push_back(film.depth(x));
    const Real s_ref = fit_line(line_x, fy, xc).b;
    auto depth_at = [&](Real x) { return s.a + s.b * (x - xc); };
    const auto& P = sim.particles();
    ts.push_back(sim.time());
    slopes.push_back(s.b / s_ref);
    {
      Real vol = 0.0;
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.kind[i] == Kind::fluid && P.x[i].x() >= x_lo && P.x[i].x() <= x_hi) vol += P.m[i] / sim.settings().rho0;
      depth_ks.push_back(s.a);
      depth_vol.push_back(vol / (x_hi - x_lo));
    }
    if (early) return;
    ++w.samples;
    w.slope += s.b;
    w.slope_ref += s_ref;
    w.depth += s.a;
    // The fluid particles of the middle third at their own eta: the profile error and the
    // mean flux, sum V_i u_i / (L/3) with the particles' volumes m_i / rho0.
    Real q = 0.0, vol = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != Kind::fluid || P.x[i].x() < x_lo || P.x[i].x() > x_hi) continue;
      const Real eta = P.x[i].y() / depth_at(P.x[i].x());
      const Real e = P.v[i].x() / U - film_profile(eta);
      w.e2 += e * e;
      w.count += 1.0;
      q += P.m[i] / sim.settings().rho0 * P.v[i].x();
      vol += P.m[i] / sim.settings().rho0;
      if (eta < 0.75) {
        w.density += P.rho[i];
        w.density_n += 1.0;
      }
      const auto bin = std::clamp(static_cast<int>(std::floor(eta * rows)), 0, rows - 1);
      w.bin_u[static_cast<std::size_t>(bin)] += P.v[i].x() / U;
      w.bin_n[static_cast<std::size_t>(bin)] += 1.0;
    }
    w.flux += q / (x_hi - x_lo);
    w.mass_depth += vol / (x_hi - x_lo);
    std::vector<Vec2> pts;
    for (int j = 0; j < n_vert; ++j) {
      const Real x = x_lo + (x_hi - x_lo) * j / (n_vert - 1);
      for (int m = 0; m < n_eta; ++m) pts.emplace_back(x, (m + 0.5) / n_eta * depth_at(x));
    }
    const auto pv = sample(sim, pts, ProbeSource::fluid_and_boundary);
    for (int j = 0; j < n_vert; ++j)
      for (int m = 0; m < n_eta; ++m)
        w.probe_u[static_cast<std::size_t>(m)] += pv.u[static_cast<std::size_t>(j * n_eta + m)] / U / n_vert;
  };
  std::vector<Real> sx, sy;  // the surface over the whole length at the end
  auto at_end = [&](const Simulation<2>& sim) {
    for (int k = 0; k < columns; ++k) {
      const Real x = (k + 0.5) * dx;
      const Vec2 c = surface_crossing(sim, {x, 0.25 * h}, {x, 2.0 * h}, 351);
      sx.push_back(x);
      sy.push_back(c.y());
    }
  };
  const auto r = run_builtin("belt", {"discretisation.spacing=" + num(dx_case)}, end, o, on_step, at_end);
  fill_common(res, r);

  const bool ended = wa.samples > 0 && wb.samples > 0;
  const bool p_ended = wa.p_samples > 0 && wb.p_samples > 0;
  auto mean = [](Real sum, int n, bool ok) { return ok ? sum / n : nan_v; };
  const Real hb = mean(wb.depth, wb.samples, ended);
  // The pressure's slope (the acceptance) and the surface's, each against its film fit.
  const Real p_b = mean(wb.p_slope, wb.p_samples, p_ended), p_a = mean(wa.p_slope, wa.p_samples, p_ended);
  const Real p_ref = mean(wb.p_ref, wb.p_samples, p_ended);
  const Real e_p_slope = std::abs(p_b - p_ref) / p_ref;
  const Real e_p_steady = std::abs(p_b - p_a) / p_ref;
  const Real s_b = mean(wb.slope, wb.samples, ended), s_a = mean(wa.slope, wa.samples, ended);
  const Real s_ref = mean(wb.slope_ref, wb.samples, ended);
  const Real e_s_slope = std::abs(s_b - s_ref) / s_ref;
  const Real e_s_steady = std::abs(s_b - s_a) / s_ref;
  auto profile_of = [&](const Window& w) { return ended && w.count > 0.0 ? std::sqrt(w.e2 / w.count) : nan_v; };
  const Real e_profile = profile_of(wb);
  const Real e_flux = ended ? std::abs(wb.flux / wb.samples) / (U * h) : nan_v;
  Real e_probe = ended ? 0.0 : nan_v;
  for (int m = 0; ended && m < n_eta; ++m) {
    const Real d = wb.probe_u[static_cast<std::size_t>(m)] / wb.samples - film_profile((m + 0.5) / n_eta);
    e_probe += d * d / n_eta;
  }
  e_probe = std::sqrt(e_probe);
  // The particles' mean profile, in rows of eta: the probes' figure without the interpolant.
  Real e_rows = ended ? 0.0 : nan_v;
  int n_rows = 0;
  for (int k = 0; ended && k < rows; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (wb.bin_n[kk] <= 0.0) continue;
    const Real d = wb.bin_u[kk] / wb.bin_n[kk] - film_profile((k + 0.5) / rows);
    e_rows += d * d;
    ++n_rows;
  }
  e_rows = n_rows > 0 ? std::sqrt(e_rows / n_rows) : nan_v;

  res.measures.push_back({"surface slope in the middle third from the pressure: dp/dx / (rho g) of a plane fitted to p "
                          "over the fluid particles of the lower half of the depth (time mean over the last quarter) "
                          "against the same fit of the thin film through the measured surface: relative error",
                          100.0 * e_p_slope, 3.0, "%"});
  res.measures.push_back({"velocity profile in the middle third, probes at eta = (m + 1/2)/20 on 11 verticals, mean over "
                          "them and the last quarter: L2 error / U",
                          100.0 * e_probe, 2.0, "%"});
  res.measures.push_back({"net flux through the middle third (time mean over the last quarter) / (U h)", 100.0 * e_flux,
                          1.0, "%"});
  res.measures.push_back({"steady state: change of the mean pressure slope from the quarter before / film slope",
                          100.0 * e_p_steady, 1.0, "%"});
  res.measures.push_back({"surface slope in the middle third from the kernel-sum surface (1/2, line fit, time mean over "
                          "the last quarter) against the same fit of the thin film: relative error",
                          100.0 * e_s_slope, nan_v, "%", false});
  res.measures.push_back({"steady state of the kernel-sum surface's slope: change of its mean from the quarter before / "
                          "film slope",
                          100.0 * e_s_steady, nan_v, "%", false});
  res.convergence_error = e_p_slope;

  char b[480];
  const Real nu = mu / rho;
  const Real S = slope_exact_h / (h * h);
  std::snprintf(b, sizeof b,
                "Re = U h / nu = %.3g, Fr = U / sqrt(g h) = %.3g, slope S = 3 mu U / (rho g h^2) = %.3g, Re S = %.3g, "
                "S^2 = %.3g, rise over the middle third S L / 3 = %.3g dx, viscous times h^2/nu run: %.3g",
                U * h / nu, U / std::sqrt(g * h), S, U * h / nu * S, S * S, S * L / 3.0 / dx, end * nu / (h * h));
  res.notes.emplace_back(b);
  std::snprintf(b, sizeof b,
                "mid-length depth (kernel sum 1/2) %.5g m, volume of the middle third's fluid / (L/3) %.5g m, filled "
                "%.5g m; summation density / rho0 below eta = 3/4 %.4g; pressure's vertical gradient / (rho g) %.4g "
                "(hydrostatic: -1); %d + %d samples",
                hb, mean(wb.mass_depth, wb.samples, ended), h,
                wb.density_n > 0.0 ? wb.density / wb.density_n / rho : nan_v,
                mean(wb.p_vertical, wb.p_samples, p_ended), wa.samples, wb.samples);
  res.notes.emplace_back(b);
  std::snprintf(b, sizeof b,
                "slopes (last quarter, quarter before, film): pressure %.5g, %.5g, %.5g; kernel-sum surface %.5g, "
                "%.5g, %.5g",
                p_b, p_a, p_ref, s_b, s_a, s_ref);
  res.notes.emplace_back(b);
  std::snprintf(b, sizeof b,
                "profile L2 error / U: the particles' mean in rows of eta %.3g %%; every particle at its own eta "
                "(with the scatter of single particles) %.3g %% (quarter before %.3g %%)",
                100.0 * e_rows, 100.0 * e_profile, 100.0 * profile_of(wa));
  res.notes.emplace_back(b);
  if (lost_lines > 0) res.notes.push_back(std::to_string(lost_lines) + " surface lines found no surface");

  res.panels.push_back({"free surface at the end", "x [m]", "y [m]", false});
  res.panels.push_back({"u(y) in the middle third (mean of the last quarter)", "u / U", "eta = y / h", false});
  res.panels.push_back({"surface slope in the middle third", "t [s]", "slope / thin film's", false});
  res.panels.push_back({"mean depth of the middle third", "t [s]", "depth / filled depth", false});
  write(o, res, "surface.csv", sx, sy, "SPH, kernel sum 1/2", "markers", 0);
  if (ended) {
    // The thin-film surface over the whole length, d(h^3)/dx = 9 mu U / (rho g), through
    // the measured mean depth of the middle third.
    const Film whole = film_through(k9, xc, line_x, hb);
    std::vector<Real> ex, ey;
    for (int k = 0; k <= 100; ++k) {
      const Real x = L * k / 100.0;
      const Real h3 = whole.hm * whole.hm * whole.hm + k9 * (x - xc);
      if (!(h3 > 0.0)) continue;
      ex.push_back(x);
      ey.push_back(std::cbrt(h3));
    }
    write(o, res, "surface_film.csv", ex, ey, "thin film through the middle third's mean depth", "line", 0);
    std::vector<Real> bu, be, pu, pe, fu, fe;
    for (int k = 0; k < rows; ++k)
      if (wb.bin_n[static_cast<std::size_t>(k)] > 0.0) {
        bu.push_back(wb.bin_u[static_cast<std::size_t>(k)] / wb.bin_n[static_cast<std::size_t>(k)]);
        be.push_back((k + 0.5) / rows);
      }
    for (int m = 0; m < n_eta; ++m) {
      pu.push_back(wb.probe_u[static_cast<std::size_t>(m)] / wb.samples);
      pe.push_back((m + 0.5) / n_eta);
    }
    for (int k = 0; k <= 50; ++k) {
      fe.push_back(k / 50.0);
      fu.push_back(film_profile(k / 50.0));
    }
    write(o, res, "profile_particles.csv", bu, be, "SPH, fluid particles in rows of eta", "markers", 1);
    write(o, res, "profile_probes.csv", pu, pe, "SPH, probes", "markers", 1);
    write(o, res, "profile_film.csv", fu, fe, "1 - 3 eta + 1.5 eta^2", "line", 1);
    write(o, res, "slope_pressure.csv", ts, p_slopes, "SPH, pressure (plane fit)", "line", 2);
    write(o, res, "slope.csv", ts, slopes, "SPH, kernel-sum surface (line fit)", "line", 2);
    write(o, res, "slope_exact.csv", {0.0, end}, {1.0, 1.0}, "thin film", "line", 2);
    std::vector<Real> dk, dv;
    for (std::size_t k = 0; k < depth_ks.size(); ++k) {
      dk.push_back(depth_ks[k] / h);
      dv.push_back(depth_vol[k] / h);
    }
    write(o, res, "depth_kernel_sum.csv", ts, dk, "kernel-sum surface (line fit's mean)", "line", 3);
    write(o, res, "depth_volume.csv", ts, dv, "fluid volume / (L/3)", "line", 3);
  }
  return res;
}

}  // namespace isph::validate::detail
