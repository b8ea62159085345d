// Checkpoints (include/isph/io/checkpoint.hpp): the particles' ids travel with their state
// in the run's order (a run renumbers its particles, Simulation::reorder_particles), and a
// file of another size or an older format is refused with a message naming it.
#include "isph/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>

#include "../support/temp_dir.hpp"
#include "isph/core/error.hpp"

using namespace isph;

namespace {

class Checkpoints : public test::TempDirTest {};

io::Checkpoint sample() {
  io::Checkpoint c;
  c.time = 0.125;
  c.step = 417;
  c.frame = 3;
  c.id = {2, 0, 3, 1};  // not in increasing order: the order of a renumbered run
  for (int k = 0; k < 4; ++k) {
    c.x.emplace_back(0.1 * k, -0.2 * k);
    c.v.emplace_back(1.0 + k, 2.0 - k);
    c.p.push_back(100.0 * k + 0.5);
  }
  c.resolved_case = "[case]\nname = \"x\"\n";
  return c;
}

}  // namespace

TEST_F(Checkpoints, RoundTripKeepsTheIdsInTheirOrder) {
  const auto c = sample();
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  const auto r = io::read_checkpoint(file, 4);
  EXPECT_EQ(r.time, c.time);
  EXPECT_EQ(r.step, c.step);
  EXPECT_EQ(r.frame, c.frame);
  EXPECT_EQ(r.id, c.id);
  EXPECT_EQ(r.x, c.x);
  EXPECT_EQ(r.v, c.v);
  EXPECT_EQ(r.p, c.p);
  EXPECT_EQ(r.resolved_case, c.resolved_case);
}

TEST_F(Checkpoints, RoundTripKeepsTheVerletPositions) {
  auto c = sample();
  for (int k = 0; k < 4; ++k) c.x_verlet.emplace_back(0.1 * k + 1e-5, -0.2 * k - 2e-5);
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  EXPECT_EQ(io::read_checkpoint(file, 4).x_verlet, c.x_verlet);
  // Cut in the middle of the Verlet block: refused, with the reason.
  std::string bytes = test::read_all(file);
  bytes.resize(bytes.size() - 8);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    io::read_checkpoint(file, 4);
    FAIL() << "a truncated Verlet block was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Verlet positions"), std::string::npos) << e.what();
  }
  c.x_verlet.pop_back();
  EXPECT_THROW(io::write_checkpoint(dir_ / "bad.bin", c), std::invalid_argument);
}

TEST_F(Checkpoints, RefusesAnotherParticleCountAndArraysOfDifferentLengths) {
  auto c = sample();
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  try {
    io::read_checkpoint(file, 5);
    FAIL() << "a checkpoint of 4 particles read for 5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds 4 particles, the case has 5"), std::string::npos) << e.what();
  }
  c.id.pop_back();
  EXPECT_THROW(io::write_checkpoint(dir_ / "bad.bin", c), std::invalid_argument);
}

TEST_F(Checkpoints, RefusesTheFormatWithoutIds) {
  // Version 2 stored no ids: its particle data cannot be put back in a renumbered run's order.
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, sample());
  std::string bytes = test::read_all(file);
  const std::uint32_t v2 = 2;
  bytes.replace(8, sizeof v2, reinterpret_cast<const char*>(&v2), sizeof v2);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    io::read_checkpoint(file, 4);
    FAIL() << "a version-2 checkpoint was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 2, this isph reads version " +
                                         std::to_string(io::Checkpoint::format_version)),
              std::string::npos)
        << e.what();
  }
}
