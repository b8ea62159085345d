#include "isph/io/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "isph/core/error.hpp"
#include "isph/io/atomic_file.hpp"

namespace isph::io {

namespace {

constexpr char magic[8] = {'I', 'S', 'P', 'H', 'C', 'K', 'P', 'T'};

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

template <class T>
bool get(const std::string& in, std::size_t& pos, T& value) {
  if (pos + sizeof value > in.size()) return false;
  std::memcpy(&value, in.data() + pos, sizeof value);
  pos += sizeof value;
  return true;
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  if (c.id.size() != c.x.size() || c.v.size() != c.x.size() || c.p.size() != c.x.size())
    throw std::invalid_argument("write_checkpoint: the particle arrays differ in length");
  std::string out(magic, sizeof magic);
  put(out, Checkpoint::format_version);
  put(out, c.time);
  put(out, c.step);
  put(out, c.frame);
  put(out, static_cast<std::uint64_t>(c.resolved_case.size()));
  out += c.resolved_case;
  put(out, static_cast<std::uint64_t>(c.x.size()));
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    put(out, c.id[i]);
    put(out, c.x[i].x());
    put(out, c.x[i].y());
    put(out, c.v[i].x());
    put(out, c.v[i].y());
    put(out, c.p[i]);
  }
  if (!c.x_verlet.empty() && c.x_verlet.size() != c.x.size())
    throw std::invalid_argument("write_checkpoint: the Verlet positions differ in length from the particles");
  put(out, static_cast<std::uint64_t>(c.x_verlet.size()));
  for (const auto& q : c.x_verlet) {
    put(out, q.x());
    put(out, q.y());
  }
  write_file_atomic(path, out);
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::size_t expected_particles) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot open checkpoint '" + path.string() + "'");
  const std::string in((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { return InputError("checkpoint '" + path.string() + "': " + why); };
  if (in.size() < sizeof magic || std::memcmp(in.data(), magic, sizeof magic) != 0)
    throw bad("not an isph checkpoint");
  std::size_t pos = sizeof magic;
  std::uint32_t version = 0;
  std::uint64_t n = 0;
  Checkpoint c;
  if (!get(in, pos, version)) throw bad("truncated header");
  if (version != Checkpoint::format_version)
    throw bad("format version " + std::to_string(version) + ", this isph reads version " +
              std::to_string(Checkpoint::format_version));
  std::uint64_t case_size = 0;
  if (!get(in, pos, c.time) || !get(in, pos, c.step) || !get(in, pos, c.frame) || !get(in, pos, case_size) ||
      case_size > in.size() - pos)
    throw bad("truncated header");
  c.resolved_case = in.substr(pos, case_size);
  pos += case_size;
  if (!get(in, pos, n)) throw bad("truncated header");
  if (n != expected_particles)
    throw bad("holds " + std::to_string(n) + " particles, the case has " + std::to_string(expected_particles));
  if (in.size() - pos < n * (sizeof(std::int64_t) + 5 * sizeof(double)) + sizeof(std::uint64_t))
    throw bad("truncated particle data");
  c.id.resize(n);
  c.x.resize(n);
  c.v.resize(n);
  c.p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double a = 0.0, b = 0.0, u = 0.0, w = 0.0, q = 0.0;
    get(in, pos, c.id[i]);
    get(in, pos, a);
    get(in, pos, b);
    get(in, pos, u);
    get(in, pos, w);
    get(in, pos, q);
    c.x[i] = {a, b};
    c.v[i] = {u, w};
    c.p[i] = q;
  }
  std::uint64_t nv = 0;
  get(in, pos, nv);
  if ((nv != 0 && nv != n) || in.size() - pos != nv * 2 * sizeof(double))
    throw bad("truncated or oversized Verlet positions (" + std::to_string(nv) + " for " + std::to_string(n) +
              " particles)");
  c.x_verlet.resize(nv);
  for (auto& q : c.x_verlet) {
    double a = 0.0, b = 0.0;
    get(in, pos, a);
    get(in, pos, b);
    q = {a, b};
  }
  return c;
}

}  // namespace isph::io
