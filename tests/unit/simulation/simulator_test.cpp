// Servo, limits, watchdog, lag/drop, determinism and input errors of the Simulator, on small
// URDFs written by the test (the ARMAR-III model has its own test file).
#include "components/simulation/simulator.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "framework/common/error.hpp"
#include "tests/unit/simulation/test_urdf.hpp"
#include "tests/unit/simulation/within_limits.hpp"

namespace ambidex::simulation {
namespace {

using testing::ArmUrdf;
using testing::TreeUrdf;
using testing::WithinLimits;
using testing::WriteTemp;

class SimulatorTest : public ::testing::Test {
 protected:
  std::string arm_ = WriteTemp("arm.urdf", ArmUrdf());
  std::string tree_ = WriteTemp("tree.urdf", TreeUrdf());
};

TEST_F(SimulatorTest, BuildsJointsAndSensorsFromTheUrdf) {
  Simulator arm(arm_);
  EXPECT_EQ(arm.joint_names(),
            (std::vector<std::string>{"shoulder_left", "elbow_left", "wrist_2_left"}));
  ASSERT_EQ(arm.ft_sensor_names(), std::vector<std::string>{"left"});
  EXPECT_EQ(arm.ft_sensor_link(0), "hand_left");
  EXPECT_DOUBLE_EQ(arm.lower_limits()[1], -2.0);
  EXPECT_DOUBLE_EQ(arm.upper_limits()[1], 0.5);
  EXPECT_DOUBLE_EQ(arm.velocity_limits()[0], 1.0);
  EXPECT_NEAR(arm.SubtreeMass("hand_left"), 1.0, 1e-9);
  EXPECT_NEAR(arm.SubtreeMass("base_link"), 5.0 + 2.0 + 1.2 + 1.0, 1e-9);

  Simulator tree(tree_);
  EXPECT_EQ(tree.num_joints(), 7u);
  EXPECT_EQ(tree.ft_sensor_names(), (std::vector<std::string>{"left", "right"}));
}

TEST_F(SimulatorTest, ZeroConfigurationPlacesLinksLikeTheUrdf) {
  SimulatorParams params;
  params.robot_pose.translation() = Eigen::Vector3d(1.0, 2.0, 0.0);
  Simulator sim(arm_, params);
  // base 1 m pedestal, upper arm 0.3, forearm 0.25, hand turned 0.3 rad about z, tcp 0.12 ahead.
  const Eigen::Vector3d expected =
      Eigen::Vector3d(1.55, 2.0, 1.0) + 0.12 * Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0);
  EXPECT_LT((sim.TrueLinkPose("tcp_left").translation() - expected).norm(), 1e-9);
  // Elbow -90 deg about y: the forearm points up.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  q[1] = -M_PI / 2;
  sim.SetJointPositions(q);
  EXPECT_LT((sim.TrueLinkPose("hand_left").translation() - Eigen::Vector3d(1.3, 2.0, 1.25)).norm(),
            1e-9);
}

TEST_F(SimulatorTest, FollowsConstantVelocityCommandWithinOnePercent) {
  Simulator sim(tree_);
  Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
  command << 0.2, 0.3, -0.25, 0.4, -0.3, 0.5, -0.35;
  double q_half = 0.0;
  Eigen::VectorXd q_start;
  for (int tick = 0; tick < 1000; ++tick) {
    if (tick % 10 == 0) sim.CommandJointVelocities(command);  // a 100 Hz command stream
    sim.Step(0.001);
    ASSERT_TRUE(WithinLimits(sim));
    if (tick == 499) {
      q_start = sim.true_joint_state().position;
      q_half = sim.time();
    }
  }
  const Eigen::VectorXd rate = (sim.true_joint_state().position - q_start) / (sim.time() - q_half);
  for (Eigen::Index j = 0; j < 7; ++j) {
    EXPECT_LT(std::abs(rate[j] - command[j]), 0.01 * std::abs(command[j])) << sim.joint_names()[j];
    EXPECT_LT(std::abs(sim.true_joint_state().velocity[j] - command[j]),
              0.01 * std::abs(command[j]));
  }
  // The robot's own view agrees up to its encoder offsets and noise.
  const Eigen::VectorXd seen = sim.joint_state().position - sim.encoder_offsets();
  EXPECT_LT((seen - sim.true_joint_state().position).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(SimulatorTest, NeverExceedsJointOrVelocityLimits) {
  for (const double sign : {1.0, -1.0}) {
    Simulator sim(arm_);
    const Eigen::VectorXd command =
        Eigen::VectorXd::Constant(3, 5.0 * sign);  // 5x the velocity limit
    bool saturated = false;
    for (int tick = 0; tick < 4000; ++tick) {
      if (tick % 10 == 0) sim.CommandJointVelocities(command);
      sim.Step(0.001);
      ASSERT_TRUE(WithinLimits(sim));
      saturated |= std::abs(sim.true_joint_state().velocity[0]) > 0.999;
    }
    EXPECT_TRUE(saturated) << "the servo reaches the velocity limit";
    const Eigen::VectorXd& limit = sign > 0 ? sim.upper_limits() : sim.lower_limits();
    EXPECT_LT((sim.true_joint_state().position - limit).cwiseAbs().maxCoeff(), 1e-9)
        << "rests on its limits";
    EXPECT_LT(sim.true_joint_state().velocity.cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST_F(SimulatorTest, HoldsPositionUnderGravityWithZeroCommand) {
  Simulator sim(tree_);
  Eigen::VectorXd q(7);
  q << 0.3, 0.5, -1.0, 0.4, -0.6, -0.8, 0.2;
  sim.SetJointPositions(q);
  for (int tick = 0; tick < 2000; ++tick) {
    if (tick % 10 == 0) sim.CommandJointVelocities(Eigen::VectorXd::Zero(7));
    sim.Step(0.001);
  }
  EXPECT_LT((sim.true_joint_state().position - q).cwiseAbs().maxCoeff(), 1e-12);
  // The servo carries the arm's weight: the shoulder pitch... here the elbow (y axis) works hard.
  EXPECT_GT(std::abs(sim.true_joint_state().effort[2]), 1.0);
}

TEST_F(SimulatorTest, WatchdogStopsTheArm) {
  SimulatorParams params;
  params.watchdog_s = 0.1;
  Simulator sim(arm_, params);
  EXPECT_TRUE(sim.watchdog_active()) << "no command yet";
  sim.CommandJointVelocities(Eigen::VectorXd::Constant(3, 0.5));
  sim.Step(0.05);
  EXPECT_FALSE(sim.watchdog_active());
  EXPECT_GT(sim.true_joint_state().velocity[0], 0.4);
  sim.Step(0.15);  // 0.2 s since the only command
  EXPECT_TRUE(sim.watchdog_active());
  const double stopped_at = sim.true_joint_state().position[0];
  EXPECT_EQ(sim.true_joint_state().velocity[0], 0.0);
  sim.Step(0.5);
  EXPECT_EQ(sim.true_joint_state().position[0], stopped_at);
  // A fresh command stream moves it again.
  for (int i = 0; i < 30; ++i) {
    sim.CommandJointVelocities(Eigen::VectorXd::Constant(3, 0.5));
    sim.Step(0.01);
  }
  EXPECT_FALSE(sim.watchdog_active());
  EXPECT_GT(sim.true_joint_state().position[0], stopped_at + 0.05);
}

TEST_F(SimulatorTest, CommandLagDelaysTheServo) {
  SimulatorParams params;
  params.command_lag_s = 0.05;
  params.max_acceleration = 0.0;  // instantaneous, so the onset is sharp
  Simulator sim(arm_, params);
  sim.CommandJointVelocities(Eigen::VectorXd::Constant(3, 0.5));
  sim.Step(0.045);
  EXPECT_EQ(sim.true_joint_state().velocity[0], 0.0);
  EXPECT_EQ(sim.true_joint_state().position[0], 0.0);
  sim.Step(0.01);
  EXPECT_GT(sim.true_joint_state().velocity[0], 0.3) << "moving 5 ms after the lag";
  sim.Step(0.05);
  EXPECT_NEAR(sim.true_joint_state().velocity[0], 0.5, 0.005);
}

TEST_F(SimulatorTest, TrackingErrorOfAVelocityStepSettles) {
  SimulatorParams params;
  params.max_acceleration = 0.0;  // a true step of the reference
  params.watchdog_s = 0.0;
  Simulator sim(tree_, params);
  Eigen::VectorXd q(7);
  q << 0.3, 0.5, -1.0, 0.4, -0.6, -0.8, 0.2;
  sim.SetJointPositions(q);
  Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
  command << 0.4, 0.5, 0.0, -0.5, 0.3, 0.0, 0.0;  // coupled joints of a tree, under gravity
  sim.CommandJointVelocities(command);
  double peak = 0.0;
  for (int tick = 1; tick <= 300; ++tick) {
    sim.Step(0.001);
    ASSERT_TRUE(WithinLimits(sim));
    const double error = (sim.true_joint_state().velocity - command).cwiseAbs().maxCoeff();
    const Eigen::VectorXd beyond =
        (sim.true_joint_state().velocity - command)
            .cwiseProduct(command.cwiseSign());  // > 0: faster than commanded
    peak = std::max(peak, beyond.maxCoeff());
    if (tick == 2) {
      EXPECT_GT(error, 0.1) << "a real servo needs time to accelerate";
    }
    if (tick >= 60) {  // 15 ms at the torque limits, then the servo's own settling
      ASSERT_LT(error, 0.005) << "not settled at " << tick << " ms";
    }
  }
  EXPECT_LT(peak, 0.03) << "overshoot (critically damped servo, anti-windup)";
  // The position follows the integrated command: the stiffness term removes the lag.
  sim.Step(0.5);
  EXPECT_LT((sim.true_joint_state().position - (q + command * sim.time())).cwiseAbs().maxCoeff(),
            0.01);
}

TEST_F(SimulatorTest, AHeavyLoadSaturatesTheJointAtItsTorqueLimit) {
  SimulatorParams params;
  params.watchdog_s = 0.0;
  Simulator sim(arm_, params);
  ASSERT_EQ(sim.effort_limits()[1], 100.0) << "the URDF effort of the elbow";
  sim.CommandJointVelocities(Eigen::VectorXd::Zero(3));
  sim.Step(0.1);
  const double holding = sim.joint_state().effort[1];
  EXPECT_LT(std::abs(holding), 100.0);
  // 600 N down on the hand, 0.37 m from the elbow (y axis): about 220 Nm, beyond its 100 Nm.
  sim.ApplyExternalForce({"tcp_left", {0, 0, -600}, {0, 0, 0}, 0.1, 0.3});
  const double before = sim.true_joint_state().position[1];
  for (int i = 0; i < 20; ++i) {
    sim.Step(0.01);
    ASSERT_TRUE(WithinLimits(sim));
    EXPECT_EQ(std::abs(sim.joint_state().effort[1]), 100.0) << "at the limit while loaded";
  }
  const double dragged = sim.true_joint_state().position[1] - before;
  EXPECT_GT(std::abs(dragged), 0.02) << "the load drags the elbow";
  // The elbow axis is +y: a downward force at +x turns it positive (right-hand rule).
  EXPECT_GT(dragged, 0.0);
  EXPECT_LT(std::abs(sim.true_joint_state().velocity[1]), 1.0 + 1e-12);
  // Load gone: back within the limit, holding where it was left (the reference followed it).
  sim.Step(0.2);
  EXPECT_LT(std::abs(sim.joint_state().effort[1]), 100.0);
  EXPECT_NEAR(sim.joint_state().effort[1], holding, 0.2 * std::abs(holding) + 0.5);
  EXPECT_LT(std::abs(sim.true_joint_state().velocity[1]), 1e-3);
}

TEST_F(SimulatorTest, ServoDynamicsAgreeWithSimbody) {
  // The servo's own inverse dynamics and Simbody's forward dynamics of the same torques give the
  // same accelerations: moving, under gravity, with a push and (below) a saturated joint.
  SimulatorParams params;
  params.watchdog_s = 0.0;
  Simulator sim(tree_, params);
  Eigen::VectorXd command(7);
  command << 0.3, -0.5, 0.4, 0.6, -0.4, 0.5, 0.7;
  sim.ApplyExternalForce({"hand_right", {20, -10, 5}, {0.02, 0, 0}, 0.0, 1.0});
  for (int i = 0; i < 40; ++i) {
    sim.CommandJointVelocities(i % 2 ? command : Eigen::VectorXd(-command));
    sim.Step(0.01);
    const Eigen::VectorXd reference = sim.ReferenceAccelerations();
    ASSERT_LT((sim.true_accelerations() - reference).cwiseAbs().maxCoeff(),
              1e-6 * (1.0 + reference.cwiseAbs().maxCoeff()))
        << "t=" << sim.time();
  }
  sim.ApplyExternalForce({"tcp_left", {0, 0, -3000}, {0, 0, 0}, sim.time(), 1.0});
  sim.Step(0.01);
  ASSERT_EQ(sim.joint_state().effort.cwiseAbs().maxCoeff(), 100.0) << "saturated";
  const Eigen::VectorXd reference = sim.ReferenceAccelerations();
  EXPECT_LT((sim.true_accelerations() - reference).cwiseAbs().maxCoeff(),
            1e-6 * (1.0 + reference.cwiseAbs().maxCoeff()));
}

TEST_F(SimulatorTest, DropsCommandsWithTheConfiguredProbability) {
  SimulatorParams params;
  params.command_drop_probability = 0.3;
  Simulator sim(arm_, params);
  for (int i = 0; i < 2000; ++i) {
    sim.CommandJointVelocities(Eigen::VectorXd::Zero(3));
    sim.Step(0.001);
  }
  EXPECT_EQ(sim.commands_sent(), 2000u);
  EXPECT_NEAR(static_cast<double>(sim.commands_delivered()) / 2000.0, 0.7, 0.05);
}

/// Runs a scripted session with noise, drops and a push; returns every published sample.
std::vector<double> Script(const std::string& urdf, std::uint64_t seed) {
  SimulatorParams params;
  params.seed = seed;
  params.command_drop_probability = 0.2;
  Simulator sim(urdf, params);
  sim.ApplyExternalForce({"hand_left", {1.0, 2.0, -3.0}, {0.02, 0, 0}, 0.3, 0.2});
  std::vector<double> out;
  std::uint64_t last = 0;
  for (int tick = 0; tick < 1000; ++tick) {
    if (tick % 10 == 0)
      sim.CommandJointVelocities(Eigen::VectorXd::Constant(
          static_cast<Eigen::Index>(sim.num_joints()), 0.3 * std::sin(tick * 0.01)));
    sim.Step(0.001);
    if (sim.joint_state().seq != last) {
      last = sim.joint_state().seq;
      for (double v : sim.joint_state().position)
        out.push_back(v);
      for (double v : sim.wrench(0).force)
        out.push_back(v);
      for (double v : sim.wrench(0).torque)
        out.push_back(v);
    }
  }
  return out;
}

TEST_F(SimulatorTest, DeterministicForASeed) {
  const std::vector<double> a = Script(tree_, 7);
  const std::vector<double> b = Script(tree_, 7);
  const std::vector<double> c = Script(tree_, 8);
  ASSERT_EQ(a.size(), 100u * (7 + 6));
  EXPECT_EQ(a, b) << "bit-identical for the same seed";
  EXPECT_NE(a, c);
}

TEST_F(SimulatorTest, PacesToRealTimeWhenAsked) {
  SimulatorParams params;
  params.realtime_factor = 2.0;  // twice as fast as real time
  Simulator sim(arm_, params);
  sim.Step(0.01);  // starts the pacing clock
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 20; ++i)
    sim.Step(0.01);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(wall, 0.2 / 2.0 - 1e-3) << "never ahead of the paced clock";
  EXPECT_NEAR(sim.time(), 0.21, 1e-12);
}

TEST_F(SimulatorTest, RejectsBadInputNamingTheFileOrField) {
  auto message = [](const auto& make) {
    try {
      make();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  EXPECT_NE(message([] { Simulator("/nonexistent/robot.urdf"); }).find("/nonexistent/robot.urdf"),
            std::string::npos);
  const std::string broken = WriteTemp("broken.urdf", "<robot name=\"x\"><link name=\"a\"></robot");
  EXPECT_NE(message([&] { Simulator s(broken); }).find(broken), std::string::npos);
  const std::string floating =
      WriteTemp("floating.urdf",
                "<robot name=\"f\"><link name=\"base_link\"/><link name=\"b\"/><joint "
                "name=\"free\" type=\"floating\">"
                "<parent link=\"base_link\"/><child link=\"b\"/></joint></robot>");
  EXPECT_NE(message([&] { Simulator s(floating); }).find("'free'"), std::string::npos);
  SimulatorParams bad_sensor;
  bad_sensor.ft_sensors = {{"left", "no_such_joint"}};
  EXPECT_NE(message([&] { Simulator s(arm_, bad_sensor); }).find("ft_sensors[0].joint"),
            std::string::npos);
  SimulatorParams bad_rate;
  bad_rate.joint_state_rate_hz = 300.0;
  EXPECT_NE(message([&] { Simulator s(arm_, bad_rate); }).find("joint_state_rate_hz"),
            std::string::npos);
  Simulator sim(arm_);
  EXPECT_THROW(sim.CommandJointVelocities(Eigen::VectorXd::Zero(2)), InputError);
  EXPECT_THROW(sim.TrueLinkPose("nope"), InputError);
  EXPECT_THROW(sim.Step(-1.0), InputError);
  EXPECT_THROW(sim.ApplyExternalForce({"hand_left", {1, 0, 0}, {0, 0, 0}, 0.0, 0.0}), InputError);
}

}  // namespace
}  // namespace ambidex::simulation
