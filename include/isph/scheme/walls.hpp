#pragma once
// The wall model: the boundary bodies and their particles' motion, the pressure groups
// (a wall particle and the dummies that copy its pressure, paper section 5.1), the wall
// particles between dummy columns and their fixed weights, the extrapolated no-slip
// wall's factors of each pair (Morris, Fox & Zhu 1997), the safeguard that keeps fluid
// off the wall lines, and the loads the fluid puts on each body.
#include <cstdint>
#include <utility>
#include <vector>

#include "isph/boundary/motion.hpp"
#include "isph/core/dim.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/forces.hpp"
#include "isph/scheme/settings.hpp"

namespace isph {

/// The pressure force and viscous force (per unit depth in 2D) that the fluid exerts on
/// one body, and their moment about a centre (the z component in 2D).
template <int D>
struct BodyLoad {
  Vec<D> force = Vec<D>::Zero();
  Spin<D> torque = Dim<D>::zero_spin();
  Spin<D> viscous_torque = Dim<D>::zero_spin();  ///< the part of torque from the viscous pair forces
  /// The rate of work the body does on the fluid [W, per unit depth in 2D]: minus the sum
  /// of each pair force on the body dotted with the body's velocity at the boundary
  /// particle, -(F . V + T . Omega) for a rigid law; the power its drive delivers.
  Real power = 0.0;
};

template <int D>
class WallModel {
 public:
  WallModel() = default;
  /// The pressure groups from the mirrors, and the between-wall weights from the
  /// reference positions x0 (the bodies are rigid, so they are fixed).
  WallModel(const Particles<D>& p, std::vector<BodyOf<D>> bodies, const SchemeSettingsOf<D>& s,
            const AnyKernel<D>& kernel);

  /// Positions, velocities and normals of every body's particles from its law at time t.
  void move(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, Real t);
  /// The factor beta of an extrapolated no-slip wall for fluid particle i and boundary
  /// particle j; 1 for two fluid particles or with wall_velocity.
  [[nodiscard]] Real beta(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                          const SchemeSettingsOf<D>& s, std::size_t i, std::size_t j) const;
  /// The rigid-motion correction of an extrapolated wall (Simulation::wall_offset).
  [[nodiscard]] Vec<D> offset(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                              const SchemeSettingsOf<D>& s, std::size_t i, std::size_t j) const;
  /// beta and offset of every pair of nl (extrapolated walls only).
  void update_pair_factors(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const NeighborList& nl,
                           const SchemeSettingsOf<D>& s);
  /// The pair factors for the viscous term: null unless the walls are extrapolated.
  [[nodiscard]] const std::vector<Real>* pair_betas() const { return extrapolated_ ? &beta_ : nullptr; }
  [[nodiscard]] const std::vector<Vec<D>>* pair_offsets() const { return extrapolated_ ? &offset_ : nullptr; }

  /// Pressure group of particle i: g from group_begin (-1: the particle itself) to
  /// group_end (its dummies); a fluid particle's group is itself.
  [[nodiscard]] std::int64_t group_begin(std::size_t) const { return -1; }
  [[nodiscard]] std::int64_t group_end(std::size_t i) const { return group_offsets_[i + 1] - group_offsets_[i]; }
  [[nodiscard]] std::size_t group_member(std::size_t i, std::int64_t g) const {
    return g < 0 ? i : static_cast<std::size_t>(group_members_[group_offsets_[i] + g]);
  }
  /// The boundary pressures from the wall particles' solved ones: each dummy copies its
  /// wall particle's, a wall particle between dummy columns takes the kernel-weighted
  /// mean of those around it that hold an unknown.
  void scatter_pressure(Particles<D>& p) const;

  /// After move(): at each wall particle the body force less the wall's acceleration,
  /// F(x_w, v_w) - a_w (forces.hpp, BodyOf::acceleration_at), and each dummy particle's
  /// pressure offset c_d = p_d - p_w = rho0 (F - a_w) . (x_d - x_w) (boundary.dummy_pressure
  /// = "hydrostatic"; with "copy" c_d = 0). Neither is kept when neither
  /// boundary.dummy_pressure nor boundary.dry_walls asks for them.
  void update_wall_forces(const Particles<D>& p, const FrameAt<D>& frame, const SchemeSettingsOf<D>& s);
  /// c_d of particle i (0 for a fluid or wall particle, and with dummy_pressure = "copy").
  [[nodiscard]] Real dummy_offset(std::size_t i) const { return dummy_offset_.empty() ? 0.0 : dummy_offset_[i]; }
  [[nodiscard]] bool has_dummy_offsets() const { return !dummy_offset_.empty(); }
  /// The dry walls' pressure (boundary.dry_walls = "extrapolated"): each wall particle w
  /// with dummies for which `dry` is set takes the fluid's pressure extrapolated onto it,
  /// Adami, Hu & Adams (2012) Eq. 27,
  ///   p_w = [sum_f p_f W_wf + (F - a_w) . sum_f rho_f r_wf W_wf] / sum_f W_wf,
  /// over its fluid neighbours f in nl (r_wf = x_w - x_f at the pair cache's positions;
  /// p_w = 0 without any). With v_star (boundary.dry_walls = "projected") F - a_w is
  /// replaced by the fluid's (v*_f - v_w) / dt. Call before scatter_pressure, which then
  /// gives its dummies p_w + c_d.
  void extrapolate_dry_walls(Particles<D>& p, const std::vector<std::uint8_t>& dry,
                             const std::vector<std::uint8_t>& is_fluid, const std::vector<Real>& rho,
                             const NeighborList& nl, const PairCache<D>& pc, const AnyKernel<D>& kernel,
                             const std::vector<Vec<D>>* v_star = nullptr, Real dt = 0.0) const;

  /// The safeguard (Simulation::keep_off_walls); returns the particles put back.
  std::size_t keep_off(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid, const NeighborList& nl,
                       const SchemeSettingsOf<D>& s);

  /// Simulation::load_on_body, from the pairs of the last step. With `eta` (a
  /// generalized-Newtonian fluid) each viscous pair force takes the fluid particle's
  /// viscosity, and the traction term of a turning wall the mean of its fluid neighbours'.
  [[nodiscard]] BodyLoad<D> load_on_body(int body, const Vec<D>& centre, const Particles<D>& p,
                                         const std::vector<std::uint8_t>& is_fluid, const std::vector<Real>& rho_op,
                                         const NeighborList& nl, const PairCache<D>& pc,
                                         const SchemeSettingsOf<D>& s,
                                         const std::vector<Real>* eta = nullptr) const;

  /// After a renumbering (new_of[old] = new, order[new] = old): the groups and the
  /// between-wall lists in the new indices, each in the same sequence as before.
  void renumber(const std::vector<std::int32_t>& order, const std::vector<std::int32_t>& new_of);
  /// The per-particle fields of the wall model (particles/fields.hpp).
  template <class F>
  void for_each_field(F&& f) {
    f("near_wall", near_wall_);
    f("wall_force", wall_force_);
    f("dummy_offset", dummy_offset_);
  }

  [[nodiscard]] const std::vector<BodyOf<D>>& bodies() const { return bodies_; }
  /// The time the boundary particles were last moved to.
  [[nodiscard]] Real time() const { return t_bodies_; }

 private:
  void add_transpose_traction(int body, const Vec<D>& centre, const Particles<D>& p, const NeighborList& nl,
                              const SchemeSettingsOf<D>& s, const std::vector<Real>* eta, BodyLoad<D>& load) const;

  std::vector<BodyOf<D>> bodies_;
  Real t_bodies_ = 0.0;
  bool extrapolated_ = false;
  std::vector<typename Dim<D>::Rotation> pose_;  ///< each body's rotation, this step
  // Pressure groups: a wall particle (member 0) and the dummies that copy its pressure (CSR).
  std::vector<std::int64_t> group_offsets_;
  std::vector<std::int32_t> group_members_;
  std::vector<std::int64_t> group_offsets_spare_;  ///< renumber()'s next CSR, swapped in
  std::vector<std::int32_t> group_members_spare_;
  // Wall particles between dummy columns: their pressure sources and fixed weights (CSR).
  std::vector<std::int32_t> between_walls_, between_sources_;
  std::vector<std::int64_t> between_offsets_;
  std::vector<Real> between_weights_;
  std::vector<Real> beta_;      ///< beta of every pair of the neighbour list (extrapolated walls only)
  std::vector<Vec<D>> offset_;  ///< offset of every pair (extrapolated walls only)
  std::vector<std::uint8_t> near_wall_;  ///< keep_off: fluid particles with a wall neighbour
  std::vector<Vec<D>> wall_force_;        ///< F - a_w at each wall particle (update_wall_forces)
  std::vector<Real> dummy_offset_;        ///< c_d = p_d - p_w at each dummy particle
  // Per-particle parts of load_on_body (a query between steps, so its scratch is mutable).
  mutable std::vector<Vec<D>> load_f_;
  mutable std::vector<Spin<D>> load_tq_, load_tqv_;
  mutable std::vector<Real> load_pw_;
};

}  // namespace isph
