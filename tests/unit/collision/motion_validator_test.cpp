#include "framework/robotics/collision/discrete_motion_validator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"

namespace ambidex::collision {
namespace {

/// A StateValidator from a predicate, recording every checked configuration.
class FakeStates final : public StateValidator {
 public:
  FakeStates(std::size_t dof, std::function<bool(std::span<const double>)> valid)
      : dof_(dof), valid_(std::move(valid)) {}
  bool IsValid(std::span<const double> q) override {
    ++checks_;
    seen.emplace_back(q.begin(), q.end());
    return valid_(q);
  }
  std::size_t dof() const override { return dof_; }
  std::uint64_t state_checks() const override { return checks_; }
  void ResetCounters() override { checks_ = 0; }
  std::unique_ptr<StateValidator> Clone() const override {
    return std::make_unique<FakeStates>(*this);
  }
  std::vector<std::vector<double>> seen;

 private:
  std::size_t dof_;
  std::function<bool(std::span<const double>)> valid_;
  std::uint64_t checks_ = 0;
};

TEST(CoarseToFine, VisitsEveryIndexOnceEndFirstThenBisection) {
  for (std::size_t n : {1u, 2u, 3u, 5u, 8u, 50u, 64u, 65u, 1000u}) {
    std::vector<std::size_t> order;
    ForEachCoarseToFine(n, [&](std::size_t k) {
      order.push_back(k);
      return true;
    });
    ASSERT_EQ(order.size(), n);
    EXPECT_EQ(order.front(), n);
    std::vector<std::size_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_EQ(sorted[i], i + 1);
    // After the first m checks no gap between checked indices (with 0 and n) is much larger than
    // n / m: the coarse-to-fine property.
    for (std::size_t m = 2; m <= n; m *= 2) {
      std::vector<std::size_t> first(order.begin(), order.begin() + m);
      first.push_back(0);
      std::sort(first.begin(), first.end());
      std::size_t gap = 0;
      for (std::size_t i = 1; i < first.size(); ++i)
        gap = std::max(gap, first[i] - first[i - 1]);
      EXPECT_LE(gap, 2 * n / (m - 1) + 1) << "n " << n << " m " << m;
    }
  }
  std::vector<std::size_t> order;
  ForEachCoarseToFine(8, [&](std::size_t k) {
    order.push_back(k);
    return true;
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{8, 4, 2, 6, 1, 3, 5, 7}));
}

TEST(DiscreteMotionValidator, StepsFollowTheMetric) {
  FakeStates states(2, [](auto) { return true; });
  DiscreteMotionValidator max_abs(states);
  const double a[] = {0.0, 0.0}, b[] = {0.5, -0.3};
  EXPECT_EQ(max_abs.Steps(a, b), 50u);
  EXPECT_EQ(max_abs.Steps(a, a), 1u);
  DiscreteMotionValidator l2(states, {1.0 / 32, StepMetric::kL2});
  EXPECT_EQ(l2.Steps(a, b), static_cast<std::size_t>(std::ceil(std::hypot(0.5, 0.3) * 32)));
  EXPECT_THROW(DiscreteMotionValidator(states, {0.0}), InputError);
}

TEST(DiscreteMotionValidator, FreeEdgeChecksEveryStateAtResolutionButNotTheStart) {
  FakeStates states(2, [](auto) { return true; });
  DiscreteMotionValidator motion(states);
  const double a[] = {0.1, 0.2}, b[] = {0.6, -0.1};
  EXPECT_TRUE(motion.IsValid(a, b));
  EXPECT_EQ(motion.last_states_checked(), 50u);
  ASSERT_EQ(states.seen.size(), 50u);
  EXPECT_EQ(states.seen.front(), (std::vector<double>{0.6, -0.1}));  // q_b first
  std::vector<double> x;
  for (const auto& q : states.seen) {
    x.push_back(q[0]);
    // Every state lies on the segment.
    EXPECT_NEAR((q[0] - 0.1) / 0.5, (q[1] - 0.2) / -0.3, 1e-12);
  }
  std::sort(x.begin(), x.end());
  EXPECT_GT(x.front(), 0.1 + 1e-9);  // q_a itself is not checked
  double prev = 0.1;
  for (double v : x) {
    EXPECT_LE(v - prev, 0.01 + 1e-12);  // no joint moves more than max_step between states
    prev = v;
  }
  EXPECT_EQ(motion.motions_checked(), 1u);
}

TEST(DiscreteMotionValidator, BlockedEdgeFailsAfterFewChecks) {
  // Walls across a 2 m edge of 200 states; walking from q_a would need 98, 59 and 153 checks.
  // Bisection finds a wall of width w states after at most about 2 * 200 / w checks: the middle
  // wall at the 2nd check, a 6-state wall at 30 % within 12, a 2-state wall within 64.
  for (auto [lo, hi, budget] :
       {std::tuple{0.975, 1.025, 2u}, std::tuple{0.58, 0.64, 12u}, std::tuple{1.525, 1.545, 64u}}) {
    FakeStates states(
        1, [lo = lo, hi = hi](std::span<const double> q) { return q[0] < lo || q[0] > hi; });
    DiscreteMotionValidator motion(states);
    const double a[] = {0.0}, b[] = {2.0};
    EXPECT_FALSE(motion.IsValid(a, b));
    EXPECT_LE(motion.last_states_checked(), budget) << lo;
    EXPECT_EQ(states.state_checks(), motion.last_states_checked());
  }
  // An invalid end is found by the first check.
  FakeStates end_blocked(1, [](std::span<const double> q) { return q[0] < 1.9; });
  DiscreteMotionValidator motion(end_blocked);
  const double a[] = {0.0}, b[] = {2.0};
  EXPECT_FALSE(motion.IsValid(a, b));
  EXPECT_EQ(motion.last_states_checked(), 1u);
}

TEST(DiscreteMotionValidator, NarrowObstacleBetweenCoarseSamplesIsStillFound) {
  // Only one state at the resolution (x = 0.73) is invalid: the edge must still fail.
  FakeStates states(1, [](std::span<const double> q) { return std::abs(q[0] - 0.73) > 0.004; });
  DiscreteMotionValidator motion(states);
  const double a[] = {0.0}, b[] = {1.0};
  EXPECT_FALSE(motion.IsValid(a, b));
}

TEST(RobotStateValidator, LimitsThenFkThenCollision) {
  // A one-link robot: a sphere on a prismatic x joint, a wall at x = 1.
  RobotCollisionModel model;
  model.num_links = 1;
  model.shapes.push_back({0, {geometry::Shape::Sphere(0.1), Eigen::Isometry3d::Identity()}});
  CollisionWorld world;
  Eigen::Isometry3d wall = Eigen::Isometry3d::Identity();
  wall.translation().x() = 1.0;
  world.AddObstacle("wall", {geometry::Shape::Box(0.1, 2, 2), wall});
  int fk_calls = 0;
  ForwardKinematics fk = [&fk_calls](std::span<const double> q,
                                     std::span<Eigen::Isometry3d> poses) {
    ++fk_calls;
    poses[0] = Eigen::Isometry3d::Identity();
    poses[0].translation().x() = q[0];
  };
  RobotStateValidatorParams limits;
  limits.lower = {-0.5};
  limits.upper = {2.0};
  RobotStateValidator v(1, fk, CollisionChecker(model, world), limits);
  const double free[] = {0.5}, wall_hit[] = {0.88}, out[] = {-0.6};
  EXPECT_TRUE(v.IsValid(free));
  EXPECT_FALSE(v.IsValid(wall_hit));
  EXPECT_FALSE(v.IsValid(out));
  EXPECT_EQ(fk_calls, 2);  // the limit check comes first
  EXPECT_EQ(v.state_checks(), 3u);
  EXPECT_EQ(v.checker().checks(), 2u);
  auto clone = v.Clone();
  EXPECT_EQ(clone->state_checks(), 3u);
  clone->ResetCounters();
  EXPECT_EQ(clone->state_checks(), 0u);
  EXPECT_EQ(v.state_checks(), 3u);
  EXPECT_TRUE(clone->IsValid(free));
  // Through the motion validator: the edge 0.5 -> 1.5 crosses the wall.
  DiscreteMotionValidator motion(v);
  const double far[] = {1.5};
  EXPECT_FALSE(motion.IsValid(free, far));
  limits.upper = {};
  EXPECT_THROW(RobotStateValidator(1, fk, CollisionChecker(model, world), limits), InputError);
}

}  // namespace
}  // namespace ambidex::collision
