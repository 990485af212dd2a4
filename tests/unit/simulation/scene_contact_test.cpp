// Scene bodies: a touch loads the wrist sensor; a grasped object hangs on the hand and moves with
// it; with push_objects a free object slides once the push exceeds its friction (the contact
// model of scene_contact.hpp).
#include "components/simulation/scene_contact.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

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

// A 5 cm robot sphere and a 0.5 kg graspable 10 cm cube resting at the origin.
class ObjectPushTest : public ::testing::Test {
 protected:
  void Configure(bool push, bool graspable = true) {
    RobotShape sphere;
    sphere.body = 0;
    sphere.shape.shape = geometry::Shape::Sphere(0.05);
    contact_.Configure({sphere}, kStiffness, ObjectPush{push, 0.5, {0.0, 0.0, -9.81}});
    contact_.AddBody(Box("cube", {0.1, 0.1, 0.1}, {0, 0, 0}, graspable, 0.5));
  }
  /// Places the sphere at x (its surface reaches x + 0.05), advances, returns the force on it.
  Eigen::Vector3d TouchAt(const Eigen::Vector3d& centre) {
    poses_[0].pose.translation() = centre;
    moved_ = contact_.Advance(poses_);
    contact_.Compute(poses_, forces_);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const ContactForce& f : forces_)
      sum += f.force_world;
    return sum;
  }
  Eigen::Vector3d Cube() const { return contact_.Pose(0, poses_).translation(); }

  static constexpr double kStiffness = 2e4;
  static constexpr double kFriction = 0.5 * 0.5 * 9.81;  // mu m g = 2.45 N
  static constexpr double kDepthTolerance = 1e-6;        // libccd MPR's tolerance [m]
  SceneContact contact_;
  std::vector<BodyPose> poses_ = std::vector<BodyPose>(1);
  std::vector<ContactForce> forces_;
  double moved_ = 0.0;
};

TEST_F(ObjectPushTest, WithoutPushingAnObjectIsFixedAndPushesBackWithTheFullPenalty) {
  Configure(false);
  // The sphere 1 cm into the cube's -x face (at x = -0.05).
  const Eigen::Vector3d f = TouchAt({-0.09, 0.0, 0.0});
  EXPECT_EQ(moved_, 0.0);
  EXPECT_LT((f - Eigen::Vector3d(-kStiffness * 0.01, 0, 0)).norm(), kDepthTolerance * kStiffness)
      << f.transpose();
  EXPECT_EQ(Cube(), Eigen::Vector3d::Zero());
}

TEST_F(ObjectPushTest, APushBeyondFrictionSlidesTheObjectAndTheRobotFeelsOnlyFriction) {
  Configure(true);
  // Below friction (0.05 mm deep: 1 N < 2.45 N) nothing moves: the robot feels the penalty.
  Eigen::Vector3d f = TouchAt({-0.09995, 0.0, 0.0});
  EXPECT_EQ(moved_, 0.0);
  EXPECT_NEAR(f.x(), -1.0, kDepthTolerance * kStiffness);
  // 1 cm deep: the cube slides along +x until the push is mu m g.
  f = TouchAt({-0.09, 0.0, 0.0});
  EXPECT_NEAR(moved_, 0.01 - kFriction / kStiffness, kDepthTolerance);
  EXPECT_NEAR(Cube().x(), 0.01 - kFriction / kStiffness, kDepthTolerance);
  EXPECT_NEAR(Cube().y(), 0.0, kDepthTolerance);
  EXPECT_NEAR(Cube().z(), 0.0, 1e-12) << "it slides on its support, never up or down";
  EXPECT_NEAR(f.norm(), kFriction, kDepthTolerance * kStiffness) << f.transpose();
  EXPECT_LT(f.x(), 0.0) << "the cube pushes the robot back";
  // The robot sweeps on over 10 cm in 0.25 mm steps (a 1 kHz tick at 0.25 m/s): the cube keeps
  // ahead of it and the force never exceeds friction.
  double worst = 0.0;
  for (int i = 1; i <= 400; ++i)
    worst = std::max(worst, TouchAt({-0.09 + 2.5e-4 * i, 0, 0}).norm());
  EXPECT_LT(worst, kFriction + kDepthTolerance * kStiffness);
  EXPECT_NEAR(Cube().x(), 0.11 - kFriction / kStiffness, 1e-5);
  // Backing off leaves it where it is.
  EXPECT_EQ(TouchAt({-0.5, 0, 0}), Eigen::Vector3d::Zero());
  EXPECT_NEAR(Cube().x(), 0.11 - kFriction / kStiffness, 1e-5);
}

TEST_F(ObjectPushTest, PressingDownOnAnObjectDoesNotSlideIt) {
  Configure(true);
  const Eigen::Vector3d f = TouchAt({0.0, 0.0, 0.09});  // 1 cm into the top face
  EXPECT_EQ(moved_, 0.0) << "the support carries a vertical push";
  EXPECT_LT((f - Eigen::Vector3d(0, 0, kStiffness * 0.01)).norm(), kDepthTolerance * kStiffness)
      << f.transpose();
}

TEST_F(ObjectPushTest, ObstaclesNeverMove) {
  Configure(true, /*graspable=*/false);
  const Eigen::Vector3d f = TouchAt({-0.09, 0.0, 0.0});
  EXPECT_EQ(moved_, 0.0);
  EXPECT_NEAR(f.x(), -kStiffness * 0.01, kDepthTolerance * kStiffness);
}

// The simulated arm sweeps its hand into a light free box: with push_objects the box is pushed
// away and the wrist reads a few newtons (friction); without, the fixed box resists with the
// full penalty force up to the servo's torque limits (what the reactive layer calls a collision).
TEST_F(SceneContactTest, APushedObjectMovesAndLoadsTheWristOnlyWithItsFriction) {
  double peak[2] = {0.0, 0.0};
  double shift[2] = {0.0, 0.0};
  for (const bool push : {false, true}) {
    SimulatorParams params;
    params.push_objects = push;
    params.ft_force_noise_std = 0.0;
    params.ft_torque_noise_std = 0.0;
    Simulator sim(arm_, params);
    const Eigen::Vector3d tcp = sim.TrueLinkPose("tcp_left").translation();
    const Eigen::Vector3d at = tcp + Eigen::Vector3d(0, -0.1, 0);
    sim.AddSceneBody(Box("box", {0.05, 0.05, 0.05}, at, true, 0.2));
    sim.Step(0.01);
    ASSERT_EQ(sim.contact_force(), 0.0) << "not touching yet";
    for (int i = 0; i < 60; ++i) {
      sim.CommandJointVelocities(Eigen::Vector3d(-0.3, 0.0, 0.0));  // the hand sweeps to -y
      sim.Step(0.01);
      peak[push] = std::max(peak[push], sim.contact_force());
    }
    shift[push] = (sim.SceneBodyPose("box").translation() - at).norm();
  }
  const double friction = 0.5 * 0.2 * 9.81;
  std::printf(
      "fixed box: peak contact %.1f N; pushed box: peak %.2f N (friction %.2f N), moved "
      "%.1f mm\n",
      peak[false], peak[true], friction, 1e3 * shift[true]);
  EXPECT_EQ(shift[false], 0.0);
  EXPECT_GT(peak[false], 10.0 * friction) << "a fixed box resists";
  EXPECT_GT(shift[true], 0.02) << "the box was pushed";
  EXPECT_GT(peak[true], 0.0);
  EXPECT_LT(peak[true], 2.0 * friction) << "the touch costs about its friction";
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
