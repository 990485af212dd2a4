#include "components/motion_planning/termination_condition.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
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
  // t0 before the deadline is set, so the time from t0 to its expiry is at least 5 ms.
  const auto t0 = std::chrono::steady_clock::now();
  const auto ptc = TerminationCondition::After(5ms);
  while (!ptc()) {
  }
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 5ms);
}

TEST(TerminationConditionTest, AfterMsTakesOnlyTimeoutsTheClockCanHold) {
  EXPECT_EQ(TerminationCondition::AfterMs(0.0).Check(), StopReason::kTimeout);
  const auto longest = TerminationCondition::AfterMs(TerminationCondition::kMaxTimeoutMs);
  EXPECT_EQ(longest.Check(), StopReason::kNone);
  EXPECT_GT(longest.deadline(), std::chrono::steady_clock::now() + std::chrono::hours(24 * 11));
  for (const double bad : {-1.0, 1e9 + 1.0, 1e300, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(TerminationCondition::AfterMs(bad), InputError) << bad;
  }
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

TEST(WorkRaceTest, TheSmallestWorkKeyWinsWhicheverLaneFinishesFirst) {
  const WorkRace race(3);
  EXPECT_EQ(race.winner(), -1);
  race.Finish(2, 50);  // finishes first in wall time, after 50 checks
  EXPECT_EQ(race.winner(), 2);
  race.Finish(0, 70);  // more work: does not win
  EXPECT_EQ(race.winner(), 2);
  race.Finish(1, 50);  // the same work: the lower lane wins the tie
  EXPECT_EQ(race.winner(), 1);
  race.Finish(0, 49);
  EXPECT_EQ(race.winner(), 0);
}

TEST(WorkRaceTest, ALaneStopsOnlyOnceItsWorkHasPassedTheWinners) {
  const WorkRace race(2);
  const TerminationCondition lane0 = TerminationCondition::Lane(race, 0);
  // A copy (as sub-planners get) and an OR with a deadline share the lane's count.
  const TerminationCondition lane1 =
      TerminationCondition::Lane(race, 1) | TerminationCondition::After(std::chrono::hours(1));
  const TerminationCondition lane1_copy = lane1;
  for (int i = 0; i < 10; ++i)
    EXPECT_FALSE(lane1()) << i;  // nobody has finished: never fires
  race.Finish(0, 4);             // key 4 * 2 + 0 = 8
  EXPECT_EQ(lane1.lane_checks(), 10u);
  // Lane 1 has passed lane 0's work (10 checks > 4): it stops.
  EXPECT_EQ(lane1_copy.Check(), StopReason::kCancelled);
  EXPECT_EQ(lane1.lane_checks(), 11u);
  // Lane 0 is not stopped before its own finishing count: checks 0..4 have keys 0..8.
  for (int i = 0; i <= 4; ++i)
    EXPECT_FALSE(lane0()) << i;
  EXPECT_TRUE(lane0());  // check 5: key 10 > 8
  const WorkRace other(2);
  EXPECT_THROW(lane0 | TerminationCondition::Lane(other, 0), InputError);
  EXPECT_THROW(TerminationCondition::Lane(race, 2), InputError);
  EXPECT_THROW(WorkRace(0), InputError);
  EXPECT_EQ(TerminationCondition().lane_checks(), 0u);
}

}  // namespace
}  // namespace ambidex::planning
