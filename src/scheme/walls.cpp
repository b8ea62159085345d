#include "isph/scheme/walls.hpp"

#include <algorithm>
#include <cmath>

#include "isph/scheme/viscosity.hpp"

namespace isph {

template <int D>
WallModel<D>::WallModel(const Particles<D>& p, std::vector<BodyOf<D>> bodies, const SchemeSettingsOf<D>& s,
                        const AnyKernel<D>& kernel)
    : bodies_(std::move(bodies)), extrapolated_(s.viscous_wall == ViscousWall::extrapolated) {
  const std::size_t n = p.size();
  // Pressure groups: each wall particle with the dummy particles that mirror it.
  group_offsets_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (p.kind[i] == Kind::dummy) ++group_offsets_[p.mirror[i] + 1];
  for (std::size_t i = 0; i < n; ++i) group_offsets_[i + 1] += group_offsets_[i];
  group_members_.resize(static_cast<std::size_t>(group_offsets_[n]));
  {
    std::vector<std::int64_t> fill(group_offsets_.begin(), group_offsets_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (p.kind[i] == Kind::dummy) group_members_[fill[p.mirror[i]]++] = static_cast<std::int32_t>(i);
  }
  // A wall particle between two dummy columns holds no unknown; its pressure (for output
  // and loads) is the kernel-weighted mean of the wall particles of its body around it
  // that do. The body is rigid, so the weights are fixed: computed once, from x0.
  CellList<D> cells;
  NeighborList nl;
  cells.build(p.x0, 2.0 * s.h(), s.periodic);
  cells.neighbors(p.x0, nl);
  std::visit(
      [&](const auto& k) {
        between_offsets_.assign(1, 0);
        for (std::size_t i = 0; i < n; ++i) {
          if (p.kind[i] != Kind::wall || group_end(i) > 0) continue;
          between_walls_.push_back(static_cast<std::int32_t>(i));
          for (auto q = nl.begin(i); q < nl.end(i); ++q) {
            const auto j = nl.indices[q];
            if (p.kind[j] != Kind::wall || group_end(j) == 0 || p.body[j] != p.body[i]) continue;
            between_sources_.push_back(j);
            between_weights_.push_back(k.W(s.periodic.nearest(p.x0[i] - p.x0[j]).norm()));
          }
          between_offsets_.push_back(static_cast<std::int64_t>(between_sources_.size()));
        }
      },
      kernel);
}

template <int D>
void WallModel<D>::move(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, Real t) {
  t_bodies_ = t;
  // Each body's rotation at t once (the same cos and sin for all its particles).
  pose_.resize(bodies_.size());
  for (std::size_t b = 0; b < bodies_.size(); ++b) pose_[b] = bodies_[b].position.rotation_at(t);
  const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    if (is_fluid[i]) continue;
    const BodyOf<D>& b = bodies_[p.body[i]];
    const auto& turn = pose_[p.body[i]];
    const Vec<D>& centre = b.position.centre;
    p.x[i] = b.position.kind == MotionLawOf<D>::Kind::fixed ? p.x0[i] : Vec<D>(centre + turn(p.x0[i] - centre));
    p.v[i] = b.velocity_at(p.x[i], t);
    p.n[i] = turn(p.n0[i]);
  }
}

template <int D>
Real WallModel<D>::beta(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const SchemeSettingsOf<D>& s,
                        std::size_t i, std::size_t j) const {
  if (s.viscous_wall != ViscousWall::extrapolated || !is_fluid[i] || is_fluid[j]) return 1.0;
  // Morris, Fox & Zhu (1997): the boundary particle's velocity is the fluid's extrapolated
  // through the wall line, v_j = v_w - (d_j / d_i)(v_i - v_w), so v_i - v_j = beta (v_i - v_w).
  const std::size_t w = p.kind[j] == Kind::dummy ? static_cast<std::size_t>(p.mirror[j]) : j;
  const Vec<D>& nw = p.n[w];  // outward, away from the fluid
  const Real dj = std::max<Real>(0.0, s.periodic.nearest(p.x[j] - p.x[w]).dot(nw));
  const Real di = s.periodic.nearest(p.x[w] - p.x[i]).dot(nw);
  if (!(di > 0.0)) return s.viscous_wall_beta_max;
  return std::min(s.viscous_wall_beta_max, 1.0 + dj / di);
}

template <int D>
Vec<D> WallModel<D>::offset(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                            const SchemeSettingsOf<D>& s, std::size_t i, std::size_t j) const {
  if (s.viscous_wall != ViscousWall::extrapolated || !is_fluid[i] || is_fluid[j]) return Vec<D>::Zero();
  // The extrapolation is of the fluid's velocity relative to the body: on a turning wall
  // the rigid velocity differs between x_i and x_j, and extrapolating the absolute
  // velocity would shear a fluid that turns with the body (docs/numerics.md).
  const Real b = beta(p, is_fluid, s, i, j);
  const Vec<D> vi_body = bodies_[p.body[j]].velocity_at(p.x[i], t_bodies_);
  return (1.0 - 1.0 / b) * (vi_body - p.v[j]);
}

template <int D>
void WallModel<D>::update_pair_factors(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                                       const NeighborList& nl, const SchemeSettingsOf<D>& s) {
  if (s.viscous_wall != ViscousWall::extrapolated) return;
  resize_discarding(beta_, nl.pairs());
  resize_discarding(offset_, nl.pairs());
  const auto n = static_cast<std::int64_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    for (auto e = nl.begin(i); e < nl.end(i); ++e) {
      const auto j = static_cast<std::size_t>(nl.indices[e]);
      beta_[e] = beta(p, is_fluid, s, static_cast<std::size_t>(i), j);
      offset_[e] = offset(p, is_fluid, s, static_cast<std::size_t>(i), j);
    }
}

template <int D>
void WallModel<D>::update_wall_forces(const Particles<D>& p, const FrameAt<D>& frame, const SchemeSettingsOf<D>& s) {
  const bool hydrostatic = s.dummy_pressure == DummyPressure::hydrostatic;
  if (!hydrostatic && s.dry_walls == DryWalls::zero) return;
  const std::size_t n = p.size();
  wall_force_.resize(n);
  const auto ni = static_cast<std::int64_t>(n);
  // At a wall that moves rigidly with its body the fluid's acceleration is the wall's,
  // so the momentum equation there reads grad p / rho = F - a_w: the pressure the
  // dummies need for the fluid beside them to feel no spurious force (Adami, Hu & Adams
  // 2012, Eq. 27; their g is the body force F here, gravity and the turning frame's
  // terms, with the Coriolis term at the wall's own velocity).
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < ni; ++i) {
    if (p.kind[i] != Kind::wall) {
      wall_force_[i] = Vec<D>::Zero();
      continue;
    }
    const BodyOf<D>& b = bodies_[p.body[i]];
    wall_force_[i] = frame.body_force(p.x[i], p.v[i]) - b.acceleration_at(p.x[i], t_bodies_);
  }
  if (!hydrostatic) {
    dummy_offset_.clear();
    return;
  }
  dummy_offset_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < ni; ++i) {
    if (p.kind[i] != Kind::dummy) {
      dummy_offset_[i] = 0.0;
      continue;
    }
    const auto w = static_cast<std::size_t>(p.mirror[i]);
    dummy_offset_[i] = s.rho0 * wall_force_[w].dot(s.periodic.nearest(p.x[i] - p.x[w]));
  }
}

template <int D>
void WallModel<D>::extrapolate_dry_walls(Particles<D>& p, const std::vector<std::uint8_t>& dry,
                                         const std::vector<std::uint8_t>& is_fluid, const std::vector<Real>& rho,
                                         const NeighborList& nl, const PairCache<D>& pc,
                                         const AnyKernel<D>& kernel, const std::vector<Vec<D>>* v_star,
                                         Real dt) const {
  const auto n = static_cast<std::int64_t>(p.size());
  std::visit(
      [&](const auto& k) {
#pragma omp parallel for schedule(static)
        for (std::int64_t w = 0; w < n; ++w) {
          if (!dry[w]) continue;
          Real sw = 0.0, sp = 0.0;
          Vec<D> sr = Vec<D>::Zero();
          for (auto e = nl.begin(w); e < nl.end(w); ++e) {
            const auto f = static_cast<std::size_t>(nl.indices[e]);
            if (!is_fluid[f]) continue;
            const Vec<D> r = pc.r(static_cast<std::size_t>(w), f);  // r_wf = x_w - x_f
            const Real W = k.W(r.norm());
            sw += W;
            sp += W * p.p[f];
            // projected: the acceleration the correction must give f relative to the
            // wall is (v*_f - v_w) / dt, which at rest in gravity is g, as in Eq. 27.
            if (v_star)
              sp += (rho[f] * W / dt) * ((*v_star)[f] - p.v[w]).dot(r);
            else
              sr += (rho[f] * W) * r;
          }
          p.p[w] = sw > 0.0 ? (sp + (v_star ? 0.0 : wall_force_[w].dot(sr))) / sw : 0.0;
        }
      },
      kernel);
}

template <int D>
void WallModel<D>::scatter_pressure(Particles<D>& p) const {
  const std::size_t n = p.size();
  // The copy adds nothing (not even +0.0, which would turn a -0.0 into +0.0).
  const bool offsets = has_dummy_offsets();
  for (std::size_t i = 0; i < n; ++i)
    if (p.kind[i] == Kind::dummy) p.p[i] = offsets ? p.p[p.mirror[i]] + dummy_offset_[i] : p.p[p.mirror[i]];
  // A wall particle between two dummy columns takes the kernel-weighted mean of the
  // wall particles around it that hold an unknown (for output and loads only).
  for (std::size_t a = 0; a + 1 < between_offsets_.size(); ++a) {
    Real sw = 0.0, sp = 0.0;
    for (auto e = between_offsets_[a]; e < between_offsets_[a + 1]; ++e) {
      sw += between_weights_[e];
      sp += between_weights_[e] * p.p[between_sources_[e]];
    }
    p.p[between_walls_[a]] = sw > 0.0 ? sp / sw : 0.0;
  }
}

template <int D>
std::size_t WallModel<D>::keep_off(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                                   const NeighborList& nl, const SchemeSettingsOf<D>& s) {
  const Real dmin = s.wall_clearance * s.dx;
  const Real reach = 0.5 * s.dx;  // tangential: wall particles stand dx/2 apart
  const auto n = static_cast<std::int64_t>(p.size());
  // Only a fluid particle with a wall particle among its neighbours can be moved. The
  // wall particles' own lists name them (a boundary particle's list holds its fluid
  // neighbours, the same pairs), so most of the fluid is skipped without reading its list.
  near_wall_.assign(p.size(), 0);
  for (std::int64_t j = 0; j < n; ++j)
    if (p.kind[j] == Kind::wall)
      for (auto q = nl.begin(j); q < nl.end(j); ++q) near_wall_[static_cast<std::size_t>(nl.indices[q])] = 1;
  std::int64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::int64_t i = 0; i < n; ++i) {
    if (!is_fluid[i] || !near_wall_[i]) continue;
    bool moved = false;
    for (auto q = nl.begin(i); q < nl.end(i); ++q) {
      const auto j = nl.indices[q];
      if (p.kind[j] != Kind::wall) continue;
      const Vec<D>& nj = p.n[j];
      const Vec<D> r = s.periodic.nearest(p.x[i] - p.x[j]);
      const Real d = r.dot(nj);  // < 0 on the fluid side
      if (d <= -dmin || (r - d * nj).norm() > reach) continue;
      p.x[i] -= (d + dmin) * nj;
      const Real vn = (p.v[i] - p.v[j]).dot(nj);
      if (vn > 0.0) p.v[i] -= vn * nj;
      moved = true;
    }
    count += moved;
  }
  return static_cast<std::size_t>(count);
}

template <int D>
BodyLoad<D> WallModel<D>::load_on_body(int body, const Vec<D>& centre, const Particles<D>& p,
                                       const std::vector<std::uint8_t>& is_fluid, const std::vector<Real>& rho_op,
                                       const NeighborList& nl, const PairCache<D>& pc,
                                       const SchemeSettingsOf<D>& s, const std::vector<Real>* eta) const {
  BodyLoad<D> load;
  const std::size_t n = p.size();
  if (nl.particles() != n || pc.f.size() != nl.pairs()) return load;  // no step taken yet
  load_f_.resize(n);
  load_tq_.resize(n);
  load_tqv_.resize(n);
  load_pw_.resize(n);
  const bool extrapolated = s.viscous_wall == ViscousWall::extrapolated;
  const auto ni = static_cast<std::int64_t>(n);
  // The pairs of the last step, with its geometry (the pair cache): the forces the fluid
  // felt from the body in that step, with the new pressure of Eq. 10 and the new
  // velocities in the viscous term. Per particle, then summed in index order, so the sum
  // is the same for any thread count.
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < ni; ++i) {
    Vec<D> f = Vec<D>::Zero();
    Spin<D> tq = Dim<D>::zero_spin(), tqv = Dim<D>::zero_spin();
    Real pw = 0.0;
    if (is_fluid[i]) {
      for (auto e = nl.begin(i); e < nl.end(i); ++e) {
        const auto j = static_cast<std::size_t>(nl.indices[e]);
        if (is_fluid[j] || p.body[j] != body) continue;
        const Vec<D> rij = pc.r(static_cast<std::size_t>(i), j);
        const Vec<D> g = pc.grad(static_cast<std::size_t>(e), rij);
        // The pair forces of Eq. 10 and of the viscous term (Eq. 12, or Monaghan's form)
        // on fluid particle i from boundary particle j; the body feels the opposite. The
        // torque is taken at x_j: for Monaghan's central force the same as at x_i, for
        // Eq. 12 not (its pair force is not along r_ij).
        const Vec<D> on_i_pressure =
            -p.m[i] * p.m[j] * (p.p[i] / (rho_op[i] * rho_op[i]) + p.p[j] / (rho_op[j] * rho_op[j])) * g;
        const Vec<D> on_i_visc = viscous_pair<D>(p, rho_op, s, static_cast<std::size_t>(i), j, rij, g, pc.f[e],
                                                 extrapolated ? beta_[e] : 1.0,
                                                 extrapolated ? offset_[e] : Vec<D>(Vec<D>::Zero()), eta);
        const Vec<D> on_body = -(on_i_pressure + on_i_visc);
        f += on_body;
        pw -= on_body.dot(p.v[j]);  // a boundary particle carries its body's velocity
        tq += Dim<D>::moment(Vec<D>(p.x[j] - centre), on_body);
        tqv -= Dim<D>::moment(Vec<D>(p.x[j] - centre), on_i_visc);
      }
    }
    load_f_[i] = f;
    load_tq_[i] = tq;
    load_tqv_[i] = tqv;
    load_pw_[i] = pw;
  }
  for (std::size_t i = 0; i < n; ++i) {
    load.force += load_f_[i];
    load.torque += load_tq_[i];
    load.viscous_torque += load_tqv_[i];
    load.power += load_pw_[i];
  }
  if (s.viscous_operator == ViscousOperator::morris) add_transpose_traction(body, centre, p, nl, s, eta, load);
  return load;
}

template <int D>
void WallModel<D>::add_transpose_traction(int body, const Vec<D>& centre, const Particles<D>& p,
                                          const NeighborList& nl, const SchemeSettingsOf<D>& s,
                                          const std::vector<Real>* eta, BodyLoad<D>& load) const {
  // Eq. 12 is the divergence of the flux mu grad v, not of the stress mu (grad v + grad v^T):
  // the same momentum equation for a divergence-free field, but its pair forces across a
  // wall carry the traction mu (grad v) n, short of mu (grad v)^T n. At a no-slip wall in
  // rigid motion V = U + Omega x x that missing part is fixed by the wall alone: the
  // tangential derivatives of v are those of V and incompressibility gives n . dv/dn = 0,
  // so (grad v)^T n = (grad V)^T n = n x Omega, (n_y, -n_x) Omega in 2D. Its torque on a
  // turning body is -mu Omega times the integral of x . n over the wetted wall
  // (-2 pi mu Omega R^2 on a cylinder of radius R); the pair forces alone fall well short
  // of the exact torque in taylor-couette (docs/numerics.md). The wall particles stand
  // dx/2 apart; a wall particle is wetted if a fluid particle is within its kernel.
  const Spin<D> omega = bodies_[static_cast<std::size_t>(body)].velocity_spin(t_bodies_);
  if (Dim<D>::is_zero(omega) || nl.particles() != p.size()) return;
  const Real dl = 0.5 * s.dx;
  for (std::size_t w = 0; w < p.size(); ++w) {
    if (p.kind[w] != Kind::wall || p.body[w] != body || nl.end(w) == nl.begin(w)) continue;
    const Vec<D>& nw = p.n[w];  // outward from the fluid
    // A generalized-Newtonian fluid: the viscosity at the wall, as the mean of the wall
    // particle's fluid neighbours' (its list holds fluid neighbours only).
    Real mu = s.mu;
    if (eta) {
      Real sum = 0.0;
      for (auto q = nl.begin(w); q < nl.end(w); ++q) sum += (*eta)[static_cast<std::size_t>(nl.indices[q])];
      mu = sum / static_cast<Real>(nl.end(w) - nl.begin(w));
    }
    Vec<D> on_body;
    if constexpr (D == 2)
      on_body = -(mu * omega * dl) * Vec<D>(nw.y(), -nw.x());
    else
      on_body = -(mu * dl * dl) * nw.cross(omega);  // the wall element's area dl^2
    const Spin<D> tq = Dim<D>::moment(Vec<D>(p.x[w] - centre), on_body);
    load.force += on_body;
    load.torque += tq;
    load.viscous_torque += tq;
    load.power -= on_body.dot(p.v[w]);
  }
}

template <int D>
void WallModel<D>::renumber(const std::vector<std::int32_t>& order, const std::vector<std::int32_t>& new_of) {
  const std::size_t n = order.size();
  auto remap = [&](std::int32_t& j) {
    if (j >= 0) j = new_of[static_cast<std::size_t>(j)];
  };
  // Pressure groups (CSR by particle): each wall particle keeps its dummies in the same
  // sequence, so the sums over a group are taken in the same order as before.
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
  // Wall particles between dummy columns: the same list, in the same sequence, renumbered.
  for (auto& j : between_walls_) remap(j);
  for (auto& j : between_sources_) remap(j);
}

template class WallModel<2>;
template class WallModel<3>;

}  // namespace isph
