// The MotionPlanning component's start repair (components/motion_planning/component/
// start_repair.hpp) on the kitchen with the believed start of `ambidex demo --seed 6` (the
// arms at zero, stretched forward with the hands a few cm above the sideboard, with the
// simulation's encoder offsets) and the sideboard raised as the head's encoder errors raise the
// perceived one: a hand inside the margin or a few mm into
// the sideboard is repaired and planned (before: invalid_start), the repaired start touches
// nothing and the planned path keeps the margins; a deep contact, a start out of limits and a
// valid start are left alone.
// (Kept with the demo's tests: the repair exists for the demo's believed starts.)
#include "components/motion_planning/component/start_repair.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/multi_eef_rrt.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::planning {
namespace {

const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";

/// robot/joint_state of `ambidex demo scenes/kitchen.yaml --seed 6` before the plan request.
const std::vector<std::string> kNames = {
    "hip_pitch",       "hip_roll",        "hip_yaw",          "neck_1_pitch",     "neck_2_roll",
    "neck_3_yaw",      "head_tilt",       "cameras",          "eye_left",         "eye_right",
    "shoulder_1_left", "shoulder_2_left", "upperarm_left",    "elbow_left",       "underarm_left",
    "wrist_1_left",    "wrist_2_left",    "shoulder_1_right", "shoulder_2_right", "upperarm_right",
    "elbow_right",     "underarm_right",  "wrist_1_right",    "wrist_2_right"};
const std::vector<double> kSeed6 = {-0.01103, 0.00125, 0.00115,  -0.40133, 0.00345, 0.00518,
                                    -0.41015, 0.00374, 0.0046,   -0.00431, 0.00566, 0.00518,
                                    -0.00067, -0.0023, 0.00153,  0.0001,   0.00556, 0.01112,
                                    0.00825,  0.00038, -0.00326, 0.00719,  0.0047,  0.0};

scene::Scene KitchenWithStart(const std::vector<double>& values) {
  scene::Scene s = scene::LoadScene(kKitchen);
  s.start.clear();
  for (std::size_t i = 0; i < kNames.size(); ++i)
    s.start.push_back({kNames[i], values[i], {}});
  return s;
}

/// The kitchen with seed 6's believed start (the arms stretched forward over the sideboard, the
/// hands a few cm above its top) and the sideboard `shift` metres higher, as the perceived
/// sideboard is when the head's pitch encoders are off.
scene::Scene PerceivedKitchen(double shift) {
  scene::Scene s = KitchenWithStart(kSeed6);
  for (scene::Obstacle& o : s.obstacles) {
    if (o.name == "sideboard") o.shape.pose.translation().z() += shift;
  }
  return s;
}

/// The planner's settings with the clearance from the sideboard equal to its world margin: these
/// tests place the perceived sideboard millimetres from the hands, inside or outside the margin.
GraspProblemParams MarginOnly() {
  GraspProblemParams p;
  p.clearance = p.world_margin;
  return p;
}

/// Whether the left arm's start touches anything with zero margins.
bool Touches(const scene::Scene& s) {
  GraspProblemParams zero;
  zero.world_margin = 0.0;
  zero.self_margin = 0.0;
  zero.clearance = 0.0;
  const GraspPlanningProblem p(s, zero);
  EefSetup left = p.MakeSetup("left");
  return !left.task.state_checker->IsValid(left.task.start);
}

/// The smallest sideboard shift (1 mm steps) at which the believed hand touches it.
double TouchingShift() {
  for (double shift = 0.0; shift < 0.1; shift += 0.001) {
    if (Touches(PerceivedKitchen(shift))) return shift;
  }
  return -1.0;
}

double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

/// Repairs every task of `s`, checks the repaired starts, plans from them; returns the planner's
/// status. `new_contacts_free`: the first segment makes no contact the start did not have.
PlannerStatus RepairAndPlan(const scene::Scene& s, int* repaired) {
  const GraspPlanningProblem problem(s, MarginOnly());
  std::vector<EefTask> tasks = problem.MakeTasks();
  EXPECT_EQ(tasks.size(), 2u);
  *repaired = 0;
  for (EefTask& task : tasks) {
    StartRepairParams p;
    p.seed = 6;
    const StartRepairResult r = RepairStart(problem, task, p);
    EXPECT_EQ(r.believed.size(), task.start.size());
    if (r.status == StartRepairStatus::kValid) {
      EXPECT_EQ(task.start, r.believed);
      continue;
    }
    EXPECT_EQ(r.status, StartRepairStatus::kRepaired) << task.eef << ": " << r.detail;
    if (r.status != StartRepairStatus::kRepaired) continue;
    ++*repaired;
    EXPECT_NE(r.detail.find("sideboard"), std::string::npos) << r.detail;
    EXPECT_LE(r.offset, p.max_offset + 1e-12);
    EXPECT_DOUBLE_EQ(r.offset, MaxAbsDiff(task.start, r.believed));
    EXPECT_TRUE(task.state_checker->IsValid(task.start)) << task.eef;
    std::cout << task.eef << ": " << ToString(r.status) << " by " << r.offset << " rad; "
              << r.detail << "\n";
  }
  MultiEefParams mp;
  mp.seed = 6;
  mp.threads = 1;
  MultiEefRrt planner(mp);
  const MultiEefResult res =
      planner.Solve(tasks, TerminationCondition::After(std::chrono::seconds(20)));
  if (IsSuccess(res.status)) {
    const EefTask& winner = tasks[static_cast<std::size_t>(res.eef_index)];
    const std::vector<double> first(
        res.path.data().begin(), res.path.data().begin() + static_cast<long>(winner.start.size()));
    EXPECT_EQ(first, winner.start) << "the path starts at the (repaired) start";
    // Every state of the planned path keeps the planner's margins (validity not weakened): the
    // repaired task's own checker accepts the whole path.
    for (std::size_t i = 0; i + 1 < res.path.size(); ++i)
      EXPECT_TRUE(winner.motion_checker->IsValid(res.path[i], res.path[i + 1])) << "edge " << i;
  }
  return res.status;
}

TEST(StartRepairTest, HandInsideTheMarginOfThePerceivedSideboardIsRepairedAndPlanned) {
  const double touch = TouchingShift();
  ASSERT_GT(touch, 0.006) << "the hands are a few cm above the sideboard";
  const scene::Scene s = PerceivedKitchen(touch - 0.004);  // 3-4 mm away: inside the 1 cm margin
  {
    const GraspPlanningProblem problem(s, MarginOnly());
    std::vector<EefTask> tasks = problem.MakeTasks();
    MultiEefRrt planner(MultiEefParams{});
    EXPECT_EQ(planner.Solve(tasks, TerminationCondition::After(std::chrono::seconds(20))).status,
              PlannerStatus::kInvalidStart)
        << "without the repair";
  }
  int repaired = 0;
  EXPECT_TRUE(IsSuccess(RepairAndPlan(s, &repaired)));
  EXPECT_GT(repaired, 0);
}

TEST(StartRepairTest, HandTouchingThePerceivedSideboardLeavesTheContact) {
  const double touch = TouchingShift();
  ASSERT_GT(touch, 0.0);
  const scene::Scene s = PerceivedKitchen(touch + 0.003);  // a few mm into the sideboard
  ASSERT_TRUE(Touches(s));
  int repaired = 0;
  EXPECT_TRUE(IsSuccess(RepairAndPlan(s, &repaired)));
  EXPECT_GT(repaired, 0);
  // From the repaired start the left arm touches nothing (checked independently with zero
  // margins; the right hand, not moved, still touches the raised sideboard).
  const GraspPlanningProblem problem(s, MarginOnly());
  EefSetup left = problem.MakeSetup("left");
  ASSERT_EQ(RepairStart(problem, left.task, StartRepairParams{}).status,
            StartRepairStatus::kRepaired);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(problem.tree().num_dofs());
  for (const scene::JointValue& v : s.start)
    q[problem.tree().DofIndex(v.joint)] = v.value;
  const std::vector<std::string>& joints = left.task.chain->joint_names();
  for (std::size_t i = 0; i < joints.size(); ++i)
    q[problem.tree().DofIndex(joints[i])] = left.task.start[i];
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(problem.tree().num_links()));
  problem.tree().ForwardKinematics(q, poses);
  const model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(s.end_effectors.string(), problem.tree());
  collision::CollisionChecker zero(collision::MakeRobotCollisionModel(problem.tree(), &eefs),
                                   collision::CollisionWorld::FromScene(s));
  int right_contacts = 0;
  for (const collision::CollisionPair& p : zero.AllCollisions(poses)) {
    const std::string what = zero.Describe(p);
    EXPECT_EQ(what.find("_left"), std::string::npos) << what;
    right_contacts += what.find("hand_right") != std::string::npos ? 1 : 0;
  }
  EXPECT_GT(right_contacts, 0) << "the fixture: both hands touched the raised sideboard";
}

TEST(StartRepairTest, DeepContactIsNotRepaired) {
  const double touch = TouchingShift();
  ASSERT_GT(touch, 0.0);
  const scene::Scene s = PerceivedKitchen(touch + 0.08);  // the hand 8 cm inside
  const GraspPlanningProblem problem(s, MarginOnly());
  EefSetup left = problem.MakeSetup("left");
  const std::vector<double> start = left.task.start;
  const StateChecker* checker = left.task.state_checker.get();
  const StartRepairResult r = RepairStart(problem, left.task, StartRepairParams{});
  EXPECT_EQ(r.status, StartRepairStatus::kNotFound) << r.detail;
  EXPECT_NE(r.detail.find("touching: "), std::string::npos) << r.detail;
  EXPECT_EQ(left.task.start, start) << "the task is unchanged";
  EXPECT_EQ(left.task.state_checker.get(), checker);
}

TEST(StartRepairTest, ValidStartIsLeftAlone) {
  const GraspPlanningProblem problem(kKitchen, MarginOnly());
  std::vector<EefTask> tasks = problem.MakeTasks();
  for (EefTask& task : tasks) {
    const StateChecker* checker = task.state_checker.get();
    const std::vector<double> start = task.start;
    const StartRepairResult r = RepairStart(problem, task, StartRepairParams{});
    EXPECT_EQ(r.status, StartRepairStatus::kValid) << task.eef << ": " << r.detail;
    EXPECT_EQ(task.start, start);
    EXPECT_EQ(task.state_checker.get(), checker) << "the planner's own checker stays";
    EXPECT_EQ(r.offset, 0.0);
  }
}

TEST(StartRepairTest, StartOutsideTheLimitsIsNotRepaired) {
  std::vector<double> values = kSeed6;
  values[16] = 1.0;  // wrist_2_left beyond its upper limit 0.77
  const GraspPlanningProblem problem(KitchenWithStart(values), MarginOnly());
  EefSetup left = problem.MakeSetup("left");
  const StartRepairResult r = RepairStart(problem, left.task, StartRepairParams{});
  EXPECT_EQ(r.status, StartRepairStatus::kOutOfLimits);
  EXPECT_NE(r.detail.find("wrist_2_left"), std::string::npos) << r.detail;
}

TEST(StartRepairTest, RepairIsDeterministicForASeed) {
  const GraspPlanningProblem problem(PerceivedKitchen(TouchingShift()), MarginOnly());
  std::vector<EefTask> a = problem.MakeTasks();
  std::vector<EefTask> b = problem.MakeTasks();
  StartRepairParams p;
  p.seed = 3;
  for (std::size_t i = 0; i < a.size(); ++i) {
    RepairStart(problem, a[i], p);
    RepairStart(problem, b[i], p);
    EXPECT_EQ(a[i].start, b[i].start) << a[i].eef;
  }
}

TEST(StartRepairTest, InvalidParamsAreRejected) {
  StartRepairParams p;
  p.max_offset = 0.0;
  EXPECT_THROW(p.Validate(), InputError);
  p.max_offset = 1.0;
  EXPECT_THROW(p.Validate(), InputError);
  p = StartRepairParams{};
  p.samples = 0;
  EXPECT_THROW(p.Validate(), InputError);
  EXPECT_NO_THROW(StartRepairParams{}.Validate());
}

}  // namespace
}  // namespace ambidex::planning
