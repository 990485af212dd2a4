// The robot's sensors: encoders (offset, noise, quantisation; truth kept apart) and the wrist
// F/T sensor (the hand's weight at rest, an applied force, noise).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "components/simulation/encoder_model.hpp"
#include "components/simulation/simulator.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/simulation/test_urdf.hpp"

namespace ambidex::simulation {
namespace {

constexpr double kG = 9.81;

class SensorsTest : public ::testing::Test {
 protected:
  std::string arm_ = testing::WriteTemp("arm.urdf", testing::ArmUrdf());
  std::string tree_ = testing::WriteTemp("tree.urdf", testing::TreeUrdf());
};

TEST_F(SensorsTest, EncoderOffsetsAppearInThePublishedStateAndNotInTheTruth) {
  SimulatorParams params;
  params.encoder_offset_std = 0.01;
  params.encoder_noise_std = 0.0;
  params.encoder_quantum = 0.0;
  Simulator sim(tree_, params);
  Eigen::VectorXd q(7);
  q << 0.1, -0.2, -0.3, 0.4, 0.5, -0.6, 0.7;
  sim.SetJointPositions(q);
  sim.CommandJointVelocities(Eigen::VectorXd::Zero(7));
  sim.Step(0.01);
  ASSERT_EQ(sim.joint_state().seq, 1u) << "one sample per 10 ms at 100 Hz";
  EXPECT_EQ(sim.true_joint_state().position, q) << "the truth has no offset";
  const Eigen::VectorXd& offsets = sim.encoder_offsets();
  EXPECT_LT((sim.joint_state().position - q - offsets).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(offsets.cwiseAbs().minCoeff(), 1e-6) << "every joint has its own calibration error";
  EXPECT_GT(offsets.cwiseAbs().maxCoeff(), 0.002);
  EXPECT_LT(offsets.cwiseAbs().maxCoeff(), 0.05);
  // A different seed, a different calibration.
  params.seed = 2;
  EXPECT_GT((Simulator(tree_, params).encoder_offsets() - offsets).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(SensorsTest, ExplicitEncoderOffsetReplacesTheDrawnOffsetOfItsJointOnly) {
  SimulatorParams params;
  params.encoder_offset_std = 0.01;
  params.encoder_noise_std = 0.0;
  params.encoder_quantum = 0.0;
  const Eigen::VectorXd drawn = Simulator(tree_, params).encoder_offsets();
  Simulator probe(tree_, params);
  ASSERT_GE(probe.num_joints(), 3u);
  const std::string joint = probe.joint_names()[2];
  params.encoder_offsets = {{joint, 0.02}};
  Simulator sim(tree_, params);
  Eigen::VectorXd expected = drawn;
  expected[2] = 0.02;
  EXPECT_EQ(sim.encoder_offsets(), expected) << "the other joints keep the seed's offsets";
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints()));
  q[2] = 0.3;
  sim.SetJointPositions(q);
  sim.CommandJointVelocities(Eigen::VectorXd::Zero(q.size()));
  sim.Step(0.01);
  EXPECT_NEAR(sim.joint_state().position[2], 0.32, 1e-12) << "published: truth + offset";
  EXPECT_EQ(sim.true_joint_state().position[2], 0.3) << "the truth has no offset";
  // Without the random draw, only the explicit offset remains.
  params.encoder_offset_std = 0.0;
  Simulator exact(tree_, params);
  EXPECT_EQ(exact.encoder_offsets()[2], 0.02);
  EXPECT_EQ(exact.encoder_offsets().cwiseAbs().sum(), 0.02);
}

TEST_F(SensorsTest, EncoderOffsetOfAnUnknownJointIsAnErrorNamingTheField) {
  SimulatorParams params;
  params.encoder_offsets = {{"elbow_rihgt", 0.02}};
  try {
    Simulator sim(tree_, params);
    FAIL() << "an unknown joint was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("encoder_offsets"), std::string::npos) << what;
    EXPECT_NE(what.find("elbow_rihgt"), std::string::npos) << what;
    EXPECT_NE(what.find("elbow_left"), std::string::npos) << "lists the joints: " << what;
  }
  params.encoder_offsets = {{"elbow_left", std::nan("")}};
  EXPECT_THROW(params.Validate(), InputError);
}

TEST(ParseEncoderOffsetsTest, ReadsJointEqualsOffsetAndNamesTheBadEntry) {
  const auto offsets = ParseEncoderOffsets({"elbow_right=0.02", "wrist_1_left=-1.5e-3"});
  ASSERT_EQ(offsets.size(), 2u);
  EXPECT_DOUBLE_EQ(offsets.at("elbow_right"), 0.02);
  EXPECT_DOUBLE_EQ(offsets.at("wrist_1_left"), -1.5e-3);
  EXPECT_TRUE(ParseEncoderOffsets({}).empty());
  auto message = [](const std::vector<std::string>& entries) {
    try {
      ParseEncoderOffsets(entries, "encoder_offsets");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const auto& [entries, expected] :
       std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"elbow_right:0.02"}, "encoder_offsets[0]: 'elbow_right:0.02' is not JOINT=OFFSET"},
           {{"elbow_right=0.02", "=0.1"}, "encoder_offsets[1]: '=0.1' is not JOINT=OFFSET"},
           {{"elbow_right="}, "encoder_offsets[0]: 'elbow_right=' is not JOINT=OFFSET"},
           {{"elbow_right=0.02rad"}, "offset '0.02rad' of joint 'elbow_right' is not a finite"},
           {{"elbow_right=nan"}, "is not a finite number"},
           {{"a=1", "a=2"}, "encoder_offsets[1]: joint 'a' is given twice"}}) {
    EXPECT_NE(message(entries).find(expected), std::string::npos) << message(entries);
  }
}

TEST_F(SensorsTest, EncoderNoiseIsCentredOnTheOffsetAndQuantised) {
  EncoderModelParams params;
  params.offset_std = 0.005;
  params.noise_std = 0.001;
  params.quantum = 1e-4;
  params.seed = 3;
  EncoderModel encoder(2, params);
  const Eigen::VectorXd truth = Eigen::Vector2d(0.3, -1.2);
  Eigen::VectorXd reading(2), sum = Eigen::VectorXd::Zero(2), sum_sq = Eigen::VectorXd::Zero(2);
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    encoder.Read(truth, reading);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(reading[j] / 1e-4, std::round(reading[j] / 1e-4), 1e-6) << "quantised";
    }
    const Eigen::VectorXd e = reading - truth - encoder.offsets();
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  const Eigen::VectorXd mean = sum / n;
  const Eigen::VectorXd std = (sum_sq / n - mean.cwiseProduct(mean)).cwiseSqrt();
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_NEAR(std[0], 0.001, 1e-4);
  EXPECT_NEAR(std[1], 0.001, 1e-4);
}

/// Expected sensor load of a 1 kg hand (0.8 kg box centred 5 cm ahead, 0.2 kg finger centred at
/// (0.125, 0, 0.02)) in the sensor (hand) frame, plus a force f_world at tcp (0.12, 0, 0).
void ExpectWrench(const Wrench& w, const Eigen::Isometry3d& X_WS, const Eigen::Vector3d& f_world,
                  double tol) {
  const Eigen::Matrix3d R_SW = X_WS.linear().transpose();
  const Eigen::Vector3d weight = R_SW * Eigen::Vector3d(0, 0, -1.0 * kG);
  const Eigen::Vector3d com(0.065, 0.0, 0.004);
  const Eigen::Vector3d f = R_SW * f_world;
  EXPECT_LT((w.force - (weight + f)).norm(), tol) << w.force.transpose();
  const Eigen::Vector3d torque = com.cross(weight) + Eigen::Vector3d(0.12, 0, 0).cross(f);
  EXPECT_LT((w.torque - torque).norm(), tol)
      << w.torque.transpose() << " vs " << torque.transpose();
}

TEST_F(SensorsTest, WrenchReadsTheHandWeightAtRest) {
  Simulator sim(arm_);
  Eigen::VectorXd q(3);
  q << 0.4, -0.7, 0.5;
  sim.SetJointPositions(q);
  sim.CommandJointVelocities(Eigen::VectorXd::Zero(3));
  sim.Step(0.02);
  const std::size_t left = sim.FtSensorIndex("left");
  const Eigen::Isometry3d X_WS = sim.TrueLinkPose(sim.ft_sensor_link(left));
  ExpectWrench(sim.TrueWrench(left), X_WS, Eigen::Vector3d::Zero(), 1e-9);
  ExpectWrench(sim.wrench(left), X_WS, Eigen::Vector3d::Zero(),
               0.5);  // 5 sigma of the default noise
  EXPECT_EQ(sim.wrench(left).seq, 2u);
  EXPECT_NEAR(sim.TrueWrench(left).force.norm(), sim.SubtreeMass("hand_left") * kG, 1e-9);
}

TEST_F(SensorsTest, WrenchReadsAKnownAppliedForceForItsDuration) {
  Simulator sim(arm_);
  sim.CommandJointVelocities(Eigen::VectorXd::Zero(3));
  const Eigen::Vector3d push(3.0, -2.0, 5.0);
  sim.ApplyExternalForce({"tcp_left", push, Eigen::Vector3d::Zero(), 0.1, 0.2});
  const Eigen::Isometry3d X_WS = sim.TrueLinkPose("hand_left");
  sim.Step(0.05);
  ExpectWrench(sim.TrueWrench(0), X_WS, Eigen::Vector3d::Zero(), 1e-9);
  sim.Step(0.1);  // t = 0.15: pushing
  ExpectWrench(sim.TrueWrench(0), X_WS, push, 1e-9);
  ExpectWrench(sim.wrench(0), X_WS, push, 0.5);
  EXPECT_EQ(sim.true_joint_state().position, Eigen::VectorXd::Zero(3))
      << "the stiff servo holds the pose";
  sim.Step(0.2);  // t = 0.35: over
  ExpectWrench(sim.TrueWrench(0), X_WS, Eigen::Vector3d::Zero(), 1e-9);
}

TEST_F(SensorsTest, WrenchIncludesTheInertialLoadOfTheServoMotion) {
  // Shoulder (vertical axis) from rest to 1 rad/s at the 10 rad/s^2 acceleration limit: the hand
  // (1 kg) sees m (alpha x r + omega x (omega x r)), r from the axis to its centre of mass.
  Simulator sim(arm_);
  sim.Step(0.01);
  const Eigen::Vector3d rest = sim.TrueWrench(0).force;
  auto radius = [&] {
    const Eigen::Vector3d com = sim.TrueLinkPose("hand_left") * Eigen::Vector3d(0.065, 0.0, 0.004);
    return std::hypot(com.x(), com.y());  // the shoulder axis is the world z axis
  };
  sim.CommandJointVelocities(Eigen::Vector3d(1.0, 0.0, 0.0));
  sim.Step(0.04);  // ramping
  double omega = sim.true_joint_state().velocity[0];
  ASSERT_NEAR(omega, 0.4, 1e-9);
  EXPECT_NEAR((sim.TrueWrench(0).force - rest).norm(),
              1.0 * radius() * std::hypot(10.0, omega * omega), 1e-6);
  for (int i = 0; i < 20; ++i) {
    sim.CommandJointVelocities(Eigen::Vector3d(1.0, 0.0, 0.0));
    sim.Step(0.01);
  }
  omega = sim.true_joint_state().velocity[0];
  ASSERT_NEAR(omega, 1.0, 1e-9);  // constant speed: only the centripetal part is left
  EXPECT_NEAR((sim.TrueWrench(0).force - rest).norm(), 1.0 * radius() * omega * omega, 1e-6);
}

TEST_F(SensorsTest, WrenchOnTheForearmDoesNotReachTheWristSensor) {
  Simulator sim(arm_);
  sim.ApplyExternalForce({"forearm_left", {0, 0, -50.0}, {0.1, 0, 0}, 0.0, 1.0});
  sim.Step(0.02);
  ExpectWrench(sim.TrueWrench(0), sim.TrueLinkPose("hand_left"), Eigen::Vector3d::Zero(), 1e-9);
  EXPECT_GT(std::abs(sim.true_joint_state().effort[1]), 50.0 * 0.1) << "the elbow carries it";
}

TEST_F(SensorsTest, BothWristsOfATreeReadTheirHands) {
  Simulator sim(tree_);
  Eigen::VectorXd q(7);
  q << 0.5, 0.3, -0.4, 0.2, -0.3, -1.0, -0.6;
  sim.SetJointPositions(q);
  sim.Step(0.01);
  for (const char* side : {"left", "right"}) {
    const std::size_t i = sim.FtSensorIndex(side);
    ExpectWrench(sim.TrueWrench(i), sim.TrueLinkPose(std::string("hand_") + side),
                 Eigen::Vector3d::Zero(), 1e-9);
  }
}

TEST_F(SensorsTest, SensorOnAFixedJointIsAWeld) {
  SimulatorParams params;
  params.ft_sensors = {{"finger", "finger_fixed_left"}};
  Simulator sim(arm_, params);
  sim.Step(0.01);
  ASSERT_EQ(sim.ft_sensor_link(0), "finger_left");
  const Eigen::Matrix3d R_SW = sim.TrueLinkPose("finger_left").linear().transpose();
  EXPECT_LT((sim.TrueWrench(0).force - R_SW * Eigen::Vector3d(0, 0, -0.2 * kG)).norm(), 1e-9);
  EXPECT_EQ(sim.num_joints(), 3u);
}

}  // namespace
}  // namespace ambidex::simulation
