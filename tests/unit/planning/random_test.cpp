#include "components/motion_planning/random.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ambidex::planning {
namespace {

TEST(RngTest, SameSeedSameSequenceDifferentSeedDifferentSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const auto x = a();
    EXPECT_EQ(x, b());
    differs = differs || x != c();
  }
  EXPECT_TRUE(differs);
  a.Seed(42);
  Rng d(42);
  EXPECT_EQ(a(), d());
}

TEST(RngTest, UniformValuesAreInRangeWithTheRightMean) {
  Rng rng(7);
  double sum = 0.0;
  std::vector<int> counts(10, 0);
  constexpr int kN = 100000;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const auto k = rng.UniformIndex(10);
    ASSERT_LT(k, 10u);
    ++counts[k];
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.01);
  for (int c : counts)
    EXPECT_NEAR(c, kN / 10, kN / 100);
  const double v = rng.Uniform(-3.0, -2.0);
  EXPECT_GE(v, -3.0);
  EXPECT_LT(v, -2.0);
}

}  // namespace
}  // namespace ambidex::planning
