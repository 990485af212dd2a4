#include "components/motion_planning/state_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "framework/common/error.hpp"

namespace ambidex::planning {
namespace {

TEST(StateSpaceTest, RejectsBadBoundsWithAClearMessage) {
  EXPECT_THROW(StateSpace({}, {}), InputError);
  EXPECT_THROW(StateSpace({0.0, 0.0}, {1.0}), InputError);
  EXPECT_THROW(StateSpace({0.0}, {1.0}, {0.0}), InputError);
  EXPECT_THROW(StateSpace({0.0}, {std::numeric_limits<double>::infinity()}), InputError);
  try {
    StateSpace({0.0, 2.0}, {1.0, 1.0}, {}, {"shoulder", "elbow"});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("elbow"), std::string::npos) << e.what();
  }
}

TEST(StateSpaceTest, WeightedDistanceAndInterpolation) {
  const StateSpace space({-1.0, -1.0}, {1.0, 1.0}, {4.0, 1.0});
  const std::vector<double> a{0.0, 0.0};
  const std::vector<double> b{0.5, 1.0};
  EXPECT_DOUBLE_EQ(space.DistanceSquared(a, b), 4.0 * 0.25 + 1.0);
  EXPECT_DOUBLE_EQ(space.Distance(a, b), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(StateSpace::MaxJointDistance(a, b), 1.0);
  std::vector<double> mid(2);
  space.Interpolate(a, b, 0.5, mid);
  EXPECT_DOUBLE_EQ(mid[0], 0.25);
  EXPECT_DOUBLE_EQ(mid[1], 0.5);
  EXPECT_TRUE(space.weighted());
  EXPECT_FALSE(StateSpace::Cube(3, 0, 1).weighted());
}

TEST(StateSpaceTest, SamplesStayInBoundsAndBoundsCheckRejectsNaN) {
  const StateSpace space({-2.0, 0.0, 5.0}, {-1.0, 0.0, 6.0});
  Rng rng(3);
  std::vector<double> q(3);
  for (int i = 0; i < 1000; ++i) {
    space.SampleUniform(rng, q);
    ASSERT_TRUE(space.SatisfiesBounds(q));
  }
  q[1] = std::nan("");
  EXPECT_FALSE(space.SatisfiesBounds(q));
  q = {-3.0, 0.0, 7.0};
  space.EnforceBounds(q);
  EXPECT_EQ(q, (std::vector<double>{-2.0, 0.0, 6.0}));
  EXPECT_THROW(space.CheckDimension(std::vector<double>{1.0}, "start"), InputError);
}

}  // namespace
}  // namespace ambidex::planning
