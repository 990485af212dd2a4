// `ambidex plan` end to end on the kitchen scenes: the JSON contract of docs/json-outputs.md, exit
// codes, and every returned path re-checked independently (full-robot collision check, no
// moving-link shortcut, at half the planner's edge resolution) plus the final TCP against the
// named grasp.
#include <gtest/gtest.h>

#include "tests/support/run_tool.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/model/planar_base.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::planning {
namespace {

const std::string kRoot = AMBIDEX_SOURCE_DIR;
const std::string kAmbidex = AMBIDEX_BINARY_DIR "/bin/ambidex";

using ::ambidex::test_support::RunAmbidex;
using Output = ::ambidex::test_support::ToolResult;

// Re-checks a JSON plan against the scene: start, joint limits, collisions every 0.005 rad (only
// the hand's contact shapes may touch the target), and the final TCP pose against the named grasp.
void CheckPlan(const std::string& scene_file, const nlohmann::json& j) {
  const scene::Scene scene = scene::LoadScene(kRoot + "/scenes/" + scene_file);
  const std::vector<std::string> joints = j.at("joints");
  // A plan that drives moves the platform's joints: check it on the robot with its planar base.
  const bool drives = joints.front() == "platform_x";
  const auto tree =
      drives ? model::LoadWithPlanarBase(scene.robot.string(),
                                         *model::ReadPlanarBase(scene.end_effectors.string()))
             : model::KinematicTree::FromUrdfFile(scene.robot.string());
  const auto eefs = model::EndEffectorSet::Load(scene.end_effectors.string(), tree);
  const std::string eef = j.at("eef");
  collision::CollisionChecker checker(collision::MakeRobotCollisionModel(tree, &eefs),
                                      collision::CollisionWorld::FromScene(scene));
  collision::AllowHandTouch(checker, tree, eefs, eef, *checker.world().Find(scene.target().name));
  const model::Chain chain = model::Chain::FromJoints(tree, joints, eefs.Get(eef).tcp_link);
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(tree.num_dofs());
  for (const scene::JointValue& v : scene.start)
    q_full[tree.DofIndex(v.joint)] = v.value;
  const std::vector<std::vector<double>> path = j.at("path");
  ASSERT_GE(path.size(), 2u);
  Eigen::VectorXd q(chain.size());
  chain.Gather(q_full, q);
  for (int i = 0; i < chain.size(); ++i)
    EXPECT_NEAR(path.front()[i], q[i], 1e-12) << "start";
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    double step = 0.0;
    for (int i = 0; i < chain.size(); ++i) {
      step = std::max(step, std::abs(path[s + 1][i] - path[s][i]));
    }
    const int n = std::max(1, static_cast<int>(std::ceil(step / 0.005)));
    for (int k = 0; k <= n; ++k) {
      for (int i = 0; i < chain.size(); ++i) {
        q[i] = path[s][i] + (path[s + 1][i] - path[s][i]) * k / n;
      }
      // (1e-12: interpolation may round one ulp past a limit that both ends sit on)
      ASSERT_TRUE((q.array() >= chain.lower_limits().array() - 1e-12).all());
      ASSERT_TRUE((q.array() <= chain.upper_limits().array() + 1e-12).all());
      chain.Scatter(q, q_full);
      tree.ForwardKinematics(q_full, poses);
      const collision::CollisionPair hit = checker.FirstCollision(poses);
      ASSERT_EQ(hit.kind, collision::CollisionKind::kNone)
          << scene_file << " segment " << s << " t=" << double(k) / n << ": "
          << checker.Describe(hit);
    }
  }
  // The last waypoint puts the TCP on the named grasp.
  const scene::Grasp* grasp = nullptr;
  for (const scene::Grasp& g : scene.target().GraspsFor(eef)->grasps) {
    if (g.name == j.at("grasp")) grasp = &g;
  }
  ASSERT_NE(grasp, nullptr);
  const Eigen::Isometry3d want = scene.target().shape.pose * grasp->tcp_in_object;
  const Eigen::Isometry3d got =
      scene.robot_pose * poses[static_cast<std::size_t>(tree.LinkIndex(eefs.Get(eef).tcp_link))];
  EXPECT_LE((got.translation() - want.translation()).norm(), 1e-3 + 1e-9);
  EXPECT_LE(Eigen::AngleAxisd(got.linear().transpose() * want.linear()).angle(), 0.02 + 1e-9);
  EXPECT_LE(j.at("path_length").get<double>(), j.at("raw_path_length").get<double>() + 1e-12);
}

class PlanCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kAmbidex)) << kAmbidex << " is not built";
  }
};

TEST_F(PlanCommandTest, KitchenPlansAreValidOnManySeeds) {
  for (int seed = 1; seed <= 6; ++seed) {
    const Output o =
        RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --json --seed " + std::to_string(seed));
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const auto j = nlohmann::json::parse(o.out);
    EXPECT_TRUE(j.at("success").get<bool>());
    EXPECT_EQ(j.at("seed").get<int>(), seed);
    for (const char* key :
         {"eef", "grasp", "joints", "path", "pre_grasp", "raw_path_length", "path_length",
          "ik_solutions", "planning_ms", "smoothing_ms", "total_ms", "collision_checks"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    // The default 5 cm approach in 1 cm waypoints follows the pre-grasp.
    EXPECT_EQ(j.at("pre_grasp").get<int>() + 6, static_cast<int>(j.at("path").size()));
    CheckPlan("kitchen.yaml", j);
  }
}

TEST_F(PlanCommandTest, AFarKitchenDrivesTheBaseWhereTheArmCannotReach) {
  const Output o =
      RunAmbidex("plan " + kRoot + "/scenes/kitchen_far.yaml --json --seed 1 --timeout-ms 20000");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("chain"), "platform + hip + arm");
  EXPECT_EQ(j.at("joints").size(), 13u);
  CheckPlan("kitchen_far.yaml", j);
  // --no-platform keeps the base still: every grasp is beyond reach.
  const Output still =
      RunAmbidex("plan " + kRoot + "/scenes/kitchen_far.yaml --json --no-platform");
  EXPECT_EQ(still.exit_code, 1) << still.out;
  EXPECT_EQ(nlohmann::json::parse(still.out).at("reason"), "no_ik_solution");
  // Where the arm reaches, the base stays still even when it may drive.
  const Output near = RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --json --platform");
  ASSERT_EQ(near.exit_code, 0) << near.out;
  EXPECT_EQ(nlohmann::json::parse(near.out).at("chain"), "arm");
}

TEST_F(PlanCommandTest, SameSeedSamePathWithOneEndEffector) {
  const std::string args = "plan " + kRoot + "/scenes/kitchen.yaml --json --eef right --seed 4";
  const Output a = RunAmbidex(args);
  const Output b = RunAmbidex(args);
  ASSERT_EQ(a.exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(a.out).at("path"), nlohmann::json::parse(b.out).at("path"));
}

TEST_F(PlanCommandTest, RightBlockedSelectsTheLeftHand) {
  for (int seed = 1; seed <= 4; ++seed) {
    const Output o =
        RunAmbidex("plan " + kRoot + "/scenes/kitchen_right_blocked.yaml --json --seed " +
                   std::to_string(seed));
    ASSERT_EQ(o.exit_code, 0) << o.out;
    const auto j = nlohmann::json::parse(o.out);
    EXPECT_EQ(j.at("eef"), "left");
    CheckPlan("kitchen_right_blocked.yaml", j);
  }
}

TEST_F(PlanCommandTest, UnreachableFailsWithinTheTimeoutWithExitOne) {
  const Output o =
      RunAmbidex("plan " + kRoot + "/scenes/kitchen_unreachable.yaml --json --timeout-ms 2000");
  EXPECT_EQ(o.exit_code, 1);
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_FALSE(j.at("success").get<bool>());
  const std::string reason = j.at("reason");
  EXPECT_TRUE(reason == "no_ik_solution" || reason == "timeout") << reason;
  EXPECT_LT(j.at("total_ms").get<double>(), 4000.0);  // the 2 s timeout, with slack for CI load
}

TEST_F(PlanCommandTest, BadInputExitsTwo) {
  EXPECT_EQ(RunAmbidex("plan " + kRoot + "/scenes/no_such_scene.yaml").exit_code, 2);
  EXPECT_EQ(RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --eef middle").exit_code, 2);
  EXPECT_EQ(RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --grasp r_side_60").exit_code, 2);
  EXPECT_EQ(
      RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --eef left --goal nonsense").exit_code, 2);
  EXPECT_EQ(RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --eef left --goal elbow_right=1")
                .exit_code,
            2);
  EXPECT_EQ(RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --timeout-ms -1").exit_code, 2);
}

TEST_F(PlanCommandTest, ExactGoalUsesBiRrt) {
  const Output o = RunAmbidex("plan " + kRoot +
                              "/scenes/kitchen.yaml --json --eef left --goal shoulder_1_left=-0.5 "
                              "upperarm_left=-0.3");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const auto j = nlohmann::json::parse(o.out);
  const std::vector<std::vector<double>> path = j.at("path");
  const std::vector<std::string> joints = j.at("joints");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] == "shoulder_1_left") {
      EXPECT_DOUBLE_EQ(path.back()[i], -0.5);
    }
    if (joints[i] == "upperarm_left") {
      EXPECT_DOUBLE_EQ(path.back()[i], -0.3);
    }
  }
}

}  // namespace
}  // namespace ambidex::planning
