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
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "isph/core/types.hpp"

namespace isph::io {

struct Checkpoint {
  static constexpr std::uint32_t format_version = 5;
  double time = 0.0;
  std::int64_t step = 0;
  std::int64_t frame = 0;  ///< number of the next frame file
  std::vector<std::int64_t> id;  ///< the particles' ids, in the order of x, v and p
  std::vector<Vec2> x, v;
  std::vector<double> p;
  std::vector<Vec2> x_verlet;  ///< where the Verlet list was built, same order; empty without one
  std::string resolved_case;  ///< the complete case (to_toml) the run was made with
};

/// Writes atomically (temporary file, then rename). Throws isph::OutputError.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c);

/// Reads and checks a checkpoint: every section's CRC-32, its length, its format version,
/// and `expected_particles`. Throws isph::InputError naming the file, the section and what
/// is wrong with it (for a damaged section the CRC-32 stored and the one found).
Checkpoint read_checkpoint(const std::filesystem::path& path, std::size_t expected_particles);

}  // namespace isph::io
