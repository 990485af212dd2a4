#include "components/motion_planning/ik_rrt.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "components/motion_planning/shortcut_smoother.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/unit/planning/arm_box_checker.hpp"
#include "tests/unit/planning/armar3_test.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;
using testing::ArmBoxChecker;
using testing::PathValidAt;

constexpr double kResolution = 0.01;  // rad, max joint step (docs/cli.md, "ambidex plan")
constexpr double kMargin = 0.03;      // m: >= the motion of any arm point in half a step

StateSpace SpaceOf(const model::Chain& chain) {
  return StateSpace({chain.lower_limits().data(), chain.lower_limits().data() + chain.size()},
                    {chain.upper_limits().data(), chain.upper_limits().data() + chain.size()}, {},
                    chain.joint_names());
}

// An ARMAR-III arm with a box between the start TCP and a set of reachable goal poses.
struct ArmProblem {
  model::Chain chain;
  Eigen::AlignedBox3d box;
  std::vector<double> start;
  std::vector<Eigen::Isometry3d> goals;
};

class IkRrtTest : public testing::Armar3Test {
 protected:
  /// Goals are TCP poses of random configurations that are valid with the box.
  static ArmProblem MakeProblem(const char* eef, std::uint64_t seed, int num_goals) {
    ArmProblem p{eefs_->MakeChain(*tree_, eef, false), {}, {}, {}};
    const int n = p.chain.size();
    p.start.assign(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      p.start[i] = std::clamp(0.0, p.chain.lower_limits()[i], p.chain.upper_limits()[i]);
    }
    Rng rng(seed);
    Eigen::VectorXd q(n);
    const Eigen::Map<const Eigen::VectorXd> q0(p.start.data(), n);
    const Eigen::Vector3d p0 = p.chain.TipPose(q0).translation();
    // A box half-way to the first far-away goal, then more goals valid with it.
    for (int tries = 0; tries < 10000 && p.goals.size() < static_cast<std::size_t>(num_goals);
         ++tries) {
      for (int i = 0; i < n; ++i) {
        q[i] = rng.Uniform(p.chain.lower_limits()[i], p.chain.upper_limits()[i]);
      }
      const Eigen::Vector3d tcp = p.chain.TipPose(q).translation();
      if ((tcp - p0).norm() < 0.35) continue;
      if (p.goals.empty()) {
        // Centre the box half-way between the start TCP and the first goal.
        const Eigen::Vector3d c = 0.5 * (tcp + p0);
        p.box = Eigen::AlignedBox3d(c - Eigen::Vector3d::Constant(0.1),
                                    c + Eigen::Vector3d::Constant(0.1));
        ArmBoxChecker check(p.chain, p.box, kMargin);
        if (!check.IsValid(p.start)) continue;
      }
      ArmBoxChecker check(p.chain, p.box, kMargin);
      if (!check.IsValid({q.data(), static_cast<std::size_t>(n)})) continue;
      p.goals.push_back(p.chain.TipPose(q));
    }
    return p;
  }
};

struct PlanRun {
  IkPlanResult result;
  std::uint64_t state_checks = 0;
  int slices = 1;
};

/// One query of `p`; with `slice` > 0 in slices (Begin, then Resume paused every `slice`
/// race-lane checks) instead of one Solve.
PlanRun Plan(const ArmProblem& p, std::uint64_t seed, TerminationCondition ptc,
             int first_ik_attempts = IkRrtParams{}.first_ik_attempts, std::uint64_t slice = 0) {
  ArmBoxChecker checker(p.chain, p.box, kMargin);
  DiscreteMotionChecker motion(checker, kResolution);
  IkParams ik_params;
  ik_params.seed = seed;
  ik_params.max_attempts = 30;
  IkSolver ik(p.chain, ik_params, &checker);
  IkRrtParams params;
  params.seed = seed;
  params.first_ik_attempts = first_ik_attempts;
  IkRrt planner(SpaceOf(p.chain), checker, motion, ik, params);
  PlanRun run;
  if (slice == 0) {
    run.result = planner.Solve(p.start, p.goals, ptc);
  } else {
    const WorkRace race(1);
    const TerminationCondition lane = ptc | TerminationCondition::Lane(race, 0);
    planner.Begin(p.start, p.goals);
    while (!planner.Resume(lane, lane.lane_checks() + slice))
      ++run.slices;
    run.result = planner.TakeResult();
  }
  run.state_checks = checker.state_checks();
  return run;
}

TEST_F(IkRrtTest, ReachesAGraspWithAValidPathOnBothArms) {
  int detours = 0;  // runs where the straight line to the reached goal is blocked
  for (const char* eef : {"left", "right"}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const int num_goals = seed % 2 == 0 ? 1 : 4;
      const ArmProblem p = MakeProblem(eef, seed, num_goals);
      ASSERT_EQ(p.goals.size(), static_cast<std::size_t>(num_goals));
      const PlanRun run = Plan(p, seed, TerminationCondition::After(10s));
      ASSERT_EQ(run.result.status, PlannerStatus::kExactSolution) << eef << " seed " << seed;
      const IkPlanResult& r = run.result;
      ASSERT_GE(r.grasp, 0);
      ASSERT_LT(r.grasp, num_goals);
      EXPECT_GE(r.ik_solutions, 1);
      EXPECT_LE(r.ik_solutions, r.ik_calls);
      // Starts at the start; ends at a configuration whose TCP reaches the chosen grasp.
      ASSERT_GE(r.path.size(), 2u);
      for (std::size_t i = 0; i < p.start.size(); ++i)
        EXPECT_EQ(r.path.front()[i], p.start[i]);
      const Eigen::Map<const Eigen::VectorXd> end(r.path.back().data(), p.chain.size());
      const Eigen::Isometry3d tcp = p.chain.TipPose(end);
      EXPECT_LE((tcp.translation() - p.goals[r.grasp].translation()).norm(), 1e-3 + 1e-12);
      EXPECT_LE(Eigen::AngleAxisd(tcp.linear().transpose() * p.goals[r.grasp].linear()).angle(),
                0.02 + 1e-12);
      // Independent re-check against the ungrown box at 5x finer resolution.
      ArmBoxChecker exact(p.chain, p.box, 0.0);
      EXPECT_TRUE(PathValidAt(r.path, exact, kResolution / 5)) << eef << " seed " << seed;
      Path straight(p.start.size());
      straight.Append(r.path.front());
      straight.Append(r.path.back());
      // A detour: the straight line is blocked, or RRT iterations beyond the IK calls were needed.
      detours += (!PathValidAt(straight, exact, kResolution / 5) ||
                  r.iterations > static_cast<std::uint64_t>(r.ik_calls))
                     ? 1
                     : 0;
      // Smoothing keeps it valid and does not lengthen it.
      ArmBoxChecker checker(p.chain, p.box, kMargin);
      DiscreteMotionChecker motion(checker, kResolution);
      ShortcutSmoother smoother(SpaceOf(p.chain), motion);
      Path smoothed = r.path;
      const SmoothResult s = smoother.Smooth(smoothed);
      EXPECT_LE(s.length, s.raw_length + 1e-12);
      EXPECT_TRUE(PathValidAt(smoothed, exact, kResolution / 5));
    }
  }
  // The box must matter in a good share of the problems, or the test proves little.
  EXPECT_GE(detours, 6) << "of 16";
}

TEST_F(IkRrtTest, SameSeedSamePathAndGrasp) {
  const ArmProblem p = MakeProblem("right", 3, 5);
  const PlanRun a = Plan(p, 21, TerminationCondition::After(10s));
  const PlanRun b = Plan(p, 21, TerminationCondition::After(10s));
  ASSERT_EQ(a.result.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(a.result.path.data(), b.result.path.data());
  EXPECT_EQ(a.result.grasp, b.result.grasp);
  EXPECT_EQ(a.state_checks, b.state_checks);
}

TEST_F(IkRrtTest, UnreachableGoalsGiveNoIkSolutionAfterTryingEachGraspOnce) {
  ArmProblem p = MakeProblem("left", 2, 1);
  for (auto& g : p.goals)
    g.translation() += Eigen::Vector3d(3.0, 0.0, 0.0);
  p.goals.push_back(p.goals.front());
  p.goals.back().translation().z() += 1.0;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanRun run = Plan(p, 1, TerminationCondition::After(10s), 0);
  EXPECT_EQ(run.result.status, PlannerStatus::kNoIkSolution);
  EXPECT_EQ(run.result.ik_calls, 2);
  EXPECT_EQ(run.result.ik_solutions, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
  // first_ik_attempts 1 (the default): four calls per grasp in rounds that both grasps finish
  // before the next begins (the descent from the start, then up to 4, 16 and all 30 attempts with
  // ik_attempts_growth 4), and the same answer.
  const PlanRun split = Plan(p, 1, TerminationCondition::After(10s), 1);
  EXPECT_EQ(split.result.status, PlannerStatus::kNoIkSolution);
  EXPECT_EQ(split.result.ik_calls, 8);
  EXPECT_EQ(split.result.ik_solutions, 0);
}

TEST_F(IkRrtTest, FirstIkAttemptsReachesAGraspWithAValidPathAndTheSamePathPerSeed) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const ArmProblem p = MakeProblem(seed % 2 == 0 ? "left" : "right", seed, 4);
    const PlanRun a = Plan(p, seed, TerminationCondition::After(10s), 1);
    const PlanRun b = Plan(p, seed, TerminationCondition::After(10s), 1);
    ASSERT_EQ(a.result.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_EQ(a.result.path.data(), b.result.path.data()) << "seed " << seed;
    EXPECT_EQ(a.result.grasp, b.result.grasp) << "seed " << seed;
    EXPECT_LE(a.result.ik_solutions, a.result.ik_calls);
    ArmBoxChecker exact(p.chain, p.box, 0.0);
    EXPECT_TRUE(PathValidAt(a.result.path, exact, kResolution / 5)) << "seed " << seed;
  }
}

TEST_F(IkRrtTest, SlicedQueryMakesTheSameStepsAsSolve) {
  // Begin, then Resume paused every few race-lane checks, gives exactly Solve's result.
  int sliced_queries = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const ArmProblem p = MakeProblem(seed % 2 == 0 ? "left" : "right", seed, 4);
    const PlanRun whole = Plan(p, seed, TerminationCondition::After(10s));
    const PlanRun run = Plan(p, seed, TerminationCondition::After(10s),
                             IkRrtParams{}.first_ik_attempts, /*slice=*/3);
    const IkPlanResult& sliced = run.result;
    ASSERT_EQ(whole.result.status, PlannerStatus::kExactSolution) << "seed " << seed;
    sliced_queries += run.slices > 1 ? 1 : 0;
    EXPECT_EQ(sliced.status, whole.result.status);
    EXPECT_EQ(sliced.grasp, whole.result.grasp) << "seed " << seed;
    EXPECT_EQ(sliced.iterations, whole.result.iterations) << "seed " << seed;
    EXPECT_EQ(sliced.ik_calls, whole.result.ik_calls) << "seed " << seed;
    EXPECT_EQ(sliced.path.data(), whole.result.path.data()) << "seed " << seed;
  }
  EXPECT_GE(sliced_queries, 3);  // some queries end within their first slice
}

TEST_F(IkRrtTest, InvalidStartAndBadInput) {
  const ArmProblem p = MakeProblem("right", 4, 2);
  ArmBoxChecker checker(p.chain, p.box, kMargin);
  DiscreteMotionChecker motion(checker, kResolution);
  IkSolver ik(p.chain, {}, &checker);
  IkRrt planner(SpaceOf(p.chain), checker, motion, ik);
  std::vector<double> outside = p.start;
  outside[0] = p.chain.upper_limits()[0] + 1.0;
  EXPECT_EQ(planner.Solve(outside, p.goals, {}).status, PlannerStatus::kInvalidStart);
  EXPECT_THROW(planner.Solve(p.start, {}, {}), InputError);
  IkRrtParams bad;
  bad.ik_probability = 1.5;
  EXPECT_THROW(IkRrt(SpaceOf(p.chain), checker, motion, ik, bad), InputError);
  const StateSpace wrong = StateSpace::Cube(3, -1, 1);
  EXPECT_THROW(IkRrt(wrong, checker, motion, ik), InputError);
}

}  // namespace
}  // namespace ambidex::planning
