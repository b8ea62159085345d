// The helpers of the validation cases (case_common.hpp).
#include "case_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "isph/validate/probes.hpp"

namespace isph::validate::detail {

/// The spacing of a run: the case's own per resolution, or standard / refinement.
Real spacing(const CaseOptions& o, Real test, Real standard, Real fine) {
  if (o.refinement > 0.0) return standard / o.refinement;
  switch (o.resolution) {
    case Resolution::test: return test;
    case Resolution::standard: return standard;
    case Resolution::fine: return fine;
  }
  return standard;
}

/// A measure's tolerance: the one the case is meant to meet (at the standard resolution,
/// at --fine and in convergence studies), or the one for the coarse test resolution of
/// the ctest label, where the discretisation error is larger.
Real tol(const CaseOptions& o, Real standard, Real test) {
  return o.resolution == Resolution::test && !(o.refinement > 0.0) ? test : standard;
}

std::string num(Real v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

CaseRun run_builtin(const std::string& name, std::vector<std::string> sets, Real end, const CaseOptions& o,
                    const std::function<void(const Simulation<2>&, const CaseSetup&)>& on_step,
                    const std::function<void(const Simulation<2>&)>& at_end) {
  sets.emplace_back("output.pictures=false");
  sets.insert(sets.end(), o.overrides.begin(), o.overrides.end());
  const auto params = load_case(name, sets);
  CaseRun r;
  r.setup = build_case(params);
  RunOptions opt;
  opt.progress = o.progress;
  opt.end_time = end;
  opt.on_step = [&](const Simulation<2>& sim, const CaseSetup& c) {
    if (on_step) on_step(sim, c);
    if (at_end && sim.time() >= end - 1e-9 * std::max<Real>(end, 1.0)) at_end(sim);
  };
  r.summary = run_case(r.setup, params, opt);
  return r;
}

void fill_common(CaseResult& res, const CaseRun& r) {
  res.dx = r.setup.scheme.dx;
  res.fluid = r.summary.fluid;
  res.steps += r.summary.steps;
  res.wall_seconds += r.summary.wall_seconds;
  res.shifting = r.setup.scheme.shifting;
  if (r.summary.failed_solves > 0)
    res.notes.push_back(std::to_string(r.summary.failed_solves) + " pressure solves missed their tolerance");
  // With the wall safeguard off (boundary.wall_clearance = 0) only the pressure keeps the
  // fluid off the walls: the runner's container check counts what crosses a wall line.
  res.notes.push_back("walls: " + std::to_string(r.summary.wall_crossings) +
                      " fluid particle-steps across a wall line (at most " +
                      std::to_string(r.summary.max_wall_crossings) + " in one step), the safeguard "
                      "(boundary.wall_clearance) acting " + std::to_string(r.summary.wall_contacts) + " times");
}

/// Linear interpolation of a sampled history at time t (NaN outside it).
Real at_time(const std::vector<Real>& ts, const std::vector<Real>& ys, Real t) {
  if (ts.empty() || t < ts.front() || t > ts.back()) return std::numeric_limits<Real>::quiet_NaN();
  const auto it = std::lower_bound(ts.begin(), ts.end(), t);
  const auto k = static_cast<std::size_t>(it - ts.begin());
  if (k == 0) return ys.front();
  const Real w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return (1.0 - w) * ys[k - 1] + w * ys[k];
}

void write(const CaseOptions& o, CaseResult& res, const std::string& file, const std::vector<Real>& x,
           const std::vector<Real>& y, const std::string& label, const std::string& style, int panel) {
  if (o.dir.empty()) return;
  write_xy_csv(o.dir / file, x, y);
  res.series.push_back({file, label, style, panel});
}

/// v_theta(r) at the radii rs, averaged over `lines` radial probe lines about the origin
/// (fluid and dummy particles: the dummies carry their wall's velocity).
std::vector<Real> azimuthal_profile(const Simulation<2>& sim, const std::vector<Real>& rs, int lines) {
  std::vector<Vec2> pts;
  for (int l = 0; l < lines; ++l) {
    const Real th = 2.0 * pi * (l + 0.5) / lines;
    for (Real r : rs) pts.push_back(r * Vec2(std::cos(th), std::sin(th)));
  }
  const auto v = sample(sim, pts, ProbeSource::fluid_and_boundary);
  std::vector<Real> out(rs.size(), 0.0);
  for (int l = 0; l < lines; ++l) {
    const Real th = 2.0 * pi * (l + 0.5) / lines;
    const Vec2 e(-std::sin(th), std::cos(th));
    for (std::size_t k = 0; k < rs.size(); ++k) {
      const std::size_t q = static_cast<std::size_t>(l) * rs.size() + k;
      out[k] += (v.u[q] * e.x() + v.v[q] * e.y()) / lines;
    }
  }
  return out;
}

std::vector<Real> linspace(Real a, Real b, int n) {
  std::vector<Real> out;
  for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * k / (n - 1));
  return out;
}

}  // namespace isph::validate::detail
