// Scene bodies: a touch loads the wrist sensor; a grasped object hangs on the hand and moves with
// it.
#include "components/simulation/scene_contact.hpp"

#include <gtest/gtest.h>

#include "components/simulation/simulator.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/simulation/test_urdf.hpp"

namespace ambidex::simulation {
namespace {

class SceneContactTest : public ::testing::Test {
 protected:
  std::string arm_ = testing::WriteTemp("arm.urdf", testing::ArmUrdf());
};

SceneBody Box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& xyz,
              bool graspable = false, double mass = 0.5) {
  SceneBody b;
  b.name = name;
  b.shape = geometry::Shape::Box(size.x(), size.y(), size.z());
  b.pose.translation() = xyz;
  b.graspable = graspable;
  b.mass = mass;
  return b;
}

TEST(SceneContactPointDistance, MatchesTheShapes) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(SceneContact::PointDistance(geometry::Shape::Box(0.2, 0.4, 0.6), pose, {1.5, 0, 0}),
              0.4, 1e-12);
  EXPECT_NEAR(SceneContact::PointDistance(geometry::Shape::Box(0.2, 0.4, 0.6), pose, {1.0, 0, 0.2}),
              -0.1, 1e-12);
  EXPECT_NEAR(SceneContact::PointDistance(geometry::Shape::Sphere(0.1), pose, {1, 0.3, 0}), 0.2,
              1e-12);
  EXPECT_NEAR(SceneContact::PointDistance(geometry::Shape::Cylinder(0.1, 0.4), pose, {1, 0, 0.5}),
              0.3, 1e-12);
  EXPECT_NEAR(SceneContact::PointDistance(geometry::Shape::Capsule(0.1, 0.4), pose, {1, 0, 0.5}),
              0.2, 1e-12);
}

TEST(SceneContactForces, PushTheRobotShapeOutOfTheObstacle) {
  SceneContact contact;
  RobotShape sphere;
  sphere.body = 0;
  sphere.shape.shape = geometry::Shape::Sphere(0.05);
  contact.Configure({sphere}, 1000.0);
  contact.AddBody(Box("table", {1, 1, 0.1}, {0, 0, -0.05}));  // top face at z = 0
  std::vector<BodyPose> poses(1);
  std::vector<ContactForce> forces;
  poses[0].pose.translation() = Eigen::Vector3d(0.1, 0.0, 0.06);  // above: no contact
  contact.Compute(poses, forces);
  EXPECT_TRUE(forces.empty());
  poses[0].pose.translation() = Eigen::Vector3d(0.1, 0.0, 0.04);  // 1 cm deep
  contact.Compute(poses, forces);
  ASSERT_EQ(forces.size(), 1u);
  EXPECT_LT((forces[0].force_world - Eigen::Vector3d(0, 0, 10.0)).norm(), 1e-3)
      << forces[0].force_world.transpose();
  EXPECT_THROW(contact.AddBody(Box("table", {1, 1, 1}, {0, 0, 0})), InputError);
  EXPECT_THROW(contact.AddBody(Box("flat", {1, 0, 1}, {0, 0, 0})), InputError);
}

TEST_F(SceneContactTest, ATouchShowsUpInTheWrench) {
  Simulator sim(arm_);
  sim.Step(0.01);
  const Eigen::Vector3d rest = sim.TrueWrench(0).force;
  // A wall just beside the hand; the arm swings into it about the shoulder.
  const Eigen::Vector3d tcp = sim.TrueLinkPose("tcp_left").translation();
  sim.AddSceneBody(Box("wall", {0.1, 0.1, 1.0}, tcp + Eigen::Vector3d(0, -0.12, 0)));
  sim.Step(0.01);
  EXPECT_LT((sim.TrueWrench(0).force - rest).norm(), 1e-9) << "not touching yet";
  EXPECT_EQ(sim.contact_force(), 0.0);
  for (int i = 0; i < 200 && sim.contact_force() == 0.0; ++i) {
    sim.CommandJointVelocities(Eigen::Vector3d(-0.3, 0.0, 0.0));  // shoulder: the hand sweeps to -y
    sim.Step(0.01);
  }
  sim.CommandJointVelocities(Eigen::Vector3d::Zero());
  sim.Step(0.05);
  EXPECT_GT(sim.contact_force(), 0.0);
  EXPECT_GT((sim.TrueWrench(0).force - rest).norm(), 1.0);
}

TEST_F(SceneContactTest, GraspedObjectLoadsTheHandAndMovesWithIt) {
  Simulator sim(arm_);
  const Eigen::Vector3d tcp = sim.TrueLinkPose("tcp_left").translation();
  sim.AddSceneBody(Box("far_box", {0.05, 0.05, 0.05}, tcp + Eigen::Vector3d(0, 0.5, 0), true));
  // Just below the TCP, clear of the hand's shapes.
  const Eigen::Vector3d cup_at = tcp + Eigen::Vector3d(0.02, 0, -0.07);
  sim.AddSceneBody(Box("cup", {0.04, 0.04, 0.1}, cup_at, true, 0.3));
  sim.Step(0.01);
  const double rest = sim.TrueWrench(0).force.norm();
  EXPECT_EQ(sim.contact_force(), 0.0);
  EXPECT_EQ(sim.Grasp("tcp_left", 0.01), "") << "2 cm away";
  EXPECT_EQ(sim.Grasp("tcp_left", 0.03), "cup");
  EXPECT_EQ(sim.Grasp("tcp_left", 0.03), "") << "nothing else near";
  sim.Step(0.01);
  EXPECT_NEAR(sim.TrueWrench(0).force.norm(), rest + 0.3 * 9.81, 1e-6);
  EXPECT_EQ(sim.contact_force(), 0.0) << "a held object does not push its hand";
  const Eigen::Isometry3d X_hand_cup =
      sim.TrueLinkPose("hand_left").inverse() * sim.SceneBodyPose("cup");
  for (int i = 0; i < 50; ++i) {
    sim.CommandJointVelocities(Eigen::Vector3d(0.4, -0.3, 0.2));
    sim.Step(0.01);
  }
  const Eigen::Isometry3d moved =
      sim.TrueLinkPose("hand_left").inverse() * sim.SceneBodyPose("cup");
  EXPECT_LT((moved.matrix() - X_hand_cup.matrix()).norm(), 1e-9);
  EXPECT_GT((sim.SceneBodyPose("cup").translation() - cup_at).norm(), 0.05);
  const Eigen::Vector3d dropped_at = sim.SceneBodyPose("cup").translation();
  EXPECT_EQ(sim.Release("tcp_left"), "cup");
  sim.Step(0.3);  // the watchdog stops the arm: static again
  EXPECT_NEAR(sim.TrueWrench(0).force.norm(), rest, 1e-6);
  EXPECT_LT((sim.SceneBodyPose("cup").translation() - dropped_at).norm(), 1e-12);
}

}  // namespace
}  // namespace ambidex::simulation
