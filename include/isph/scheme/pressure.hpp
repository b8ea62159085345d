#pragma once
// The pressure projection (paper section 2.2, Eq. 5, 11, 13): the unknowns' numbering,
// the assembly of the pressure Poisson system with its wall groups, a closed domain's
// fix, the solve, the scatter of the solution to the particles, and the correction of
// the velocity with the new pressure gradient (Eq. 6, 10).
#include <cstdint>
#include <vector>

#include "isph/linalg/solver.hpp"
#include "isph/neighbors/cell_list.hpp"
#include "isph/operators/pairs.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/settings.hpp"
#include "isph/scheme/step_fields.hpp"
#include "isph/scheme/walls.hpp"

namespace isph {

struct StepReport;

template <int D>
class PressureProjection {
 public:
  PressureProjection() = default;
  explicit PressureProjection(std::size_t n);

  /// boundary.surface_contact = "unilateral": marks the free-surface particles that touch
  /// a wall (a wall particle's line within one spacing, across it or before it, and its
  /// foot within one spacing of the wall particle), which then take an equation of their
  /// own (SurfaceContact). Call once a step, before the first assemble().
  void find_contacts(const Particles<D>& p, const StepFields<D>& f, const NeighborList& nl, const PairCache<D>& pc,
                     const AnyKernel<D>& kernel, const SchemeSettingsOf<D>& s);

  /// The unknowns (fluid and wetted wall particles off the free surface), numbered cell
  /// by cell, and the system sum_j a_qj (p_q - p_j) = -div v*_q / dt of Eq. 13 over
  /// each unknown's wall group, weighted by volume; then the closed domain's fix.
  void assemble(Real dt, const Particles<D>& p, const StepFields<D>& f, const WallModel<D>& walls,
                const NeighborList& nl, const PairCache<D>& pc, const CellList<D>& cells,
                const SchemeSettingsOf<D>& s, StepReport& report);
  /// Solves the assembled system (warm-started from the last pressure); with unilateral
  /// contacts, again after each release of contacts in tension (release_tension), at most
  /// boundary.contact_passes times in all.
  void solve(std::size_t particles, const SchemeSettingsOf<D>& s, StepReport& report);
  /// The solution to the particles: a closed domain's mean removed, p at every
  /// unknown's particle, the dry walls' (boundary.dry_walls), the boundary pressures
  /// (WallModel::scatter_pressure), and the
  /// background pressure of Hu & Adams (2009) into the report.
  void scatter(Particles<D>& p, const StepFields<D>& f, const WallModel<D>& walls, const NeighborList& nl,
               const PairCache<D>& pc, const AnyKernel<D>& kernel, const SchemeSettingsOf<D>& s, StepReport& report);
  /// v^{n+1} = v* - dt (1/rho) grad p (Eq. 6, 10), the gradient renormalised on the free
  /// surface (SchemeSettings::surface_gradient_correction).
  void correct(Real dt, Particles<D>& p, StepFields<D>& f, const NeighborList& nl, const PairCache<D>& pc,
               const SchemeSettingsOf<D>& s, Real p_background) const;

  /// The particles were renumbered: a kept AMG hierarchy belongs to the old numbering.
  void renumbered() { ++numbering_; }
  /// The per-particle fields of the projection (particles/fields.hpp). They are refilled
  /// every step before they are read; they follow a renumbering all the same.
  template <class F>
  void for_each_field(F&& f) {
    f("div", div_);
    f("is_unknown", is_unknown_);
    f("want_div", want_div_);
    f("dry", dry_);
    f("contact", contact_);
    f("gap_source", gap_source_);
    f("unknown_of", unknown_of_);
    f("column", column_);
  }

  [[nodiscard]] const linalg::SparseMatrix& matrix() const { return A_; }
  [[nodiscard]] const linalg::Vector& rhs() const { return b_; }
  [[nodiscard]] const std::vector<int>& unknown_index() const { return unknown_of_; }
  [[nodiscard]] bool closed_domain() const { return closed_; }

 private:
  /// After a solve: the contacts whose pressure came out negative are released (p = 0
  /// again, as on the rest of the surface), in the assembled system itself. True when any
  /// was, so that the system is to be solved again.
  bool release_tension(StepReport& report);
  /// The normalised residual that leaves an RMS density error of s.density_error
  /// (pressure.stopping = density-error).
  [[nodiscard]] Real density_error_tolerance(const SchemeSettingsOf<D>& s) const;
  /// Makes the pressure system of a domain without free surface (closed_) solvable
  /// (SchemeSettings::closed_domain).
  void fix_closed_domain(const Particles<D>& p, const StepFields<D>& f, const SchemeSettingsOf<D>& s);
  [[nodiscard]] static bool keep_amg(const SchemeSettingsOf<D>& s) {
    return s.solver.preconditioner == linalg::Preconditioner::amg && s.solver.amg_setup_interval > 1;
  }

  std::vector<Real> div_;
  std::vector<std::uint8_t> is_unknown_, want_div_;
  std::vector<std::uint8_t> contact_;  ///< surface particles in unilateral contact with a wall (find_contacts)
  /// Each contact's source for its gap: the divergence that opening the gap deficit by
  /// boundary.contact_relaxation of it in one step gives, over dt (find_contacts).
  std::vector<Real> gap_source_;
  std::vector<int> released_rows_;          ///< release_tension(): the rows of the contacts it released
  std::vector<std::uint8_t> is_wall_row_;   ///< per row: a wall group's (with contacts only)
  bool contacts_ = false;              ///< whether contact_ was filled this step
  /// The sum over a full support of the Laplacian's pair coefficients, -sum_j a_ij of
  /// Eq. 13 at rest on the lattice of spacing dx (find_contacts): what a contact's row
  /// misses beyond it is vacuum at p = 0.
  Real full_support_ = 0.0;
  std::vector<std::uint8_t> dry_;  ///< wall particles with dummies whose fluid neighbours are all on the surface
  std::vector<int> unknown_of_, column_, capacity_;  ///< column_: unknown_of_ of the particle's pressure group
  std::vector<std::uint8_t> row_isolated_;  ///< rows with no coupling (p = 0)
  bool closed_ = false;                     ///< no free surface in the last solve
  linalg::CsrBuilder csr_;
  /// Per-thread column -> slot map of the row being assembled (-1: no entry yet), so a
  /// column that several members of a wall group couple to is summed in place.
  std::vector<std::vector<int>> slots_;
  linalg::SparseMatrix A_;  ///< rows in assembly order, not sorted: no sparse-sparse expressions on it
  linalg::Solver solver_;   ///< keeps its work vectors (and an AMG hierarchy) from step to step
  /// The particle of each unknown, and a counter that renumbered() advances: the
  /// numbering in which a kept AMG hierarchy stays valid (pressure.amg_setup_interval).
  std::vector<int> row_place_;
  std::uint64_t numbering_ = 0;
  linalg::Vector b_, x_;
  std::vector<Real> row_volume_;  ///< V_r: the volume of each row's pressure group
  Real dt_ = 0.0;                 ///< the step of the last assembly
};

}  // namespace isph
