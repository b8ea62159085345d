#include "isph/io/checkpoint.hpp"

#include <zlib.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "isph/core/error.hpp"
#include "isph/io/atomic_file.hpp"

namespace isph::io {

namespace {

// The layout (format 6), every number in the machine's byte order as before:
//   header: magic, u32 format version, f64 time, i64 step, i64 frame, u64 bytes of the
//           resolved case, u64 particles, u64 Verlet positions; then the header's CRC-32
//   then the sections, each its bytes followed by their CRC-32 (zlib's crc32, u32):
//           the resolved case; the state fields in the order of their registry, each
//           named by its field (for Particles: x and v, 2 f64 each, p, f64, id, i64);
//           the Verlet positions (2 f64 each, none without a list)
// A damaged byte anywhere changes one section's CRC, and the reader names that section.
// Format 5 had the same sections with the ids first; a change to the state fields of the
// registry changes the layout, and format_version with it.
constexpr char magic[8] = {'I', 'S', 'P', 'H', 'C', 'K', 'P', 'T'};
constexpr std::size_t header_bytes = sizeof magic + sizeof(std::uint32_t) + sizeof(double) + 5 * sizeof(std::uint64_t);
constexpr std::size_t crc_bytes = sizeof(std::uint32_t);

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

template <class T>
T get(const std::string& in, std::size_t& pos) {
  T value{};
  std::memcpy(&value, in.data() + pos, sizeof value);
  pos += sizeof value;
  return value;
}

std::uint32_t crc_of(const char* data, std::size_t size) {
  // crc32_z takes a size_t length: one call for arrays of any size.
  return static_cast<std::uint32_t>(
      ::crc32_z(::crc32_z(0L, Z_NULL, 0), reinterpret_cast<const unsigned char*>(data), size));
}

/// Appends the CRC-32 of everything from `from` to the end of `out`.
void seal(std::string& out, std::size_t from) { put(out, crc_of(out.data() + from, out.size() - from)); }

std::string hex(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIx32, v);
  return b;
}

struct Section {
  const char* name;
  std::size_t bytes;  ///< without its CRC
};

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  const std::size_t n =
      c.state.empty() || c.state.front().value_bytes == 0 ? 0 : c.state.front().bytes.size() / c.state.front().value_bytes;
  std::size_t state_bytes = 0;
  for (const auto& s : c.state) {
    if (s.value_bytes == 0 || s.bytes.size() != n * s.value_bytes)
      throw std::invalid_argument("write_checkpoint: the particle arrays differ in length ('" + s.name + "')");
    state_bytes += s.bytes.size();
  }
  if (!c.x_verlet.empty() && c.x_verlet.size() != n)
    throw std::invalid_argument("write_checkpoint: the Verlet positions differ in length from the particles");
  std::string out;
  out.reserve(header_bytes + c.resolved_case.size() + state_bytes + c.x_verlet.size() * 16 +
              (c.state.size() + 3) * crc_bytes);
  out.append(magic, sizeof magic);
  put(out, Checkpoint::format_version);
  put(out, c.time);
  put(out, c.step);
  put(out, c.frame);
  put(out, static_cast<std::uint64_t>(c.resolved_case.size()));
  put(out, static_cast<std::uint64_t>(n));
  put(out, static_cast<std::uint64_t>(c.x_verlet.size()));
  seal(out, 0);
  std::size_t from = out.size();
  out += c.resolved_case;
  seal(out, from);
  for (const auto& s : c.state) {
    from = out.size();
    out += s.bytes;
    seal(out, from);
  }
  from = out.size();
  for (const auto& q : c.x_verlet) {
    put(out, q.x());
    put(out, q.y());
  }
  seal(out, from);
  write_file_atomic(path, out);
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::size_t expected_particles,
                           const std::vector<StateSection>& layout) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot open checkpoint '" + path.string() + "'");
  const std::string in((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw InputError("cannot read checkpoint '" + path.string() + "'");
  auto bad = [&](const std::string& section, const std::string& why) {
    return InputError("checkpoint '" + path.string() + "', section '" + section + "': " + why);
  };
  const auto sizes = [&](std::size_t need) {
    return "the file has " + std::to_string(in.size()) + " bytes, " + std::to_string(need) + " expected";
  };

  // The whole file is verified before any of it is used.
  if (in.empty()) throw bad("header", "the file is empty");
  if (in.size() < sizeof magic || std::memcmp(in.data(), magic, sizeof magic) != 0)
    throw bad("header", "not an isph checkpoint (it does not start with ISPHCKPT)");
  std::size_t pos = sizeof magic;
  if (in.size() < pos + sizeof(std::uint32_t)) throw bad("header", "cut short before the format version");
  const auto version = get<std::uint32_t>(in, pos);
  if (version != Checkpoint::format_version)
    throw bad("header", "format version " + std::to_string(version) + ", this isph reads version " +
                            std::to_string(Checkpoint::format_version) +
                            (version < Checkpoint::format_version && version > 0
                                 ? " (written by an older isph: run the case again from the start)"
                                 : " (written by a newer isph, or the header is damaged)"));
  if (in.size() < header_bytes + crc_bytes) throw bad("header", "cut short: " + sizes(header_bytes + crc_bytes));
  {
    std::size_t at = header_bytes;
    const auto stored = get<std::uint32_t>(in, at);
    const auto found = crc_of(in.data(), header_bytes);
    if (stored != found)
      throw bad("header", "damaged: CRC-32 expected " + hex(stored) + " (stored), found " + hex(found) +
                              " over bytes 0 to " + std::to_string(header_bytes - 1));
  }
  Checkpoint c;
  c.time = get<double>(in, pos);
  c.step = get<std::int64_t>(in, pos);
  c.frame = get<std::int64_t>(in, pos);
  const auto case_size = get<std::uint64_t>(in, pos);
  const auto n = get<std::uint64_t>(in, pos);
  const auto nv = get<std::uint64_t>(in, pos);
  pos += crc_bytes;
  // The counts passed the header's CRC; bounded all the same, so that the section sizes
  // and their sum below cannot overflow.
  constexpr std::uint64_t limit = std::uint64_t{1} << 56U;
  if (case_size > limit || n > limit || nv > limit)
    throw bad("header", "counts beyond any file (" + std::to_string(case_size) + " bytes of case, " +
                            std::to_string(n) + " particles, " + std::to_string(nv) + " Verlet positions)");
  // The resolved case, the state fields of `layout`, the Verlet positions.
  std::vector<Section> sections{{"resolved case", case_size}};
  for (const auto& s : layout) sections.push_back({s.name.c_str(), n * s.value_bytes});
  sections.push_back({"Verlet positions", nv * 2 * sizeof(double)});
  std::size_t total = header_bytes + crc_bytes;
  for (const auto& s : sections) total += s.bytes + crc_bytes;
  std::vector<std::size_t> start(sections.size());
  for (std::size_t k = 0, at = pos; k < sections.size(); ++k) {
    const auto& s = sections[k];
    start[k] = at;
    if (in.size() - at < s.bytes + crc_bytes)
      throw bad(s.name, "cut short: the file ends at byte " + std::to_string(in.size()) +
                            ", inside this section (bytes " + std::to_string(at) + " to " +
                            std::to_string(at + s.bytes + crc_bytes - 1) + "); " + sizes(total));
    std::size_t crc_at = at + s.bytes;
    const auto stored = get<std::uint32_t>(in, crc_at);
    const auto found = crc_of(in.data() + at, s.bytes);
    if (stored != found)
      throw bad(s.name, "damaged: CRC-32 expected " + hex(stored) + " (stored), found " + hex(found) +
                            " over its " + std::to_string(s.bytes) + " bytes from byte " + std::to_string(at));
    at = crc_at;
  }
  if (in.size() != total) throw bad("end", "bytes after the last section: " + sizes(total));

  // Sound; now what it holds must fit the case.
  if (n != expected_particles)
    throw bad("header", "holds " + std::to_string(n) + " particles, the case has " +
                            std::to_string(expected_particles));
  if (nv != 0 && nv != n)
    throw bad("Verlet positions", std::to_string(nv) + " Verlet positions for " + std::to_string(n) + " particles");
  c.resolved_case = in.substr(start[0], case_size);
  for (std::size_t k = 0; k < layout.size(); ++k)
    c.state.push_back({layout[k].name, layout[k].value_bytes, in.substr(start[k + 1], sections[k + 1].bytes)});
  pos = start.back();
  c.x_verlet.resize(nv);
  for (auto& q : c.x_verlet) {
    const auto qx = get<double>(in, pos);
    const auto qy = get<double>(in, pos);
    q = {qx, qy};
  }
  return c;
}

}  // namespace isph::io
