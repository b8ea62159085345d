#pragma once
// The registry of per-particle fields: every per-particle array of the particle set (and
// of each stage that keeps one) is named once in its owner's for_each_field, and what
// goes over all of them (renumbering, output, growth) loops over that list instead of
// naming the arrays again. A field's type says its component count (FieldTraits), its
// declaration (Field) what else goes over it: the frames (output) and the checkpoint (state).
#include <cstdint>
#include <vector>

#include "isph/core/types.hpp"

namespace isph {

/// What goes over a field besides renumbering and growth, as flags of Field::roles.
enum FieldRole : unsigned {
  field_output = 1U,  ///< written as point data of every frame (io::append_point_data)
  field_state = 2U,   ///< restart state: a section of the checkpoint (io::save_state)
};

/// One field's declaration in its owner's for_each_field: its name, its roles and the name
/// of its point-data array in the frames. It converts to its name, so that a visitor which
/// needs only the name (renumbering, growth) takes a const char*, and an owner whose fields
/// have no roles may pass the bare name.
struct Field {
  const char* name;
  unsigned roles = 0;
  const char* output_name = nullptr;  ///< the frames' array name; the field's name when null
  constexpr Field(const char* field_name, unsigned field_roles = 0, const char* array_name = nullptr)
      : name(field_name), roles(field_roles), output_name(array_name ? array_name : field_name) {}
  constexpr operator const char*() const { return name; }  // NOLINT(google-explicit-constructor)
  [[nodiscard]] constexpr bool has(FieldRole r) const { return (roles & r) != 0; }
};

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
