#pragma once
// The registry of per-particle fields: every per-particle array of the particle set (and
// of each stage that keeps one) is named once in its owner's for_each_field, and what
// goes over all of them (renumbering, output, growth) loops over that list instead of
// naming the arrays again. A field's type says its component count (FieldTraits).
#include <cstdint>
#include <vector>

#include "isph/core/types.hpp"

namespace isph {

/// Components of one particle's value of a field, and its zero.
template <class T>
struct FieldTraits {
  static constexpr int components = 1;
  static T zero() { return T{}; }
};
template <int D>
struct FieldTraits<Vec<D>> {
  static constexpr int components = D;
  static Vec<D> zero() { return Vec<D>::Zero(); }
};

/// a[k] = a_old[order[k]], in place: each cycle of the permutation is followed once, so
/// that no second array is needed. `done` is scratch of one byte a particle. An array
/// of another length than order (stage scratch not sized yet) has nothing to carry.
template <class T>
void gather_field(std::vector<T>& a, const std::vector<std::int32_t>& order, std::vector<std::uint8_t>& done) {
  const std::size_t n = order.size();
  if (a.size() != n) return;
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

/// Renumbers every field of `owner` (anything with for_each_field): new index k is old
/// index order[k]. Stored particle indices inside the fields are not remapped here;
/// their owners do that (Particles::remap_indices, WallModel::renumber).
template <class Owner>
void permute_fields(Owner& owner, const std::vector<std::int32_t>& order, std::vector<std::uint8_t>& done) {
  owner.for_each_field([&](const char*, auto& a) { gather_field(a, order, done); });
}

}  // namespace isph
