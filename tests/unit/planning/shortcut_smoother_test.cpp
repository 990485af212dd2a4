#include "components/motion_planning/shortcut_smoother.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/synthetic_problems.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/planning/path_check.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;
using testing::PathIsValid;

constexpr double kResolution = 0.005;

class ShortcutSmootherOnPlannedPaths : public ::testing::TestWithParam<std::size_t> {};

TEST_P(ShortcutSmootherOnPlannedPaths, NeverLongerStaysValidKeepsEndpoints) {
  const std::size_t dim = GetParam();
  double raw_sum = 0.0;
  double smooth_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 15; ++seed) {
    SyntheticProblem p = MakeRandomBoxes(dim, dim == 2 ? 30 : 60, dim == 2 ? 0.06 : 0.15, 4);
    p.world.SetMargin(kResolution / 2);
    DiscreteMotionChecker motion(p.world, kResolution);
    RRTConnectParams params;
    params.range = 0.1;
    params.seed = seed;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    const double raw = PathLength(p.world.space(), r.path);
    ShortcutParams sp;
    sp.seed = seed;
    ShortcutSmoother smoother(p.world.space(), motion, sp);
    const SmoothResult s = smoother.Smooth(r.path);
    EXPECT_EQ(s.status, PlannerStatus::kExactSolution);
    EXPECT_DOUBLE_EQ(s.raw_length, raw);
    EXPECT_LE(s.length, raw + 1e-12) << "seed " << seed;
    EXPECT_DOUBLE_EQ(s.length, PathLength(p.world.space(), r.path));
    EXPECT_LE(s.cycles, sp.cycles);
    EXPECT_TRUE(PathIsValid(p, r.path, kResolution / 8)) << "seed " << seed;
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i) {
      ASSERT_TRUE(p.world.SegmentIsFree(r.path[i], r.path[i + 1])) << "seed " << seed;
    }
    raw_sum += raw;
    smooth_sum += s.length;
  }
  // Shortcutting must actually help on RRT paths (they zig-zag), not merely not hurt.
  EXPECT_LT(smooth_sum, 0.9 * raw_sum);
}

INSTANTIATE_TEST_SUITE_P(Dimensions, ShortcutSmootherOnPlannedPaths, ::testing::Values(2, 7));

TEST(ShortcutSmootherTest, PartialShortcutsAreAppliedAndKeepPathsValid) {
  // Partial shortcuts only (probability 1, no greedy pass, every gain counts) on planned 7-D
  // paths: they are applied, never lengthen the path and every segment stays valid.
  int partial_applied = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SyntheticProblem p = MakeRandomBoxes(7, 60, 0.15, 4);
    p.world.SetMargin(kResolution / 2);
    DiscreteMotionChecker motion(p.world, kResolution);
    RRTConnectParams params;
    params.range = 0.1;
    params.seed = seed;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    const double raw = PathLength(p.world.space(), r.path);
    ShortcutParams sp;
    sp.seed = seed;
    sp.partial_probability = 1.0;
    sp.greedy_vertices = false;
    sp.final_vertex_pass = false;
    sp.remove_redundant = false;
    sp.min_relative_gain = 0.0;
    ShortcutSmoother smoother(p.world.space(), motion, sp);
    const SmoothResult s = smoother.Smooth(r.path);
    EXPECT_EQ(s.partial_shortcuts, s.shortcuts);
    partial_applied += s.partial_shortcuts;
    EXPECT_LE(s.length, raw + 1e-12);
    EXPECT_DOUBLE_EQ(s.length, PathLength(p.world.space(), r.path));
    EXPECT_TRUE(PathIsValid(p, r.path, kResolution / 8)) << "seed " << seed;
    for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
      ASSERT_TRUE(p.world.SegmentIsFree(r.path[i], r.path[i + 1])) << "seed " << seed;
  }
  EXPECT_GT(partial_applied, 10);
}

TEST(ShortcutSmootherTest, SameSeedSamePathWithPartialShortcuts) {
  SyntheticProblem p = MakeRandomBoxes(7, 60, 0.15, 4);
  p.world.SetMargin(kResolution / 2);
  DiscreteMotionChecker motion(p.world, kResolution);
  RRTConnectParams params;
  params.range = 0.1;
  RRTConnect planner(p.world.space(), p.world, motion, params);
  const PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  ShortcutParams sp;
  sp.seed = 5;
  sp.partial_probability = 0.5;
  Path a = r.path;
  Path b = r.path;
  ShortcutSmoother(p.world.space(), motion, sp).Smooth(a);
  ShortcutSmoother(p.world.space(), motion, sp).Smooth(b);
  EXPECT_EQ(a.data(), b.data());
  ShortcutParams bad;
  bad.partial_probability = 1.5;
  EXPECT_THROW(ShortcutSmoother(p.world.space(), motion, bad), InputError);
}

// Forwards to another checker and records every segment it is asked about.
class RecordingChecker final : public MotionChecker {
 public:
  explicit RecordingChecker(MotionChecker& inner) : inner_(inner) {}
  bool IsValid(ConstState a, ConstState b) override {
    std::vector<double> key(a.begin(), a.end());
    key.insert(key.end(), b.begin(), b.end());
    segments.push_back(std::move(key));
    return inner_.IsValid(a, b);
  }
  std::vector<std::vector<double>> segments;

 private:
  MotionChecker& inner_;
};

// The checks are the cost of smoothing: none may be repeated. In particular the redundant-
// waypoint pass right after a complete final vertex pass would re-check exactly the pairs
// path[i] -> path[i + 2] that pass found blocked.
TEST(ShortcutSmootherTest, SmoothNeverChecksTheSameSegmentTwice) {
  int multi_waypoint_results = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SyntheticProblem p = MakeRandomBoxes(7, 60, 0.15, 4);
    p.world.SetMargin(kResolution / 2);
    DiscreteMotionChecker motion(p.world, kResolution);
    RRTConnectParams params;
    params.range = 0.1;
    params.seed = seed;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    RecordingChecker recording(motion);
    ShortcutParams sp;
    sp.seed = seed;
    ShortcutSmoother smoother(p.world.space(), recording, sp);
    const SmoothResult s = smoother.Smooth(r.path);
    ASSERT_EQ(s.status, PlannerStatus::kExactSolution);
    ASSERT_FALSE(recording.segments.empty());
    std::vector<std::vector<double>> sorted = recording.segments;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "seed " << seed;
    if (r.path.size() >= 3) ++multi_waypoint_results;
    EXPECT_TRUE(PathIsValid(p, r.path, kResolution / 8)) << "seed " << seed;
  }
  // Paths that keep 3+ waypoints are the ones where a pass after the vertex pass could repeat.
  EXPECT_GT(multi_waypoint_results, 0);
}

// Why Smooth may skip the redundant-waypoint checks after a complete vertex pass: the public
// pass, which checks every pair itself, never finds anything to remove there.
TEST(ShortcutSmootherTest, RedundantPassAfterAVertexPassFindsNothingMore) {
  SyntheticProblem p = MakeRandomBoxes(2, 30, 0.06, 4);
  p.world.SetMargin(kResolution / 2);
  DiscreteMotionChecker motion(p.world, kResolution);
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    RRTConnectParams params;
    params.range = 0.1;
    params.seed = seed;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(20s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    ShortcutSmoother smoother(p.world.space(), motion);
    smoother.ReduceVertices(r.path);
    const std::uint64_t before = motion.num_motion_checks();
    // What Smooth skips after a complete vertex pass: checking it here must remove nothing.
    EXPECT_EQ(smoother.RemoveRedundantWaypoints(r.path), 0u) << "seed " << seed;
    checked += static_cast<int>(motion.num_motion_checks() - before);
  }
  EXPECT_GT(checked, 0);
}

// A motion checker that accepts everything, for paths in empty space.
class AlwaysValid final : public MotionChecker {
 public:
  bool IsValid(ConstState, ConstState) override {
    ++calls;
    return true;
  }
  int calls = 0;
};

TEST(ShortcutSmootherTest, RedundantAndRepeatedWaypointsAreRemoved) {
  const StateSpace space = StateSpace::Cube(2, 0, 1);
  AlwaysValid motion;
  ShortcutSmoother smoother(space, motion);
  Path path(2);
  for (double x : {0.0, 0.25, 0.25, 0.5, 0.75, 1.0})
    path.Append(std::vector<double>{x, x});
  EXPECT_EQ(smoother.RemoveRedundantWaypoints(path), 4u);
  ASSERT_EQ(path.size(), 2u);
  EXPECT_EQ(path.back()[0], 1.0);
}

// Rejects every segment that starts at x = 0 and ends beyond x = 0.5.
class BlockedFromStart final : public MotionChecker {
 public:
  bool IsValid(ConstState a, ConstState b) override {
    ++calls;
    return !(a[0] == 0.0 && b[0] > 0.5);
  }
  int calls = 0;
};

TEST(ShortcutSmootherTest, GreedyVertexPassJoinsEachWaypointToTheFarthestVisibleOne) {
  const StateSpace space = StateSpace::Cube(2, 0, 1);
  BlockedFromStart motion;
  ShortcutSmoother smoother(space, motion);
  Path path(2);
  for (double x : {0.0, 0.25, 0.5, 0.75, 1.0})
    path.Append(std::vector<double>{x, x == 0.25 || x == 0.75 ? 1.0 : 0.0});
  // From x = 0: 1.0 and 0.75 are blocked, 0.5 is seen; from 0.5: 1.0 is seen.
  EXPECT_EQ(smoother.ReduceVertices(path), 2u);
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(path[0][0], 0.0);
  EXPECT_EQ(path[1][0], 0.5);
  EXPECT_EQ(path[2][0], 1.0);
  EXPECT_EQ(motion.calls, 4);
  // In free space the first check (start to goal) leaves a straight segment.
  AlwaysValid free;
  ShortcutSmoother free_smoother(space, free);
  Path zigzag(2);
  for (double x : {0.0, 0.25, 0.5, 0.75, 1.0})
    zigzag.Append(std::vector<double>{x, x == 0.25 || x == 0.75 ? 1.0 : 0.0});
  EXPECT_EQ(free_smoother.ReduceVertices(zigzag), 3u);
  EXPECT_EQ(zigzag.size(), 2u);
  EXPECT_EQ(free.calls, 1);
}

TEST(ShortcutSmootherTest, StopsEarlyWhenNothingHelps) {
  const StateSpace space = StateSpace::Cube(2, 0, 1);
  AlwaysValid motion;
  ShortcutParams params;
  params.cycles = 300;
  params.max_idle_cycles = 20;
  params.greedy_vertices = false;  // it would straighten the path before the first cycle
  ShortcutSmoother smoother(space, motion, params);
  // A straight path with collinear waypoints: no shortcut can shorten it.
  Path path(2);
  for (double x : {0.0, 0.3, 0.6, 1.0})
    path.Append(std::vector<double>{x, 0.5});
  const SmoothResult r = smoother.Smooth(path);
  EXPECT_EQ(r.cycles, 20);
  EXPECT_EQ(r.shortcuts, 0);
  EXPECT_EQ(path.size(), 2u);  // the redundant-waypoint pass still straightens it
  EXPECT_DOUBLE_EQ(r.length, 1.0);
}

TEST(ShortcutSmootherTest, ExpiredConditionStopsAndKeepsPathIntact) {
  const StateSpace space = StateSpace::Cube(2, 0, 1);
  AlwaysValid motion;
  ShortcutSmoother smoother(space, motion);
  Path path(2);
  for (double x : {0.0, 0.5, 1.0})
    path.Append(std::vector<double>{x, x * x});
  const std::vector<double> before = path.data();
  const SmoothResult r = smoother.Smooth(path, TerminationCondition::After(0s));
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_EQ(path.data(), before);
  EXPECT_EQ(motion.calls, 0);
  Path wrong(3);
  EXPECT_THROW(smoother.Smooth(wrong), InputError);
  ShortcutParams bad;
  bad.cycles = -1;
  EXPECT_THROW(ShortcutSmoother(space, motion, bad), InputError);
}

}  // namespace
}  // namespace ambidex::planning
