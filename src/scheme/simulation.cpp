#include "isph/scheme/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "isph/core/error.hpp"
#include "isph/particles/fields.hpp"
#include "isph/scheme/kinematics.hpp"

namespace isph {

namespace {

/// Runs one stage and adds its wall-clock seconds to `sink`: the one place the stages
/// of advance() are timed.
template <class F>
void timed(double& sink, F&& stage) {
  const auto t0 = std::chrono::steady_clock::now();
  stage();
  sink += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

template <int D>
Simulation<D>::Simulation(Particles<D> particles, std::vector<BodyOf<D>> bodies, Settings settings)
    : Simulation(std::move(particles), std::move(bodies), settings,
                 rheology::make_rheology(settings.rheology, settings.mu)) {}

template <int D>
Simulation<D>::Simulation(Particles<D> particles, std::vector<BodyOf<D>> bodies, Settings settings,
                          rheology::Rheology rheology)
    : p_(std::move(particles)), s_(settings), kernel_(make_kernel<D>(s_.kernel, s_.h())) {
  s_.viscous_scheme = resolved_viscous_scheme(s_.viscous_scheme, rheology.newtonian());
  // The Newtonian paths read settings.mu: a Newtonian model of another viscosity would be
  // ignored without a word.
  if (rheology.newtonian() && !(rheology.viscosity(0.0, s_.rheology.temperature) == s_.mu))
    throw std::invalid_argument("Simulation: a Newtonian rheology's viscosity must be settings.mu");
  for (int d = 0; d < D; ++d)
    if (s_.pressure_gradient[d] != 0.0 && !s_.periodic.axis[static_cast<std::size_t>(d)])
      throw std::invalid_argument("Simulation: a pressure gradient can be imposed along a periodic axis only (axis " +
                                  std::to_string(d) + " is not periodic)");
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.kind[i] != Kind::fluid && (p_.body[i] < 0 || p_.body[i] >= static_cast<int>(bodies.size())))
      throw std::invalid_argument("Simulation: boundary particle without a valid body");
    if (p_.kind[i] == Kind::dummy && (p_.mirror[i] < 0 || p_.kind[p_.mirror[i]] != Kind::wall))
      throw std::invalid_argument("Simulation: dummy particle whose mirror is not a wall particle");
  }
  viscous_ = ViscousTerm<D>(s_, std::move(rheology));
  f_.is_fluid.resize(n);
  for (std::size_t i = 0; i < n; ++i) f_.is_fluid[i] = p_.kind[i] == Kind::fluid;
  viscous_.start(p_, f_.is_fluid, s_);
  f_.v_old.resize(n);
  f_.v_star.resize(n);
  f_.acc.resize(n);
  f_.rho_op.assign(n, s_.rho0);
  pressure_ = PressureProjection<D>(n);
  walls_ = WallModel<D>(p_, std::move(bodies), s_, kernel_);
  move_boundaries(t_);
}

template <int D>
Real Simulation<D>::stable_time_step(const std::array<Real, 4>& l) const {
  return std::min({s_.max_dt, l[0], l[1], l[2], l[3]});
}

template <int D>
StepReport Simulation<D>::advance(Real dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("Simulation::advance: dt must be positive");
  report_ = StepReport{};
  report_.dt = dt;
  const NeighborList& nl = search_.list();
  const PairCache<D>& pc = search_.pairs();
  // The walls move to the new time first: the viscous term and the projection see the
  // boundary velocities of t + dt (paper section 5.1).
  timed(times_.boundaries, [&] { move_boundaries(t_ + dt); });
  timed(times_.neighbors, [&] {
    // Every reorder_interval steps the particles are first renumbered along the cells'
    // space-filling curve (not physics: only the order of sums changes), so that the
    // neighbour loops read memory nearly in sequence.
    if (s_.reorder_interval > 0 && step_ % s_.reorder_interval == 0) reorder_particles();
    update_neighbors();
  });
  timed(times_.free_surface, [&] { detect_free_surface(); });
  timed(times_.predict, [&] { predict(dt); });
  timed(times_.assembly, [&] {
    pressure_.find_contacts(p_, f_, nl, pc, kernel_, s_);
    pressure_.assemble(dt, p_, f_, walls_, nl, pc, search_.cells(), s_, report_);
  });
  timed(times_.solve, [&] {
    pressure_.solve(p_.size(), s_, report_);
    pressure_.scatter(p_, f_, walls_, nl, pc, kernel_, s_, report_);
  });
  timed(times_.correct, [&] { correct(dt); });
  timed(times_.advect, [&] {
    advect(dt);
    if (s_.shifting) shift_particles(dt);
    if (s_.wall_clearance > 0.0) keep_off_walls();
  });
  t_ += dt;
  ++step_;

  // The first fluid particle with a non-finite value, if any (a minimum: the same for any
  // thread count).
  const auto n = static_cast<std::int64_t>(p_.size());
  std::int64_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::int64_t i = 0; i < n; ++i)
    if (f_.is_fluid[i] && (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.p[i])))
      bad = std::min(bad, i);
  if (bad < n) {
    const auto i = static_cast<std::size_t>(bad);
    std::ostringstream msg;
    msg << "the solution diverged at step " << step_ << ", t = " << t_ << " s: fluid particle " << p_.id[i]
        << " has a non-finite value (x = " << p_.x[i].transpose() << ", v = " << p_.v[i].transpose()
        << ", p = " << p_.p[i] << ")";
    throw DivergenceError(msg.str());
  }
  return report_;
}

template <int D>
void Simulation<D>::update_neighbors() {
  search_.update(p_, f_.is_fluid, s_, kernel_);
  walls_.update_pair_factors(p_, f_.is_fluid, search_.list(), s_);
}

template <int D>
void Simulation<D>::predict(Real dt) {
  const auto n = static_cast<std::int64_t>(p_.size());
  const FrameAt frame = frame_at(t_);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    f_.v_old[i] = p_.v[i];
    f_.acc[i] = f_.is_fluid[i] ? frame.body_force(p_.x[i], p_.v[i]) : Vec<D>::Zero();
  }
  viscous_.predict(viscous_inputs(), dt, f_.acc, f_.v_star, report_);
}

template <int D>
void Simulation<D>::solve_pressure(Real dt) {
  report_.dt = dt;
  pressure_.find_contacts(p_, f_, search_.list(), search_.pairs(), kernel_, s_);
  pressure_.assemble(dt, p_, f_, walls_, search_.list(), search_.pairs(), search_.cells(), s_, report_);
  pressure_.solve(p_.size(), s_, report_);
  pressure_.scatter(p_, f_, walls_, search_.list(), search_.pairs(), kernel_, s_, report_);
}

template <int D>
void Simulation<D>::permute(const std::vector<std::int32_t>& order) {
  const std::size_t n = p_.size();
  // new_of[old] = new: every stored particle index is mapped through it.
  // Scratch kept from one renumbering to the next: the time loop does not allocate.
  new_of_.resize(n);
  for (std::size_t k = 0; k < n; ++k) new_of_[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
  // Every per-particle field, through the registries of its owners.
  permute_fields(p_, order, permute_done_);
  p_.remap_indices(new_of_);
  permute_fields(f_, order, permute_done_);
  permute_fields(pressure_, order, permute_done_);
  permute_fields(walls_, order, permute_done_);
  permute_fields(viscous_, order, permute_done_);
  // The stored particle indices of the stages, and what a renumbering invalidates: a
  // kept AMG hierarchy, the Verlet list. The neighbour list and its pair data refer to
  // the old numbering: update_neighbors() rebuilds them (advance() calls it right after
  // the reorder; restore_order() drops them).
  walls_.renumber(order, new_of_);
  pressure_.renumbered();
  search_.renumbered();
}

template <int D>
void Simulation<D>::reorder_particles() {
  if (const auto* order = search_.renumbering(p_.x, s_)) permute(*order);
}

template <int D>
void Simulation<D>::restore_order(const std::vector<std::int64_t>& ids) {
  const std::size_t n = p_.size();
  if (ids.size() != n) throw std::invalid_argument("Simulation::restore_order: the number of ids differs");
  std::vector<std::size_t> by_id = p_.by_id();
  std::vector<std::int32_t> order(n);
  std::vector<std::uint8_t> taken(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    // The present index of ids[k]: a binary search over the present ids, sorted.
    const auto it = std::lower_bound(by_id.begin(), by_id.end(), ids[k],
                                     [&](std::size_t i, std::int64_t v) { return p_.id[i] < v; });
    if (it == by_id.end() || p_.id[*it] != ids[k] || taken[*it])
      throw std::invalid_argument("Simulation::restore_order: the ids are not a permutation of the particles' ids");
    taken[*it] = 1;
    order[k] = static_cast<std::int32_t>(*it);
  }
  permute(order);
  // The neighbour data of the old numbering goes (the positions may be a failed step's,
  // not fit for a search); the next step rebuilds it.
  search_.drop();
}

template <int D>
Vec<D> Simulation<D>::viscous_pair_force(std::size_t i, std::size_t j) const {
  const Vec<D> rij = s_.periodic.nearest(p_.x[i] - p_.x[j]);
  const Real r = rij.norm();
  const Real eta2 = 0.01 * s_.h() * s_.h();
  const Vec<D> g =
      std::visit([&](const auto& k) -> Vec<D> { return grad_W<std::decay_t<decltype(k)>, D>(k, rij, r); }, kernel_);
  return viscous_pair(i, j, rij, g, rij.dot(g) / (r * r + eta2), wall_beta(i, j), wall_offset(i, j));
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace isph
