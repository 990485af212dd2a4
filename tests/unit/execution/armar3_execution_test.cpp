// Closed loop on the simulated ARMAR-III right arm: the follower reads the encoder joint state
// (with calibration offsets, noise and quantisation), commands joint velocities through the
// Simulator's servo (acceleration limited), and reaches the final waypoint inside the C-space
// and TCP velocity limits. Also the workspace limit on the pure kinematic chain.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "components/execution/trajectory_follower.hpp"
#include "components/simulation/simulator.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution {
namespace {

using Eigen::VectorXd;

std::vector<VectorXd> ArmPath() {
  VectorXd a = testing::Armar3RightArm::Bent(), b(7), c(7);
  b << 0.5, 0.6, -0.5, -1.2, 0.6, 0.25, 0.3;
  c << -0.1, 0.9, 0.1, -0.6, 0.0, -0.2, 0.5;
  return {a, b, c};
}

class Armar3ExecutionTest : public ::testing::Test {
 protected:
  testing::Armar3RightArm arm_;
};

TEST_F(Armar3ExecutionTest, ClosedLoopWithSimulatorReachesFinalWaypoint) {
  simulation::SimulatorParams sim_params;
  sim_params.seed = 7;
  simulation::Simulator sim(testing::kArmar3Dir + "/armar3.urdf", sim_params);
  std::vector<int> index;  // chain column -> simulator joint
  for (const std::string& name : arm_.chain.joint_names())
    index.push_back(static_cast<int>(sim.JointIndex(name)));

  const std::vector<VectorXd> path = ArmPath();
  VectorXd q_full = VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints()));
  for (int i = 0; i < 7; ++i)
    q_full[index[i]] = path.front()[i];
  sim.SetJointPositions(q_full);

  TrajectoryFollowerParams params;
  params.cspace_velocity_limits = VectorXd::Constant(7, 0.5);
  params.workspace_velocity_limit = 0.25;
  params.goal_tolerance = 2e-3;
  params.position_gain = 0.5;  // the joint state is sampled at 100 Hz behind the commands
  TrajectoryFollower follower(arm_.chain, params);
  follower.SetPath(path);

  const double dt = 0.01;
  sim.Step(dt);
  VectorXd q(7), v(7), command = VectorXd::Zero(q_full.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, 7);
  double max_deviation = 0.0;
  FollowerStatus status = FollowerStatus::kFollowing;
  int steps = 0;
  for (; steps < 3000; ++steps) {
    const auto& state = sim.joint_state();
    for (int i = 0; i < 7; ++i)
      q[i] = state.position[index[i]];
    status = follower.Update(q, dt, v);
    if (status == FollowerStatus::kDone) break;
    ASSERT_EQ(status, FollowerStatus::kFollowing);
    for (int i = 0; i < 7; ++i)
      EXPECT_LE(std::abs(v[i]), 0.5 + 1e-12);
    arm_.chain.Jacobian(q, jacobian);
    EXPECT_LE((jacobian.topRows<3>() * v).norm(), 0.25 + 1e-9);
    const auto& truth = sim.true_joint_state();
    for (int i = 0; i < 7; ++i)
      EXPECT_LE(std::abs(truth.velocity[index[i]]), 0.5 + 1e-6);
    if (steps > 50) max_deviation = std::max(max_deviation, follower.path_deviation());
    for (int i = 0; i < 7; ++i)
      command[index[i]] = v[i];
    sim.CommandJointVelocities(command);
    sim.Step(dt);
  }
  ASSERT_EQ(status, FollowerStatus::kDone) << "progress " << follower.progress();
  for (int i = 0; i < 7; ++i)
    q[i] = sim.joint_state().position[index[i]];
  EXPECT_LE((q - path.back()).lpNorm<Eigen::Infinity>(), 2e-3);
  EXPECT_LT(max_deviation, 0.03) << "stays close to the planned path";
  // The largest joint moves (0.4 then 0.6 rad) at 0.5 rad/s take 2 s at least.
  EXPECT_GT(steps * dt, 2.0);
  std::printf("closed loop: %.2f s, max deviation %.4f rad\n", steps * dt, max_deviation);
}

TEST_F(Armar3ExecutionTest, WorkspaceLimitBoundsTcpSpeed) {
  // Kinematic robot (q += v dt): the TCP speed measured by FK stays near v_w, and the slower
  // TCP limit makes the execution slower than the C-space limit alone.
  auto run = [&](double v_w, double* max_speed) {
    TrajectoryFollowerParams params;
    params.workspace_velocity_limit = v_w;
    TrajectoryFollower follower(arm_.chain, params);
    const std::vector<VectorXd> path = ArmPath();
    follower.SetPath(path);
    VectorXd q = path.front(), v(7);
    const double dt = 0.01;
    int steps = 0;
    *max_speed = 0.0;
    for (; steps < 10000 && follower.Update(q, dt, v) == FollowerStatus::kFollowing; ++steps) {
      const Eigen::Vector3d x0 = arm_.chain.TipPose(q).translation();
      q += v * dt;
      *max_speed = std::max(*max_speed, (arm_.chain.TipPose(q).translation() - x0).norm() / dt);
    }
    EXPECT_TRUE(follower.done());
    return steps * dt;
  };
  double fast_speed = 0.0, slow_speed = 0.0;
  const double fast = run(10.0, &fast_speed);
  const double slow = run(0.1, &slow_speed);
  EXPECT_LE(slow_speed, 0.1 * 1.02);  // linearisation error of one 1 mm step
  EXPECT_GT(fast_speed, 0.2);
  EXPECT_GT(slow, 1.5 * fast);
}

}  // namespace
}  // namespace ambidex::execution
