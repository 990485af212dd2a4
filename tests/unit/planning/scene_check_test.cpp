// The scene check every command runs before it plans or starts anything (CheckScene in
// grasp_planning_problem.hpp): grasps of an unknown end effector, a start outside the joint
// limits, a body inside the robot at its start; `ambidex plan` and `ambidex demo` refuse each
// such scene alike, with exit 2 and the same message naming the scene file's line.
#include <chrono>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::planning {
namespace {

using ::testing::HasSubstr;

const std::string kRoot = AMBIDEX_SOURCE_DIR;

/// scenes/kitchen.yaml with absolute robot paths and `from` replaced by `to` (once), written as
/// `name`.
std::string Kitchen(const std::string& name, const std::string& from = "",
                    const std::string& to = "") {
  std::string s = test_support::ReadFile(kRoot + "/scenes/kitchen.yaml");
  for (const std::string key : {"robot", "end_effectors"}) {
    const std::string a = key + ": ../robots", b = key + ": " + kRoot + "/robots";
    s.replace(s.find(a), a.size(), b);
  }
  if (!from.empty()) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
  }
  return test_support::WriteTempFile(name, s);
}

/// The message of the InputError CheckScene throws on `file` ("" when it passes).
std::string CheckError(const std::string& file) {
  const scene::Scene scene = scene::LoadScene(file);
  const auto tree = model::KinematicTree::FromUrdfFile(scene.robot.string());
  const auto eefs = model::EndEffectorSet::Load(scene.end_effectors.string(), tree);
  try {
    CheckScene(scene, tree, eefs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

struct BadScene {
  std::string file;
  std::vector<std::string> message;  ///< parts of the error
};

std::vector<BadScene> BadScenes() {
  return {
      {Kitchen("unknown_eef.yaml", "      right:\n", "      lefty:\n"),
       {"unknown_eef.yaml:40:7: ", "end effector 'lefty'", "(left, right)"}},
      {Kitchen("start_limits.yaml", "head_tilt: -0.4}", "head_tilt: -0.4, elbow_left: 5.0}"),
       {"start_limits.yaml:18:", "start: joint 'elbow_left' at 5 is outside its limits"}},
      {Kitchen("start_head_tilt.yaml", "head_tilt: -0.4}", "head_tilt: 2.5}"),
       {"start_head_tilt.yaml:18:", "joint 'head_tilt' at 2.5 is outside its limits"}},
      {Kitchen("in_torso.yaml", "  - {name: cup,",
               "  - {name: in_torso, box: [0.1, 0.1, 0.1], pose: {xyz: [0, 0, 1.2], rpy: [0, 0, "
               "0]}}\n  - {name: cup,"),
       {"in_torso.yaml:23:5: 'in_torso' overlaps the robot at its start (link '"}},
      {Kitchen("target_inside.yaml", "pose: {xyz: [0.56, 0, 1.04]", "pose: {xyz: [0, 0, 1.2]"),
       {"target_inside.yaml:25:5: 'mashed_potatoes' overlaps the robot at its start"}},
  };
}

TEST(SceneCheck, TheShippedScenesPass) {
  for (const char* name :
       {"kitchen.yaml", "kitchen_right_blocked.yaml", "kitchen_unreachable.yaml"}) {
    EXPECT_EQ(CheckError(kRoot + "/scenes/" + name), "") << name;
  }
}

TEST(SceneCheck, BadScenesAreRefusedNamingTheLine) {
  for (const BadScene& b : BadScenes()) {
    const std::string error = CheckError(b.file);
    for (const std::string& part : b.message)
      EXPECT_THAT(error, HasSubstr(part)) << b.file;
  }
}

// The planning problem of a scene file (ambidex plan, bench plan, the planning component) runs
// the check: grasps of an unknown end effector were dropped without a word before.
TEST(SceneCheck, ThePlanningProblemOfAFileRunsIt) {
  for (const BadScene& b : BadScenes()) {
    try {
      GraspPlanningProblem problem(b.file, GraspProblemParams{});
      ADD_FAILURE() << "no error for " << b.file;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(b.message[0]));
    }
  }
}

// `ambidex plan` and `ambidex demo` give one verdict: exit 2 and the same message, the demo
// before anything starts (a target inside the robot waited 30 s for a scene before).
TEST(SceneCheck, PlanAndDemoGiveTheSameVerdict) {
  for (const BadScene& b : BadScenes()) {
    const auto plan = test_support::RunAmbidex("plan " + b.file, test_support::Stderr::kMerge);
    const auto t0 = std::chrono::steady_clock::now();
    const auto demo = test_support::RunAmbidex("demo " + b.file + " --timeout 60 --report " +
                                                   test_support::TestTempDir().string() + "/report",
                                               test_support::Stderr::kMerge);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(plan.exit_code, 2) << plan.out;
    EXPECT_EQ(demo.exit_code, 2) << demo.out;
    EXPECT_LT(seconds, 10.0) << demo.out;
    for (const std::string& part : b.message) {
      EXPECT_THAT(plan.out, HasSubstr(part));
      EXPECT_THAT(demo.out, HasSubstr(part));
    }
  }
}

}  // namespace
}  // namespace ambidex::planning
