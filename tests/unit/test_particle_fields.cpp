// The registry of per-particle fields (particles/fields.hpp): every field of the particle
// set is visited once with its name and component count, add() and a renumbering go
// over all of them, and gather_field follows any permutation's cycles in place.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "isph/particles/fields.hpp"
#include "isph/particles/particles.hpp"
#include "isph/scheme/step_fields.hpp"

using namespace isph;

namespace {

Particles<2> some_particles(int n) {
  Particles<2> p;
  for (int i = 0; i < n; ++i)
    p.add(Vec2(i, 2.0 * i), Vec2(-i, 0.5 * i), 1.0 + i, 1000.0 + i, static_cast<Kind>(i % 3), i % 3 ? 0 : -1,
          i % 3 == 2 ? i - 1 : -1, Vec2(0.0, i % 3 == 1 ? 1.0 : 0.0));
  for (int i = 0; i < n; ++i) p.p[static_cast<std::size_t>(i)] = 10.0 * i;
  return p;
}

}  // namespace

TEST(ParticleFields, EveryFieldOnceWithItsComponents) {
  Particles<2> p = some_particles(5);
  std::map<std::string, int> seen;
  std::set<std::size_t> sizes;
  p.for_each_field([&](const char* name, auto& a) {
    using T = typename std::decay_t<decltype(a)>::value_type;
    EXPECT_EQ(seen.count(name), 0u) << name;
    seen[name] = FieldTraits<T>::components;
    sizes.insert(a.size());
  });
  EXPECT_EQ(seen.size(), 13u);
  EXPECT_EQ(seen.at("x"), 2);
  EXPECT_EQ(seen.at("v"), 2);
  EXPECT_EQ(seen.at("n"), 2);
  EXPECT_EQ(seen.at("m"), 1);
  EXPECT_EQ(seen.at("id"), 1);
  EXPECT_EQ(seen.at("kind"), 1);
  EXPECT_EQ(sizes, std::set<std::size_t>{5u});  // add() grew every field
  const Particles<2>& c = p;
  int count = 0;
  c.for_each_field([&](const char*, const auto&) { ++count; });
  EXPECT_EQ(count, 13);
}

TEST(ParticleFields, GatherFollowsAnyPermutation) {
  std::mt19937 rng(7);
  for (int n : {1, 2, 7, 64}) {
    std::vector<std::int32_t> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> a(static_cast<std::size_t>(n)), before;
    std::iota(a.begin(), a.end(), 100);
    before = a;
    std::vector<std::uint8_t> done;
    gather_field(a, order, done);
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k], before[static_cast<std::size_t>(order[k])]);
    std::vector<int> other(3, 1);  // another length: not a per-particle array, untouched
    gather_field(other, order, done);
    if (n != 3) {
      EXPECT_EQ(other, std::vector<int>(3, 1));
    }
  }
}

TEST(ParticleFields, PermuteCarriesEveryFieldAndRemapsIndices) {
  Particles<2> p = some_particles(9);
  const Particles<2> old = p;
  std::vector<std::int32_t> order = {4, 0, 8, 2, 6, 1, 3, 7, 5};
  std::vector<std::int32_t> new_of(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    new_of[static_cast<std::size_t>(order[k])] = static_cast<std::int32_t>(k);
  std::vector<std::uint8_t> done;
  permute_fields(p, order, done);
  p.remap_indices(new_of);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto o = static_cast<std::size_t>(order[k]);
    EXPECT_EQ(p.id[k], old.id[o]);
    EXPECT_EQ(p.x[k], old.x[o]);
    EXPECT_EQ(p.v[k], old.v[o]);
    EXPECT_EQ(p.m[k], old.m[o]);
    EXPECT_EQ(p.p[k], old.p[o]);
    EXPECT_EQ(p.kind[k], old.kind[o]);
    EXPECT_EQ(p.n0[k], old.n0[o]);
    // A mirror names the same particle (by id) as before.
    if (old.mirror[o] >= 0) {
      EXPECT_EQ(p.id[static_cast<std::size_t>(p.mirror[k])], old.id[static_cast<std::size_t>(old.mirror[o])]);
    } else {
      EXPECT_EQ(p.mirror[k], -1);
    }
  }
  // A stage's fields follow through the same registry.
  StepFields<2> f;
  f.rho_op = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  f.is_fluid.assign(9, 1);
  permute_fields(f, order, done);
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(f.rho_op[k], static_cast<Real>(order[k]));
  EXPECT_TRUE(f.v_old.empty());  // not sized yet: nothing carried
}
