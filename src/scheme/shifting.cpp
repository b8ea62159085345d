#include "isph/scheme/shifting.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "isph/scheme/shifting_stability.hpp"

namespace isph {

template <int D>
void ParticleShifting<D>::apply(Real dt, Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                                const NeighborList& nl, const SchemeSettingsOf<D>& s, const AnyKernel<D>& kernel,
                                std::vector<Vec<D>>& work) {
  // The bound is a template flag, so that a run without it keeps the loop it had.
  if (s.shifting_stability_limit) {
    const Real d_max = diffusion_limit(kernel, s.dx);
    std::visit([&](const auto& k) { apply_with<true>(k, dt, d_max, p, is_fluid, nl, s, work); }, kernel);
  } else {
    std::visit([&](const auto& k) { apply_with<false>(k, dt, 0.0, p, is_fluid, nl, s, work); }, kernel);
  }
}

template <int D>
Real ParticleShifting<D>::diffusion_limit(const AnyKernel<D>& kernel, Real dx) {
  const Real h = std::visit([](const auto& k) { return k.h; }, kernel);
  if (!(limit_ > 0.0 && h == limit_h_ && dx == limit_dx_)) {
    // 1 / lambda_max rather than the bare stability limit 2 / lambda_max: every lattice
    // mode then decays without changing sign from pass to pass, while at the limit the
    // shortest one is only not amplified, and the flow's strain keeps feeding it.
    limit_ = 1.0 / std::visit([&](const auto& k) { return shifting_lambda_max<D>(k, dx); }, kernel);
    limit_h_ = h;
    limit_dx_ = dx;
  }
  return limit_;
}

template <int D>
template <bool Limited, class K>
void ParticleShifting<D>::apply_with(const K& kernel, Real dt, Real d_max, Particles<D>& p,
                                     const std::vector<std::uint8_t>& is_fluid, const NeighborList& nl,
                                     const SchemeSettingsOf<D>& s, std::vector<Vec<D>>& work) {
  const auto n = static_cast<std::int64_t>(p.size());
  const Real h = s.h();
  const Real inv_w_dx = 1.0 / kernel.W(s.dx);
  const Real limit = 0.1 * s.dx;
  const bool wrap = s.periodic.any();
  const bool tangential = s.shifting_surface == SurfaceShifting::tangential;
  const K k = kernel;
  std::int64_t longest = 0;
  for (std::int64_t i = 0; i < n; ++i) longest = std::max(longest, nl.end(i) - nl.begin(i));
  // The concentration gradient at the positions after advection (Lind et al. 2012): the
  // pair cache holds the start of the step, and taking the gradient there lets a particle
  // that the step carried against a wall stay there (a long first step of the implicit
  // viscous scheme then lost fluid through a wall).
  // Displacements first, then applied: every particle sees the same configuration. Per
  // particle, the separations, then their kernel terms in a branch-free loop the compiler
  // vectorises, then the sum in neighbour order.
#pragma omp parallel
  {
#pragma omp single
    scratch_.resize(static_cast<std::size_t>(omp_get_num_threads()));
    std::vector<Real>& buf = scratch_[static_cast<std::size_t>(omp_get_thread_num())];
    const auto need = static_cast<std::size_t>((D + 1) * longest);
    if (buf.size() < need) buf.resize(need);
    Real* R = buf.data();
    Real* C = buf.data() + D * longest;
#pragma omp for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
      work[i] = Vec<D>::Zero();
      if (!is_fluid[i] || (p.free_surface[i] && !tangential)) continue;
      const auto b = nl.begin(i);
      const auto len = nl.end(i) - b;
      const Vec<D> xi = p.x[i];
      for (std::int64_t e = 0; e < len; ++e) {
        const auto j = nl.indices[b + e];
        const Vec<D> rij = wrap ? s.periodic.nearest(xi - p.x[j]) : Vec<D>(xi - p.x[j]);
        for (int d = 0; d < D; ++d) R[D * e + d] = rij[d];
        C[e] = p.m[j];
      }
      for (std::int64_t e = 0; e < len; ++e) {
        Real r2 = 0.0;
        for (int d = 0; d < D; ++d) r2 += R[D * e + d] * R[D * e + d];
        const Real r = std::sqrt(r2);
        const KernelValue kv = k.eval_branchless(r);
        const Real f = kv.w * inv_w_dx;
        // The tensile correction 1 + 0.2 (W_ij / W(dx))^4 pushes apart pairs that cluster.
        static_assert(shifting_tensile_power == 4, "the power is written out below");
        const Real c = C[e] / s.rho0 * (1.0 + shifting_tensile_coefficient * f * f * f * f) * kv.dw / r;
        C[e] = r > 0.0 ? c : 0.0;
      }
      Vec<D> grad_c = Vec<D>::Zero();
      for (std::int64_t e = 0; e < len; ++e)
        for (int d = 0; d < D; ++d) grad_c[d] += C[e] * R[D * e + d];
      // D = A h |v| dt (Lind et al. 2012), bounded by the shift's own stability limit
      // where shifting.stability_limit asks for it.
      Real diffusion = s.shifting_coefficient * h * p.v[i].norm() * dt;
      if constexpr (Limited) diffusion = std::min(diffusion, d_max);
      Vec<D> dx = -diffusion * grad_c;
      if (tangential && p.free_surface[i]) {
        // Lind et al. (2012) at the free surface: the shift loses its component along the
        // normal n, taken from the gradient of the plain kernel sum (without the tensile
        // term, whose gradient is the shift's own direction and would leave nothing). The
        // particles next to the surface keep their whole shift: with its outward normal
        // part removed, or its whole normal part, the paper's case lost area steadily over
        // a turn (docs/free-surface.md, "Free-surface particles shifted along the surface").
        // Its terms are evaluated here, for the few surface particles, so that the loop
        // above stays the same for every other particle.
        Vec<D> grad_c0 = Vec<D>::Zero();
        for (std::int64_t e = 0; e < len; ++e) {
          Real r2 = 0.0;
          for (int d = 0; d < D; ++d) r2 += R[D * e + d] * R[D * e + d];
          const Real r = std::sqrt(r2);
          if (!(r > 0.0)) continue;
          const Real c0 = p.m[nl.indices[b + e]] / s.rho0 * k.eval_branchless(r).dw / r;
          for (int d = 0; d < D; ++d) grad_c0[d] += c0 * R[D * e + d];
        }
        const Real g0 = grad_c0.norm();
        if (g0 > 0.0) {
          const Vec<D> normal = grad_c0 / g0;
          dx -= dx.dot(normal) * normal;
        } else {
          dx.setZero();  // no normal to project on (a particle alone): it stays put
        }
      }
      const Real dl = dx.norm();
      if (dl > limit) dx *= limit / dl;
      work[i] = dx;
    }
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i)
    if (is_fluid[i]) p.x[i] = s.periodic.wrap(p.x[i] + work[i]);
}

template class ParticleShifting<2>;
template class ParticleShifting<3>;

}  // namespace isph
