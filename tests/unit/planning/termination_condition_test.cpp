#include "components/motion_planning/termination_condition.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "framework/common/error.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;

TEST(TerminationConditionTest, DefaultNeverFires) {
  const TerminationCondition never;
  EXPECT_FALSE(never());
  EXPECT_EQ(never.Check(), StopReason::kNone);
  EXPECT_FALSE(never.has_deadline());
}

TEST(TerminationConditionTest, DeadlineFiresAsTimeout) {
  EXPECT_EQ(TerminationCondition::After(0s).Check(), StopReason::kTimeout);
  EXPECT_EQ(TerminationCondition::After(1h).Check(), StopReason::kNone);
  const auto ptc = TerminationCondition::After(5ms);
  const auto t0 = std::chrono::steady_clock::now();
  while (!ptc()) {
  }
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 5ms);
}

TEST(TerminationConditionTest, CancelTokenIsSharedAndResettable) {
  CancelToken token;
  const auto ptc = TerminationCondition::Cancelled(token);
  EXPECT_FALSE(ptc());
  CancelToken copy = token;
  copy.Cancel();
  EXPECT_TRUE(token.is_cancelled());
  EXPECT_EQ(ptc.Check(), StopReason::kCancelled);
  token.Reset();
  EXPECT_FALSE(ptc());
}

TEST(TerminationConditionTest, OrTakesEarlierDeadlineAndAllFlagsCancelWins) {
  CancelToken a, b;
  const auto late = TerminationCondition::After(1h) | TerminationCondition::Cancelled(a);
  const auto early = TerminationCondition::After(0s) | TerminationCondition::Cancelled(b);
  const auto both = late | early;
  EXPECT_EQ(both.num_flags(), 2);
  EXPECT_EQ(both.deadline(), early.deadline());
  EXPECT_EQ(both.Check(), StopReason::kTimeout);
  b.Cancel();
  EXPECT_EQ(both.Check(), StopReason::kCancelled);
  EXPECT_EQ(late.Check(), StopReason::kNone);
  // The same token twice counts once.
  EXPECT_EQ((late | late).num_flags(), 1);
}

TEST(TerminationConditionTest, TooManyFlagsThrow) {
  CancelToken t[5];
  TerminationCondition ptc;
  for (int i = 0; i < 4; ++i)
    ptc = ptc | TerminationCondition::Cancelled(t[i]);
  EXPECT_THROW(ptc | TerminationCondition::Cancelled(t[4]), InputError);
}

TEST(TerminationConditionTest, CancelFromAnotherThreadIsSeen) {
  CancelToken token;
  const auto ptc = TerminationCondition::Cancelled(token) | TerminationCondition::After(10s);
  std::thread canceller([token] {
    std::this_thread::sleep_for(2ms);
    token.Cancel();
  });
  while (!ptc()) {
  }
  canceller.join();
  EXPECT_EQ(ptc.Check(), StopReason::kCancelled);
}

}  // namespace
}  // namespace ambidex::planning
