#include "components/motion_planning/validity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include "components/motion_planning/synthetic_problems.hpp"
#include "framework/common/error.hpp"

namespace ambidex::planning {
namespace {

// Records every state it is asked about; valid unless x0 is inside a blocked interval.
class RecordingChecker final : public StateChecker {
 public:
  explicit RecordingChecker(double block_lo = 2.0, double block_hi = 2.0)
      : lo_(block_lo), hi_(block_hi) {}
  bool IsValid(ConstState q) override {
    seen.push_back(q[0]);
    return !(q[0] >= lo_ && q[0] <= hi_);
  }
  std::size_t dof() const override { return 2; }
  std::uint64_t state_checks() const override { return seen.size(); }
  void ResetCounters() override { seen.clear(); }
  std::unique_ptr<StateChecker> Clone() const override {
    return std::make_unique<RecordingChecker>(lo_, hi_);
  }
  std::vector<double> seen;

 private:
  double lo_, hi_;
};

TEST(DiscreteMotionCheckerTest, ChecksEveryStepOnceEndFirstThenCoarseToFine) {
  RecordingChecker checker;
  DiscreteMotionChecker motion(checker, 0.1);
  const std::vector<double> a{0.0, 0.0};
  const std::vector<double> b{1.0, 0.5};  // 10 steps in x0
  EXPECT_EQ(motion.NumSteps(a, b), 10u);
  EXPECT_TRUE(motion.IsValid(a, b));
  ASSERT_EQ(checker.seen.size(), 10u);  // 9 interior states + the end
  EXPECT_DOUBLE_EQ(checker.seen[0], 1.0);
  EXPECT_DOUBLE_EQ(checker.seen[1], 0.5);  // then the midpoint
  std::set<long> steps;
  for (double x : checker.seen)
    steps.insert(std::lround(x * 10));
  EXPECT_EQ(steps.size(), 10u);
  EXPECT_EQ(*steps.begin(), 1);
  EXPECT_EQ(*steps.rbegin(), 10);
  EXPECT_EQ(motion.num_state_checks(), 10u);
}

TEST(DiscreteMotionCheckerTest, BlockedSegmentFailsEarly) {
  RecordingChecker checker(0.45, 0.55);
  DiscreteMotionChecker motion(checker, 0.01);
  const std::vector<double> a{0.0, 0.0};
  const std::vector<double> b{1.0, 0.0};
  EXPECT_FALSE(motion.IsValid(a, b));
  // Coarse-to-fine hits the middle long before a linear sweep would (51 checks).
  EXPECT_LT(checker.seen.size(), 10u);
}

TEST(DiscreteMotionCheckerTest, L2MetricAndBadResolution) {
  RecordingChecker checker;
  DiscreteMotionChecker motion(checker, 0.1, EdgeMetric::kL2);
  const std::vector<double> a{0.0, 0.0};
  const std::vector<double> b{0.3, 0.4};
  EXPECT_EQ(motion.NumSteps(a, b), 5u);
  EXPECT_THROW(DiscreteMotionChecker(checker, 0.0), InputError);
  EXPECT_THROW(DiscreteMotionChecker(checker, -1.0), InputError);
}

TEST(BoxWorldTest, ExactSegmentTestAgreesWithDenseSampling) {
  const SyntheticProblem p = MakeRandomBoxes(3, 20, 0.08, 5);
  Rng rng(9);
  std::vector<double> a(3), b(3), q(3);
  int blocked = 0;
  for (int t = 0; t < 300; ++t) {
    p.world.space().SampleUniform(rng, a);
    p.world.space().SampleUniform(rng, b);
    bool dense_free = true;
    for (int k = 0; k <= 2000 && dense_free; ++k) {
      p.world.space().Interpolate(a, b, k / 2000.0, q);
      dense_free = p.world.IsFree(q);
    }
    // Dense sampling can miss a corner clip; it can never find a hit the exact test misses.
    if (!dense_free) {
      EXPECT_FALSE(p.world.SegmentIsFree(a, b));
    }
    blocked += dense_free ? 0 : 1;
  }
  EXPECT_GT(blocked, 10);
  auto clone = p.world.Clone();
  EXPECT_EQ(clone->state_checks(), 0u);
  EXPECT_EQ(clone->IsValid(p.start), true);
  EXPECT_EQ(clone->IsValid(p.goal), true);
}

TEST(BoxWorldTest, HalfResolutionMarginMakesDiscreteEdgeChecksExact) {
  for (std::size_t dim : {2u, 7u}) {
    SyntheticProblem p = MakeRandomBoxes(dim, dim == 2 ? 8 : 15, 0.1, 8);
    constexpr double kResolution = 0.02;
    p.world.SetMargin(kResolution / 2);
    DiscreteMotionChecker motion(p.world, kResolution);
    Rng rng(dim);
    std::vector<double> a(dim), b(dim);
    int accepted = 0;
    for (int t = 0; t < 3000; ++t) {
      p.world.space().SampleUniform(rng, a);
      if (!p.world.IsValid(a)) continue;
      for (std::size_t i = 0; i < dim; ++i)
        b[i] = std::clamp(a[i] + rng.Uniform(-0.3, 0.3), 0.0, 1.0);
      if (motion.IsValid(a, b)) {
        ++accepted;
        ASSERT_TRUE(p.world.SegmentIsFree(a, b));
      }
    }
    EXPECT_GT(accepted, 100) << "dimension " << dim;
  }
  EXPECT_THROW(MakeNarrowPassage(2, 0.1).world.SetMargin(-1.0), InputError);
}

}  // namespace
}  // namespace ambidex::planning
