// Unit tests of the cell-linked-list neighbour search (include/isph/neighbors/cell_list.hpp)
// against the O(N^2) reference, on uniform random, clustered and cell-boundary points.
#include "isph/neighbors/cell_list.hpp"

#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace {

using isph::CellList;
using isph::NeighborList;
using isph::Real;
using isph::Vec;

template <int D>
std::vector<Vec<D>> uniform_points(std::size_t n, Real side, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(0.0, side);
  std::vector<Vec<D>> x(n);
  for (auto& p : x)
    for (int d = 0; d < D; ++d) p[d] = u(gen);
  return x;
}

// A few tight Gaussian clusters (many points per cell) plus a sparse background.
template <int D>
std::vector<Vec<D>> clustered_points(std::size_t n, Real side, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> u(0.0, side);
  std::normal_distribution<Real> g(0.0, 0.01 * side);
  std::vector<Vec<D>> centres(5);
  for (auto& c : centres)
    for (int d = 0; d < D; ++d) c[d] = u(gen);
  std::vector<Vec<D>> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 10 == 0) {
      for (int d = 0; d < D; ++d) x[i][d] = u(gen);
    } else {
      const auto& c = centres[i % centres.size()];
      for (int d = 0; d < D; ++d) x[i][d] = c[d] + g(gen);
    }
  }
  // Exact duplicates of a few points: distance 0 < radius, so they are neighbours.
  for (std::size_t i = 0; i + 1 < n && i < 50; i += 7) x[i + 1] = x[i];
  return x;
}

// Points on a grid whose spacing is exactly the search radius, anchored at the
// bounding-box minimum: every point lies on a cell boundary, and grid neighbours are
// exactly `radius` apart, so (strictly closer than radius) they are NOT neighbours.
// Random points jittered by +-radius/1000 about the same grid are mixed in.
template <int D>
std::vector<Vec<D>> boundary_points(Real radius, int per_side, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<Real> jitter(-1e-3 * radius, 1e-3 * radius);
  std::vector<Vec<D>> x;
  const int total = D == 2 ? per_side * per_side : per_side * per_side * per_side;
  for (int c = 0; c < total; ++c) {
    Vec<D> p;
    int rem = c;
    for (int d = 0; d < D; ++d) {
      p[d] = (rem % per_side) * radius;
      rem /= per_side;
    }
    x.push_back(p);
    if (c % 3 == 0) {
      Vec<D> q = p;
      for (int d = 0; d < D; ++d) q[d] += jitter(gen);
      x.push_back(q);
    }
  }
  return x;
}

std::vector<std::int32_t> sorted_row(const NeighborList& nl, std::size_t i) {
  std::vector<std::int32_t> r(nl.indices.begin() + nl.begin(i), nl.indices.begin() + nl.end(i));
  std::sort(r.begin(), r.end());
  return r;
}

template <int D>
void expect_same_as_brute_force(const std::vector<Vec<D>>& x, Real radius, const std::string& what,
                                const isph::Periodicity<D>& periodic = {}) {
  CellList<D> cl;
  cl.build(x, radius, periodic);
  NeighborList nl, ref;
  cl.neighbors(x, nl);
  isph::brute_force_neighbors<D>(x, radius, ref, periodic);
  ASSERT_EQ(nl.particles(), x.size()) << what;
  ASSERT_EQ(ref.particles(), x.size()) << what;
  EXPECT_EQ(nl.pairs(), ref.pairs()) << what;
  ASSERT_EQ(nl.offsets.front(), 0) << what;
  ASSERT_EQ(static_cast<std::size_t>(nl.offsets.back()), nl.indices.size()) << what;
  std::size_t mismatches = 0, self = 0, unsorted_dupes = 0;
  std::vector<std::vector<std::int32_t>> rows(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    rows[i] = sorted_row(nl, i);
    const auto& a = rows[i];
    const auto b = sorted_row(ref, i);  // already in index order
    if (a != b) ++mismatches;
    if (std::find(a.begin(), a.end(), static_cast<std::int32_t>(i)) != a.end()) ++self;
    if (std::adjacent_find(a.begin(), a.end()) != a.end()) ++unsorted_dupes;
  }
  EXPECT_EQ(mismatches, 0u) << what << ": particles whose neighbour set differs from brute force";
  EXPECT_EQ(self, 0u) << what << ": particles listed as their own neighbour";
  EXPECT_EQ(unsorted_dupes, 0u) << what << ": particles with a neighbour listed twice";
  // The neighbour relation is symmetric.
  std::size_t asym = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (auto k = nl.begin(i); k < nl.end(i); ++k) {
      const auto& row = rows[static_cast<std::size_t>(nl.indices[k])];
      if (!std::binary_search(row.begin(), row.end(), static_cast<std::int32_t>(i))) ++asym;
    }
  EXPECT_EQ(asym, 0u) << what;
}

template <int D>
void run_brute_force_suite(std::uint32_t seed) {
  const std::size_t n = D == 2 ? 3000 : 2500;
  const Real side = 1.0;
  const auto uni = uniform_points<D>(n, side, seed);
  const auto clu = clustered_points<D>(n, side, seed + 1);
  // From ~1 neighbour per particle to a few hundred; 0.3 gives a 4^D grid, so most
  // particles sit in boundary cells whose stencil is clipped.
  for (const Real radius : {0.013, 0.05, 0.11, 0.3}) {
    expect_same_as_brute_force<D>(uni, radius, "uniform r=" + std::to_string(radius));
    expect_same_as_brute_force<D>(clu, radius, "clustered r=" + std::to_string(radius));
  }
  // A radius beyond the domain's diagonal: one cell, every pair a neighbour.
  const auto few = uniform_points<D>(400, side, seed + 3);
  expect_same_as_brute_force<D>(few, 2.0, "one cell r=2");
  for (const Real radius : {0.25, 0.1, 0.0625}) {
    const auto bnd = boundary_points<D>(radius, D == 2 ? 40 : 12, seed + 2);
    expect_same_as_brute_force<D>(bnd, radius, "cell boundaries r=" + std::to_string(radius));
  }
}

TEST(CellListTest, MatchesBruteForce2D) { run_brute_force_suite<2>(12345u); }
TEST(CellListTest, MatchesBruteForce3D) { run_brute_force_suite<3>(54321u); }

TEST(CellListTest, GridPointsExactlyOneRadiusApartAreNotNeighbours) {
  // Spacing 0.25 is exact in binary, so grid neighbours are exactly r apart and the
  // strict test |x_i - x_j| < r excludes them: every point has no neighbour.
  const auto x = boundary_points<2>(0.25, 10, 1u);
  std::vector<Vec<2>> grid;
  for (const auto& p : x)
    if (std::fmod(p.x(), 0.25) == 0.0 && std::fmod(p.y(), 0.25) == 0.0) grid.push_back(p);
  ASSERT_EQ(grid.size(), 100u);
  CellList<2> cl;
  cl.build(grid, 0.25);
  NeighborList nl;
  cl.neighbors(grid, nl);
  EXPECT_EQ(nl.pairs(), 0u);
  // Just above the spacing, each interior point has its 4 axis neighbours (the
  // diagonals are 0.354 away).
  cl.build(grid, 0.2500001);
  cl.neighbors(grid, nl);
  EXPECT_EQ(nl.pairs(), 4u * 100u - 4u * 10u);  // 2 * (edges of a 10x10 grid) = 2 * 180
}

template <int D>
void expect_identical(const NeighborList& a, const NeighborList& b, const std::string& what) {
  EXPECT_EQ(a.offsets, b.offsets) << what;
  EXPECT_EQ(a.indices, b.indices) << what;
}

template <int D>
void run_determinism(std::uint32_t seed) {
  const auto x = clustered_points<D>(D == 2 ? 3000 : 2500, 1.0, seed);
  const Real radius = 0.05;
  CellList<D> c1, c2;
  NeighborList a, b, rebuilt;
  c1.build(x, radius);
  c1.neighbors(x, a);
  c2.build(x, radius);
  c2.neighbors(x, b);
  expect_identical<D>(a, b, "two independent builds");
  // Rebuilding the same object (storage reused) after a build on other data.
  const auto other = uniform_points<D>(500, 0.3, seed + 9);
  c1.build(other, 0.02);
  c1.neighbors(other, rebuilt);
  c1.build(x, radius);
  c1.neighbors(x, rebuilt);
  expect_identical<D>(a, rebuilt, "rebuild of a reused cell list");
  // The documented order: cells in stencil order (which visits the 3^D cells in
  // increasing linear cell index), particles in index order within a cell. Recompute
  // each particle's cell from the documented grid (origin at the bounding-box minimum,
  // side = radius, row-major with x fastest) and check that every row is strictly
  // increasing in (cell, index).
  {
    Vec<D> lo = x[0], hi = x[0];
    for (const auto& p : x) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::vector<std::int64_t> dims(D);
    for (int d = 0; d < D; ++d) dims[d] = static_cast<std::int64_t>(std::floor((hi[d] - lo[d]) / radius)) + 1;
    auto cell = [&](const Vec<D>& p) {
      std::int64_t c = 0;
      for (int d = D - 1; d >= 0; --d) {
        auto k = static_cast<std::int64_t>(std::floor((p[d] - lo[d]) / radius));
        k = std::clamp<std::int64_t>(k, 0, dims[d] - 1);
        c = c * dims[d] + k;
      }
      return c;
    };
    std::size_t out_of_order = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (auto k = a.begin(i) + 1; k < a.end(i); ++k) {
        const auto j0 = a.indices[k - 1], j1 = a.indices[k];
        const auto cell0 = cell(x[j0]), cell1 = cell(x[j1]);
        if (!(cell0 < cell1 || (cell0 == cell1 && j0 < j1))) ++out_of_order;
      }
    EXPECT_EQ(out_of_order, 0u) << "neighbours not in (cell, index) order";
  }
#ifdef _OPENMP
  const int saved = omp_get_max_threads();
  NeighborList t1, t2;
  omp_set_num_threads(1);
  c2.build(x, radius);
  c2.neighbors(x, t1);
  omp_set_num_threads(2);
  c2.build(x, radius);
  c2.neighbors(x, t2);
  omp_set_num_threads(saved);
  expect_identical<D>(t1, t2, "1 vs 2 threads");
  expect_identical<D>(a, t1, "default vs 1 thread");
#else
  GTEST_SKIP() << "built without OpenMP: thread-count independence not tested";
#endif
}

TEST(CellListTest, DeterministicOrder2D) { run_determinism<2>(777u); }
TEST(CellListTest, DeterministicOrder3D) { run_determinism<3>(778u); }

TEST(CellListTest, EdgeCases) {
  CellList<2> cl;
  NeighborList nl;
  std::vector<Vec<2>> none;
  cl.build(none, 0.1);
  cl.neighbors(none, nl);
  EXPECT_EQ(nl.particles(), 0u);
  EXPECT_EQ(nl.pairs(), 0u);
  std::vector<Vec<2>> one{Vec<2>(0.3, -0.2)};
  cl.build(one, 0.1);
  cl.neighbors(one, nl);
  EXPECT_EQ(nl.particles(), 1u);
  EXPECT_EQ(nl.pairs(), 0u);
  EXPECT_THROW(cl.build(one, 0.0), std::invalid_argument);
  EXPECT_THROW(cl.build(one, -1.0), std::invalid_argument);
  std::vector<Vec<2>> bad{Vec<2>(0.0, 0.0), Vec<2>(std::nan(""), 0.0)};
  EXPECT_THROW(cl.build(bad, 0.1), std::invalid_argument);
  // Two points, one far away (a lost particle): the grid would be huge.
  std::vector<Vec<2>> runaway{Vec<2>(0.0, 0.0), Vec<2>(1e6, 1e6)};
  EXPECT_THROW(cl.build(runaway, 1e-3), std::runtime_error);
}

}  // namespace

// Periodic axes: the nearest image counts, across the ends of the period, also with a
// period that is not a whole number of radii and with one axis periodic only.
template <int D>
void run_periodic_suite(std::uint32_t seed) {
  const Real side = 1.0;
  for (Real radius : {0.1, 0.13, 0.3}) {
    for (int mask = 1; mask < (1 << D); ++mask) {
      isph::Periodicity<D> per;
      per.lo = Vec<D>::Zero();
      per.hi = Vec<D>::Constant(side);
      for (int d = 0; d < D; ++d) per.axis[d] = (mask >> d) & 1;
      const auto x = uniform_points<D>(D == 2 ? 600 : 1500, side, seed + static_cast<std::uint32_t>(mask));
      expect_same_as_brute_force<D>(x, radius, "periodic mask " + std::to_string(mask) + " r=" + std::to_string(radius),
                                    per);
    }
  }
}

TEST(CellListTest, PeriodicMatchesBruteForce2D) { run_periodic_suite<2>(99u); }
TEST(CellListTest, PeriodicMatchesBruteForce3D) { run_periodic_suite<3>(98u); }

TEST(CellListTest, PeriodicNeighboursAcrossTheEnds) {
  isph::Periodicity<2> per;
  per.axis = {true, false};
  per.hi = Vec<2>(1.0, 1.0);
  const std::vector<Vec<2>> x = {Vec<2>(0.01, 0.5), Vec<2>(0.98, 0.5), Vec<2>(0.5, 0.5)};
  CellList<2> cl;
  cl.build(x, 0.1, per);
  NeighborList nl;
  cl.neighbors(x, nl);
  ASSERT_EQ(nl.end(0) - nl.begin(0), 1);
  EXPECT_EQ(nl.indices[nl.begin(0)], 1);
  EXPECT_NEAR(per.nearest(x[0] - x[1]).x(), 0.03, 1e-12);
  EXPECT_NEAR(per.wrap(Vec<2>(1.02, 0.5)).x(), 0.02, 1e-12);
  EXPECT_NEAR(per.wrap(Vec<2>(-0.02, 0.5)).x(), 0.98, 1e-12);
  // A period shorter than three radii is refused.
  EXPECT_THROW(cl.build(x, 0.4, per), std::invalid_argument);
}
