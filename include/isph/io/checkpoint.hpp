#pragma once
// Checkpoints: the whole state a run needs to go on bit for bit (particle positions,
// velocities and pressures, the time, the step and the frame counter), in a small
// versioned binary format, written atomically. Boundary particles are stored too,
// although their motion laws would give them back: the file is then a complete picture.
// The particles are stored in the simulation's present order with their ids: a run
// renumbers its particles now and then (Simulation::reorder_particles), and continuing
// bit for bit needs that order back (Simulation::restore_order). With a Verlet list
// (discretisation.neighbour_skin), the positions it was last built at are stored as well:
// the restarted run builds the same list from them, so its neighbours come in the same
// order as in the run that never stopped.
// Every section (the header, the resolved case, each array) carries its CRC-32 (zlib), and
// a reader checks them all before it uses any of it: a damaged, cut or foreign file is
// refused with the section named, never continued from.
// The particle state is what the registry of fields marks field_state (Particles::
// for_each_field): save_state packs each such field into a section named by the field,
// load_state puts them back, so that a field added there with that role is restart state.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "isph/core/types.hpp"
#include "isph/particles/fields.hpp"

namespace isph::io {

/// One field of the particle state: its values as bytes, in the machine's byte order.
struct StateSection {
  std::string name;             ///< the field's name in its owner's registry
  std::size_t value_bytes = 0;  ///< bytes of one particle's value
  std::string bytes;            ///< the values in the particles' present order; empty in a layout
};

struct Checkpoint {
  static constexpr std::uint32_t format_version = 6;
  double time = 0.0;
  std::int64_t step = 0;
  std::int64_t frame = 0;  ///< number of the next frame file
  /// The state fields (ids, positions, velocities, pressures for Particles), in the
  /// registry's order and the particles' present order: save_state.
  std::vector<StateSection> state;
  std::vector<Vec2> x_verlet;  ///< where the Verlet list was built, same order; empty without one
  std::string resolved_case;  ///< the complete case (to_toml) the run was made with

  /// The section of field `name`; throws std::invalid_argument if there is none.
  [[nodiscard]] const StateSection& section(const std::string& name) const {
    for (const auto& s : state)
      if (s.name == name) return s;
    throw std::invalid_argument("checkpoint: no state section '" + name + "'");
  }
};

/// Writes atomically (temporary file, then rename). Throws isph::OutputError, and
/// std::invalid_argument when the state sections differ in particle count.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);

/// Reads and checks a checkpoint: every section's CRC-32, its length, its format version,
/// and `expected_particles`; `layout` names the state sections expected, in order, with the
/// bytes of one value (state_layout). Throws isph::InputError naming the file, the section
/// and what is wrong with it (for a damaged section the CRC-32 stored and the one found).
Checkpoint read_checkpoint(const std::filesystem::path& path, std::size_t expected_particles,
                           const std::vector<StateSection>& layout);

/// The fields of `owner` with the field_state role, as sections of a checkpoint. A field
/// given that role changes the file's layout: raise Checkpoint::format_version with it.
template <class Owner>
std::vector<StateSection> save_state(const Owner& owner) {
  std::vector<StateSection> out;
  owner.for_each_field([&](const Field& field, const auto& a) {
    if (!field.has(field_state)) return;
    using T = typename std::decay_t<decltype(a)>::value_type;
    out.push_back({field.name, sizeof(T),
                   std::string(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(T))});
  });
  return out;
}

/// The state sections read_checkpoint expects for `owner`: names and value sizes.
template <class Owner>
std::vector<StateSection> state_layout(const Owner& owner) {
  std::vector<StateSection> out;
  owner.for_each_field([&](const Field& field, const auto& a) {
    if (!field.has(field_state)) return;
    out.push_back({field.name, sizeof(typename std::decay_t<decltype(a)>::value_type), {}});
  });
  return out;
}

/// The values of state field `name`, as type T.
template <class T>
std::vector<T> state_values(const Checkpoint& c, const std::string& name) {
  const auto& s = c.section(name);
  if (s.value_bytes != sizeof(T) || s.bytes.size() % sizeof(T) != 0)
    throw std::invalid_argument("checkpoint: state section '" + name + "' does not hold values of this type");
  std::vector<T> values(s.bytes.size() / sizeof(T));
  // Through void*: Eigen's fixed-size vectors are plain arrays of doubles.
  if (!values.empty()) std::memcpy(static_cast<void*>(values.data()), s.bytes.data(), s.bytes.size());
  return values;
}

/// Puts every field of `owner` with the field_state role back from `c`.
template <class Owner>
void load_state(Owner& owner, const Checkpoint& c) {
  owner.for_each_field([&](const Field& field, auto& a) {
    if (!field.has(field_state)) return;
    a = state_values<typename std::decay_t<decltype(a)>::value_type>(c, field.name);
  });
}

}  // namespace isph::io
