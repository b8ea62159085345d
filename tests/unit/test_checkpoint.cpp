// Checkpoints (include/isph/io/checkpoint.hpp): the particles' ids travel with their state
// in the run's order (a run renumbers its particles, Simulation::reorder_particles), and a
// file of another size or an older format is refused with a message naming it. Damage in
// any section (a flipped bit, overwritten bytes, a cut, an empty file) is refused with the
// section named; the same through the command-line tool: tests/cli_integrity.sh.
#include "isph/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../support/temp_dir.hpp"
#include "isph/core/error.hpp"
#include "isph/particles/particles.hpp"

using namespace isph;

namespace {

class Checkpoints : public test::TempDirTest {};

/// The state fields of four particles (the other fields stay empty: not in a checkpoint).
Particles<2> sample_particles() {
  Particles<2> p;
  p.id = {2, 0, 3, 1};  // not in increasing order: the order of a renumbered run
  for (int k = 0; k < 4; ++k) {
    p.x.emplace_back(0.1 * k, -0.2 * k);
    p.v.emplace_back(1.0 + k, 2.0 - k);
    p.p.push_back(100.0 * k + 0.5);
  }
  return p;
}

io::Checkpoint sample() {
  io::Checkpoint c;
  c.time = 0.125;
  c.step = 417;
  c.frame = 3;
  c.state = io::save_state(sample_particles());
  c.resolved_case = "[case]\nname = \"x\"\n";
  return c;
}

/// What a run of Particles<2> expects to read.
io::Checkpoint read(const std::filesystem::path& file, std::size_t n) {
  return io::read_checkpoint(file, n, io::state_layout(Particles<2>{}));
}

void write_bytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << bytes;
}

/// The message of the refusal to read `file`, or "" when it was read.
std::string refusal(const std::filesystem::path& file) {
  try {
    read(file, 4);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct SectionPlace {
  std::string name;
  std::size_t begin, end;  ///< its bytes with their CRC-32
};

/// Where format 6 puts each section of `c` (the layout in src/io/checkpoint.cpp): the
/// state fields of Particles in the order of its registry, each named by its field.
std::vector<SectionPlace> layout(const io::Checkpoint& c) {
  const std::size_t n = c.section("id").bytes.size() / 8;
  const std::array<std::pair<const char*, std::size_t>, 7> sizes{{{"header", 60},
                                                                  {"resolved case", c.resolved_case.size()},
                                                                  {"x", 16 * n},
                                                                  {"v", 16 * n},
                                                                  {"p", 8 * n},
                                                                  {"id", 8 * n},
                                                                  {"Verlet positions", 16 * c.x_verlet.size()}}};
  std::vector<SectionPlace> out;
  std::size_t at = 0;
  for (const auto& [name, bytes] : sizes) {
    out.push_back({name, at, at + bytes + 4});
    at += bytes + 4;
  }
  return out;
}

}  // namespace

TEST_F(Checkpoints, RoundTripKeepsTheIdsInTheirOrder) {
  const auto c = sample();
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  const auto r = read(file, 4);
  EXPECT_EQ(r.time, c.time);
  EXPECT_EQ(r.step, c.step);
  EXPECT_EQ(r.frame, c.frame);
  Particles<2> q;
  io::load_state(q, r);
  const auto p = sample_particles();
  EXPECT_EQ(q.id, p.id);
  EXPECT_EQ(q.x, p.x);
  EXPECT_EQ(q.v, p.v);
  EXPECT_EQ(q.p, p.p);
  EXPECT_TRUE(q.rho.empty());  // not restart state
  EXPECT_EQ(r.resolved_case, c.resolved_case);
}

TEST_F(Checkpoints, RoundTripKeepsTheVerletPositions) {
  auto c = sample();
  for (int k = 0; k < 4; ++k) c.x_verlet.emplace_back(0.1 * k + 1e-5, -0.2 * k - 2e-5);
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  EXPECT_EQ(read(file, 4).x_verlet, c.x_verlet);
  // Cut in the middle of the Verlet block: refused, with the reason.
  std::string bytes = test::read_all(file);
  bytes.resize(bytes.size() - 8);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << bytes;
  }
  try {
    read(file, 4);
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
    read(file, 5);
    FAIL() << "a checkpoint of 4 particles read for 5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds 4 particles, the case has 5"), std::string::npos) << e.what();
  }
  auto p = sample_particles();
  p.id.pop_back();
  c.state = io::save_state(p);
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
    read(file, 4);
    FAIL() << "a version-2 checkpoint was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("format version 2, this isph reads version " +
                                         std::to_string(io::Checkpoint::format_version)),
              std::string::npos)
        << e.what();
  }
}

TEST_F(Checkpoints, TheLayoutIsTheDocumentedOne) {
  auto c = sample();
  for (int k = 0; k < 4; ++k) c.x_verlet.emplace_back(0.5 * k, 0.25 * k);
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  EXPECT_EQ(test::read_all(file).size(), layout(c).back().end);
}

TEST_F(Checkpoints, AFlippedBitInAnySectionIsRefusedNamingIt) {
  auto c = sample();
  for (int k = 0; k < 4; ++k) c.x_verlet.emplace_back(0.5 * k, 0.25 * k);
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  const std::string good = test::read_all(file);
  for (const auto& s : layout(c)) {
    // In the section's data, in its middle and at its first byte, and in its CRC. The
    // header's first 12 bytes (magic and version) have messages of their own: below.
    const std::size_t first = s.name == "header" ? 12 : s.begin;
    for (const std::size_t at : {first, (first + s.end - 4) / 2, s.end - 1}) {
      for (const unsigned bit : {0U, 5U}) {
        std::string bytes = good;
        bytes[at] = static_cast<char>(static_cast<unsigned char>(bytes[at]) ^ (1U << bit));
        write_bytes(file, bytes);
        const std::string why = refusal(file);
        EXPECT_NE(why.find("section '" + s.name + "': damaged: CRC-32 expected 0x"), std::string::npos)
            << "bit " << bit << " of byte " << at << ": " << why;
        EXPECT_NE(why.find(file.string()), std::string::npos) << why;
      }
    }
  }
}

TEST_F(Checkpoints, OverwrittenBytesAreRefused) {
  // 23 bytes in the middle of the file (as a stray write would), the length unchanged.
  const auto c = sample();
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  std::string bytes = test::read_all(file);
  const std::size_t mid = bytes.size() / 2;
  bytes.replace(mid, 23, std::string(23, 'A'));
  write_bytes(file, bytes);
  std::string named;
  for (const auto& s : layout(c))
    if (s.begin <= mid && mid < s.end) named = s.name;
  const std::string why = refusal(file);
  EXPECT_NE(why.find("section '" + named + "': damaged"), std::string::npos) << why;
}

TEST_F(Checkpoints, ACutAnywhereIsRefusedNamingTheSection) {
  auto c = sample();
  c.resolved_case += std::string(1000, '#');  // a cut file far shorter than the case the header announces
  for (int k = 0; k < 4; ++k) c.x_verlet.emplace_back(0.5 * k, 0.25 * k);
  const auto file = dir_ / "checkpoint.bin";
  io::write_checkpoint(file, c);
  const std::string good = test::read_all(file);
  for (const auto& s : layout(c)) {
    for (const std::size_t keep : {s.begin + 1, s.end - 1}) {
      if (keep < 12) continue;  // inside the magic and version: below
      write_bytes(file, good.substr(0, keep));
      const std::string why = refusal(file);
      EXPECT_NE(why.find("section '" + s.name + "': cut short"), std::string::npos) << keep << " bytes: " << why;
    }
  }
  write_bytes(file, good + "x");
  EXPECT_NE(refusal(file).find("section 'end': bytes after the last section"), std::string::npos) << refusal(file);
}

TEST_F(Checkpoints, AnEmptyFileAForeignOneAndAnotherVersionAreRefused) {
  const auto file = dir_ / "checkpoint.bin";
  write_bytes(file, "");
  EXPECT_NE(refusal(file).find("section 'header': the file is empty"), std::string::npos) << refusal(file);
  write_bytes(file, "ISPHCK");
  EXPECT_NE(refusal(file).find("section 'header': not an isph checkpoint"), std::string::npos) << refusal(file);
  write_bytes(file, "ISPHCKPT\x05");
  EXPECT_NE(refusal(file).find("section 'header': cut short"), std::string::npos) << refusal(file);
  io::write_checkpoint(file, sample());
  const std::string good = test::read_all(file);
  std::string bytes = good;
  bytes[0] = 'J';
  write_bytes(file, bytes);
  EXPECT_NE(refusal(file).find("not an isph checkpoint"), std::string::npos) << refusal(file);
  // The format before the checksums (version 4), the one with the ids first (version 5)
  // and a newer one: both versions named.
  for (const std::uint32_t v : {4U, 5U, io::Checkpoint::format_version + 1}) {
    bytes = good;
    bytes.replace(8, sizeof v, reinterpret_cast<const char*>(&v), sizeof v);
    write_bytes(file, bytes);
    EXPECT_NE(refusal(file).find("section 'header': format version " + std::to_string(v) +
                                 ", this isph reads version " + std::to_string(io::Checkpoint::format_version)),
              std::string::npos)
        << refusal(file);
  }
  write_bytes(file, good);
  EXPECT_EQ(refusal(file), "");
}
