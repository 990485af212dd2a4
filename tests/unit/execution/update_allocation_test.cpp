// TrajectoryFollower::Update and CSpaceDeltaSolver::Compute do not allocate (control-loop hot
// paths). Counts operator new in this test binary.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include "components/execution/cspace_delta.hpp"
#include "components/execution/gaze_controller.hpp"
#include "components/execution/path_executor.hpp"
#include "components/execution/trajectory_follower.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution {
namespace {

TEST(ExecutionAllocationTest, UpdateAndComputeDoNotAllocate) {
  testing::Armar3RightArm arm;
  TrajectoryFollowerParams params;
  params.workspace_velocity_limit = 0.2;
  TrajectoryFollower follower(arm.chain, params);
  Eigen::VectorXd a = testing::Armar3RightArm::Bent(), b = a, c = a;
  b[0] += 0.3;
  b[3] -= 0.2;
  c[1] += 0.4;
  follower.SetPath({a, b, c});
  CSpaceDeltaSolver solver(arm.chain);
  Eigen::VectorXd q = a, v(7), dq(7);
  const long before = test_support::AllocationCount();
  int steps = 0, solved = 0;
  for (; steps < 5000; ++steps) {
    const double dt = steps % 2 ? 0.005 : 0.02;
    if (follower.Update(q, dt, v) != FollowerStatus::kFollowing) break;
    q += 0.9 * v * dt;
    solved += solver.Compute(q, Eigen::Vector3d(0.01, 0.0, -0.01), dq) ? 1 : 0;
  }
  const long allocations = test_support::AllocationCount() - before;
  EXPECT_TRUE(follower.done());
  EXPECT_GT(solved, 0);
  EXPECT_EQ(allocations, 0) << "over " << steps << " control steps";
}

TEST(ExecutionAllocationTest, PathExecutorUpdateDoesNotAllocate) {
  testing::Armar3RightArm arm;
  PathExecutorParams params;
  params.follower.workspace_velocity_limit = 0.2;
  PathExecutor executor(arm.tree, arm.chain, arm.eefs.Get("right").marker, params);
  Eigen::VectorXd a = testing::Armar3RightArm::Bent(), b = a;
  b[0] += 0.3;
  b[3] -= 0.2;
  const Eigen::Isometry3d target = arm.chain.TipPose(b);
  ASSERT_TRUE(executor.StartPath({a, b}, target));
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  inputs.marker->visible = true;
  // The target seen in the same frame: the estimate takes the marker relative to it.
  inputs.marker->target_in_frame = target.translation() + Eigen::Vector3d(0.005, 0.0, 0.0);
  Eigen::VectorXd q = a, v(7), offset = Eigen::VectorXd::Constant(7, 0.05);
  const long before = test_support::AllocationCount();
  int steps = 0;
  for (; steps < 3000; ++steps) {
    inputs.marker->position_in_base =
        arm.chain.TipPose(q) * executor.marker_in_tcp() + Eigen::Vector3d(0.005, 0.0, 0.0);
    if (steps == 100) executor.SetCompliance(ComplianceMode::kYield, offset);
    if (steps == 120) executor.SetCompliance(ComplianceMode::kIdle, offset);
    if (executor.Update(0.01, q, inputs, v).state == ExecutionState::kSucceeded) break;
    q += v * 0.01;
  }
  const long allocations = test_support::AllocationCount() - before;
  EXPECT_EQ(executor.status().state, ExecutionState::kSucceeded);
  EXPECT_GT(executor.status().corrections, 10);
  // The orientation estimate ran on every fresh frame (MarkerCalibration::Add, its Gauss-Newton
  // iteration and TcpOrientation) inside the counted loops.
  EXPECT_GT(executor.status().calibration_frames, 10);
  EXPECT_EQ(allocations, 0) << "over " << steps << " loops";
  // The failure paths do not allocate either.
  ASSERT_TRUE(executor.StartPath({a, b}, target));
  const long before_fail = test_support::AllocationCount();
  inputs.joint_state_age_s = 1.0;
  executor.Update(0.01, a, inputs, v);
  EXPECT_EQ(executor.status().state, ExecutionState::kFailed);
  EXPECT_EQ(test_support::AllocationCount() - before_fail, 0);
}

TEST(ExecutionAllocationTest, BlockedAndStalledJointsDoNotAllocate) {
  testing::Armar3RightArm arm;
  PathExecutorParams params;
  params.follower.workspace_velocity_limit = 0.2;
  PathExecutor executor(arm.tree, arm.chain, arm.eefs.Get("right").marker, params);
  Eigen::VectorXd a = testing::Armar3RightArm::Bent(), b = a;
  b[0] += 0.3;
  b[6] += 0.2;
  const Eigen::Isometry3d target = arm.chain.TipPose(b);
  ExecutorInputs inputs;
  inputs.target_in_base = target;
  inputs.marker = MarkerSample{};
  inputs.marker->visible = true;
  for (const bool corrected : {false, true}) {    // corrected: the final alignment with the lock
    for (const double short_by : {0.01, 0.15}) {  // blocked and completed; too far: failed
      ASSERT_TRUE(executor.StartPath({a, b}, corrected ? std::optional(target) : std::nullopt));
      Eigen::VectorXd q = a, v(7);
      const long before = test_support::AllocationCount();
      for (int steps = 0; steps < 3000; ++steps) {
        inputs.marker->position_in_base =
            arm.chain.TipPose(q) * executor.marker_in_tcp() + Eigen::Vector3d(0.003, 0.0, 0.0);
        if (executor.Update(0.01, q, inputs, v).state != ExecutionState::kRunning) break;
        q += v * 0.01;
        q[6] = std::min(q[6], b[6] - short_by);
      }
      EXPECT_EQ(test_support::AllocationCount() - before, 0) << executor.status().reason;
      EXPECT_EQ(executor.status().state,
                short_by < 0.05 ? ExecutionState::kSucceeded : ExecutionState::kFailed)
          << executor.status().reason;
      if (corrected && short_by < 0.05) {
        EXPECT_GE(executor.status().settle_frames, 30);
      }
    }
  }
}

TEST(ExecutionAllocationTest, GazeUpdateDoesNotAllocate) {
  testing::Armar3RightArm arm;
  GazeController gaze(arm.tree);
  Eigen::VectorXd q = arm.tree.NeutralConfiguration(), v(gaze.num_joints());
  Eigen::Vector3d centre, axis;
  gaze.Rig(q, centre, axis);
  const Eigen::Vector3d point = centre + 0.7 * axis + Eigen::Vector3d(0.1, -0.2, -0.1);
  const long before = test_support::AllocationCount();
  int tracking = 0;
  for (int steps = 0; steps < 500; ++steps) {
    tracking += gaze.Update(0.01, q, steps == 50 ? Eigen::Vector3d::Constant(NAN) : point, v) ==
                GazeResult::kTracking;
    for (int i = 0; i < gaze.num_joints(); ++i)
      q[gaze.dofs()[static_cast<std::size_t>(i)]] += v[i] * 0.01;
  }
  EXPECT_EQ(test_support::AllocationCount() - before, 0);
  EXPECT_GT(tracking, 10);
}
}  // namespace
}  // namespace ambidex::execution
