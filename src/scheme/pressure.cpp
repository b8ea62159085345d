#include "isph/scheme/pressure.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <omp.h>

#include "isph/operators/operators.hpp"
#include "isph/scheme/simulation.hpp"

namespace isph {

template <int D>
PressureProjection<D>::PressureProjection(std::size_t n) {
  div_.assign(n, 0.0);
  is_unknown_.assign(n, 0);
  unknown_of_.assign(n, -1);
  column_.assign(n, -1);
  want_div_.assign(n, 0);
  dry_.assign(n, 0);
  contact_.assign(n, 0);
  gap_source_.assign(n, 0.0);
}

template <int D>
void PressureProjection<D>::find_contacts(const Particles<D>& p, const StepFields<D>& f, const NeighborList& nl,
                                          const PairCache<D>& pc, const AnyKernel<D>& kernel,
                                          const SchemeSettingsOf<D>& s) {
  contacts_ = s.surface_contact == SurfaceContact::unilateral;
  if (!contacts_) return;
  if (full_support_ == 0.0) {
    // The lattice sum of -a_ij = -m 8 / (2 rho0)^2 r . grad W / (r^2 + 0.01 h^2) over the
    // nodes of spacing dx within the support (m = rho0 dx^D).
    const Real h = s.h(), eta2 = 0.01 * h * h, m = s.rho0 * std::pow(s.dx, D);
    const int k = static_cast<int>(std::ceil(2.0 * h / s.dx));
    Real sum = 0.0;
    std::array<int, 3> c{};
    const int count = static_cast<int>(std::pow(2 * k + 1, D));
    for (int idx = 0; idx < count; ++idx) {
      int rest = idx;
      Vec<D> r;
      for (int d = 0; d < D; ++d) {
        c[static_cast<std::size_t>(d)] = rest % (2 * k + 1) - k;
        rest /= 2 * k + 1;
        r[d] = s.dx * c[static_cast<std::size_t>(d)];
      }
      const Real rn = r.norm();
      if (rn == 0.0) continue;
      const Vec<D> g = std::visit(
          [&](const auto& kk) -> Vec<D> { return grad_W<std::decay_t<decltype(kk)>, D>(kk, r, rn); }, kernel);
      sum -= m * 8.0 / (4.0 * s.rho0 * s.rho0) * r.dot(g) / (rn * rn + eta2);
    }
    full_support_ = sum;
  }
  const auto n = static_cast<std::int64_t>(p.size());
  const Real reach = s.dx;
  const Real rest_gap = 0.5 * s.dx;  // where the fill puts the fluid off a wall line
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    contact_[i] = 0;
    gap_source_[i] = 0.0;
    if (!f.is_fluid[i] || !p.free_surface[i]) continue;
    // The wall lines within reach: the particle is a contact if it moves into any of them
    // (relative to the wall) or stands closer to one than the fill's dx/2. One that moves
    // off every wall at its fill distance or farther would only come out in tension and
    // be released by another pass. The wall normal n_j points out of the fluid: d < 0 on
    // the fluid's side; the nearest line has the largest d.
    Real d_max = -reach;
    std::int64_t nearest = -1;
    bool approaching = false;
    for (auto e = nl.begin(i); e < nl.end(i); ++e) {
      const auto j = nl.indices[e];
      if (p.kind[j] != Kind::wall) continue;
      const Vec<D> r = pc.r(static_cast<std::size_t>(i), j);
      const Real d = r.dot(p.n[j]);
      if (!(d > -reach) || (r - d * p.n[j]).norm() > reach) continue;
      approaching = approaching || (f.v_star[i] - p.v[j]).dot(p.n[j]) > 0.0;
      if (d > d_max || nearest < 0) {
        d_max = d;
        nearest = j;
      }
    }
    if (nearest < 0) continue;
    const Real deficit = d_max + rest_gap;  // rest_gap - the gap
    if (!approaching && !(deficit > 0.0)) continue;
    const Vec<D>& nw = p.n[static_cast<std::size_t>(nearest)];
    contact_[i] = 1;
    if (!(deficit > 0.0) || s.contact_relaxation == 0.0) continue;
    // Moving off the wall at speed u, the particle's divergence against the boundary
    // particles b is u S, S = sum_b V_b n . grad_i W_ib (n the nearest wall's normal).
    // Asking for u = relaxation * deficit / dt adds u S / dt to the row's source.
    Real S = 0.0;
    for (auto e = nl.begin(i); e < nl.end(i); ++e) {
      const auto j = nl.indices[e];
      if (f.is_fluid[j]) continue;
      const Vec<D> r = pc.r(static_cast<std::size_t>(i), j);
      S += p.m[j] / f.rho_op[j] * nw.dot(pc.grad(static_cast<std::size_t>(e), r));
    }
    gap_source_[i] = s.contact_relaxation * deficit * std::max(S, 0.0);
  }
}

template <int D>
bool PressureProjection<D>::release_tension(StepReport& report) {
  if (!contacts_) return false;
  const auto n = static_cast<std::int64_t>(contact_.size());
  released_rows_.clear();
  for (std::int64_t i = 0; i < n; ++i)
    if (contact_[i] && is_unknown_[i] && x_[unknown_of_[i]] < 0.0) {
      contact_[i] = 0;
      released_rows_.push_back(unknown_of_[i]);
    }
  if (released_rows_.empty()) return false;
  report.contacts_released += released_rows_.size();
  // A released contact is Dirichlet p = 0 again. Assembling anew would give the same
  // system: the rows coupled to it keep the coupling on their diagonal and lose the
  // off-diagonal entry, its own row goes, and so does a wall group left with no unknown
  // neighbour (dry, p = 0). Here the same is done in place: such rows become the identity
  // with a zero right-hand side, and the numbering and the last solution stay, the warm
  // start of the next solve.
  Real* values = A_.valuePtr();
  const int* outer = A_.outerIndexPtr();
  const int* inner = A_.innerIndexPtr();
  const auto make_identity = [&](int r) {
    for (int e = outer[r]; e < outer[r + 1]; ++e) values[e] = inner[e] == r ? 1.0 : 0.0;
    b_[r] = 0.0;
    x_[r] = 0.0;
  };
  for (const int r : released_rows_) {
    for (int e = outer[r]; e < outer[r + 1]; ++e) {
      const int c = inner[e];
      if (c == r) continue;
      for (int k = outer[c]; k < outer[c + 1]; ++k)
        if (inner[k] == r) values[k] = 0.0;
    }
    make_identity(r);
  }
  // Wall groups whose every unknown neighbour was released.
  for (const int r : released_rows_)
    for (int e = outer[r]; e < outer[r + 1]; ++e) {
      const int c = inner[e];
      if (c == r || !is_wall_row_[static_cast<std::size_t>(c)]) continue;
      bool coupled = false;
      for (int k = outer[c]; k < outer[c + 1] && !coupled; ++k) coupled = inner[k] != c && values[k] != 0.0;
      if (!coupled) make_identity(c);
    }
  return true;
}

template <int D>
void PressureProjection<D>::assemble(Real dt, const Particles<D>& p, const StepFields<D>& f,
                                     const WallModel<D>& walls, const NeighborList& nl, const PairCache<D>& pc,
                                     const CellList<D>& cells, const SchemeSettingsOf<D>& s, StepReport& report) {
  const std::size_t n = p.size();
  const auto& is_fluid = f.is_fluid;
  const auto& rho_op = f.rho_op;
  // Unknowns: fluid and wall particles off the free surface. Free-surface particles
  // are Dirichlet p = 0; a dummy particle takes its wall particle's pressure
  // (homogeneous Neumann, paper section 5.1), so it is folded into that column.
  int rows = 0;
  const auto nn = static_cast<std::int64_t>(n);
  std::int64_t surface = 0, contacts = 0;
  // A surface particle in unilateral contact with a wall takes an equation (SurfaceContact).
  const bool with_contacts = contacts_;
  const auto takes_equation = [&](std::size_t j) { return !p.free_surface[j] || (with_contacts && contact_[j]); };
#pragma omp parallel for schedule(static) reduction(+ : surface, contacts)
  for (std::int64_t i = 0; i < nn; ++i) {
    if (is_fluid[i]) {
      is_unknown_[i] = takes_equation(static_cast<std::size_t>(i));
      surface += p.free_surface[i];
      contacts += with_contacts && contact_[i];
      continue;
    }
    // A wall particle with no dummy column carries no mass and no equation. A wall
    // group whose fluid neighbours are all on the free surface is dry: no unknown, for
    // its only couplings would be Dirichlet ones, and p = rhs / diag from a handful of
    // surface particles is noise that splashes them off the wall. Its pressure is 0 in
    // the solve, and after it either stays 0 (the surface's) or is extrapolated from the
    // fluid (boundary.dry_walls, WallModel::extrapolate_dry_walls).
    bool wet = false;
    if (p.kind[i] == Kind::wall && walls.group_end(i) > 0) {
      for (auto g = walls.group_begin(i); g < walls.group_end(i) && !wet; ++g) {
        const auto q = walls.group_member(i, g);
        for (auto e = nl.begin(q); e < nl.end(q) && !wet; ++e) {
          const auto j = nl.indices[e];
          wet = is_fluid[j] && takes_equation(j);
        }
      }
    }
    is_unknown_[i] = wet;
    dry_[i] = p.kind[i] == Kind::wall && walls.group_end(i) > 0 && !wet;
  }
  // Unknowns numbered cell by cell (the neighbour search's order), not by particle
  // index: a row's neighbours are visited cell by cell, so the solver reads its
  // vectors almost in order.
  // With a kept AMG hierarchy, row_place_ records the particle of each unknown.
  row_place_.clear();
  const bool place_rows = keep_amg(s);
  for (const auto i : cells.order()) {
    unknown_of_[i] = is_unknown_[i] ? rows++ : -1;
    if (place_rows && is_unknown_[i]) row_place_.push_back(static_cast<int>(i));
  }
  // The column each particle's pressure enters: its own unknown, or for a dummy its
  // wall particle's (-1: Dirichlet p = 0 on the free surface, or no equation).
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < nn; ++i)
    column_[i] = unknown_of_[p.kind[i] == Kind::dummy ? static_cast<std::size_t>(p.mirror[i]) : i];
  // The divergence is needed at every particle of an unknown's group.
  for (std::size_t i = 0; i < n; ++i)
    want_div_[i] = is_unknown_[i] || (p.kind[i] == Kind::dummy && is_unknown_[p.mirror[i]]);
  // At a boundary particle only its fluid neighbours count, as in the Laplacian: the
  // velocity jump between two bodies (the turning tank's dummies beside the barrel's at
  // rest) is not a source of the fluid's pressure. Counted, it gave the corner wall
  // groups, which touch few fluid particles, large spurious negative pressures.
  ops::velocity_divergence<D>(pc, f.v_star, p.m, rho_op, nl, want_div_, div_, &is_fluid);

  capacity_.assign(static_cast<std::size_t>(rows), 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_unknown_[i]) continue;
    int cap = 1;
    for (auto g = walls.group_begin(i); g < walls.group_end(i); ++g) {
      const auto q = walls.group_member(i, g);
      cap += static_cast<int>(nl.end(q) - nl.begin(q));
    }
    capacity_[unknown_of_[i]] = cap;
  }
  csr_.reset(capacity_, rows, A_);
  row_isolated_.assign(static_cast<std::size_t>(rows), 0);
  if (with_contacts) {  // release_tension() asks which rows are wall groups
    is_wall_row_.assign(static_cast<std::size_t>(rows), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (is_unknown_[i] && !is_fluid[i]) is_wall_row_[static_cast<std::size_t>(unknown_of_[i])] = 1;
  }
  b_.resize(rows);
  x_.resize(rows);
  row_volume_.resize(static_cast<std::size_t>(rows));
  dt_ = dt;

  const auto ni = static_cast<std::int64_t>(n);
  const bool offsets = walls.has_dummy_offsets();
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
      Real diag = 0.0, rhs = 0.0, volume = 0.0;
      // A wall particle and the dummy particles that copy its pressure share one
      // unknown, so its equation is the volume-weighted sum of the equations of the
      // whole group (a fluid particle's group is itself). Weighting every row by its
      // volume V_i makes the pair terms V_i a_ij symmetric, so that the discrete fluxes
      // balance and the whole velocity jump at a wall acts as a source, also the part
      // that the kernel spreads onto the dummy layers.
      for (auto g = walls.group_begin(i); g < walls.group_end(i); ++g) {
        const auto q = walls.group_member(i, g);
        const Real Vq = p.m[q] / rho_op[q];
        volume += Vq;
        for (auto e = nl.begin(q); e < nl.end(q); ++e) {
          const auto j = nl.indices[e];
          // Between two boundary particles there is no equation to satisfy: the wall
          // pressure is the Neumann extension of the fluid's (dp/dn = 0), not a field
          // of its own. Coupling walls to walls would let pressure diffuse along the
          // wall layers to the dry wall above the free surface and leak the source.
          if (!is_fluid[q] && !is_fluid[j]) continue;
          const int col = column_[j];
          if (col == r) continue;  // the same unknown on both sides: p_q - p_j = 0
          // Eq. 13 with the sign turned so the diagonal is positive:
          //   sum_j a_qj (p_q - p_j) = -div v*_q / dt,  a_qj = -laplacian_coefficient >= 0.
          const Real a = -Vq * ops::laplacian_coefficient(pc.f[e], p.m[j], rho_op[q], rho_op[j]);
          diag += a;
          // A dummy's pressure is its wall particle's plus a known offset c_d
          // (boundary.dummy_pressure): with p_d = p_w + c_d the pair term a (p_q - p_j)
          // puts a (c_j - c_q) on the right-hand side (one of q, j is fluid, c = 0 there),
          // and the matrix stays the symmetric one of the copied pressure.
          if (offsets) rhs += a * (walls.dummy_offset(j) - walls.dummy_offset(q));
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
        if (s.source == SourceTerm::density_invariant && is_fluid[q]) {
          // Shao & Lo (2003): div((1/rho) grad p) = (rho0 - rho*) / (rho0 dt^2), with the
          // intermediate density rho* = rho^n (1 - dt div v*) from Eq. 1.
          const Real rho_star = p.rho[q] * (1.0 - dt * div_[q]);
          src = -(s.rho0 - rho_star) / (s.rho0 * dt * dt);
        } else if (s.source == SourceTerm::mixed && is_fluid[q] &&
                   (s.contact_density_relaxation || !(with_contacts && contact_[q]))) {
          // Asai et al. (2012): the divergence-free source plus the density error of the
          // summation density (Eq. 8, at the step's start), relaxed by gamma:
          //   div((1/rho) grad p) = div v* / dt + gamma (rho0 - rho) / (rho0 dt^2),
          // so that the corrected velocity's divergence is gamma (rho - rho0) / (rho0 dt):
          // a compressed particle is made to spread, gamma of its error in one step. A
          // unilateral contact's support is cut by the free surface, so its summation
          // density is low at rest; with boundary.contact_density_relaxation = false it
          // keeps Eq. 5's source and the gap term alone.
          src -= s.density_relaxation * (s.rho0 - p.rho[q]) / (s.rho0 * dt * dt);
        }
        if (with_contacts && contact_[q]) src += gap_source_[q] / (dt * dt);
        rhs += Vq * src;
      }
      for (int e = 1; e < len; ++e) slot[static_cast<std::size_t>(cols[e])] = -1;
      if (with_contacts && contact_[i]) {
        // A contact lies on the free surface: the part of its support that holds no
        // particle is vacuum at p = 0, a Dirichlet coupling that enters the diagonal only.
        // Without it a film one particle thick would be a Neumann island, singular.
        const Real Vi = p.m[i] / rho_op[i];
        diag += std::max(0.0, Vi * full_support_ - diag);
      }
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
      // hypre's IJ interface take any column order (sorting would cost time for nothing).
      csr_.finish_row_unsorted(r, len);
      b_[r] = rhs;
      row_volume_[static_cast<std::size_t>(r)] = volume;
      x_[r] = p.p[i];  // warm start from the last step's pressure
    }
  }
  csr_.build(A_);
  report.free_surface = static_cast<std::size_t>(surface);
  report.surface_contacts = static_cast<std::size_t>(contacts);
  closed_ = surface == 0;
  fix_closed_domain(p, f, s);
}

template <int D>
void PressureProjection<D>::fix_closed_domain(const Particles<D>& p, const StepFields<D>& f,
                                              const SchemeSettingsOf<D>& s) {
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
  if (s.closed_domain != ClosedDomain::pin) return;
  // Pin: the fluid unknown of the smallest id becomes p = 0 (by id, not by index, which
  // reorder_particles changes); its column is dropped from the other rows so that the
  // matrix stays symmetric (CG needs it).
  int pin = -1;
  std::int64_t pin_id = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (f.is_fluid[i] && is_unknown_[i] && !row_isolated_[unknown_of_[i]] && p.id[i] < pin_id) {
      pin = unknown_of_[i];
      pin_id = p.id[i];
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
Real PressureProjection<D>::density_error_tolerance(const SchemeSettingsOf<D>& s) const {
  // Row r is V_r times Eq. 13 (V_r the volume of its pressure group), so a residual r_r
  // leaves the corrected velocity a divergence dt r_r / V_r and the density an error
  // dt^2 r_r / V_r after the step. With equal volumes its RMS over the rows is
  // density_error when |r| = density_error sqrt(sum V_r^2) / dt^2, the normalised
  // residual below (rows of larger volume, the wall groups, weigh more in |r|). Summed in
  // row order, so the tolerance, like the solve, does not depend on the number of threads.
  const Real bn = b_.norm();
  if (!(bn > 0.0) || !(dt_ > 0.0)) return s.solver.tolerance;
  Real v2 = 0.0;
  for (std::size_t r = 0; r < row_volume_.size(); ++r)
    if (!row_isolated_[r]) v2 += row_volume_[r] * row_volume_[r];
  return std::clamp(s.density_error * std::sqrt(v2) / (dt_ * dt_ * bn), 1e-14, 0.5);
}

template <int D>
void PressureProjection<D>::solve(std::size_t particles, const SchemeSettingsOf<D>& s, StepReport& report) {
  // A kept AMG hierarchy stays valid in the particles' numbering, which changes only
  // when they are renumbered; the unknowns' own numbering changes every step.
  const linalg::RowSpace space{&row_place_, static_cast<int>(particles), numbering_};
  int iterations = 0, setups = 0;
  linalg::SolverSettings settings = s.solver;
  for (;;) {
    if (s.pressure_stopping == PressureStopping::density_error) settings.tolerance = density_error_tolerance(s);
    const auto res = solver_.solve(A_, b_, x_, settings, keep_amg(s) ? &space : nullptr);
    iterations += res.iterations;
    setups += res.setups;
    report.residual = res.residual;
    report.converged = res.converged;
    // Unilateral wall contacts (boundary.surface_contact): those left in tension are
    // released and the system is solved again, until none is or the passes run out.
    if (report.pressure_passes >= s.contact_passes || !release_tension(report)) break;
    ++report.pressure_passes;
  }
  report.iterations = iterations;
  report.setups = setups;
  report.unknowns = static_cast<std::size_t>(A_.rows());
}

template <int D>
void PressureProjection<D>::scatter(Particles<D>& p, const StepFields<D>& f, const WallModel<D>& walls,
                                    const NeighborList& nl, const PairCache<D>& pc, const AnyKernel<D>& kernel,
                                    const SchemeSettingsOf<D>& s, StepReport& report) {
  const std::size_t n = p.size();
  if (closed_) {
    // Mean removal: the fluid-volume mean of the pressure is zero (the constant the
    // pure Neumann problem leaves free). Pinning already fixed it at one particle.
    if (s.closed_domain == ClosedDomain::mean) {
      Real sv = 0.0, spv = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!f.is_fluid[i] || !is_unknown_[i]) continue;
        const Real V = p.m[i] / f.rho_op[i];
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
    if (p.kind[i] == Kind::dummy) continue;
    p.p[i] = is_unknown_[i] ? x_[unknown_of_[i]] : 0.0;
    // A contact still in tension when the passes ran out is released here (p >= 0).
    if (contacts_ && contact_[i] && p.p[i] < 0.0) p.p[i] = 0.0;
    pmin = std::min(pmin, p.p[i]);
  }
  if (s.dry_walls != DryWalls::zero) {
    const bool projected = s.dry_walls == DryWalls::projected;
    walls.extrapolate_dry_walls(p, dry_, f.is_fluid, f.rho_op, nl, pc, kernel, projected ? &f.v_star : nullptr,
                                report.dt);
    for (std::size_t i = 0; i < n; ++i)
      if (dry_[i]) pmin = std::min(pmin, p.p[i]);
  }
  walls.scatter_pressure(p);
  // Hu & Adams (2009), section 2.5: where negative pressure appears, the pressure
  // gradient uses a background pressure equal to the magnitude of the most negative one.
  report.p_background = s.background_pressure ? -pmin : 0.0;
}

template <int D>
void PressureProjection<D>::correct(Real dt, Particles<D>& p, StepFields<D>& f, const NeighborList& nl,
                                    const PairCache<D>& pc, const SchemeSettingsOf<D>& s, Real p_background) const {
  const auto& is_fluid = f.is_fluid;
  const auto& rho_op = f.rho_op;
  auto& acc = f.acc;
  ops::pressure_gradient<D>(pc, p.p, p_background, p.m, rho_op, nl, is_fluid, acc);
  const auto n = static_cast<std::int64_t>(p.size());
  if (s.surface_gradient_correction) {
    // On a free-surface particle p_i = 0, so Eq. 10 is sum_j V_j p_j grad W_ij / rho:
    // the gradient of p over a kernel that the surface cuts in half, which gives about
    // half the true gradient and lets the surface layer fall through the fluid. There
    // the sum is renormalised (Bonet & Lok 1999) with M = sum_j V_j (x_j - x_i) (x)
    // grad_i W_ij, which makes it exact for a linear pressure; elsewhere Eq. 10 stands.
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      if (!is_fluid[i] || !p.free_surface[i]) continue;
      // A unilateral contact keeps Eq. 10's symmetric form, which pushes it off every
      // neighbour with p > 0, the wall's dummy layers among them; the renormalised
      // difference form sees only the neighbours' differences from p_i, and with p_i
      // above the wall's it would drive the particle into the wall.
      if (contacts_ && contact_[i]) continue;
      Eigen::Matrix<Real, D, D> M = Eigen::Matrix<Real, D, D>::Zero();
      Vec<D> g = Vec<D>::Zero();
      for (auto q = nl.begin(i); q < nl.end(i); ++q) {
        const auto j = nl.indices[q];
        const Vec<D> rij = pc.r(static_cast<std::size_t>(i), j);
        const Vec<D> gw = pc.grad(static_cast<std::size_t>(q), rij);
        const Real Vj = p.m[j] / rho_op[j];
        M.noalias() -= Vj * rij * gw.transpose();
        g += (Vj * (p.p[j] - p.p[i])) * gw;
      }
      // A particle with too few neighbours (a splash) has no reliable M: keep Eq. 10.
      const Real det = M.determinant();
      if (!(det > s.surface_correction_min_det)) continue;
      acc[i] = M.transpose().inverse() * g / rho_op[i];
    }
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    if (is_fluid[i]) p.v[i] = f.v_star[i] - dt * acc[i];  // Eq. 6, from v* (the printed v^n is a misprint)
}

template class PressureProjection<2>;
template class PressureProjection<3>;

}  // namespace isph
