// Counts heap allocations with a replaced global operator new, to prove that RRTConnect's loop
// does not allocate: the number of allocations in Solve() must not grow with the iterations.
#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include <chrono>

#include "components/motion_planning/approach_line.hpp"
#include "components/motion_planning/random.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "components/motion_planning/synthetic_problems.hpp"
#include "tests/unit/planning/arm_box_checker.hpp"
#include "tests/unit/planning/armar3_test.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;

TEST(PlannerAllocationTest, RRTConnectSolveAllocatesOnlyTheResultPath) {
  for (std::size_t dim : {2u, 7u}) {
    SyntheticProblem p = MakeNarrowPassage(dim, dim == 2 ? 0.02 : 0.06);
    p.world.SetMargin(0.0025);
    DiscreteMotionChecker motion(p.world, 0.005);
    RRTConnectParams params;
    params.range = 0.1;
    params.max_nodes = 200000;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    const auto ptc = TerminationCondition::After(30s);
    const long before = test_support::AllocationCount();
    const PlanResult r = planner.Solve(p.start, p.goal, ptc);
    const long allocations = (test_support::AllocationCount() - before);
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    EXPECT_GT(r.iterations, 50u) << "the problem is too easy to prove anything";
    EXPECT_LE(allocations, 1) << r.iterations << " iterations";
  }
}

// The approach line is the IK's validity callback inside the planner loop: no check allocates.
class ApproachAllocationTest : public testing::Armar3Test {};

TEST_F(ApproachAllocationTest, ApproachLineChecksDoNotAllocate) {
  auto chain = std::make_shared<const model::Chain>(eefs_->MakeChain(*tree_, "left", false));
  ApproachLine line(chain, std::make_unique<testing::ArmBoxChecker>(
                               *chain,
                               Eigen::AlignedBox3d(Eigen::Vector3d::Constant(50.0),
                                                   Eigen::Vector3d::Constant(51.0)),
                               0.0));
  Rng rng(3);
  std::vector<std::vector<double>> draws(40, std::vector<double>(chain->size()));
  for (auto& q : draws) {
    for (int i = 0; i < chain->size(); ++i)
      q[static_cast<std::size_t>(i)] =
          rng.Uniform(chain->lower_limits()[i], chain->upper_limits()[i]);
  }
  int valid = 0;
  const long before = test_support::AllocationCount();
  for (const auto& q : draws)
    valid += line.IsValid(q) ? 1 : 0;
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  EXPECT_GE(valid, 5) << "too few lines computed to prove anything";
}

TEST(PlannerAllocationTest, FailedSolveDoesNotAllocateAtAll) {
  SyntheticProblem p = MakeEnclosedGoal(4);
  DiscreteMotionChecker motion(p.world, 0.005);
  RRTConnect planner(p.world.space(), p.world, motion);
  const auto ptc = TerminationCondition::After(50ms);
  const long before = test_support::AllocationCount();
  const PlanResult r = planner.Solve(p.start, p.goal, ptc);
  EXPECT_EQ((test_support::AllocationCount() - before), 0);
  EXPECT_EQ(r.status, PlannerStatus::kTimeout);
  EXPECT_GT(r.iterations, 100u);
}

TEST(PlannerAllocationTest, SmoothingCyclesDoNotAllocate) {
  // The reservations before the cycles are the only allocations: their number does not grow
  // with the cycles or with the shortcuts (full and partial) that were applied.
  long counts[2] = {0, 0};
  int run = 0;
  for (int cycles : {20, 600}) {
    SyntheticProblem p = MakeNarrowPassage(7, 0.06);
    p.world.SetMargin(0.0025);
    DiscreteMotionChecker motion(p.world, 0.005);
    RRTConnectParams params;
    params.range = 0.1;
    RRTConnect planner(p.world.space(), p.world, motion, params);
    PlanResult r = planner.Solve(p.start, p.goal, TerminationCondition::After(30s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    ShortcutParams sp;
    sp.cycles = cycles;
    sp.max_idle_cycles = 0;
    sp.partial_probability = 0.5;
    ShortcutSmoother smoother(p.world.space(), motion, sp);
    const long before = test_support::AllocationCount();
    const SmoothResult s = smoother.Smooth(r.path);
    const long allocations = test_support::AllocationCount() - before;
    EXPECT_GT(s.shortcuts, 1) << "nothing was shortened: the test proves nothing";
    // Path, scratch path, cumulative lengths, and the two per-waypoint "known blocked" flag
    // buffers of the final vertex pass.
    EXPECT_LE(allocations, 5) << cycles << " cycles, " << s.shortcuts << " shortcuts ("
                              << s.partial_shortcuts << " partial)";
    counts[run++] = allocations;
  }
  EXPECT_EQ(counts[0], counts[1]);
}

}  // namespace
}  // namespace ambidex::planning
