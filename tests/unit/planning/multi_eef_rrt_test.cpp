#include "components/motion_planning/multi_eef_rrt.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/unit/planning/arm_box_checker.hpp"
#include "tests/unit/planning/armar3_test.hpp"
#include "tests/unit/planning/plan_checks.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;
using testing::ArmBoxChecker;
using testing::PathValidAt;

constexpr double kResolution = 0.01;
constexpr double kMargin = 0.03;

// Rejects every motion: IK solutions exist, but no edge can be added.
class NoMotion final : public MotionChecker {
 public:
  bool IsValid(ConstState, ConstState) override { return false; }
};

class MultiEefRrtTest : public testing::Armar3Test {
 protected:
  /// A task for one arm with `num_goals` reachable goals (TCP poses of random configurations
  /// valid against `box`), or unreachable ones (moved 3 m away) when `reachable` is false.
  static EefTask MakeTask(const std::string& eef, std::uint64_t seed, int num_goals, bool reachable,
                          const Eigen::AlignedBox3d& box) {
    EefTask t;
    t.eef = eef;
    t.chain = std::make_shared<const model::Chain>(eefs_->MakeChain(*tree_, eef, false));
    const model::Chain& chain = *t.chain;
    const int n = chain.size();
    t.start.assign(static_cast<std::size_t>(n), 0.0);
    for (int i = 0; i < n; ++i) {
      t.start[i] = std::clamp(0.0, chain.lower_limits()[i], chain.upper_limits()[i]);
    }
    auto checker = std::make_unique<ArmBoxChecker>(chain, box, kMargin);
    Rng rng(seed);
    Eigen::VectorXd q(n);
    while (t.goals.size() < static_cast<std::size_t>(num_goals)) {
      for (int i = 0; i < n; ++i) {
        q[i] = rng.Uniform(chain.lower_limits()[i], chain.upper_limits()[i]);
      }
      if (!checker->IsValid({q.data(), static_cast<std::size_t>(n)})) continue;
      Eigen::Isometry3d goal = chain.TipPose(q);
      if (!reachable) goal.translation().x() += 3.0;
      t.goals.push_back(goal);
      t.grasp_names.push_back(eef + "_grasp_" + std::to_string(t.goals.size() - 1));
    }
    t.state_checker = std::move(checker);
    t.motion_checker = std::make_unique<DiscreteMotionChecker>(*t.state_checker, kResolution);
    return t;
  }

  static Eigen::AlignedBox3d FarBox() {
    return Eigen::AlignedBox3d(Eigen::Vector3d::Constant(50.0), Eigen::Vector3d::Constant(51.0));
  }
};
TEST_F(MultiEefRrtTest, BothHandsReachableGivesANamedValidSmoothedSolution) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::vector<EefTask> tasks;
    tasks.push_back(MakeTask("left", seed, 10, true, FarBox()));
    tasks.push_back(MakeTask("right", seed + 100, 10, true, FarBox()));
    MultiEefParams params;
    params.seed = seed;
    MultiEefRrt planner(params);
    const MultiEefResult r = planner.Solve(tasks, TerminationCondition::After(10s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    ASSERT_GE(r.eef_index, 0);
    const EefTask& t = tasks[static_cast<std::size_t>(r.eef_index)];
    EXPECT_EQ(r.eef, t.eef);
    EXPECT_EQ(r.joints, t.chain->joint_names());
    const int grasp = r.tasks[static_cast<std::size_t>(r.eef_index)].grasp;
    ASSERT_GE(grasp, 0);
    EXPECT_EQ(r.grasp, t.grasp_names[static_cast<std::size_t>(grasp)]);
    EXPECT_GE(r.ik_solutions, 1);
    EXPECT_LE(r.path_length, r.raw_path_length + 1e-12);
    ASSERT_GE(r.path.size(), 2u);
    for (std::size_t i = 0; i < t.start.size(); ++i)
      EXPECT_EQ(r.path.front()[i], t.start[i]);
    const Eigen::Map<const Eigen::VectorXd> end(r.path.back().data(), t.chain->size());
    EXPECT_LE((t.chain->TipPose(end).translation() - t.goals[grasp].translation()).norm(),
              1e-3 + 1e-12);
    ArmBoxChecker exact(*t.chain, FarBox(), 0.0);
    EXPECT_TRUE(PathValidAt(r.path, exact, kResolution / 5));
    // The loser was stopped by the winner (or finished at the same moment).
    const PlannerStatus loser = r.tasks[static_cast<std::size_t>(1 - r.eef_index)].status;
    EXPECT_TRUE(loser == PlannerStatus::kCancelled || loser == PlannerStatus::kExactSolution)
        << ToString(loser);
  }
}

TEST_F(MultiEefRrtTest, WorkRaceGivesTheSameWinnerAndPathOnOneAndManyThreads) {
  // The race is decided by work (extend steps), so one thread, where the tasks run one after the
  // other, and several threads, where they race on different cores, pick the same hand, grasp
  // and path; both hands win some seeds, so it is a real race and not a fixed order.
  int left_wins = 0, right_wins = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    std::vector<MultiEefResult> results;
    for (const int threads : {1, 2, 2, 1}) {
      std::vector<EefTask> tasks;
      tasks.push_back(MakeTask("left", seed, 10, true, FarBox()));
      tasks.push_back(MakeTask("right", seed + 100, 10, true, FarBox()));
      MultiEefParams params;
      params.seed = seed;
      params.threads = threads;
      MultiEefRrt planner(params);
      results.push_back(planner.Solve(tasks, TerminationCondition::After(10s)));
      ASSERT_EQ(results.back().status, PlannerStatus::kExactSolution) << "seed " << seed;
    }
    for (std::size_t k = 1; k < results.size(); ++k) {
      EXPECT_EQ(results[k].eef, results[0].eef) << "seed " << seed << " run " << k;
      EXPECT_EQ(results[k].grasp, results[0].grasp) << "seed " << seed << " run " << k;
      EXPECT_EQ(results[k].path.data(), results[0].path.data()) << "seed " << seed;
      const int loser = 1 - results[k].eef_index;
      EXPECT_EQ(results[k].tasks[static_cast<std::size_t>(loser)].status,
                PlannerStatus::kCancelled);
    }
    left_wins += results[0].eef == "left";
    right_wins += results[0].eef == "right";
  }
  EXPECT_GE(left_wins, 1);
  EXPECT_GE(right_wins, 1);
}

TEST_F(MultiEefRrtTest, GoalChoiceEndsAtAValidSolutionOfTheNamedGraspAndNeverLengthens) {
  // The kitchen through GraspPlanningProblem (URDF geometry, the planner's margins): with goal
  // choice each path is no longer than without, ends at an IK solution of the grasp it names,
  // and passes a fresh checker at 0.01 rad; the same seed gives the same path.
  GraspProblemParams no_approach;  // goal choice moves the path's end: no approach line
  no_approach.approach_distance = 0.0;
  const GraspPlanningProblem problem(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml", no_approach);
  int shorter = 0, other_grasp = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    GraspQuery query;
    query.seed = seed;
    query.threads = 1;
    query.goal_choice = false;
    const MultiEefResult plain = problem.Solve(query).plan;
    query.goal_choice = true;
    const MultiEefResult r = problem.Solve(query).plan;
    const MultiEefResult again = problem.Solve(query).plan;
    ASSERT_EQ(plain.status, PlannerStatus::kExactSolution) << "seed " << seed;
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_EQ(r.path.data(), again.path.data()) << "seed " << seed;
    EXPECT_EQ(r.grasp, again.grasp) << "seed " << seed;
    EXPECT_EQ(r.eef, plain.eef) << "seed " << seed;  // the race is decided before
    EXPECT_LE(r.path_length, plain.path_length + 1e-9) << "seed " << seed;
    shorter += r.path_length < plain.path_length - 1e-6;
    other_grasp += r.grasp_changed;
    EXPECT_EQ(r.grasp_changed, r.grasp != plain.grasp) << "seed " << seed;
    EfSetupCheck(problem, r, seed);
  }
  EXPECT_GE(shorter, 4);
  EXPECT_GE(other_grasp, 2);
}

TEST_F(MultiEefRrtTest, WithAnApproachThePathEndsWithTheStraightLineAfterItsPreGrasp) {
  // Both hands have an approach line: the winner's path is the smoothed path to a pre-grasp, then
  // exactly the line that a fresh ApproachLine computes from the path's end (an IK solution of
  // the named grasp), and the whole path passes the checker at 0.01 rad.
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::vector<EefTask> tasks;
    tasks.push_back(MakeTask("left", seed, 10, true, FarBox()));
    tasks.push_back(MakeTask("right", seed + 100, 10, true, FarBox()));
    for (EefTask& t : tasks)
      t.approach = std::make_unique<ApproachLine>(t.chain, t.state_checker->Clone());
    MultiEefParams params;
    params.seed = seed;
    MultiEefRrt planner(params);
    const MultiEefResult r = planner.Solve(tasks, TerminationCondition::After(10s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    const EefTask& t = tasks[static_cast<std::size_t>(r.eef_index)];
    const int steps = 5;  // 5 cm in 1 cm steps
    ASSERT_GE(r.pre_grasp, 1) << "seed " << seed;
    ASSERT_EQ(r.path.size(), static_cast<std::size_t>(r.pre_grasp + 1 + steps)) << "seed " << seed;
    ApproachLine line(t.chain, t.state_checker->Clone());
    ASSERT_TRUE(line.IsValid(r.path.back())) << "seed " << seed;
    for (int k = 0; k <= steps; ++k) {
      for (int i = 0; i < t.chain->size(); ++i)
        EXPECT_EQ(r.path[static_cast<std::size_t>(r.pre_grasp + k)][i], line.waypoint(steps - k)[i])
            << "seed " << seed << " waypoint " << k;
    }
    const auto it = std::find(t.grasp_names.begin(), t.grasp_names.end(), r.grasp);
    ASSERT_NE(it, t.grasp_names.end());
    const Eigen::Isometry3d& goal = t.goals[static_cast<std::size_t>(it - t.grasp_names.begin())];
    const Eigen::Isometry3d tip =
        t.chain->TipPose(Eigen::Map<const Eigen::VectorXd>(r.path.back().data(), t.chain->size()));
    EXPECT_LE((tip.translation() - goal.translation()).norm(),
              IkParams{}.position_tolerance + 1e-9);
    EXPECT_TRUE(PathValidAt(r.path, *t.state_checker, kResolution)) << "seed " << seed;
  }
}

TEST_F(MultiEefRrtTest, KitchenGraspPathsComeInAlongTheGraspAxis) {
  // The kitchen with the default approach (5 cm): from its pre-grasp on, the TCP moves on the
  // named grasp's approach axis, from 5 cm back to the grasp; with approach_distance 0 there is no
  // pre-grasp.
  const GraspPlanningProblem problem(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml",
                                     GraspProblemParams{});
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    GraspQuery query;
    query.seed = seed;
    query.threads = 1;
    const MultiEefResult r = problem.Solve(query).plan;
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    ASSERT_GE(r.pre_grasp, 1) << "seed " << seed;
    EfSetupCheck(problem, r, seed);
    EefSetup setup = problem.MakeSetup(r.eef);
    const EefTask& t = setup.task;
    const auto it = std::find(t.grasp_names.begin(), t.grasp_names.end(), r.grasp);
    ASSERT_NE(it, t.grasp_names.end());
    const Eigen::Isometry3d& goal = t.goals[static_cast<std::size_t>(it - t.grasp_names.begin())];
    const Eigen::Vector3d axis = goal.linear().col(2);
    double previous_back = std::numeric_limits<double>::infinity();
    for (std::size_t w = static_cast<std::size_t>(r.pre_grasp); w < r.path.size(); ++w) {
      const Eigen::Vector3d p =
          t.chain->TipPose(Eigen::Map<const Eigen::VectorXd>(r.path[w].data(), t.chain->size()))
              .translation() -
          goal.translation();
      const double back = -p.dot(axis);
      EXPECT_LE((p + back * axis).norm(), 2.5e-3) << "seed " << seed << " waypoint " << w;
      EXPECT_LT(back, previous_back) << "seed " << seed << " waypoint " << w;
      // The goal and its line keep the IK's limit margin (GraspProblemParams::ik_limit_margin).
      for (int i = 0; i < t.chain->size(); ++i) {
        EXPECT_GE(r.path[w][i], t.chain->lower_limits()[i] + 0.05 - 1e-12) << "waypoint " << w;
        EXPECT_LE(r.path[w][i], t.chain->upper_limits()[i] - 0.05 + 1e-12) << "waypoint " << w;
      }
      previous_back = back;
      if (w == static_cast<std::size_t>(r.pre_grasp)) {
        EXPECT_NEAR(back, 0.05, 2.5e-3);
      }
    }
    EXPECT_NEAR(previous_back, 0.0, 1.5e-3) << "seed " << seed;
  }
  GraspProblemParams none;
  none.approach_distance = 0.0;
  const GraspPlanningProblem plain(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml", none);
  EXPECT_EQ(plain.Solve(GraspQuery{}).plan.pre_grasp, -1);
}

TEST_F(MultiEefRrtTest, GoalChoiceAndGoalShortcutRefuseTasksWithAnApproach) {
  for (const bool choice : {true, false}) {
    std::vector<EefTask> tasks;
    tasks.push_back(MakeTask("left", 1, 3, true, FarBox()));
    tasks.front().approach =
        std::make_unique<ApproachLine>(tasks.front().chain, tasks.front().state_checker->Clone());
    MultiEefParams params;
    params.goal_choice = choice;
    params.goal_shortcut = !choice;
    MultiEefRrt planner(params);
    EXPECT_THROW(planner.Solve(tasks, TerminationCondition::After(10s)), InputError);
  }
}

TEST_F(MultiEefRrtTest, ReusedPlannerGivesTheSamePathsAsFreshOnes) {
  // One planner across queries (its trees rebound to each query's tasks, the left arm's planner
  // reused for a right-arm task of another query) plans exactly what a fresh planner plans.
  MultiEefParams params;
  params.threads = 1;
  MultiEefRrt reused(params);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const std::string eef = seed % 2 == 0 ? "left" : "right";
    params.seed = seed;
    std::vector<EefTask> a;
    a.push_back(MakeTask(eef, seed, 5, true, FarBox()));
    std::vector<EefTask> b;
    b.push_back(MakeTask(eef, seed, 5, true, FarBox()));
    reused.SetParams(params);
    const MultiEefResult r = reused.Solve(a, TerminationCondition::After(10s));
    MultiEefRrt fresh(params);
    const MultiEefResult f = fresh.Solve(b, TerminationCondition::After(10s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    ASSERT_EQ(f.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_EQ(r.eef, eef);
    EXPECT_EQ(r.grasp, f.grasp) << "seed " << seed;
    EXPECT_EQ(r.path.data(), f.path.data()) << "seed " << seed;
    ArmBoxChecker exact(*a[0].chain, FarBox(), 0.0);
    EXPECT_TRUE(PathValidAt(r.path, exact, kResolution / 5));
  }
}

TEST_F(MultiEefRrtTest, PreparedPlannerGivesTheSamePathsAsFreshOnes) {
  // Prepared on goal-less tasks of both arms that die before the query, then solving tasks of
  // other checkers: the same plan as a fresh planner's, on each seed.
  MultiEefParams params;
  params.threads = 1;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    params.seed = seed;
    MultiEefRrt prepared(params);
    {
      std::vector<EefTask> empty;
      for (const char* eef : {"left", "right"}) {
        empty.push_back(MakeTask(eef, seed, 0, true, FarBox()));
        ASSERT_TRUE(empty.back().goals.empty());
      }
      prepared.Prepare(empty);
    }
    const auto make = [&] {
      std::vector<EefTask> tasks;
      tasks.push_back(MakeTask("right", seed, 4, true, FarBox()));
      tasks.push_back(MakeTask("left", seed + 10, 4, true, FarBox()));
      return tasks;
    };
    std::vector<EefTask> a = make(), b = make();
    const MultiEefResult r = prepared.Solve(a, TerminationCondition::After(10s));
    MultiEefRrt fresh(params);
    const MultiEefResult f = fresh.Solve(b, TerminationCondition::After(10s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_EQ(r.eef, f.eef) << "seed " << seed;
    EXPECT_EQ(r.grasp, f.grasp) << "seed " << seed;
    EXPECT_EQ(r.path.data(), f.path.data()) << "seed " << seed;
  }
  // A task without checkers cannot be prepared.
  std::vector<EefTask> incomplete;
  incomplete.push_back(MakeTask("left", 1, 0, true, FarBox()));
  incomplete.back().state_checker.reset();
  MultiEefRrt planner(params);
  EXPECT_THROW(planner.Prepare(incomplete), InputError);
}

TEST_F(MultiEefRrtTest, BlockedHandIsNotChosenTheOtherIsImplicitly) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    std::vector<EefTask> tasks;
    tasks.push_back(MakeTask("right", seed, 10, false, FarBox()));  // unreachable grasps
    tasks.push_back(MakeTask("left", seed, 10, true, FarBox()));
    MultiEefRrt planner;
    const MultiEefResult r = planner.Solve(tasks, TerminationCondition::After(10s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
    EXPECT_EQ(r.eef, "left");
    EXPECT_EQ(r.tasks[0].ik_solutions, 0);
    EXPECT_EQ(r.grasp.rfind("left_grasp_", 0), 0u) << r.grasp;
  }
}

TEST_F(MultiEefRrtTest, OnOneThreadAHandThatCannotWinStopsAfterTheWinnersWork) {
  // The right hand's ten grasps are out of reach and each has a large IK budget; the left hand
  // plans at once. On one thread the tasks run in slices of work in turn, so the right hand is
  // cut soon after the left one's work, long before its grasps' budgets are spent (an unsliced
  // right task that ran first would make every round's call of every grasp: 10 x 6, rounds of 1, 4,
  // 16, 64, 256 and 1000 attempts).
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    MultiEefParams params;
    params.threads = 1;
    params.seed = seed;
    params.ik.max_attempts = 1000;
    std::vector<EefTask> tasks;
    tasks.push_back(MakeTask("left", seed, 4, true, FarBox()));
    tasks.push_back(MakeTask("right", seed, 10, false, FarBox()));
    MultiEefRrt planner(params);
    const MultiEefResult r = planner.Solve(tasks, TerminationCondition::After(30s));
    ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_EQ(r.eef, "left");
    EXPECT_LE(r.tasks[1].ik_calls, 30) << "seed " << seed;
    // The same plan on two threads.
    params.threads = 2;
    MultiEefRrt two(params);
    std::vector<EefTask> again;
    again.push_back(MakeTask("left", seed, 4, true, FarBox()));
    again.push_back(MakeTask("right", seed, 10, false, FarBox()));
    const MultiEefResult t = two.Solve(again, TerminationCondition::After(30s));
    EXPECT_EQ(t.eef, r.eef);
    EXPECT_EQ(t.grasp, r.grasp);
    EXPECT_EQ(t.path.data(), r.path.data()) << "seed " << seed;
  }
}

TEST_F(MultiEefRrtTest, NoReachableGraspGivesNoIkSolution) {
  std::vector<EefTask> tasks;
  tasks.push_back(MakeTask("right", 1, 3, false, FarBox()));
  tasks.push_back(MakeTask("left", 2, 3, false, FarBox()));
  MultiEefParams params;
  params.ik.max_attempts = 10;
  MultiEefRrt planner(params);
  const MultiEefResult r = planner.Solve(tasks, TerminationCondition::After(10s));
  EXPECT_EQ(r.status, PlannerStatus::kNoIkSolution);
  EXPECT_EQ(r.ik_solutions, 0);
  EXPECT_TRUE(r.path.empty());
  // Three IK calls per grasp, in rounds (first_ik_attempts, ik_attempts_growth): the first
  // attempt, then up to 4, then all 10.
  EXPECT_EQ(r.tasks[0].ik_calls, 9);
  EXPECT_EQ(r.tasks[1].ik_calls, 9);
}

TEST_F(MultiEefRrtTest, UnconnectableProblemTimesOutAndCancelStopsIt) {
  auto make_tasks = [&] {
    std::vector<EefTask> tasks;
    for (const char* eef : {"left", "right"}) {
      tasks.push_back(MakeTask(eef, 5, 3, true, FarBox()));
      tasks.back().motion_checker = std::make_unique<NoMotion>();
    }
    return tasks;
  };
  MultiEefRrt planner;
  {
    std::vector<EefTask> tasks = make_tasks();
    const auto t0 = std::chrono::steady_clock::now();
    const MultiEefResult r = planner.Solve(tasks, TerminationCondition::After(400ms));
    EXPECT_EQ(r.status, PlannerStatus::kTimeout);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
    // Grasps are solvable but not connectable (a generous deadline: the machine is shared).
    EXPECT_GE(r.ik_solutions, 1);
  }
  {
    std::vector<EefTask> tasks = make_tasks();
    CancelToken token;
    std::thread canceller([token] {
      std::this_thread::sleep_for(30ms);
      token.Cancel();
    });
    const auto t0 = std::chrono::steady_clock::now();
    const MultiEefResult r = planner.Solve(
        tasks, TerminationCondition::Cancelled(token) | TerminationCondition::After(20s));
    canceller.join();
    EXPECT_EQ(r.status, PlannerStatus::kCancelled);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s);
  }
}

TEST_F(MultiEefRrtTest, IncompleteTasksAreRejected) {
  MultiEefRrt planner;
  std::vector<EefTask> none;
  EXPECT_THROW(planner.Solve(none, {}), InputError);
  std::vector<EefTask> tasks;
  tasks.push_back(MakeTask("left", 1, 2, true, FarBox()));
  tasks.back().grasp_names.pop_back();
  EXPECT_THROW(planner.Solve(tasks, {}), InputError);
  tasks.back().grasp_names.push_back("x");
  tasks.back().motion_checker.reset();
  EXPECT_THROW(planner.Solve(tasks, {}), InputError);
  MultiEefParams bad;
  bad.threads = -1;
  EXPECT_THROW(MultiEefRrt{bad}, InputError);
}

}  // namespace
}  // namespace ambidex::planning
