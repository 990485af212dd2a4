// The simulator on the project's ARMAR-III URDF (skipped until robots/armar3/armar3.urdf exists).
#include <gtest/gtest.h>

#include <filesystem>

#include "components/simulation/simulator.hpp"

namespace ambidex::simulation {
namespace {

const std::string kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";

class Armar3SimulationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kUrdf)) << kUrdf << " does not exist";
  }
};

TEST_F(Armar3SimulationTest, HasTheDesignJointsAndBothWristSensors) {
  Simulator sim(kUrdf);
  for (const char* joint : {"hip_pitch", "hip_roll", "hip_yaw", "neck_1_pitch", "neck_2_roll",
                            "neck_3_yaw", "head_tilt", "cameras", "eye_left", "eye_right"}) {
    EXPECT_NO_THROW(sim.JointIndex(joint)) << joint;
  }
  for (const char* side : {"left", "right"}) {
    for (const char* j : {"shoulder_1_", "shoulder_2_", "upperarm_", "elbow_", "underarm_",
                          "wrist_1_", "wrist_2_"}) {
      EXPECT_NO_THROW(sim.JointIndex(std::string(j) + side)) << j << side;
    }
    EXPECT_NO_THROW(sim.FtSensorIndex(side));
  }
  // The TCPs at q = 0 (data README), as the simulator places them.
  EXPECT_LT(
      (sim.TrueLinkPose("tcp_left").translation() - Eigen::Vector3d(0.513, 0.31948, 1.0775)).norm(),
      1e-3);
  EXPECT_LT((sim.TrueLinkPose("tcp_right").translation() - Eigen::Vector3d(0.513, -0.31948, 1.0775))
                .norm(),
            1e-3);
}

TEST_F(Armar3SimulationTest, FollowsVelocityWithinLimitsAndHoldsUnderGravity) {
  Simulator sim(kUrdf);
  const auto n = static_cast<Eigen::Index>(sim.num_joints());
  Eigen::VectorXd command(n);
  for (Eigen::Index j = 0; j < n; ++j)
    command[j] = (j % 2 == 0 ? 0.1 : -0.1) * (1 + j % 3);
  Eigen::VectorXd q_mid;
  for (int tick = 0; tick < 600; ++tick) {
    if (tick % 10 == 0) sim.CommandJointVelocities(command);
    sim.Step(0.001);
    const JointState& t = sim.true_joint_state();
    for (Eigen::Index j = 0; j < n; ++j) {
      ASSERT_GE(t.position[j], sim.lower_limits()[j]);
      ASSERT_LE(t.position[j], sim.upper_limits()[j]);
      ASSERT_LE(std::abs(t.velocity[j]), sim.velocity_limits()[j] + 1e-12);
    }
    if (tick == 299) q_mid = t.position;
  }
  const Eigen::VectorXd rate = (sim.true_joint_state().position - q_mid) / 0.3;
  for (Eigen::Index j = 0; j < n; ++j) {
    // Joints that reached a limit stop; the others track the command within 1 %.
    const double q = sim.true_joint_state().position[j];
    if (q == sim.lower_limits()[j] || q == sim.upper_limits()[j]) continue;
    EXPECT_LT(std::abs(rate[j] - command[j]), 0.01 * std::abs(command[j]))
        << sim.joint_names()[static_cast<std::size_t>(j)];
  }
  const Eigen::VectorXd held = sim.true_joint_state().position;
  for (int tick = 0; tick < 1000; ++tick) {
    if (tick % 10 == 0) sim.CommandJointVelocities(Eigen::VectorXd::Zero(n));
    sim.Step(0.001);
  }
  const Eigen::VectorXd drift = sim.true_joint_state().position - held;
  // After the 10 rad/s^2 ramp-down (< 0.05 rad at 0.3 rad/s) the arm stays put.
  EXPECT_LT(drift.cwiseAbs().maxCoeff(), 0.01);
  const Eigen::VectorXd settled = sim.true_joint_state().position;
  sim.Step(0.5);
  EXPECT_EQ(sim.true_joint_state().position, settled);
}

TEST_F(Armar3SimulationTest, WristsReadTheirHandsWeight) {
  Simulator sim(kUrdf);
  sim.Step(0.01);
  for (const char* side : {"left", "right"}) {
    const std::size_t i = sim.FtSensorIndex(side);
    const double weight = sim.SubtreeMass(sim.ft_sensor_link(i)) * 9.81;
    EXPECT_GT(weight, 1.0) << side;
    const Eigen::Matrix3d R_SW = sim.TrueLinkPose(sim.ft_sensor_link(i)).linear().transpose();
    EXPECT_LT((sim.TrueWrench(i).force - R_SW * Eigen::Vector3d(0, 0, -weight)).norm(), 1e-6)
        << side;
  }
}

}  // namespace
}  // namespace ambidex::simulation
