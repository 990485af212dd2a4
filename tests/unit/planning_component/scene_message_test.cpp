// The one mapping between scene::Scene and ambidex::msgs::Scene (scene_message.hpp): a scene
// survives the round trip, other objects travel as obstacles, the frame decides robot_pose, and
// a malformed message is rejected naming the field.
#include "framework/conversions/scene_message.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "framework/common/error.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::conversions {
namespace {

using namespace std::chrono_literals;

scene::Scene Kitchen() {
  return scene::LoadScene(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml");
}

double PoseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() + (a.linear() - b.linear()).norm();
}

/// Expects `fn` to throw an InputError whose message contains `field`.
template <class F>
void ExpectFieldError(F&& fn, const std::string& field) {
  try {
    fn();
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

class SceneMessageTest : public ::testing::Test {
 protected:
  SceneMessageTest() : base_(Kitchen()) {
    // A second, non-target object and a robot placed off the origin.
    scene::Object extra;
    extra.name = "ball";
    extra.shape.shape = geometry::Shape::Sphere(0.04);
    extra.shape.pose = Eigen::Translation3d(0.5, 0.3, 1.0) * Eigen::Isometry3d::Identity();
    base_.objects.insert(base_.objects.begin(), extra);
    base_.target_index = 1;
    base_.robot_pose = Eigen::Translation3d(0.1, 0.2, 0.0) *
                       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                       Eigen::Isometry3d::Identity();
    ToSceneMessage(base_, "base_link", 1500ms, *msg_);
  }
  scene::Scene base_;
  msgs::Sample<ambidex_msgs_Scene> msg_;
};

TEST_F(SceneMessageTest, RoundTripKeepsObstaclesTargetAndGrasps) {
  EXPECT_EQ(msgs::View(msg_->header.frame_id), "base_link");
  EXPECT_EQ(msgs::FromTime(msg_->header.stamp), std::chrono::nanoseconds(1500ms));
  const scene::Scene back = FromSceneMessage(*msg_, base_);
  // The robot side comes from the base scene; the frame is the robot's, so no robot_pose.
  EXPECT_EQ(back.robot, base_.robot);
  EXPECT_EQ(back.end_effectors, base_.end_effectors);
  EXPECT_EQ(back.start.size(), base_.start.size());
  EXPECT_LT(PoseError(back.robot_pose, Eigen::Isometry3d::Identity()), 1e-12);
  // Obstacles: the file's four, then the non-target object.
  ASSERT_EQ(back.obstacles.size(), base_.obstacles.size() + 1);
  for (std::size_t i = 0; i < base_.obstacles.size(); ++i) {
    EXPECT_EQ(back.obstacles[i].name, base_.obstacles[i].name);
    EXPECT_EQ(back.obstacles[i].shape.shape.type, base_.obstacles[i].shape.shape.type);
    EXPECT_EQ(back.obstacles[i].shape.shape.size, base_.obstacles[i].shape.shape.size);
    EXPECT_LT(PoseError(back.obstacles[i].shape.pose, base_.obstacles[i].shape.pose), 1e-12);
  }
  EXPECT_EQ(back.obstacles.back().name, "ball");
  EXPECT_EQ(back.obstacles.back().shape.shape.type, geometry::ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(back.obstacles.back().shape.shape.size.x(), 0.04);
  // The target with every grasp.
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.target_index, 0u);
  const scene::Object& t = back.target();
  const scene::Object& expected = base_.target();
  EXPECT_EQ(t.name, "mashed_potatoes");
  EXPECT_EQ(t.shape.shape.size, expected.shape.shape.size);
  EXPECT_LT(PoseError(t.shape.pose, expected.shape.pose), 1e-12);
  ASSERT_EQ(t.grasps.size(), expected.grasps.size());
  for (std::size_t s = 0; s < t.grasps.size(); ++s) {
    EXPECT_EQ(t.grasps[s].end_effector, expected.grasps[s].end_effector);
    ASSERT_EQ(t.grasps[s].grasps.size(), expected.grasps[s].grasps.size());
    for (std::size_t g = 0; g < t.grasps[s].grasps.size(); ++g) {
      EXPECT_EQ(t.grasps[s].grasps[g].name, expected.grasps[s].grasps[g].name);
      EXPECT_LT(PoseError(t.grasps[s].grasps[g].tcp_in_object,
                          expected.grasps[s].grasps[g].tcp_in_object),
                1e-9);
    }
  }
}

TEST_F(SceneMessageTest, WorldFrameKeepsTheBaseRobotPose) {
  msgs::SetString(msg_->header.frame_id, "world");
  const scene::Scene back = FromSceneMessage(*msg_, base_);
  EXPECT_LT(PoseError(back.robot_pose, base_.robot_pose), 1e-12);
}

TEST_F(SceneMessageTest, ReusedMessageShrinksAndGrows) {
  scene::Scene small = base_;
  small.obstacles.resize(1);
  small.objects.erase(small.objects.begin());
  small.target_index = 0;
  ToSceneMessage(small, "base_link", 0ns, *msg_);
  EXPECT_EQ(FromSceneMessage(*msg_, base_).obstacles.size(), 1u);
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  EXPECT_EQ(FromSceneMessage(*msg_, base_).obstacles.size(), 5u);
}

TEST_F(SceneMessageTest, MalformedMessagesAreRejectedNamingTheField) {
  const auto from = [this] { FromSceneMessage(*msg_, base_); };
  msg_->obstacles._buffer[2].pose.position[1] = std::numeric_limits<double>::quiet_NaN();
  ExpectFieldError(from, "obstacles[2].pose.position");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msg_->target.pose.orientation[3] = 2.0;
  ExpectFieldError(from, "target.pose.orientation");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msgs::Assign(msg_->target.shape.dimensions, std::vector<double>{0.1, 0.2});
  ExpectFieldError(from, "target.shape.dimensions");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msg_->obstacles._buffer[0].shape.dimensions._buffer[0] = -1.0;
  ExpectFieldError(from, "obstacles[0].shape.dimensions");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msgs::SetString(msg_->obstacles._buffer[1].name, "sideboard");
  ExpectFieldError(from, "obstacles[1].name");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msgs::SetString(msg_->target.name, "");
  ExpectFieldError(from, "target.name");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msgs::SetString(msg_->grasps._buffer[1].grasps._buffer[3].name, "r_side_30");
  ExpectFieldError(from, "grasps[1].grasps[3].name");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  msgs::SetString(msg_->grasps._buffer[1].eef, "left");
  ExpectFieldError(from, "grasps[1].eef");
  ToSceneMessage(base_, "base_link", 0ns, *msg_);
  const std::int32_t unknown_kind = 17;  // as the wire's int32 would bring it
  std::memcpy(&msg_->obstacles._buffer[0].shape.kind, &unknown_kind, sizeof(unknown_kind));
  ExpectFieldError(from, "obstacles[0].shape.kind");
  // A scene without objects has no target to send.
  scene::Scene none = base_;
  none.objects.clear();
  EXPECT_THROW(ToSceneMessage(none, "base_link", 0ns, *msg_), InputError);
}

}  // namespace
}  // namespace ambidex::conversions
