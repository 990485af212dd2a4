#include "components/motion_planning/rrt_connect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "components/motion_planning/synthetic_problems.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/planning/path_check.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;
using testing::PathIsValid;

constexpr double kResolution = 0.005;

struct Solved {
  PlanResult result;
  std::uint64_t state_checks = 0;
};

Solved SolveProblem(SyntheticProblem& p, std::uint64_t seed, double range = 0.2,
                    TerminationCondition ptc = TerminationCondition::After(20s),
                    std::size_t max_nodes = 50000) {
  p.world.SetMargin(kResolution / 2);  // makes discrete edge checks exact (see BoxWorld)
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.range = range;
  params.seed = seed;
  params.max_nodes = max_nodes;
  RRTConnect planner(p.world.space(), p.world, motion, params);
  Solved s{planner.Solve(p.start, p.goal, ptc), motion.num_state_checks()};
  return s;
}

struct ProblemCase {
  const char* name;
  SyntheticProblem (*make)();
};

class RRTConnectOnSyntheticProblems : public ::testing::TestWithParam<ProblemCase> {};

TEST_P(RRTConnectOnSyntheticProblems, EveryPathIsValidAtFineResolution) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SyntheticProblem p = GetParam().make();
    const Solved s = SolveProblem(p, seed);
    ASSERT_EQ(s.result.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_TRUE(PathIsValid(p, s.result.path, kResolution / 8)) << "seed " << seed;
    for (std::size_t i = 0; i + 1 < s.result.path.size(); ++i) {
      ASSERT_TRUE(p.world.SegmentIsFree(s.result.path[i], s.result.path[i + 1])) << "seed " << seed;
    }
    EXPECT_GT(s.result.iterations, 0u);  // the straight line is blocked in every problem
  }
}

TEST_P(RRTConnectOnSyntheticProblems, SameSeedGivesIdenticalPath) {
  SyntheticProblem p1 = GetParam().make();
  SyntheticProblem p2 = GetParam().make();
  SyntheticProblem p3 = GetParam().make();
  const Solved a = SolveProblem(p1, 77);
  const Solved b = SolveProblem(p2, 77);
  const Solved c = SolveProblem(p3, 78);
  ASSERT_EQ(a.result.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(a.result.path.data(), b.result.path.data());
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  EXPECT_EQ(a.state_checks, b.state_checks);
  EXPECT_NE(a.result.path.data(), c.result.path.data());
}

INSTANTIATE_TEST_SUITE_P(
    Problems, RRTConnectOnSyntheticProblems,
    ::testing::Values(ProblemCase{"passage2d", [] { return MakeNarrowPassage(2, 0.04); }},
                      ProblemCase{"passage7d", [] { return MakeNarrowPassage(7, 0.08); }},
                      ProblemCase{"boxes2d", [] { return MakeRandomBoxes(2, 30, 0.06, 3); }},
                      ProblemCase{"boxes7d", [] { return MakeRandomBoxes(7, 60, 0.15, 4); }}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RRTConnectTest, InvalidStartAndGoalAreStatusesNotExceptions) {
  SyntheticProblem p = MakeNarrowPassage(2, 0.1);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnect planner(p.world.space(), p.world, motion);
  const std::vector<double> in_wall{0.5, 0.1};
  const std::vector<double> outside{1.5, 0.5};
  EXPECT_EQ(planner.Solve(in_wall, p.goal, {}).status, PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.Solve(outside, p.goal, {}).status, PlannerStatus::kInvalidStart);
  EXPECT_EQ(planner.Solve(p.start, in_wall, {}).status, PlannerStatus::kInvalidGoal);
  EXPECT_THROW(planner.Solve(std::vector<double>{0.1}, p.goal, {}), InputError);
  EXPECT_EQ(ToString(PlannerStatus::kInvalidGoal), "invalid_goal");
}

TEST(RRTConnectTest, DirectlyConnectableQueryIsOneEdge) {
  SyntheticProblem p{"empty", BoxWorld(StateSpace::Cube(3, 0, 1), {}), std::vector<double>(3, 0.1),
                     std::vector<double>(3, 0.9)};
  const Solved s = SolveProblem(p, 1);
  ASSERT_EQ(s.result.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(s.result.path.size(), 2u);
  EXPECT_EQ(s.result.iterations, 0u);
}

TEST(RRTConnectTest, ImpossibleProblemTimesOutOnTheSteadyClock) {
  SyntheticProblem p = MakeEnclosedGoal(3);
  const auto t0 = std::chrono::steady_clock::now();
  const Solved s = SolveProblem(p, 1, 0.2, TerminationCondition::After(100ms), 1 << 20);
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(s.result.status, PlannerStatus::kTimeout);
  EXPECT_TRUE(s.result.path.empty());
  EXPECT_GE(elapsed, 100ms);
  EXPECT_LT(elapsed, 2s);  // generous: the machine is shared
}

TEST(RRTConnectTest, NodeLimitIsReported) {
  SyntheticProblem p = MakeEnclosedGoal(2);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.max_nodes = 200;
  RRTConnect planner(p.world.space(), p.world, motion, params);
  const PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
  EXPECT_EQ(r.status, PlannerStatus::kNodeLimit);
  EXPECT_LE(r.start_tree_size, 200u);
  EXPECT_LE(r.goal_tree_size, 200u);
}

TEST(RRTConnectTest, CancelFromAnotherThreadStopsSolveQuickly) {
  SyntheticProblem p = MakeEnclosedGoal(7);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.max_nodes = 1 << 19;
  RRTConnect planner(p.world.space(), p.world, motion, params);
  CancelToken token;
  std::atomic<std::int64_t> cancelled_at{0};
  std::thread canceller([&] {
    std::this_thread::sleep_for(50ms);
    cancelled_at = std::chrono::steady_clock::now().time_since_epoch().count();
    token.Cancel();
  });
  const PlanResult r = planner.Solve(
      p.start, p.goal, TerminationCondition::Cancelled(token) | TerminationCondition::After(30s));
  const auto returned = std::chrono::steady_clock::now().time_since_epoch().count();
  canceller.join();
  EXPECT_EQ(r.status, PlannerStatus::kCancelled);
  const auto latency = std::chrono::steady_clock::duration(returned - cancelled_at.load());
  // The benchmark measures the real figure (well under 1 ms). Here only a bound far below the 30 s
  // deadline, generous enough for a loaded CI machine that deschedules the test's threads.
  EXPECT_LT(latency, 2s) << std::chrono::duration<double, std::milli>(latency).count() << " ms";
}

TEST(RRTConnectTest, RejectsBadParams) {
  SyntheticProblem p = MakeNarrowPassage(2, 0.1);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.range = 0.0;
  EXPECT_THROW(RRTConnect(p.world.space(), p.world, motion, params), InputError);
  params.range = 0.1;
  params.max_nodes = 1;
  EXPECT_THROW(RRTConnect(p.world.space(), p.world, motion, params), InputError);
}

// SearchTree::Connect: kSteps adds range-sized nodes up to the target; kDirect reaches a
// visible target with one node (one long checked edge) and falls back to steps when the segment
// is blocked; kDirectOnly then adds nothing.
TEST(SearchTreeConnectTest, DirectModeAddsOneNodeWhenTheTargetIsVisible) {
  SyntheticProblem p = MakeNarrowPassage(2, 0.04);
  p.world.SetMargin(kResolution / 2);
  DiscreteMotionChecker motion(p.world, kResolution);
  const std::vector<double> from{0.1, 0.2};
  const std::vector<double> visible{0.3, 0.8};  // left of the wall
  const std::vector<double> behind{0.9, 0.9};   // right of the wall, not through the slot
  const TerminationCondition never;
  for (const ConnectMode mode :
       {ConnectMode::kSteps, ConnectMode::kDirect, ConnectMode::kDirectOnly}) {
    SearchTree tree(p.world.space(), 100);
    tree.AddRoot(from);
    std::int32_t reached = -1;
    ASSERT_EQ(tree.Connect(visible, 0.1, motion, mode, never, &reached), ExtendStatus::kReached);
    ASSERT_GE(reached, 0);
    EXPECT_EQ(std::vector<double>(tree.state(reached).begin(), tree.state(reached).end()), visible);
    EXPECT_EQ(tree.size(), mode == ConnectMode::kSteps ? 8u : 2u);  // root + ceil(0.632 / 0.1)
    EXPECT_EQ(tree.parent(reached), mode == ConnectMode::kSteps ? 6 : 0);
  }
  for (const ConnectMode mode :
       {ConnectMode::kSteps, ConnectMode::kDirect, ConnectMode::kDirectOnly}) {
    SearchTree tree(p.world.space(), 100);
    tree.AddRoot(from);
    std::int32_t reached = -1;
    const ExtendStatus status = tree.Connect(behind, 0.1, motion, mode, never, &reached);
    EXPECT_EQ(status, ExtendStatus::kTrapped);
    if (mode == ConnectMode::kDirectOnly) {
      EXPECT_EQ(tree.size(), 1u);
    } else {
      EXPECT_GT(tree.size(), 1u);  // stepped up to the wall
      for (std::size_t i = 1; i < tree.size(); ++i) {
        const auto n = static_cast<std::int32_t>(i);
        EXPECT_TRUE(p.world.SegmentIsFree(tree.state(tree.parent(n)), tree.state(n)));
      }
    }
  }
}

// Connect steps from the node it just added instead of querying the nearest node (it is the
// nearest): on random box worlds, with trees grown from random samples, every Connect adds
// bit for bit the nodes, parents and status that Extend repeated until not advanced adds.
TEST(SearchTreeConnectTest, StepsAddTheSameNodesAsRepeatedExtend) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    SyntheticProblem p = MakeRandomBoxes(7, 40, 0.15, seed);
    DiscreteMotionChecker motion(p.world, 0.02);
    const TerminationCondition never;
    SearchTree connect(p.world.space(), 4000);
    SearchTree extend(p.world.space(), 4000);
    connect.AddRoot(p.start);
    extend.AddRoot(p.start);
    Rng rng(seed);
    std::vector<double> q(p.world.space().dimension());
    int advanced = 0;
    for (int it = 0; it < 200; ++it) {
      p.world.space().SampleUniform(rng, q);
      std::int32_t got = -1;
      const ExtendStatus a = connect.Connect(q, 0.1, motion, ConnectMode::kSteps, never, &got);
      std::int32_t want = -1;
      ExtendStatus b = ExtendStatus::kAdvanced;
      int steps = 0;
      while (b == ExtendStatus::kAdvanced) {
        b = extend.Extend(q, 0.1, motion, &want);
        ++steps;
      }
      advanced += steps > 2 ? 1 : 0;
      ASSERT_EQ(a, b) << "seed " << seed << " iteration " << it;
      ASSERT_EQ(got, want);
      ASSERT_EQ(connect.size(), extend.size());
    }
    for (std::size_t i = 0; i < connect.size(); ++i) {
      const auto n = static_cast<std::int32_t>(i);
      ASSERT_EQ(connect.parent(n), extend.parent(n));
      const ConstState x = connect.state(n);
      const ConstState y = extend.state(n);
      ASSERT_TRUE(std::equal(x.begin(), x.end(), y.begin())) << "node " << i;
    }
    EXPECT_GT(advanced, 10) << "too few multi-step connects to prove anything";
  }
}

TEST(RRTConnectTest, DirectConnectPathsAreValidAndDeterministic) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SyntheticProblem p = MakeRandomBoxes(7, 60, 0.15, 4);
    p.world.SetMargin(kResolution / 2);
    DiscreteMotionChecker motion(p.world, kResolution);
    RRTConnectParams params;
    params.range = 0.2;
    params.seed = seed;
    params.connect = ConnectMode::kDirect;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    const PlanResult a = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
    ASSERT_EQ(a.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_TRUE(PathIsValid(p, a.path, kResolution / 8)) << "seed " << seed;
    planner.Seed(seed);
    const PlanResult b = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
    EXPECT_EQ(a.path.data(), b.path.data()) << "seed " << seed;
  }
}

}  // namespace
}  // namespace ambidex::planning
