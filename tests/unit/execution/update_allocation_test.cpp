// TrajectoryFollower::Update and CSpaceDeltaSolver::Compute do not allocate (control-loop hot
// paths). Counts operator new in this test binary.
#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include "components/execution/cspace_delta.hpp"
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

}  // namespace
}  // namespace ambidex::execution
