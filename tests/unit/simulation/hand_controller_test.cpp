// HandController without DDS: closing time, grasp of the nearest object within reach, open
// releasing and cancelling, idempotent commands, unknown end effectors and bad specs.
#include "components/simulation/hand_controller.hpp"

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "tests/unit/simulation/test_urdf.hpp"

namespace ambidex::simulation {
namespace {

class HandControllerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sim_ = std::make_unique<Simulator>(testing::WriteTemp("arm.urdf", testing::ArmUrdf()));
    tcp_ = sim_->TrueLinkPose("tcp_left").translation();
    // A 4 cm cube 1 cm beyond the TCP (surface 1 cm away) and one 30 cm away.
    sim_->AddSceneBody(SceneBody{"near",
                                 {geometry::ShapeType::kBox, Eigen::Vector3d(0.04, 0.04, 0.04)},
                                 Translation(tcp_ + Eigen::Vector3d(0.03, 0, 0)),
                                 true,
                                 0.5});
    sim_->AddSceneBody(SceneBody{"far",
                                 {geometry::ShapeType::kBox, Eigen::Vector3d(0.04, 0.04, 0.04)},
                                 Translation(tcp_ + Eigen::Vector3d(0, 0, 0.3)),
                                 true,
                                 0.5});
  }
  static Eigen::Isometry3d Translation(const Eigen::Vector3d& p) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.translation() = p;
    return x;
  }
  HandController Make(double close_s, double max_distance = 0.05) {
    return HandController({{"left", "tcp_left"}}, HandParams{max_distance, close_s}, *sim_);
  }

  std::unique_ptr<Simulator> sim_;
  Eigen::Vector3d tcp_;
};

TEST_F(HandControllerTest, ClosesAfterTheClosingTimeAndHoldsTheNearestObject) {
  HandController hands = Make(0.2);
  ASSERT_EQ(hands.Command("left", HandAction::kClose, 4, 0.0, *sim_), HandCommandStatus::kAccepted);
  const HandStatus& h = hands.hands()[0];
  EXPECT_TRUE(h.closing);
  EXPECT_FALSE(h.closed);
  EXPECT_EQ(h.last_command_id, 4u);
  EXPECT_FALSE(hands.Update(0.1, *sim_));
  EXPECT_FALSE(h.closed);
  EXPECT_TRUE(hands.Update(0.2, *sim_));
  EXPECT_TRUE(h.closed);
  EXPECT_FALSE(h.closing);
  EXPECT_EQ(h.grasped_object, "near");
  EXPECT_FALSE(hands.Update(0.3, *sim_)) << "no change after the close completed";
  // Held: the object moves with the hand.
  Eigen::VectorXd v = Eigen::VectorXd::Zero(3);
  v[1] = -0.5;
  for (int i = 0; i < 30; ++i) {
    sim_->CommandJointVelocities(v);
    sim_->Step(0.01);
  }
  const Eigen::Vector3d moved = sim_->TrueLinkPose("tcp_left").translation();
  ASSERT_GT((moved - tcp_).norm(), 0.02);
  EXPECT_NEAR((sim_->SceneBodyPose("near").translation() - moved).norm(), 0.03, 1e-3);
}

TEST_F(HandControllerTest, CloseOutOfReachClosesOnNothing) {
  HandController hands = Make(0.0, 0.005);
  hands.Command("left", HandAction::kClose, 1, 0.0, *sim_);
  EXPECT_TRUE(hands.hands()[0].closed) << "close_s = 0 closes at once";
  EXPECT_EQ(hands.hands()[0].grasped_object, "");
}

TEST_F(HandControllerTest, OpenReleasesAndCancelsAClose) {
  HandController hands = Make(0.2);
  hands.Command("left", HandAction::kClose, 1, 0.0, *sim_);
  hands.Command("left", HandAction::kOpen, 2, 0.1, *sim_);
  EXPECT_FALSE(hands.Update(0.5, *sim_)) << "the cancelled close never completes";
  EXPECT_FALSE(hands.hands()[0].closed);
  EXPECT_EQ(hands.hands()[0].last_command_id, 2u);

  hands.Command("left", HandAction::kClose, 3, 1.0, *sim_);
  hands.Update(1.2, *sim_);
  ASSERT_EQ(hands.hands()[0].grasped_object, "near");
  // A second close while closed only records the id and keeps the object.
  hands.Command("left", HandAction::kClose, 4, 1.3, *sim_);
  EXPECT_EQ(hands.hands()[0].grasped_object, "near");
  EXPECT_EQ(hands.hands()[0].last_command_id, 4u);
  hands.Command("left", HandAction::kOpen, 5, 1.4, *sim_);
  EXPECT_FALSE(hands.hands()[0].closed);
  EXPECT_EQ(hands.hands()[0].grasped_object, "");
  EXPECT_EQ(sim_->Release("tcp_left"), "") << "the simulator no longer holds it";
}

TEST_F(HandControllerTest, UnknownEndEffectorChangesNothing) {
  HandController hands = Make(0.2);
  EXPECT_EQ(hands.Command("nose", HandAction::kClose, 9, 0.0, *sim_),
            HandCommandStatus::kUnknownEef);
  EXPECT_FALSE(hands.hands()[0].closing);
  EXPECT_EQ(hands.hands()[0].last_command_id, 0u);
  EXPECT_EQ(hands.Find("nose"), nullptr);
}

TEST_F(HandControllerTest, BadSpecsAndParamsThrowNamingTheField) {
  EXPECT_THROW(HandController({{"left", "no_link"}}, HandParams{}, *sim_), InputError);
  EXPECT_THROW(HandController({{"left", "tcp_left"}, {"left", "hand_left"}}, HandParams{}, *sim_),
               InputError);
  try {
    HandController({{"left", "tcp_left"}}, HandParams{0.05, -1.0}, *sim_);
    ADD_FAILURE() << "no error for a negative close_s";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("close_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ambidex::simulation

namespace ambidex::simulation {
namespace {

// The contact shape follows the hand state: an obstacle that only the closed shape reaches is
// touched once a close has completed (not while closing) and no longer after an open.
TEST(HandControllerContactTest, TheClosedShapeTouchesOnlyWhileTheHandIsClosed) {
  SimulatorParams p;
  Simulator probe(testing::WriteTemp("arm.urdf", testing::ArmUrdf()));
  const Eigen::Isometry3d hand = probe.TrueLinkPose("hand_left");
  const Eigen::Isometry3d tcp = probe.TrueLinkPose("tcp_left");
  // Open: a small sphere at the hand origin. Closed: a sphere at the TCP, 2 cm in radius.
  geometry::PlacedShape open{geometry::Shape::Sphere(0.005), Eigen::Isometry3d::Identity()};
  geometry::PlacedShape closed{geometry::Shape::Sphere(0.02), hand.inverse() * tcp};
  // The finger link's URDF box (at the TCP) is replaced by nothing.
  p.hand_contact = {HandContactSpec{"hand_left", {open}, {closed}},
                    HandContactSpec{"finger_left", {}, {}}};
  Simulator sim(testing::WriteTemp("arm.urdf", testing::ArmUrdf()), p);
  Eigen::Isometry3d at = tcp;
  at.translation() += tcp.linear() * Eigen::Vector3d(0.0, 0.0, 0.02);  // 5 mm into the sphere
  sim.AddSceneBody(SceneBody{"post", geometry::Shape::Box(0.01, 0.01, 0.01), at, false, 0.0});
  HandController hands({{"left", "tcp_left"}}, HandParams{0.05, 0.1}, sim);
  sim.Step(0.01);
  EXPECT_EQ(sim.contact_force(), 0.0) << "open";
  hands.Command("left", HandAction::kClose, 1, sim.time(), sim);
  sim.Step(0.05);
  hands.Update(sim.time(), sim);
  EXPECT_EQ(sim.contact_force(), 0.0) << "still closing";
  sim.Step(0.06);
  EXPECT_TRUE(hands.Update(sim.time(), sim));
  EXPECT_TRUE(sim.HandClosed("tcp_left"));
  sim.Step(0.01);
  EXPECT_GT(sim.contact_force(), 10.0) << "closed";
  hands.Command("left", HandAction::kOpen, 2, sim.time(), sim);
  EXPECT_FALSE(sim.HandClosed("tcp_left"));
  sim.Step(0.3);
  EXPECT_EQ(sim.contact_force(), 0.0) << "open again";
}

}  // namespace
}  // namespace ambidex::simulation
