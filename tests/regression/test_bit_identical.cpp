// Behaviour unchanged, bit for bit: the state of twelve runs (x, v, p and the summation
// density of every particle, in id order) hashed at fixed steps, against the hashes that
// the code before the architecture's redesign produced (the last entry: the code that made
// unilateral contacts the paper's case's default). A change to the order of any sum
// fails this test; a deliberate change of round-off replaces the table and says why in its
// commit.
//
// Eigen's SIMD sums round by the vector width, and the library is built for the building
// machine's instruction set (ISPH_NATIVE), so the table holds for the instruction set it was
// recorded with. On another one the test is skipped and says so.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "isph/case/case.hpp"
#include "isph/run/runner.hpp"

using namespace isph;

namespace {

struct Recorded {
  std::string name;
  std::vector<std::string> sets;
  std::int64_t steps;
  std::int64_t every;
  std::map<std::int64_t, std::uint64_t> hashes;
};

// The instruction set the table was recorded with: -march=native on an AVX-512 machine.
#if defined(__AVX512F__) && defined(__FMA__)
constexpr bool recorded_isa = true;
#else
constexpr bool recorded_isa = false;
#endif

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t state_hash(const Particles<2>& p) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto i : p.by_id()) {
    h = fnv1a(h, p.x[i].data(), sizeof(Real) * 2);
    h = fnv1a(h, p.v[i].data(), sizeof(Real) * 2);
    h = fnv1a(h, &p.p[i], sizeof(Real));
    h = fnv1a(h, &p.rho[i], sizeof(Real));
  }
  return h;
}

const std::vector<Recorded>& table() {
  static const std::vector<Recorded> t{
      // The paper's case with the surface condition, safeguard and source it had when the
      // table was recorded (its case file now holds the films by unilateral contacts, with
      // the mixed source).
      {"revolving-tank",
       {"boundary.surface_contact=dirichlet", "boundary.wall_clearance=0.25", "pressure.source=divergence-free"},
       2000, 500,
       {{500, 0xe6d384df9181f006ull}, {1000, 0xab01af60d5b323f5ull}, {1500, 0xc440e047e6458974ull},
        {2000, 0x126dcb7c24ef9525ull}}},
      {"dam-break", {}, 1200, 300,
       {{300, 0x660948c2d9591e6aull}, {600, 0x6aa731de3463e068ull}, {900, 0xd9d5798105ad5b0dull},
        {1200, 0x872668edf0f481c7ull}}},
      // cavity and poiseuille with the extrapolated wall's cap they had when the table was
      // recorded (1.5; 4 since), then as their case files now run them.
      {"cavity", {"boundary.viscous_wall_beta_max=1.5"}, 2000, 500,
       {{500, 0x59b44c6c843bbb78ull}, {1000, 0x8dda1b44d6a6f854ull}, {1500, 0xfe9c06fa75118180ull},
        {2000, 0xe99189e666774231ull}}},
      {"taylor-couette", {}, 2000, 500,
       {{500, 0x5993430d5eef87dbull}, {1000, 0x09eb4ae61d1a9db6ull}, {1500, 0xe79c43a39c769b8aull},
        {2000, 0xa157e56beac13a93ull}}},
      {"revolving-tank",
       {"revolving_tank.frame=rotating", "boundary.surface_contact=dirichlet", "boundary.wall_clearance=0.25",
        "pressure.source=divergence-free"}, 1000,
       500,
       {{500, 0xcd22679200d2b544ull}, {1000, 0x53186bd3b2647a99ull}}},
      {"revolving-tank",
       {"time.viscous_scheme=implicit", "boundary.surface_contact=dirichlet", "boundary.wall_clearance=0.25",
        "pressure.source=divergence-free"}, 1000,
       500,
       {{500, 0xf0378e4a9424b738ull}, {1000, 0x5dd771c8ac9be417ull}}},
      {"dam-break", {"pressure.solver=cg", "pressure.preconditioner=amg"}, 500, 250,
       {{250, 0xc33a0f531925a6abull}, {500, 0xd843378da9ee1a7cull}}},
      {"poiseuille", {"boundary.viscous_wall_beta_max=1.5"}, 1000, 500,
       {{500, 0x568758e6b0056e88ull}, {1000, 0xe33b840aae11fa27ull}}},
      {"cavity", {}, 2000, 500,
       {{500, 0xe12d2a90e031f9f6ull}, {1000, 0xc073b966c0c0ccb4ull}, {1500, 0xe072acd2ef315b4aull},
        {2000, 0xea12e325febe51c5ull}}},
      {"poiseuille", {}, 1000, 500, {{500, 0x3be9fceddb978554ull}, {1000, 0x0e2dc2c07f294cbeull}}},
      // spin-up with the zero-mean pressure and taylor-green without the shift's stability
      // limit, as their case files had them when the table was recorded.
      {"spin-up", {"pressure.closed_domain=mean"}, 1000, 500,
       {{500, 0x9276c69a3dac009dull}, {1000, 0x962e8e195c36b79aull}}},
      {"taylor-green", {"shifting.stability_limit=false"}, 500, 250,
       {{250, 0x1cff81ae614c7785ull}, {500, 0x3fd44d2cde7b9028ull}}},
      // The two as their case files now run them (recorded when those became their defaults).
      {"spin-up", {}, 1000, 500, {{500, 0xdb2c79d83613badcull}, {1000, 0x04e02d33fe9d9e3eull}}},
      {"taylor-green", {}, 500, 250, {{250, 0x9c986181eb8f15abull}, {500, 0x28b9ae4eb6d83fb5ull}}},
      {"hydrostatic", {}, 1000, 500, {{500, 0xa8766a2f1eb4a016ull}, {1000, 0xe3902d42ce79d8a0ull}}},
      // The paper's case as its case file now runs it: unilateral wall contacts, no
      // safeguard, the mixed source (recorded when that became the case's default).
      {"revolving-tank", {}, 1000, 500, {{500, 0xe02c4d39a2b1d659ull}, {1000, 0xc85d988d4499a22eull}}},
  };
  return t;
}

class BitIdentical : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BitIdentical, StateHashesMatchTheRecordedOnes) {
  if (!recorded_isa) GTEST_SKIP() << "the table was recorded with AVX-512 and FMA code; this build has another vector width";
  const auto& r = table()[GetParam()];
  auto sets = r.sets;
  sets.emplace_back("output.pictures=false");
  const auto params = load_case(r.name, sets);
  const auto setup = build_case(params);
  RunOptions opt;
  opt.progress = false;
  opt.max_steps = r.steps;
  opt.end_time = 1e9;
  std::map<std::int64_t, std::uint64_t> seen;
  opt.on_step = [&](const Simulation<2>& sim, const CaseSetup&) {
    if (sim.steps() % r.every == 0) seen[sim.steps()] = state_hash(sim.particles());
  };
  run_case(setup, params, opt);
  for (const auto& [step, hash] : r.hashes) {
    ASSERT_TRUE(seen.count(step)) << r.name << ": step " << step << " not reached";
    EXPECT_EQ(seen[step], hash) << r.name << " differs from the recorded state at step " << step;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, BitIdentical, ::testing::Range<std::size_t>(0, table().size()));

}  // namespace
