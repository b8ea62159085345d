// Unit tests of the growth policy of the step's large arrays (include/isph/core/growth.hpp).
#include "isph/core/growth.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

TEST(Growth, DiscardingGrowsByAnEighthAndOnlyWhenItMust) {
  std::vector<double> v;
  isph::resize_discarding(v, 800);
  EXPECT_EQ(v.size(), 800u);
  EXPECT_EQ(v.capacity(), 900u);  // 800 + 800 / 8
  const double* storage = v.data();
  isph::resize_discarding(v, 850);  // within the room: the same storage
  EXPECT_EQ(v.data(), storage);
  EXPECT_EQ(v.capacity(), 900u);
  isph::resize_discarding(v, 300);  // shrinking keeps it too
  EXPECT_EQ(v.data(), storage);
  isph::resize_discarding(v, 1000);  // beyond: an eighth over the new size, not double
  EXPECT_EQ(v.size(), 1000u);
  EXPECT_EQ(v.capacity(), 1125u);
}

}  // namespace
