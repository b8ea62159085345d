#include "isph/scheme/simulation.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <omp.h>

#include "isph/core/error.hpp"
#include "isph/core/growth.hpp"
#include "isph/operators/operators.hpp"

namespace isph {

namespace {

class StageTimer {
 public:
  explicit StageTimer(double& sink) : sink_(sink), t0_(std::chrono::steady_clock::now()) {}
  ~StageTimer() { sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& sink_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace

template <int D>
Simulation<D>::Simulation(Particles<D> particles, std::vector<Body> bodies, SchemeSettings settings)
    : p_(std::move(particles)), bodies_(std::move(bodies)), s_(settings), kernel_(make_kernel<D>(s_.kernel, s_.h())) {
  const std::size_t n = p_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.kind[i] != Kind::fluid && (p_.body[i] < 0 || p_.body[i] >= static_cast<int>(bodies_.size())))
      throw std::invalid_argument("Simulation: boundary particle without a valid body");
    if (p_.kind[i] == Kind::dummy && (p_.mirror[i] < 0 || p_.kind[p_.mirror[i]] != Kind::wall))
      throw std::invalid_argument("Simulation: dummy particle whose mirror is not a wall particle");
  }
  if (s_.viscous_operator == ViscousOperator::monaghan && s_.viscous_scheme == ViscousScheme::backward_euler)
    throw std::invalid_argument(
        "Simulation: the Monaghan viscous operator couples the velocity components and is available with the "
        "explicit viscous step only");
  is_fluid_.resize(n);
  for (std::size_t i = 0; i < n; ++i) is_fluid_[i] = p_.kind[i] == Kind::fluid;
  v_old_.resize(n);
  v_star_.resize(n);
  acc_.resize(n);
  rho_op_.assign(n, s_.rho0);
  div_.assign(n, 0.0);
  is_unknown_.assign(n, 0);
  unknown_of_.assign(n, -1);
  column_.assign(n, -1);
  want_div_.assign(n, 0);
  // Pressure groups: each wall particle with the dummy particles that mirror it.
  group_offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (p_.kind[i] == Kind::dummy) ++group_offsets_[p_.mirror[i] + 1];
  for (std::size_t i = 0; i < n; ++i) group_offsets_[i + 1] += group_offsets_[i];
  group_members_.resize(static_cast<std::size_t>(group_offsets_[n]));
  {
    std::vector<std::int64_t> fill(group_offsets_.begin(), group_offsets_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (p_.kind[i] == Kind::dummy) group_members_[fill[p_.mirror[i]]++] = static_cast<std::int32_t>(i);
  }
  // A wall particle between two dummy columns holds no unknown; its pressure (for output
  // and loads) is the kernel-weighted mean of the wall particles of its body around it
  // that do. The body is rigid, so the weights are fixed: computed once, from x0.
  {
    CellList<D> cells;
    NeighborList nl;
    cells.build(p_.x0, 2.0 * s_.h(), s_.periodic);
    cells.neighbors(p_.x0, nl);
    std::visit(
        [&](const auto& k) {
          between_offsets_.assign(1, 0);
          for (std::size_t i = 0; i < n; ++i) {
            if (p_.kind[i] != Kind::wall || group_end(i) > 0) continue;
            between_walls_.push_back(static_cast<std::int32_t>(i));
            for (auto q = nl.begin(i); q < nl.end(i); ++q) {
              const auto j = nl.indices[q];
              if (p_.kind[j] != Kind::wall || group_end(j) == 0 || p_.body[j] != p_.body[i]) continue;
              between_sources_.push_back(j);
              between_weights_.push_back(k.W(s_.periodic.nearest(p_.x0[i] - p_.x0[j]).norm()));
            }
            between_offsets_.push_back(static_cast<std::int64_t>(between_sources_.size()));
          }
        },
        kernel_);
  }
  move_boundaries(t_);
}

template <int D>
typename Simulation<D>::FrameAt Simulation<D>::frame_at(Real t) const {
  FrameAt f;
  f.gravity = s_.gravity;
  f.centre = Vec<D>::Zero();
  if (!s_.frame.rotating) return f;
  const MotionLaw& m = s_.frame.rotation;
  // Gravity is fixed in the inertial frame, so in the turning frame it turns back by
  // the frame's angle.
  f.gravity = rotate(s_.gravity, -m.angle(t));
  f.centre = m.centre;
  f.w = m.angular_velocity(t);
  f.dw = m.angular_acceleration(t);
  f.centrifugal = s_.frame.centrifugal;
  f.coriolis = s_.frame.coriolis;
  f.euler = s_.frame.euler;
  return f;
}

template <int D>
std::array<Real, 4> Simulation<D>::time_step_limits() const {
  Real vmax = 0.0, fmax = 0.0;
  Vec<D> fdir = Vec<D>::Zero();
  const FrameAt frame = frame_at(t_);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    vmax = std::max(vmax, p_.v[i].norm());
    if (!is_fluid_[i]) continue;
    const Vec<D> f = frame.body_force(p_.x[i], p_.v[i]);
    if (f.norm() > fmax) {
      fmax = f.norm();
      fdir = f / fmax;
    }
  }
  // The fluid's extent along the strongest body force: the depth of the hydrostatic
  // pressure scale p / rho = |F| L of the pressure term below.
  Real lo = std::numeric_limits<Real>::infinity(), hi = -lo;
  if (s_.pressure_factor > 0.0 && fmax > 0.0)
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (is_fluid_[i]) {
        lo = std::min(lo, p_.x[i].dot(fdir));
        hi = std::max(hi, p_.x[i].dot(fdir));
      }
  const Real depth = hi > lo ? hi - lo : 0.0;
  const Real h = s_.h(), inf = std::numeric_limits<Real>::infinity();
  return {vmax > 0.0 ? s_.cfl * h / vmax : inf,                     // Eq. 14, CFL term
          fmax > 0.0 ? s_.force_factor * std::sqrt(h / fmax) : inf,  // Eq. 14, force term
          // Morris (1997); the implicit viscous step has no such limit.
          s_.nu() > 0.0 && s_.viscous_scheme == ViscousScheme::forward_euler ? s_.viscous_factor * h * h / s_.nu()
                                                                             : inf,
          // Eq. 10 sums (p_i + p_j) grad W_ij: under a pressure p, a particle moved by delta
          // off its neighbours' lattice feels 2 (p / rho) sum_j V_j (grad grad W_ij) delta,
          // a spring of frequency omega = c_p sqrt(2 K) with c_p = sqrt(p / rho) and
          // K h^2 = 0.72 (cubic spline, h = 1.3 dx, square lattice; 2.3 for the stiffest
          // lattice wave). The projection does not see it (it is not in Eq. 13), and the
          // explicit update (Eq. 6, then the position update) holds only for omega dt < 2:
          // dt < 1.66 h / c_p for a lone particle, 0.92 h / c_p for the stiffest wave (Swegle
          // et al. 1995 found this pressure term in SPH's dispersion relation). p ~ rho g H is
          // set by the depth and not by dx, so the force term (dt ~ sqrt(h)) outgrows this
          // limit (dt ~ h) at fine spacing: the 300k dam-break-bench blew up at dt = 3.7 h / c_p.
          // c_p is taken from the hydrostatic scale, sqrt(|F| L), not from the last solve:
          // the solved pressure carries noise that grows as 1 / dt (a particle that joins the
          // interior brings an O(1) divergence), and a step cut by it raised it further
          // (dam-break-bench at 20k: -1.0 to +0.43 MPa at t = 0.43 s; docs/numerics.md).
          s_.pressure_factor > 0.0 && depth > 0.0 ? s_.pressure_factor * h / std::sqrt(fmax * depth) : inf};
}

template <int D>
Real Simulation<D>::stable_time_step(const std::array<Real, 4>& l) const {
  return std::min({s_.max_dt, l[0], l[1], l[2], l[3]});
}

template <int D>
void Simulation<D>::move_boundaries(Real t) {
  t_bodies_ = t;
  // Each body's rotation at t once (the same cos and sin for all its particles).
  pose_.resize(bodies_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Real theta = bodies_[b].position.angle(t);
    pose_[b] = {std::cos(theta), std::sin(theta)};
  }
  const auto n = static_cast<std::int64_t>(p_.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (is_fluid_[i]) continue;
    const Body& b = bodies_[p_.body[i]];
    const auto [c, sn] = pose_[p_.body[i]];
    const Vec<D>& centre = b.position.centre;
    p_.x[i] = b.position.kind == MotionLaw::Kind::fixed ? p_.x0[i] : Vec<D>(centre + rotate(p_.x0[i] - centre, c, sn));
    p_.v[i] = b.velocity_at(p_.x[i], t);
    p_.n[i] = rotate(p_.n0[i], c, sn);
  }
}

namespace {

/// a[k] = a_old[order[k]], in place: each cycle of the permutation is followed once, so
/// that no second array is needed. `done` is scratch of one byte a particle.
template <class T>
void gather(std::vector<T>& a, const std::vector<std::int32_t>& order, std::vector<std::uint8_t>& done) {
  const std::size_t n = order.size();
  if (a.size() != n) return;  // scratch not sized yet: nothing to carry
  done.assign(n, 0);
  for (std::size_t s = 0; s < n; ++s) {
    if (done[s]) continue;
    // The cycle s <- order[s] <- order[order[s]] ... back to s.
    T first = a[s];
    std::size_t k = s;
    for (;;) {
      done[k] = 1;
      const auto j = static_cast<std::size_t>(order[k]);
      if (j == s) {
        a[k] = first;
        break;
      }
      a[k] = a[j];
      k = j;
    }
  }
}

}  // namespace

template <int D>
void Simulation<D>::permute(const std::vector<std::int32_t>& order) {
  const std::size_t n = p_.size();
  // new_of[old] = new: every stored particle index is mapped through it.
  // Scratch kept from one renumbering to the next: the time loop does not allocate.
  auto& new_of = new_of_;
  auto& done = permute_done_;
  new_of.resize(n);
  for (std::size_t k = 0; k < n; ++k) new_of[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
  auto remap = [&](std::int32_t& j) {
    if (j >= 0) j = new_of[static_cast<std::size_t>(j)];
  };
  // The particle set, field by field (particles.hpp).
  gather(p_.x, order, done);
  gather(p_.v, order, done);
  gather(p_.x0, order, done);
  gather(p_.m, order, done);
  gather(p_.rho, order, done);
  gather(p_.p, order, done);
  gather(p_.kind, order, done);
  gather(p_.body, order, done);
  gather(p_.mirror, order, done);
  for (auto& j : p_.mirror) remap(j);
  gather(p_.free_surface, order, done);
  gather(p_.id, order, done);
  gather(p_.n0, order, done);
  gather(p_.n, order, done);
  // The scheme's per-particle arrays. Most are refilled every step before they are read;
  // they are permuted all the same, so that no array is ever out of step with p_.
  gather(is_fluid_, order, done);
  gather(v_old_, order, done);
  gather(v_star_, order, done);
  gather(acc_, order, done);
  gather(rho_op_, order, done);
  gather(div_, order, done);
  gather(is_unknown_, order, done);
  gather(want_div_, order, done);
  gather(unknown_of_, order, done);
  gather(column_, order, done);
  gather(near_wall_, order, done);
  ++numbering_;  // a kept AMG hierarchy belongs to the old numbering
  // The Verlet list holds old indices: the next search starts it afresh.
  verlet_.offsets.clear();
  verlet_.indices.clear();
  x_verlet_.clear();
  // Pressure groups (CSR by particle): each wall particle keeps its dummies in the same
  // sequence, so the sums over a group are taken in the same order as before.
  {
    auto& offsets = group_offsets_spare_;
    auto& members = group_members_spare_;
    offsets.assign(n + 1, 0);
    members.resize(group_members_.size());
    for (std::size_t k = 0; k < n; ++k) {
      const auto old = static_cast<std::size_t>(order[k]);
      auto w = offsets[k];
      for (auto e = group_offsets_[old]; e < group_offsets_[old + 1]; ++e)
        members[static_cast<std::size_t>(w++)] = new_of[static_cast<std::size_t>(group_members_[e])];
      offsets[k + 1] = w;
    }
    group_offsets_.swap(offsets);
    group_members_.swap(members);
  }
  // Wall particles between dummy columns: the same list, in the same sequence, renumbered.
  for (auto& j : between_walls_) remap(j);
  for (auto& j : between_sources_) remap(j);
  // The neighbour list and its pair data refer to the old numbering: update_neighbors()
  // rebuilds them (advance() calls it right after the reorder; restore_order() drops them).
}

template <int D>
void Simulation<D>::reorder_particles() {
  cells_.build(p_.x, s_.h() * 2.0, s_.periodic);
  cells_.space_filling_order(order_);
  bool identity = true;
  for (std::size_t k = 0; k < order_.size() && identity; ++k) identity = order_[k] == static_cast<std::int32_t>(k);
  if (!identity) permute(order_);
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
  nl_.offsets.clear();
  nl_.indices.clear();
}

template <int D>
void Simulation<D>::find_neighbors() {
  const Real support = s_.h() * 2.0;
  if (!(s_.neighbour_skin > 0.0)) {
    cells_.build(p_.x, support, s_.periodic);
    // Boundary particles get only their fluid neighbours: no equation of the scheme
    // couples two boundary particles, and this halves the pairs.
    cells_.neighbors(p_.x, nl_, &is_fluid_);
    return;
  }
  const Real skin = s_.neighbour_skin * s_.dx;
  const auto n = static_cast<std::int64_t>(p_.size());
  // A pair closer than 2h now was within 2h + skin when the list was built if no particle
  // has since moved by half the skin or more.
  const bool from_saved = verlet_from_saved_ && x_verlet_.size() == p_.size();
  verlet_from_saved_ = false;
  bool rebuild = from_saved || verlet_.particles() != p_.size() || x_verlet_.size() != p_.size();
  if (!rebuild) {
    Real moved = 0.0;
#pragma omp parallel for schedule(static) reduction(max : moved)
    for (std::int64_t i = 0; i < n; ++i) moved = std::max(moved, s_.periodic.nearest(p_.x[i] - x_verlet_[i]).norm());
    rebuild = 2.0 * moved >= skin;
  }
  if (rebuild) {
    if (!from_saved) x_verlet_ = p_.x;
    cells_.build(x_verlet_, support + skin, s_.periodic);
    cells_.neighbors(x_verlet_, verlet_, &is_fluid_);
    ++verlet_builds_;
  }
  // The pairs within 2h, in the Verlet list's order: those of particle i go to the front
  // of its own stretch of the Verlet list, which is then closed up.
  const Real r2 = support * support;
  const bool wrap = s_.periodic.any();
  nl_.offsets.resize(static_cast<std::size_t>(n) + 1);
  resize_discarding(nl_.indices, verlet_.indices.size());
  verlet_keep_.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const Vec<D> xi = p_.x[i];
    auto w = verlet_.begin(i);
    for (auto e = verlet_.begin(i); e < verlet_.end(i); ++e) {
      const std::int32_t j = verlet_.indices[e];
      const Vec<D> d = wrap ? s_.periodic.nearest(xi - p_.x[j]) : Vec<D>(xi - p_.x[j]);
      nl_.indices[w] = j;
      w += d.squaredNorm() < r2;
    }
    verlet_keep_[i] = w - verlet_.begin(i);
  }
  nl_.offsets[0] = 0;
  for (std::int64_t i = 0; i < n; ++i) nl_.offsets[i + 1] = nl_.offsets[i] + verlet_keep_[i];
  // Closing up moves each stretch toward the front, never past its own start: in order.
  for (std::int64_t i = 0; i < n; ++i)
    if (nl_.offsets[i] != verlet_.begin(i))
      std::copy_n(nl_.indices.begin() + verlet_.begin(i), verlet_keep_[i], nl_.indices.begin() + nl_.offsets[i]);
  nl_.indices.resize(static_cast<std::size_t>(nl_.offsets[n]));
}

template <int D>
void Simulation<D>::update_neighbors() {
  find_neighbors();
  // The kernel of every pair once; the stages up to the correction read it.
  // With the summation density of Eq. 8, which detect_free_surface() reads.
  std::visit([&](const auto& k) { compute_pairs<D>(k, p_.x, nl_, s_.periodic, p_.m, pc_, p_.rho); }, kernel_);
  if (s_.viscous_wall == ViscousWall::extrapolated) {
    resize_discarding(beta_, nl_.pairs());
    resize_discarding(offset_, nl_.pairs());
    const auto n = static_cast<std::int64_t>(p_.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
      for (auto e = nl_.begin(i); e < nl_.end(i); ++e) {
        const auto j = static_cast<std::size_t>(nl_.indices[e]);
        beta_[e] = wall_beta(static_cast<std::size_t>(i), j);
        offset_[e] = wall_offset(static_cast<std::size_t>(i), j);
      }
  }
}

template <int D>
Vec<D> Simulation<D>::wall_offset(std::size_t i, std::size_t j) const {
  if (s_.viscous_wall != ViscousWall::extrapolated || !is_fluid_[i] || is_fluid_[j]) return Vec<D>::Zero();
  // The extrapolation is of the fluid's velocity relative to the body: on a turning wall
  // the rigid velocity differs between x_i and x_j, and extrapolating the absolute
  // velocity would shear a fluid that turns with the body (docs/numerics.md).
  const Real beta = wall_beta(i, j);
  const Vec<D> vi_body = bodies_[p_.body[j]].velocity_at(p_.x[i], t_bodies_);
  return (1.0 - 1.0 / beta) * (vi_body - p_.v[j]);
}

template <int D>
Vec<D> Simulation<D>::viscous_pair(std::size_t i, std::size_t j, const Vec<D>& rij, const Vec<D>& g, Real f,
                                   Real beta, const Vec<D>& offset) const {
  const Vec<D> dv = beta * (p_.v[i] - p_.v[j] - offset);
  const Real c = p_.m[i] * s_.mu * p_.m[j] / (rho_op_[i] * rho_op_[j]);
  if (s_.viscous_operator == ViscousOperator::monaghan)
    return ops::monaghan_pair<D>(c, rij, g, 0.01 * s_.h() * s_.h(), dv);
  return ops::morris_pair<D>(c, f, dv);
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

template <int D>
Real Simulation<D>::wall_beta(std::size_t i, std::size_t j) const {
  if (s_.viscous_wall != ViscousWall::extrapolated || !is_fluid_[i] || is_fluid_[j]) return 1.0;
  // Morris, Fox & Zhu (1997): the boundary particle's velocity is the fluid's extrapolated
  // through the wall line, v_j = v_w - (d_j / d_i)(v_i - v_w), so v_i - v_j = beta (v_i - v_w).
  const std::size_t w = p_.kind[j] == Kind::dummy ? static_cast<std::size_t>(p_.mirror[j]) : j;
  const Vec<D>& nw = p_.n[w];  // outward, away from the fluid
  const Real dj = std::max<Real>(0.0, s_.periodic.nearest(p_.x[j] - p_.x[w]).dot(nw));
  const Real di = s_.periodic.nearest(p_.x[w] - p_.x[i]).dot(nw);
  if (!(di > 0.0)) return s_.viscous_wall_beta_max;
  return std::min(s_.viscous_wall_beta_max, 1.0 + dj / di);
}

template <int D>
void Simulation<D>::detect_free_surface() {
  // p_.rho is Eq. 8's summation density, computed with the pairs (update_neighbors).
  const Real limit = s_.free_surface_threshold * s_.rho0;
  const auto n = static_cast<std::int64_t>(p_.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    // Only fluid particles can be on the free surface; a wall particle takes its
    // pressure from the fluid next to it (and p = 0 when no fluid is near). Boundary
    // particles carry the reference density (their lists hold only fluid neighbours).
    if (!is_fluid_[i]) {
      p_.rho[i] = s_.rho0;
      rho_op_[i] = s_.rho0;
      p_.free_surface[i] = 0;
      continue;
    }
    rho_op_[i] = s_.operator_density == OperatorDensity::summation ? p_.rho[i] : s_.rho0;
    // Section 5.2 (after Shao 2012): the summation density of Eq. 8 has dropped
    // below the threshold.
    p_.free_surface[i] = p_.rho[i] < limit;
  }
}

template <int D>
void Simulation<D>::predict(Real dt) {
  StageTimer timer(times_.predict);
  const auto n = static_cast<std::int64_t>(p_.size());
  const FrameAt frame = frame_at(t_);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    v_old_[i] = p_.v[i];
    acc_[i] = is_fluid_[i] ? frame.body_force(p_.x[i], p_.v[i]) : Vec<D>::Zero();
  }
  if (s_.viscous_scheme == ViscousScheme::backward_euler) {
    // (I - dt L) v~ = v^n, warm-started from v^n, then v* = v~ + dt F: the body force is
    // added after the implicit viscous sub-step, not diffused by it, or the part of it
    // that the pressure balances leaks into the no-slip walls (docs/numerics.md).
    std::copy(p_.v.begin(), p_.v.end(), v_star_.begin());
    const bool extrapolated = s_.viscous_wall == ViscousWall::extrapolated;
    viscous_.assemble(pc_, s_.mu, dt, p_.v, p_.m, rho_op_, nl_, is_fluid_, extrapolated ? &beta_ : nullptr,
                      extrapolated ? &offset_ : nullptr);
    const auto res = viscous_.solve(p_.v, v_star_, s_.viscous_solver);
    report_.viscous_iterations = res.iterations;
    report_.viscous_residual = res.residual;
    report_.viscous_converged = res.converged;
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
      if (is_fluid_[i]) v_star_[i] += dt * acc_[i];
    return;
  }
  const bool extrapolated = s_.viscous_wall == ViscousWall::extrapolated;
  if (s_.viscous_operator == ViscousOperator::monaghan)
    ops::viscous_acceleration_monaghan<D>(pc_, s_.mu, 0.01 * s_.h() * s_.h(), p_.v, p_.m, rho_op_, nl_, is_fluid_,
                                          acc_, extrapolated ? &beta_ : nullptr, extrapolated ? &offset_ : nullptr);
  else
    ops::viscous_acceleration<D>(pc_, s_.mu, p_.v, p_.m, rho_op_, nl_, is_fluid_, acc_,
                                 extrapolated ? &beta_ : nullptr, extrapolated ? &offset_ : nullptr);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) v_star_[i] = is_fluid_[i] ? Vec<D>(p_.v[i] + dt * acc_[i]) : p_.v[i];
}

template <int D>
void Simulation<D>::solve_pressure(Real dt) {
  const std::size_t n = p_.size();
  {
    StageTimer timer(times_.assembly);
    // Unknowns: fluid and wall particles off the free surface. Free-surface particles
    // are Dirichlet p = 0; a dummy particle takes its wall particle's pressure
    // (homogeneous Neumann, paper section 5.1), so it is folded into that column.
    int rows = 0;
    const auto nn = static_cast<std::int64_t>(n);
    std::int64_t surface = 0;
#pragma omp parallel for schedule(static) reduction(+ : surface)
    for (std::int64_t i = 0; i < nn; ++i) {
      if (is_fluid_[i]) {
        is_unknown_[i] = !p_.free_surface[i];
        surface += p_.free_surface[i];
        continue;
      }
      // A wall particle with no dummy column carries no mass and no equation. A wall
      // group whose fluid neighbours are all on the free surface is on the free surface
      // itself (p = 0): its only couplings would be Dirichlet ones, and p = rhs / diag
      // from a handful of surface particles is noise that splashes them off the wall.
      bool wet = false;
      if (p_.kind[i] == Kind::wall && group_end(i) > 0) {
        for (auto g = group_begin(i); g < group_end(i) && !wet; ++g) {
          const auto q = group_member(i, g);
          for (auto e = nl_.begin(q); e < nl_.end(q) && !wet; ++e) {
            const auto j = nl_.indices[e];
            wet = is_fluid_[j] && !p_.free_surface[j];
          }
        }
      }
      is_unknown_[i] = wet;
    }
    // Unknowns numbered cell by cell (the neighbour search's order), not by particle
    // index: a row's neighbours are visited cell by cell, so the solver reads its
    // vectors almost in order.
    // With a kept AMG hierarchy, row_place_ records the particle of each unknown.
    row_place_.clear();
    const bool place_rows = keep_amg();
    for (const auto i : cells_.order()) {
      unknown_of_[i] = is_unknown_[i] ? rows++ : -1;
      if (place_rows && is_unknown_[i]) row_place_.push_back(static_cast<int>(i));
    }
    // The column each particle's pressure enters: its own unknown, or for a dummy its
    // wall particle's (-1: Dirichlet p = 0 on the free surface, or no equation).
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < nn; ++i)
      column_[i] = unknown_of_[p_.kind[i] == Kind::dummy ? static_cast<std::size_t>(p_.mirror[i]) : i];
    // The divergence is needed at every particle of an unknown's group.
    for (std::size_t i = 0; i < n; ++i)
      want_div_[i] = is_unknown_[i] || (p_.kind[i] == Kind::dummy && is_unknown_[p_.mirror[i]]);
    // At a boundary particle only its fluid neighbours count, as in the Laplacian: the
    // velocity jump between two bodies (the turning tank's dummies beside the barrel's at
    // rest) is not a source of the fluid's pressure. Counted, it gave the corner wall
    // groups, which touch few fluid particles, pressures of -90 kPa.
    ops::velocity_divergence<D>(pc_, v_star_, p_.m, rho_op_, nl_, want_div_, div_, &is_fluid_);

    capacity_.assign(static_cast<std::size_t>(rows), 0);
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_unknown_[i]) continue;
      int cap = 1;
      for (auto g = group_begin(i); g < group_end(i); ++g) {
        const auto q = group_member(i, g);
        cap += static_cast<int>(nl_.end(q) - nl_.begin(q));
      }
      capacity_[unknown_of_[i]] = cap;
    }
    csr_.reset(capacity_, rows, A_);
    row_isolated_.assign(static_cast<std::size_t>(rows), 0);
    b_.resize(rows);
    x_.resize(rows);

    const auto ni = static_cast<std::int64_t>(n);
#pragma omp parallel
    {
#pragma omp single
      slots_.resize(static_cast<std::size_t>(omp_get_num_threads()));
      std::vector<int>& slot = slots_[static_cast<std::size_t>(omp_get_thread_num())];
      if (slot.size() < static_cast<std::size_t>(rows)) slot.resize(static_cast<std::size_t>(rows), -1);
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t i = 0; i < ni; ++i) {
      if (!is_unknown_[i]) continue;
      const int r = unknown_of_[i];
      int* cols = csr_.cols(r);
      Real* vals = csr_.vals(r);
      int len = 1;
      Real diag = 0.0, rhs = 0.0;
      // A wall particle and the dummy particles that copy its pressure share one
      // unknown, so its equation is the volume-weighted sum of the equations of the
      // whole group (a fluid particle's group is itself). Weighting every row by its
      // volume V_i makes the pair terms V_i a_ij symmetric, so that the discrete fluxes
      // balance and the whole velocity jump at a wall acts as a source, also the part
      // that the kernel spreads onto the dummy layers.
      for (auto g = group_begin(i); g < group_end(i); ++g) {
        const auto q = group_member(i, g);
        const Real Vq = p_.m[q] / rho_op_[q];
        for (auto e = nl_.begin(q); e < nl_.end(q); ++e) {
          const auto j = nl_.indices[e];
          // Between two boundary particles there is no equation to satisfy: the wall
          // pressure is the Neumann extension of the fluid's (dp/dn = 0), not a field
          // of its own. Coupling walls to walls would let pressure diffuse along the
          // wall layers to the dry wall above the free surface and leak the source.
          if (!is_fluid_[q] && !is_fluid_[j]) continue;
          const int col = column_[j];
          if (col == r) continue;  // the same unknown on both sides: p_q - p_j = 0
          // Eq. 13 with the sign turned so the diagonal is positive:
          //   sum_j a_qj (p_q - p_j) = -div v*_q / dt,  a_qj = -laplacian_coefficient >= 0.
          const Real a = -Vq * ops::laplacian_coefficient(pc_.f[e], p_.m[j], rho_op_[q], rho_op_[j]);
          diag += a;
          if (col < 0) continue;  // Dirichlet p = 0 on the free surface
          int& at = slot[static_cast<std::size_t>(col)];
          if (at < 0) {
            at = len;
            cols[len] = col;
            vals[len] = -a;
            ++len;
          } else {
            vals[at] -= a;
          }
        }
        // Eq. 5, divergence-free source.
        Real src = -div_[q] / dt;
        if (s_.source == SourceTerm::density_invariant && is_fluid_[q]) {
          // Shao & Lo (2003): div((1/rho) grad p) = (rho0 - rho*) / (rho0 dt^2), with the
          // intermediate density rho* = rho^n (1 - dt div v*) from Eq. 1.
          const Real rho_star = p_.rho[q] * (1.0 - dt * div_[q]);
          src = -(s_.rho0 - rho_star) / (s_.rho0 * dt * dt);
        }
        rhs += Vq * src;
      }
      for (int e = 1; e < len; ++e) slot[static_cast<std::size_t>(cols[e])] = -1;
      row_isolated_[r] = !(diag > 0.0);
      if (row_isolated_[r]) {  // nothing couples this unknown to the rest: p = 0
        diag = 1.0;
        len = 1;
        rhs = 0.0;
      }
      cols[0] = r;
      vals[0] = diag;
      // The row stays in the order its columns were met: the slot map already merged
      // the repeated ones, and the matrix-vector products, the Jacobi diagonal and
      // hypre's IJ interface take any column order (sorting cost 5 % of the step).
      csr_.finish_row_unsorted(r, len);
      b_[r] = rhs;
      x_[r] = p_.p[i];  // warm start from the last step's pressure
    }
    }
    csr_.build(A_);
    report_.free_surface = static_cast<std::size_t>(surface);
    closed_ = surface == 0;
    fix_closed_domain();
  }
  {
    StageTimer timer(times_.solve);
    // A kept AMG hierarchy stays valid in the particles' numbering, which changes only
    // when they are renumbered (permute); the unknowns' own numbering changes every step.
    const linalg::RowSpace space{&row_place_, static_cast<int>(n), numbering_};
    const auto res = solver_.solve(A_, b_, x_, s_.solver, keep_amg() ? &space : nullptr);
    report_.iterations = res.iterations;
    report_.setups = res.setups;
    report_.residual = res.residual;
    report_.converged = res.converged;
    report_.unknowns = static_cast<std::size_t>(A_.rows());
  }
  if (closed_) {
    // Mean removal: the fluid-volume mean of the pressure is zero (the constant the
    // pure Neumann problem leaves free). Pinning already fixed it at one particle.
    if (s_.closed_domain == ClosedDomain::mean) {
      Real sv = 0.0, spv = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!is_fluid_[i] || !is_unknown_[i]) continue;
        const Real V = p_.m[i] / rho_op_[i];
        sv += V;
        spv += V * x_[unknown_of_[i]];
      }
      const Real mean = sv > 0.0 ? spv / sv : 0.0;
      for (Eigen::Index r = 0; r < x_.size(); ++r)
        if (!row_isolated_[r]) x_[r] -= mean;
    }
  }
  Real pmin = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.kind[i] == Kind::dummy) continue;
    p_.p[i] = is_unknown_[i] ? x_[unknown_of_[i]] : 0.0;
    pmin = std::min(pmin, p_.p[i]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (p_.kind[i] == Kind::dummy) p_.p[i] = p_.p[p_.mirror[i]];
  // A wall particle between two dummy columns takes the kernel-weighted mean of the
  // wall particles around it that hold an unknown (for output and loads only).
  for (std::size_t a = 0; a + 1 < between_offsets_.size(); ++a) {
    Real sw = 0.0, sp = 0.0;
    for (auto e = between_offsets_[a]; e < between_offsets_[a + 1]; ++e) {
      sw += between_weights_[e];
      sp += between_weights_[e] * p_.p[between_sources_[e]];
    }
    p_.p[between_walls_[a]] = sw > 0.0 ? sp / sw : 0.0;
  }
  // Hu & Adams (2009), section 2.5: where negative pressure appears, the pressure
  // gradient uses a background pressure equal to the magnitude of the most negative one.
  report_.p_background = s_.background_pressure ? -pmin : 0.0;
}

template <int D>
void Simulation<D>::fix_closed_domain() {
  // With a free surface the Dirichlet rows fix the pressure. Without one, every row of
  // the assembled matrix sums to zero (its diagonal is the sum of its couplings), so
  // the constants are its null space and the system is singular.
  if (!closed_ || A_.rows() == 0) return;
  const auto rows = A_.rows();
  // The matrix is symmetric (volume-weighted rows, equal pair terms), so its range is
  // orthogonal to the constants: the discrete source is projected onto it (a source
  // with a net sum has no solution in a closed domain; pinning alone would put the
  // whole mismatch at the pinned particle). Isolated rows (p = 0, nothing coupled) are
  // outside the null space and keep their value.
  Real sum = 0.0;
  Eigen::Index count = 0;
  for (Eigen::Index r = 0; r < rows; ++r)
    if (!row_isolated_[r]) {
      sum += b_[r];
      ++count;
    }
  if (count == 0) return;
  const Real mean = sum / static_cast<Real>(count);
  for (Eigen::Index r = 0; r < rows; ++r)
    if (!row_isolated_[r]) b_[r] -= mean;
  if (s_.closed_domain != ClosedDomain::pin) return;
  // Pin: the fluid unknown of the smallest id becomes p = 0 (by id, not by index, which
  // reorder_particles changes); its column is dropped from the other rows so that the
  // matrix stays symmetric (CG needs it).
  int pin = -1;
  std::int64_t pin_id = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (is_fluid_[i] && is_unknown_[i] && !row_isolated_[unknown_of_[i]] && p_.id[i] < pin_id) {
      pin = unknown_of_[i];
      pin_id = p_.id[i];
    }
  if (pin < 0) return;
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (linalg::SparseMatrix::InnerIterator it(A_, r); it; ++it) {
      if (r == pin)
        it.valueRef() = it.col() == pin ? 1.0 : 0.0;
      else if (it.col() == pin)
        it.valueRef() = 0.0;
    }
  }
  b_[pin] = 0.0;
  x_[pin] = 0.0;
}

template <int D>
void Simulation<D>::correct(Real dt) {
  StageTimer timer(times_.correct);
  ops::pressure_gradient<D>(pc_, p_.p, report_.p_background, p_.m, rho_op_, nl_, is_fluid_, acc_);
  const auto n = static_cast<std::int64_t>(p_.size());
  if (s_.surface_gradient_correction) {
    // On a free-surface particle p_i = 0, so Eq. 10 is sum_j V_j p_j grad W_ij / rho:
    // the gradient of p over a kernel that the surface cuts in half, which gives about
    // half the true gradient and lets the surface layer fall through the fluid. There
    // the sum is renormalised (Bonet & Lok 1999) with M = sum_j V_j (x_j - x_i) (x)
    // grad_i W_ij, which makes it exact for a linear pressure; elsewhere Eq. 10 stands.
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      if (!is_fluid_[i] || !p_.free_surface[i]) continue;
      Eigen::Matrix<Real, D, D> M = Eigen::Matrix<Real, D, D>::Zero();
      Vec<D> g = Vec<D>::Zero();
      for (auto q = nl_.begin(i); q < nl_.end(i); ++q) {
        const auto j = nl_.indices[q];
        const Vec<D> rij = pc_.r(static_cast<std::size_t>(i), j);
        const Vec<D> gw = pc_.grad(static_cast<std::size_t>(q), rij);
        const Real Vj = p_.m[j] / rho_op_[j];
        M.noalias() -= Vj * rij * gw.transpose();
        g += (Vj * (p_.p[j] - p_.p[i])) * gw;
      }
      // A particle with too few neighbours (a splash) has no reliable M: keep Eq. 10.
      const Real det = M.determinant();
      if (!(det > s_.surface_correction_min_det)) continue;
      acc_[i] = M.transpose().inverse() * g / rho_op_[i];
    }
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    if (is_fluid_[i]) p_.v[i] = v_star_[i] - dt * acc_[i];  // Eq. 6, from v* (the printed v^n is a misprint)
}

template <int D>
void Simulation<D>::advect(Real dt) {
  StageTimer timer(times_.advect);
  const auto n = static_cast<std::int64_t>(p_.size());
  const bool wrap = s_.periodic.any();
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!is_fluid_[i]) continue;
    if (s_.position_update == PositionUpdate::trapezoidal)
      p_.x[i] += (0.5 * dt) * (p_.v[i] + v_old_[i]);  // Eq. 7
    else
      p_.x[i] += dt * p_.v[i];
    if (wrap) p_.x[i] = s_.periodic.wrap(p_.x[i]);
  }
}

template <int D>
void Simulation<D>::shift_particles(Real dt) {
  StageTimer timer(times_.advect);
  std::visit([&](const auto& k) { shift_with(k, dt); }, kernel_);
}

template <int D>
template <class K>
void Simulation<D>::shift_with(const K& kernel, Real dt) {
  const auto n = static_cast<std::int64_t>(p_.size());
  const Real h = s_.h();
  const Real inv_w_dx = 1.0 / kernel.W(s_.dx);
  const Real limit = 0.1 * s_.dx;
  const bool wrap = s_.periodic.any();
  const K k = kernel;
  std::int64_t longest = 0;
  for (std::int64_t i = 0; i < n; ++i) longest = std::max(longest, nl_.end(i) - nl_.begin(i));
  // The concentration gradient at the positions after advection (Lind et al. 2012): the
  // pair cache holds the start of the step, and taking the gradient there lets a particle
  // that the step carried against a wall stay there (measured: the implicit viscous
  // step's first, long step at dx = 1 mm then lost a fluid particle through the barrel).
  // Displacements first, then applied: every particle sees the same configuration. Per
  // particle, the separations, then their kernel terms in a branch-free loop the compiler
  // vectorises, then the sum in neighbour order.
#pragma omp parallel
  {
#pragma omp single
    shift_scratch_.resize(static_cast<std::size_t>(omp_get_num_threads()));
    std::vector<Real>& buf = shift_scratch_[static_cast<std::size_t>(omp_get_thread_num())];
    if (buf.size() < static_cast<std::size_t>((D + 1) * longest)) buf.resize(static_cast<std::size_t>((D + 1) * longest));
    Real* R = buf.data();
    Real* C = buf.data() + D * longest;
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      acc_[i] = Vec<D>::Zero();
      if (!is_fluid_[i] || p_.free_surface[i]) continue;
      const auto b = nl_.begin(i);
      const auto len = nl_.end(i) - b;
      const Vec<D> xi = p_.x[i];
      for (std::int64_t e = 0; e < len; ++e) {
        const auto j = nl_.indices[b + e];
        const Vec<D> rij = wrap ? s_.periodic.nearest(xi - p_.x[j]) : Vec<D>(xi - p_.x[j]);
        for (int d = 0; d < D; ++d) R[D * e + d] = rij[d];
        C[e] = p_.m[j];
      }
      for (std::int64_t e = 0; e < len; ++e) {
        Real r2 = 0.0;
        for (int d = 0; d < D; ++d) r2 += R[D * e + d] * R[D * e + d];
        const Real r = std::sqrt(r2);
        const KernelValue kv = k.eval_branchless(r);
        const Real f = kv.w * inv_w_dx;
        // The tensile correction 1 + 0.2 (W_ij / W(dx))^4 pushes apart pairs that cluster.
        const Real c = C[e] / s_.rho0 * (1.0 + 0.2 * f * f * f * f) * kv.dw / r;
        C[e] = r > 0.0 ? c : 0.0;
      }
      Vec<D> grad_c = Vec<D>::Zero();
      for (std::int64_t e = 0; e < len; ++e)
        for (int d = 0; d < D; ++d) grad_c[d] += C[e] * R[D * e + d];
      Vec<D> dx = -(s_.shifting_coefficient * h * p_.v[i].norm() * dt) * grad_c;
      const Real dl = dx.norm();
      if (dl > limit) dx *= limit / dl;
      acc_[i] = dx;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    if (is_fluid_[i]) p_.x[i] = s_.periodic.wrap(p_.x[i] + acc_[i]);
}

template <int D>
void Simulation<D>::keep_off_walls() {
  StageTimer timer(times_.advect);
  const Real dmin = s_.wall_clearance * s_.dx;
  const Real reach = 0.5 * s_.dx;  // tangential: wall particles stand dx/2 apart
  const auto n = static_cast<std::int64_t>(p_.size());
  // Only a fluid particle with a wall particle among its neighbours can be moved. The
  // wall particles' own lists name them (a boundary particle's list holds its fluid
  // neighbours, the same pairs), so most of the fluid is skipped without reading its list.
  near_wall_.assign(p_.size(), 0);
  for (std::int64_t j = 0; j < n; ++j)
    if (p_.kind[j] == Kind::wall)
      for (auto q = nl_.begin(j); q < nl_.end(j); ++q) near_wall_[static_cast<std::size_t>(nl_.indices[q])] = 1;
  std::int64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!is_fluid_[i] || !near_wall_[i]) continue;
    bool moved = false;
    for (auto q = nl_.begin(i); q < nl_.end(i); ++q) {
      const auto j = nl_.indices[q];
      if (p_.kind[j] != Kind::wall) continue;
      const Vec<D>& nj = p_.n[j];
      const Vec<D> r = s_.periodic.nearest(p_.x[i] - p_.x[j]);
      const Real d = r.dot(nj);  // < 0 on the fluid side
      if (d <= -dmin || (r - d * nj).norm() > reach) continue;
      p_.x[i] -= (d + dmin) * nj;
      const Real vn = (p_.v[i] - p_.v[j]).dot(nj);
      if (vn > 0.0) p_.v[i] -= vn * nj;
      moved = true;
    }
    count += moved;
  }
  report_.wall_contacts = static_cast<std::size_t>(count);
}

template <int D>
StepReport Simulation<D>::advance(Real dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("Simulation::advance: dt must be positive");
  report_ = StepReport{};
  report_.dt = dt;
  {
    StageTimer timer(times_.boundaries);
    move_boundaries(t_ + dt);
  }
  {
    StageTimer timer(times_.neighbors);
    // The cell list is rebuilt every step; every reorder_interval steps the particles
    // are first renumbered along the cells' space-filling curve (not physics: only the
    // order of sums changes), so that the neighbour loops read memory nearly in sequence.
    if (s_.reorder_interval > 0 && step_ % s_.reorder_interval == 0) reorder_particles();
    update_neighbors();
  }
  {
    StageTimer timer(times_.free_surface);
    detect_free_surface();
  }
  predict(dt);
  solve_pressure(dt);
  correct(dt);
  advect(dt);
  if (s_.shifting) shift_particles(dt);
  if (s_.wall_clearance > 0.0) keep_off_walls();
  t_ += dt;
  ++step_;

  // The first fluid particle with a non-finite value, if any (a minimum: the same for any
  // thread count).
  const auto n = static_cast<std::int64_t>(p_.size());
  std::int64_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : bad)
  for (std::int64_t i = 0; i < n; ++i)
    if (is_fluid_[i] && (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.p[i])))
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
typename Simulation<D>::Load Simulation<D>::load_on_body(int body, const Vec<D>& centre) const {
  Load load;
  const std::size_t n = p_.size();
  if (nl_.particles() != n || pc_.f.size() != nl_.pairs()) return load;  // no step taken yet
  load_f_.resize(n);
  load_tq_.resize(n);
  load_tqv_.resize(n);
  const bool extrapolated = s_.viscous_wall == ViscousWall::extrapolated;
  const auto ni = static_cast<std::int64_t>(n);
  // The pairs of the last step, with its geometry (the pair cache): the forces the fluid
  // felt from the body in that step, with the new pressure of Eq. 10 and the new
  // velocities in the viscous term. Per particle, then summed in index order, so the sum
  // is the same for any thread count.
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < ni; ++i) {
    Vec<D> f = Vec<D>::Zero();
    Real tq = 0.0, tqv = 0.0;
    if (is_fluid_[i]) {
      for (auto e = nl_.begin(i); e < nl_.end(i); ++e) {
        const auto j = static_cast<std::size_t>(nl_.indices[e]);
        if (is_fluid_[j] || p_.body[j] != body) continue;
        const Vec<D> rij = pc_.r(static_cast<std::size_t>(i), j);
        const Vec<D> g = pc_.grad(static_cast<std::size_t>(e), rij);
        // The pair forces of Eq. 10 and of the viscous term (Eq. 12, or Monaghan's form)
        // on fluid particle i from boundary particle j; the body feels the opposite. The
        // torque is taken at x_j: for Monaghan's central force the same as at x_i, for
        // Eq. 12 not (its pair force is not along r_ij).
        const Vec<D> on_i_pressure =
            -p_.m[i] * p_.m[j] * (p_.p[i] / (rho_op_[i] * rho_op_[i]) + p_.p[j] / (rho_op_[j] * rho_op_[j])) * g;
        const Vec<D> on_i_visc = viscous_pair(i, j, rij, g, pc_.f[e], extrapolated ? beta_[e] : 1.0,
                                              extrapolated ? offset_[e] : Vec<D>::Zero());
        const Vec<D> on_body = -(on_i_pressure + on_i_visc);
        f += on_body;
        tq += cross2(Vec<D>(p_.x[j] - centre), on_body);
        tqv -= cross2(Vec<D>(p_.x[j] - centre), on_i_visc);
      }
    }
    load_f_[i] = f;
    load_tq_[i] = tq;
    load_tqv_[i] = tqv;
  }
  for (std::size_t i = 0; i < n; ++i) {
    load.force += load_f_[i];
    load.torque += load_tq_[i];
    load.viscous_torque += load_tqv_[i];
  }
  if (s_.viscous_operator == ViscousOperator::morris) add_transpose_traction(body, centre, load);
  return load;
}

template <int D>
void Simulation<D>::add_transpose_traction(int body, const Vec<D>& centre, Load& load) const {
  // Eq. 12 is the divergence of the flux mu grad v, not of the stress mu (grad v + grad v^T):
  // the same momentum equation for a divergence-free field, but its pair forces across a
  // wall carry the traction mu (grad v) n, short of mu (grad v)^T n. At a no-slip wall in
  // rigid motion V = U + Omega e_z x x that missing part is fixed by the wall alone: the
  // tangential derivatives of v are those of V and incompressibility gives n . dv/dn = 0,
  // so (grad v)^T n = (grad V)^T n = Omega (n_y, -n_x). Its torque on a turning body is
  // -mu Omega times the integral of x . n over the wetted wall (-2 pi mu Omega R^2 on a
  // cylinder of radius R): measured in taylor-couette, the pair forces alone give 0.61 of
  // the exact torque on the inner cylinder (docs/numerics.md). The wall particles stand
  // dx/2 apart; a wall particle is wetted if a fluid particle is within its kernel.
  const Real omega = bodies_[static_cast<std::size_t>(body)].velocity_spin(t_bodies_);
  if (omega == 0.0 || nl_.particles() != p_.size()) return;
  const Real dl = 0.5 * s_.dx;
  for (std::size_t w = 0; w < p_.size(); ++w) {
    if (p_.kind[w] != Kind::wall || p_.body[w] != body || nl_.end(w) == nl_.begin(w)) continue;
    const Vec<D>& nw = p_.n[w];  // outward from the fluid
    const Vec<D> on_body = -(s_.mu * omega * dl) * Vec<D>(nw.y(), -nw.x());
    const Real tq = cross2(Vec<D>(p_.x[w] - centre), on_body);
    load.force += on_body;
    load.torque += tq;
    load.viscous_torque += tq;
  }
}

template class Simulation<2>;

}  // namespace isph
