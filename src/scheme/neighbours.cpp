#include "isph/scheme/neighbours.hpp"

#include <algorithm>

#include "isph/core/growth.hpp"

namespace isph {

template <int D>
const std::vector<std::int32_t>* NeighbourSearch<D>::renumbering(const std::vector<Vec<D>>& x,
                                                                 const SchemeSettingsOf<D>& s) {
  cells_.build(x, s.h() * 2.0, s.periodic);
  cells_.space_filling_order(order_);
  bool identity = true;
  for (std::size_t k = 0; k < order_.size() && identity; ++k) identity = order_[k] == static_cast<std::int32_t>(k);
  return identity ? nullptr : &order_;
}

template <int D>
void NeighbourSearch<D>::renumbered() {
  verlet_.offsets.clear();
  verlet_.indices.clear();
  x_verlet_.clear();
}

template <int D>
void NeighbourSearch<D>::find(const Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                              const SchemeSettingsOf<D>& s) {
  const Real support = s.h() * 2.0;
  if (!(s.neighbour_skin > 0.0)) {
    cells_.build(p.x, support, s.periodic);
    // Boundary particles get only their fluid neighbours: no equation of the scheme
    // couples two boundary particles, and this halves the pairs.
    cells_.neighbors(p.x, nl_, &is_fluid);
    return;
  }
  const Real skin = s.neighbour_skin * s.dx;
  const auto n = static_cast<std::int64_t>(p.size());
  // A pair closer than 2h now was within 2h + skin when the list was built if no particle
  // has since moved by half the skin or more.
  const bool from_saved = verlet_from_saved_ && x_verlet_.size() == p.size();
  verlet_from_saved_ = false;
  bool rebuild = from_saved || verlet_.particles() != p.size() || x_verlet_.size() != p.size();
  if (!rebuild) {
    Real moved = 0.0;
#pragma omp parallel for schedule(static) reduction(max : moved)
    for (std::int64_t i = 0; i < n; ++i) moved = std::max(moved, s.periodic.nearest(p.x[i] - x_verlet_[i]).norm());
    rebuild = 2.0 * moved >= skin;
  }
  if (rebuild) {
    if (!from_saved) x_verlet_ = p.x;
    cells_.build(x_verlet_, support + skin, s.periodic);
    cells_.neighbors(x_verlet_, verlet_, &is_fluid);
    ++verlet_builds_;
  }
  // The pairs within 2h, in the Verlet list's order: those of particle i go to the front
  // of its own stretch of the Verlet list, which is then closed up.
  const Real r2 = support * support;
  const bool wrap = s.periodic.any();
  nl_.offsets.resize(static_cast<std::size_t>(n) + 1);
  resize_discarding(nl_.indices, verlet_.indices.size());
  verlet_keep_.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) {
    const Vec<D> xi = p.x[i];
    auto w = verlet_.begin(i);
    for (auto e = verlet_.begin(i); e < verlet_.end(i); ++e) {
      const std::int32_t j = verlet_.indices[e];
      const Vec<D> d = wrap ? s.periodic.nearest(xi - p.x[j]) : Vec<D>(xi - p.x[j]);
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
void NeighbourSearch<D>::update(Particles<D>& p, const std::vector<std::uint8_t>& is_fluid,
                                const SchemeSettingsOf<D>& s, const AnyKernel<D>& kernel) {
  find(p, is_fluid, s);
  // The kernel of every pair once; the stages up to the correction read it.
  // With the summation density of Eq. 8, which the free-surface detection reads.
  std::visit([&](const auto& k) { compute_pairs<D>(k, p.x, nl_, s.periodic, p.m, pc_, p.rho); }, kernel);
}

template class NeighbourSearch<2>;
template class NeighbourSearch<3>;

}  // namespace isph
