// The dam-break validation case (cases/dam-break/README.md): Martin & Moyce (1952),
// square column n^2 = 1, compared by arrival times at their marks with one offset for
// the release, the front speed and the residual height; reported beside them, the early
// front against the scheme's converged solution and the potential-flow start, and
// Koshizuka & Oka's front by the same offset method.
#include "case_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "isph/diagnostics/contour_area.hpp"
#include "isph/validate/arrival.hpp"
#include "isph/validate/contour_front.hpp"
#include "isph/validate/probes.hpp"
#include "isph/validate/released_column.hpp"

namespace isph::validate::detail {

namespace {

constexpr Real nan = std::numeric_limits<Real>::quiet_NaN();

/// (T, Z) marks of a reference front table with 0 < T <= t_max.
std::vector<std::pair<Real, Real>> marks_of(const std::vector<std::vector<Real>>& table, Real t_max) {
  std::vector<std::pair<Real, Real>> out;
  for (const auto& row : table)
    if (row[0] > 0.0 && row[0] <= t_max + 1e-12) out.emplace_back(row[0], row[1]);
  return out;
}

std::string fmt3(Real v) {
  char b[32];
  std::snprintf(b, sizeof b, "%+.3f", v);
  return b;
}

}  // namespace

CaseResult dam_break(const CaseOptions& o) {
  CaseResult res;
  res.name = "dam-break";
  res.reference =
      "Martin & Moyce (1952), Phil. Trans. R. Soc. A 244, 312-324, n^2 = 1 (data/reference/martin_moyce_1952_*.csv)";
  // The overrides count here (the end time of a run for the converged reference, the
  // spacing of an investigation).
  const auto params = load_case("dam-break", o.overrides);
  const Real a = params.real("rectangular_tank.fill_width");
  const Real column_height = params.real("rectangular_tank.fill_height");
  const Real g = -params.reals("fluid.gravity")[1];
  const Real dx = spacing(o, a / 20.0, a / 50.0, a / 70.0);
  const Real tscale = std::sqrt(a / g);
  const Real end = params.real("rectangular_tank.end_time");
  const Real width = params.real("rectangular_tank.width");
  const auto front_ref = read_reference_csv(reference_dir() / "martin_moyce_1952_front.csv");
  const auto height_ref = read_reference_csv(reference_dir() / "martin_moyce_1952_n2_1_height.csv");
  const auto ko_ref = read_reference_csv(reference_dir() / "koshizuka_oka_1996_front.csv");
  const auto converged_file = reference_dir() / "dam_break_sph_converged_front.csv";
  const bool have_converged = std::filesystem::exists(converged_file);
  // Four readings of the front and two of the height: the SPH surface, where the
  // kernel sum of the fluid falls to 1/2 along a probe line (dx/2 above the floor; dx/2
  // off the wall); the outermost fluid particle plus dx/2 (the cell it stands for); the
  // outermost particle of the body of fluid connected to the column through the kernel
  // support 2h (connected_fluid), plus dx/2; and the farthest reach of the region of
  // kernel sum C >= 1/2 joined to the column (contour_front). The verdict takes the body
  // joined through 2h for the front: a particle with no fluid particle within 2h does not
  // interact with the fluid, so it is not the surge; the kernel-sum region leaves out
  // the thin tongue itself, whose particles at these spacings stand a little farther
  // apart than the fill's (cases/dam-break/README.md). For the height it takes the
  // kernel sum on the probe line (the column is thick; a particle can stick out).
  std::vector<Real> T, Z, Hh, Zp, Hp, Zc, Zs;
  // The first step from rest against potential flow at t = 0+ (released_column).
  Real face_err = nan, top_err = nan, inner_err = nan;
  FrontStart front0{nan, nan, Vec2::Zero()};
  // The kernel sum's region at every step (diagnostics/contour_area.hpp): the front's
  // reading, and the fluid's extent beside the measures (reported), its contour area's
  // largest departure from the first step over the run (the wall crossings are in every
  // case's notes, fill_common).
  std::optional<ContourArea<2>> contour;
  Real area0 = nan, area_end = nan, area_drift = 0.0;
  auto measure_area = [&](const Simulation<2>& sim) {
    const auto& s = sim.settings();
    if (!contour) contour.emplace(make_kernel<2>(s.kernel, s.h()), s.dx);
    area_end = contour->measure(sim.particles(), s.rho0, s.periodic);
    if (std::isnan(area0)) area0 = area_end;
    area_drift = std::max(area_drift, std::abs(area_end / area0 - 1.0));
  };
  auto on_step = [&](const Simulation<2>& sim, const CaseSetup&) {
    measure_area(sim);
    const auto& P = sim.particles();
    const Real d = sim.settings().dx;  // an override of the spacing counts
    Real front = 0.0, height = 0.0;
    std::size_t seed = P.size();
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != Kind::fluid) continue;
      front = std::max(front, P.x[i].x());
      if (P.x[i].x() < d) height = std::max(height, P.x[i].y());
      if (seed == P.size() || P.x[i].sum() < P.x[seed].sum()) seed = i;  // the corner at the closed wall
    }
    const auto body = connected_fluid(sim, seed, 2.0 * sim.settings().h());
    Real connected = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i)
      if (body[i]) connected = std::max(connected, P.x[i].x());
    T.push_back(sim.time() / tscale);
    Zp.push_back((front + 0.5 * d) / a);
    Zc.push_back((connected + 0.5 * d) / a);
    Zs.push_back(contour_front(*contour, P.x[seed]) / a);
    Hp.push_back((height + 0.5 * d) / a);
    const int n = static_cast<int>(std::lround(4.0 * width / d));
    Z.push_back(surface_crossing(sim, {0.5 * d, 0.5 * d}, {width, 0.5 * d}, n).x() / a);
    Hh.push_back(surface_crossing(sim, {0.5 * d, 0.5 * d}, {0.5 * d, 2.0 * a}, n).y() / a);
    if (sim.steps() == 1) {
      const auto e = release_errors(sim, a, column_height, g);
      face_err = e[0];
      top_err = e[1];
      inner_err = e[2];
      front0 = front_start(sim, a, column_height, g);
    }
  };
  const auto r = run_builtin("dam-break", {"discretisation.spacing=" + num(dx)}, end, o, on_step);
  fill_common(res, r);
  // The front's history from rest: Z(0) = 1, the column's face (the outermost particle
  // stands at a - dx/2).
  std::vector<Real> TA = T, ZA = Zc, ZS = Zs;
  TA.insert(TA.begin(), 0.0);
  ZA.insert(ZA.begin(), 1.0);
  ZS.insert(ZS.begin(), 1.0);
  const Real Tend = end / tscale;
  char b[600];

  // 1. Arrival times at Martin & Moyce's marks (T <= 3) with one offset for the release.
  const auto mm = marks_of(front_ref, 3.0);
  const auto fit = fit_arrivals(TA, ZA, mm);
  res.measures.push_back({"front: release offset dT = T(Martin & Moyce) - T(SPH), least squares over their " +
                              std::to_string(mm.size()) + " marks with T <= 3, |dT| (dT = " + fmt3(fit.offset) + ")",
                          std::abs(fit.offset), tol(o, 0.2, 0.2), ""});
  // At the coarse test spacing (a/20) the early front is further from its limit; the test
  // tolerances of the residual and the speed still fail a run without shifting, and the
  // height's, the same as at the standard spacing, fails one without the surface
  // gradient correction or with a hundred times the viscosity (docs/validation.md,
  // "dam-break").
  res.measures.push_back({"front: largest |arrival-time residual| at those marks after dT", fit.worst_residual,
                          tol(o, 0.06, 0.15), ""});
  {
    std::string t = "arrival residuals T_k - T_k(SPH) - dT at Z_k =";
    for (std::size_t k = 0; k < mm.size(); ++k) {
      std::snprintf(b, sizeof b, " %.2f: %+.3f%s", mm[k].second, fit.residual[k], k + 1 < mm.size() ? "," : "");
      t += b;
    }
    res.notes.push_back(t);
    // The front read where the kernel sum's region ends, beside the verdict's reading.
    const auto old = fit_arrivals(TA, ZS, mm);
    t = "the front read as the farthest reach of the kernel-sum region C >= 1/2 joined to the column "
        "(validate::contour_front): dT = " + fmt3(old.offset);
    std::snprintf(b, sizeof b, ", largest residual %.3g, speed dZ/dT over 1 <= T <= 3 %.4g; residuals at Z_k =",
                  old.worst_residual, least_squares_slope(T, Zs, 1.0, 3.0));
    t += b;
    for (std::size_t k = 0; k < mm.size(); ++k) {
      std::snprintf(b, sizeof b, " %.2f: %+.3f%s", mm[k].second, old.residual[k], k + 1 < mm.size() ? "," : "");
      t += b;
    }
    res.notes.push_back(t);
  }
  // 2. The front speed over 1 <= T <= 3, SPH at every step against the same fit of the marks.
  std::vector<Real> mT, mZ;
  for (const auto& [t, z] : mm) {
    mT.push_back(t);
    mZ.push_back(z);
  }
  const Real speed_ref = least_squares_slope(mT, mZ, 1.0, 3.0);
  const Real speed = least_squares_slope(T, Zc, 1.0, 3.0);
  std::snprintf(b, sizeof b,
                "front speed dZ/dT, least squares over 1 <= T <= 3 (SPH %.4g, Martin & Moyce %.4g): "
                "relative difference",
                speed, speed_ref);
  res.measures.push_back({b, 100.0 * std::abs(speed / speed_ref - 1.0), tol(o, 7.0, 15.0), "%"});
  // 3. The residual height at their times, within half a mark step (0.111 a / 2).
  Real worst_h = 0.0, worst_h_shift = 0.0, worst_h_tau = nan;
  std::vector<Real> hT, hH;
  for (const auto& row : height_ref) {
    if (row[0] <= 0.0 || row[0] > Tend + 1e-12) continue;
    hT.push_back(row[0]);
    hH.push_back(row[1]);
    const Real e = std::abs(at_time(T, Hh, row[0]) - row[1]);
    if (!(e <= worst_h)) {
      worst_h = e;
      worst_h_tau = row[0];
    }
    // With the front's offset: the experiment at tau is the model at tau - dT.
    const Real es = std::abs(at_time(T, Hh, row[0] - fit.offset) - row[1]);
    worst_h_shift = std::isnan(es) || es > worst_h_shift ? es : worst_h_shift;
  }
  res.measures.push_back({"residual height at the closed wall (kernel sum 1/2), largest |H - H(Martin & Moyce)| "
                              "at their "
                              "tabulated 0 < tau <= 3.1, in a",
                          worst_h, tol(o, 0.055, 0.055), "a"});
  std::snprintf(b, sizeof b,
                "largest height difference at tau = %.2f; with the front's dT applied (SPH at tau - dT) the largest is "
                "%.3g a",
                worst_h_tau, worst_h_shift);
  res.notes.emplace_back(b);

  // 4. The early front against the scheme's converged solution (reported).
  std::vector<Real> cT, cZ;
  if (have_converged) {
    for (const auto& row : read_reference_csv(converged_file)) {
      cT.push_back(row[0]);
      cZ.push_back(row[1]);
    }
    Real worst = 0.0, worst_T = nan;
    for (std::size_t k = 0; k < T.size() && T[k] < 0.8; ++k) {
      const Real e = std::abs(Zc[k] - at_time(cT, cZ, T[k]));
      if (!(e <= worst)) {
        worst = e;
        worst_T = T[k];
      }
    }
    res.measures.push_back({"early front (0 < T < 0.8) against the scheme's converged solution (dx = a/120, "
                                "data/reference/dam_break_sph_converged_front.csv): largest |Z - Z(converged)|, in a",
                            worst, nan, "a", false});
    const Real c1 = arrival_time(cT, cZ, mm.front().second), c2 = arrival_time(cT, cZ, mm[1].second);
    std::snprintf(b, sizeof b,
                  "largest early-front difference at T = %.3f; the converged solution reaches Z = %.2f at T = %.3f and "
                  "%.2f at T = %.3f, this run at T = %.3f and %.3f (Martin & Moyce %.2f and %.2f)",
                  worst_T, mm.front().second, c1, mm[1].second, c2, fit.arrival[0], fit.arrival[1], mm.front().first,
                  mm[1].first);
    res.notes.emplace_back(b);
  } else {
    res.measures.push_back({"early front against the scheme's converged solution: the file " + converged_file.string() +
                                " is missing",
                            nan, nan, "a", false});
  }
  // 5. The start against potential flow (reported).
  res.measures.push_back({"start: first-step acceleration of the front particle against the exact potential flow "
                              "at its "
                              "position (validate::front_start), relative error",
                          100.0 * std::abs(front0.sph / front0.exact - 1.0), nan, "%", false});
  std::snprintf(b, sizeof b,
                "first step from rest against potential flow at t = 0+ (validate::released_column, column a x a): "
                "front particle at (%.4g, %.4g) a: a_x = %.4g g (exact %.4g g); the free face, relative L2 error of "
                "a_x %.3g; the top surface, of a_y %.3g; interior RMS error %.3g g",
                front0.position.x() / a, front0.position.y() / a, front0.sph / g, front0.exact / g, face_err, top_err,
                inner_err);
  res.notes.emplace_back(b);
  // 6. Koshizuka & Oka's front by the same offset method (reported; n^2 = 2, digitised).
  const auto ko = fit_arrivals(TA, ZA, marks_of(ko_ref, 3.0));
  res.measures.push_back({"Koshizuka & Oka (1996) front, n^2 = 2, in Martin & Moyce's scaling: largest arrival "
                              "residual "
                              "after its own offset (dT = " + fmt3(ko.offset) + ")",
                          ko.worst_residual, nan, "", false});

  // The measure used before: pointwise relative error at Martin & Moyce's times, no offset.
  Real worst_front = 0.0, worst_front_T = nan, worst_front_p = 0.0, worst_front_o = 0.0;
  std::vector<Real> rT, rZ;
  for (const auto& [t, z] : mm) {
    rT.push_back(t);
    rZ.push_back(z);
    const Real e = std::abs(at_time(T, Zc, t) - z) / z;
    if (!(e <= worst_front)) {
      worst_front = e;
      worst_front_T = t;
    }
    worst_front_p = std::max(worst_front_p, std::abs(at_time(T, Z, t) - z) / z);
    worst_front_o = std::max(worst_front_o, std::abs(at_time(T, Zp, t) - z) / z);
  }
  std::snprintf(b, sizeof b,
                "without an offset, the largest relative front error at Martin & Moyce's times is %.3g %% (at T = "
                "%.2f); other readings: the kernel sum 1/2 at dx/2 above the floor %.3g %%, the outermost particle "
                "(loose ones included) %.3g %%",
                100.0 * worst_front, worst_front_T, 100.0 * worst_front_p, 100.0 * worst_front_o);
  res.notes.emplace_back(b);
  res.convergence_error = fit.worst_residual;
  std::snprintf(b, sizeof b,
                "contour area (kernel sum 1/2): largest change from the first step %.3g %%, at the end %+.3g %%",
                100.0 * area_drift, 100.0 * (area_end / area0 - 1.0));
  res.notes.emplace_back(b);

  res.panels.push_back({"surge front", "T = t sqrt(g/a)", "Z = z/a", false});
  res.panels.push_back({"residual height at the closed wall", "tau = t sqrt(g/a)", "H = h/a", false});
  res.panels.push_back({"arrival at Martin & Moyce's marks", "Z = z/a", "T(SPH) + dT - T(Martin & Moyce)", false});
  write(o, res, "front.csv", T, Z, "SPH, kernel sum 1/2", "line", 0);
  write(o, res, "front_particle.csv", T, Zp, "SPH, outermost particle", "line", 0);
  write(o, res, "front_connected.csv", TA, ZA, "SPH, connected fluid", "line", 0);
  write(o, res, "front_contour.csv", TA, ZS, "SPH, kernel-sum region joined to the column", "line", 0);
  {
    std::vector<Real> sT;
    for (Real t : TA) sT.push_back(t + fit.offset);
    write(o, res, "front_connected_shifted.csv", sT, ZA, "SPH, connected fluid, T + dT", "line", 0);
  }
  if (have_converged) write(o, res, "front_converged.csv", cT, cZ, "SPH converged (a/120)", "line", 0);
  write(o, res, "front_ref.csv", rT, rZ, "Martin & Moyce 1952", "markers", 0);
  {
    std::vector<Real> kT, kZ;
    for (const auto& [t, z] : marks_of(ko_ref, 3.2)) {
      kT.push_back(t);
      kZ.push_back(z);
    }
    write(o, res, "front_ko.csv", kT, kZ, "Koshizuka & Oka 1996 (n^2 = 2)", "markers", 0);
  }
  write(o, res, "height.csv", T, Hh, "SPH, kernel sum 1/2", "line", 1);
  write(o, res, "height_particle.csv", T, Hp, "SPH, outermost particle", "line", 1);
  write(o, res, "height_ref.csv", hT, hH, "Martin & Moyce 1952", "markers", 1);
  {
    std::vector<Real> z, e;
    for (std::size_t k = 0; k < mm.size(); ++k) {
      z.push_back(mm[k].second);
      e.push_back(-fit.residual[k]);
    }
    write(o, res, "residuals.csv", z, e, "SPH arrival + dT - Martin & Moyce", "markers", 2);
    const Real zmax = mm.back().second;
    write(o, res, "residual_band_hi.csv", {1.0, zmax}, {0.06, 0.06}, "tolerance", "line", 2);
    write(o, res, "residual_band_lo.csv", {1.0, zmax}, {-0.06, -0.06}, "-tolerance", "line", 2);
  }
  return res;
}

}  // namespace isph::validate::detail
