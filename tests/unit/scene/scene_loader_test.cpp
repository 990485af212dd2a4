#include "framework/robotics/scene/scene_loader.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/common/error.hpp"

namespace ambidex::scene {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr const char* kValid = R"(robot: ../robots/armar3/armar3.urdf
end_effectors: ../robots/armar3/armar3.eef.yaml
robot_pose: {xyz: [0.1, 0, 0], rpy: [0, 0, 1.5707963267948966]}
start: {hip_yaw: 0.25, elbow_left: -0.5}
obstacles:
  - {name: sideboard, box: [0.6, 1.4, 0.9], pose: {xyz: [0.9, 0, 0.45], rpy: [0, 0, 0]}}
  - {name: jar, cylinder: [0.04, 0.15], pose: {xyz: [0.7, 0.2, 1.0], rpy: [0, 0, 0]}}
  - {name: ball, sphere: 0.05, pose: {xyz: [0.7, -0.2, 1.0], rpy: [0, 0, 0]}}
  - {name: bar, capsule: [0.02, 0.3], pose: {xyz: [0.8, 0, 1.2], rpy: [1.5707963267948966, 0, 0]}}
objects:
  - name: box
    box: [0.06, 0.11, 0.18]
    pose: {xyz: [0.7, 0, 0.99], rpy: [0, 0, 0]}
    grasps:
      right: [{name: r1, pose: {xyz: [0, -0.1, 0], rpy: [-1.5707963267948966, 0, 0]}}]
      left:
        - {name: l1, pose: {xyz: [0, 0.1, 0], rpy: [1.5707963267948966, 0, 0]}}
        - {name: l2, pose: {xyz: [0, 0, 0.1], rpy: [3.141592653589793, 0, 0]}}
target: box
)";

/// Parses `text` and returns the InputError message ("" if it parsed).
std::string ErrorOf(const std::string& text) {
  try {
    ParseScene(text, "/scenes/test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// kValid with the first occurrence of `from` replaced by `to`.
std::string Edit(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(SceneLoader, ParsesTheContractExample) {
  const Scene s = ParseScene(kValid, "/scenes/test.yaml");
  EXPECT_EQ(s.robot, std::filesystem::path("/robots/armar3/armar3.urdf"));
  EXPECT_EQ(s.end_effectors, std::filesystem::path("/robots/armar3/armar3.eef.yaml"));
  EXPECT_NEAR(s.robot_pose.translation().x(), 0.1, 1e-12);
  EXPECT_TRUE(s.robot_pose.rotation().col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_DOUBLE_EQ(s.StartValue("hip_yaw"), 0.25);
  EXPECT_DOUBLE_EQ(s.StartValue("elbow_left"), -0.5);
  EXPECT_DOUBLE_EQ(s.StartValue("elbow_right"), 0.0);
  ASSERT_EQ(s.obstacles.size(), 4u);
  EXPECT_EQ(s.obstacles[0].shape.shape.type, geometry::ShapeType::kBox);
  EXPECT_TRUE(s.obstacles[0].shape.shape.size.isApprox(Eigen::Vector3d(0.6, 1.4, 0.9)));
  EXPECT_EQ(s.obstacles[1].shape.shape.type, geometry::ShapeType::kCylinder);
  EXPECT_EQ(s.obstacles[2].shape.shape.type, geometry::ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(s.obstacles[2].shape.shape.size.x(), 0.05);
  EXPECT_EQ(s.obstacles[3].shape.shape.type, geometry::ShapeType::kCapsule);
  // roll = pi/2 turns the capsule axis (z) onto -y.
  EXPECT_TRUE(
      s.obstacles[3].shape.pose.rotation().col(2).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_EQ(s.obstacles[3].where.line, 9);
  EXPECT_EQ(s.obstacles[3].where.column, 5);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.target().name, "box");
  ASSERT_NE(s.target().GraspsFor("left"), nullptr);
  EXPECT_EQ(s.target().GraspsFor("left")->grasps.size(), 2u);
  EXPECT_EQ(s.target().GraspsFor("right")->grasps[0].name, "r1");
  EXPECT_EQ(s.target().GraspsFor("middle"), nullptr);
  const Eigen::Isometry3d& l2 = s.target().GraspsFor("left")->grasps[1].tcp_in_object;
  EXPECT_TRUE(
      l2.rotation().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));  // top grasp points down
}

TEST(SceneLoader, RpyIsFixedAxesZYX) {
  const Eigen::Isometry3d pose = PoseFromXyzRpy({1, 2, 3}, {0.3, -0.2, 0.7});
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                       .toRotationMatrix();
  EXPECT_TRUE(pose.rotation().isApprox(expected, 1e-12));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(SceneLoader, UnknownTopLevelKeyHasLineAndColumn) {
  const std::string msg = ErrorOf(Edit("target: box", "target: box\ncolour: red"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:20:1: "));
  EXPECT_THAT(msg, HasSubstr("unknown key 'colour'"));
}

TEST(SceneLoader, UnknownKeyInObstacle) {
  const std::string msg = ErrorOf(Edit("{name: jar, ", "{name: jar, mass: 1, "));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:7:17: "));
  EXPECT_THAT(msg, HasSubstr("unknown key 'mass' in obstacle"));
}

TEST(SceneLoader, UnknownKeyInPose) {
  const std::string msg =
      ErrorOf(Edit("pose: {xyz: [0.7, 0, 0.99]", "pose: {xyz: [0.7, 0, 0.99], scale: 2"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:13:33: "));
  EXPECT_THAT(msg, HasSubstr("unknown key 'scale'"));
}

TEST(SceneLoader, MissingTopLevelKey) {
  const std::string msg = ErrorOf(Edit("target: box\n", ""));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:1:1: "));
  EXPECT_THAT(msg, HasSubstr("missing key 'target'"));
}

TEST(SceneLoader, MissingPoseOfObstacle) {
  const std::string msg = ErrorOf(Edit(", pose: {xyz: [0.7, -0.2, 1.0], rpy: [0, 0, 0]}", ""));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:8:5: "));
  EXPECT_THAT(msg, HasSubstr("missing key 'pose' in obstacle"));
}

TEST(SceneLoader, MissingRpyIsAMalformedPose) {
  const std::string msg =
      ErrorOf(Edit("pose: {xyz: [0.7, 0.2, 1.0], rpy: [0, 0, 0]}", "pose: {xyz: [0.7, 0.2, 1.0]}"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:7:47: "));
  EXPECT_THAT(msg, HasSubstr("missing key 'rpy'"));
}

TEST(SceneLoader, PoseWithTwoNumbersIsMalformed) {
  const std::string msg = ErrorOf(Edit("xyz: [0.7, 0.2, 1.0]", "xyz: [0.7, 0.2]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:7:53: "));
  EXPECT_THAT(msg, HasSubstr("list of 3 numbers"));
}

TEST(SceneLoader, PoseWithANonNumberIsMalformed) {
  const std::string msg = ErrorOf(Edit("xyz: [0.7, 0.2, 1.0]", "xyz: [0.7, north, 1.0]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:7:59: "));
  EXPECT_THAT(msg, HasSubstr("must be a number, got 'north'"));
}

TEST(SceneLoader, PoseThatIsNotAMap) {
  const std::string msg = ErrorOf(Edit(
      "robot_pose: {xyz: [0.1, 0, 0], rpy: [0, 0, 1.5707963267948966]}", "robot_pose: [0, 0, 0]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:3:13: "));
  EXPECT_THAT(msg, HasSubstr("robot_pose must be a map"));
}

TEST(SceneLoader, TwoShapeKeys) {
  const std::string msg =
      ErrorOf(Edit("{name: ball, sphere: 0.05,", "{name: ball, sphere: 0.05, box: [1, 1, 1],"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:8:32: "));
  EXPECT_THAT(msg, HasSubstr("two shape keys 'sphere' and 'box'"));
}

TEST(SceneLoader, NoShapeKey) {
  const std::string msg = ErrorOf(Edit("{name: ball, sphere: 0.05,", "{name: ball,"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:8:5: "));
  EXPECT_THAT(msg, HasSubstr("no shape key"));
}

TEST(SceneLoader, NegativeSizes) {
  std::string msg = ErrorOf(Edit("box: [0.6, 1.4, 0.9]", "box: [0.6, -1.4, 0.9]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:6:34: "));
  EXPECT_THAT(msg, HasSubstr("must not be negative"));
  msg = ErrorOf(Edit("sphere: 0.05", "sphere: -0.05"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:8:26: "));
  msg = ErrorOf(Edit("cylinder: [0.04, 0.15]", "cylinder: [-0.04, 0.15]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:7:28: "));
  msg = ErrorOf(Edit("capsule: [0.02, 0.3]", "capsule: [0.02, -0.3]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:9:33: "));
  EXPECT_THAT(msg, HasSubstr("capsule length must not be negative"));
  msg = ErrorOf(Edit("box: [0.06, 0.11, 0.18]", "box: [0.06, 0, 0.18]"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:12:17: "));
  EXPECT_THAT(msg, HasSubstr("must be positive"));
}

TEST(SceneLoader, TargetThatIsNotAnObject) {
  std::string msg = ErrorOf(Edit("target: box", "target: sideboard"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:19:9: "));
  EXPECT_THAT(msg, HasSubstr("target 'sideboard' is not one of the objects (box)"));
}

TEST(SceneLoader, DuplicateNamesAndKeys) {
  std::string msg = ErrorOf(Edit("{name: jar,", "{name: ball,"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:8:12: "));
  EXPECT_THAT(msg, HasSubstr("duplicate name 'ball'"));
  msg = ErrorOf(Edit("{name: l2,", "{name: l1,"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:18:18: "));
  EXPECT_THAT(msg, HasSubstr("duplicate grasp name 'l1'"));
  msg = ErrorOf(Edit("target: box", "target: box\ntarget: box"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:20:1: "));
  EXPECT_THAT(msg, HasSubstr("duplicate key 'target'"));
}

TEST(SceneLoader, YamlSyntaxErrorHasPosition) {
  const std::string msg = ErrorOf(Edit("start: {hip_yaw: 0.25, elbow_left: -0.5}",
                                       "start: {hip_yaw: 0.25, elbow_left: [-0.5}"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:4:"));
  EXPECT_THAT(msg, HasSubstr("YAML syntax error"));
}

TEST(SceneLoader, StartValueMustBeANumber) {
  const std::string msg = ErrorOf(Edit("elbow_left: -0.5", "elbow_left: bent"));
  EXPECT_THAT(msg, StartsWith("/scenes/test.yaml:4:36: "));
  EXPECT_THAT(msg, HasSubstr("start value of 'elbow_left' must be a number"));
}

TEST(SceneLoader, UnreadableFile) {
  try {
    LoadScene("/nonexistent/scene.yaml");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("/nonexistent/scene.yaml: cannot read"));
  }
}

TEST(SceneLoader, GraspForAnUnknownEndEffector) {
  const Scene s = ParseScene(kValid, "/scenes/test.yaml");
  const std::vector<std::string> both = {"left", "right"};
  EXPECT_NO_THROW(ValidateEndEffectors(s, both));
  const std::vector<std::string> right_only = {"right"};
  try {
    ValidateEndEffectors(s, right_only);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("/scenes/test.yaml:16:7: "));
    EXPECT_THAT(e.what(), HasSubstr("end effector 'left', which the robot does not have (right)"));
  }
}

TEST(SceneLoader, StartJointTheRobotDoesNotHave) {
  const Scene s = ParseScene(kValid, "/scenes/test.yaml");
  const std::vector<std::string> joints = {"hip_yaw", "elbow_left"};
  EXPECT_NO_THROW(ValidateJoints(s, joints));
  const std::vector<std::string> fewer = {"hip_yaw"};
  try {
    ValidateJoints(s, fewer);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("/scenes/test.yaml:4:24: "));
    EXPECT_THAT(e.what(), HasSubstr("'elbow_left'"));
  }
}

}  // namespace
}  // namespace ambidex::scene
