// Algorithm 1 on the ARMAR-III right arm: a 2 cm TCP displacement is met within the threshold
// inside the joint limits; an unreachable displacement fails cleanly and leaves delta_q alone.
#include "components/execution/cspace_delta.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution {
namespace {

class CSpaceDeltaTest : public ::testing::Test {
 protected:
  testing::Armar3RightArm arm_;
};

TEST_F(CSpaceDeltaTest, MovesTheTcpByTwoCentimetres) {
  const Eigen::VectorXd q = testing::Armar3RightArm::Bent();
  CSpaceDeltaParams params;
  CSpaceDeltaSolver solver(arm_.chain, params);
  const Eigen::Vector3d x0 = arm_.chain.TipPose(q).translation();
  for (const Eigen::Vector3d& dx :
       {Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, -0.02, 0), Eigen::Vector3d(0, 0, 0.02),
        Eigen::Vector3d(0.0115, 0.0115, -0.0115)}) {
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
    ASSERT_TRUE(solver.Compute(q, dx, dq)) << dx.transpose() << " err " << solver.last_error();
    const Eigen::VectorXd moved = q + dq;
    const Eigen::Vector3d achieved = arm_.chain.TipPose(moved).translation() - x0;
    EXPECT_LE((achieved - dx).norm(), params.threshold) << dx.transpose();
    EXPECT_GT(dq.norm(), 0.01);
    EXPECT_TRUE(((moved.array() >= arm_.chain.lower_limits().array()) &&
                 (moved.array() <= arm_.chain.upper_limits().array()))
                    .all());
    EXPECT_GT(solver.last_iterations(), 1) << "one linear step is not that accurate";
  }
  // The one-shot form gives the same answer.
  Eigen::VectorXd a(7), b(7);
  ASSERT_TRUE(solver.Compute(q, Eigen::Vector3d(0.02, 0, 0), a));
  ASSERT_TRUE(ComputeCSpaceDelta(arm_.chain, q, Eigen::Vector3d(0.02, 0, 0), params, b));
  EXPECT_LT((a - b).norm(), 1e-12);
}

// A joint the robot cannot move (blocked at its hard limit) is locked: its column is left out of
// J^+, so its delta is exactly zero and the other joints still meet the displacement.
TEST_F(CSpaceDeltaTest, ALockedJointKeepsZeroDeltaAndTheOthersMeetTheDisplacement) {
  Eigen::VectorXd q = testing::Armar3RightArm::Bent();
  q[3] = arm_.chain.lower_limits()[3];  // the elbow at its stop
  const Eigen::Vector3d dx(0.01, -0.01, 0.01);
  const Eigen::Vector3d x0 = arm_.chain.TipPose(q).translation();
  CSpaceDeltaSolver solver(arm_.chain);
  Eigen::VectorXd free_dq = Eigen::VectorXd::Zero(7), locked_dq = Eigen::VectorXd::Zero(7);
  ASSERT_TRUE(solver.Compute(q, dx, free_dq));
  EXPECT_GT(std::abs(free_dq[3]), 1e-3) << "unlocked, the elbow takes part";
  for (int j : {3, 5}) {
    solver.SetLocked(j, true);
    EXPECT_TRUE(solver.locked(j));
    ASSERT_TRUE(solver.Compute(q, dx, locked_dq)) << "joint " << j << " " << solver.last_error();
    EXPECT_EQ(locked_dq[j], 0.0);
    const Eigen::Vector3d achieved = arm_.chain.TipPose(q + locked_dq).translation() - x0;
    EXPECT_LE((achieved - dx).norm(), solver.params().threshold);
    EXPECT_TRUE(((q + locked_dq).array() >= arm_.chain.lower_limits().array()).all());
    EXPECT_TRUE(((q + locked_dq).array() <= arm_.chain.upper_limits().array()).all());
    solver.SetLocked(j, false);
  }
  // Everything locked: nothing can move, so a displacement fails and delta_q is kept.
  for (int j = 0; j < 7; ++j)
    solver.SetLocked(j, true);
  Eigen::VectorXd kept = Eigen::VectorXd::Constant(7, 0.5);
  EXPECT_FALSE(solver.Compute(q, dx, kept));
  EXPECT_EQ(kept, Eigen::VectorXd::Constant(7, 0.5));
  solver.UnlockAll();
  EXPECT_FALSE(solver.locked(3));
  ASSERT_TRUE(solver.Compute(q, dx, locked_dq));
  EXPECT_LT((locked_dq - free_dq).norm(), 1e-12);
}

TEST_F(CSpaceDeltaTest, ZeroDisplacementIsZeroDelta) {
  Eigen::VectorXd dq = Eigen::VectorXd::Ones(7);
  CSpaceDeltaSolver solver(arm_.chain);
  ASSERT_TRUE(solver.Compute(testing::Armar3RightArm::Bent(), Eigen::Vector3d::Zero(), dq));
  EXPECT_EQ(dq, Eigen::VectorXd::Zero(7));
  EXPECT_EQ(solver.last_iterations(), 0);
}

TEST_F(CSpaceDeltaTest, UnreachableDisplacementFailsAndKeepsDelta) {
  CSpaceDeltaSolver solver(arm_.chain);
  Eigen::VectorXd dq = Eigen::VectorXd::Constant(7, 0.123);
  const Eigen::VectorXd q = testing::Armar3RightArm::Bent();
  EXPECT_FALSE(solver.Compute(q, Eigen::Vector3d(2.0, 0, 0), dq));  // 2 m: beyond the arm
  EXPECT_EQ(dq, Eigen::VectorXd::Constant(7, 0.123));
  EXPECT_GT(solver.last_error(), 0.5);
  EXPECT_FALSE(solver.Compute(q, Eigen::Vector3d(std::nan(""), 0, 0), dq));
  EXPECT_EQ(dq, Eigen::VectorXd::Constant(7, 0.123));
}

TEST_F(CSpaceDeltaTest, InvalidParamsNameTheField) {
  CSpaceDeltaParams params;
  params.timeout_s = 0.0;
  EXPECT_THAT([&] { CSpaceDeltaSolver(arm_.chain, params); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("timeout_s")));
}

}  // namespace
}  // namespace ambidex::execution

namespace ambidex::execution {
namespace {

// The budget is the iteration count, so a hopeless target ends after exactly max_iterations
// (not after however many iterations the steady clock allowed on this machine), and the same
// inputs give the bitwise same Delta q and iteration count on every call.
TEST(CSpaceDeltaBudgetTest, TheIterationBudgetNotTheClockDecides) {
  const testing::Armar3RightArm arm;
  const Eigen::VectorXd q = testing::Armar3RightArm::Bent();
  CSpaceDeltaParams params;
  params.max_iterations = 37;
  params.timeout_s = 10.0;  // a cap that never triggers here
  CSpaceDeltaSolver solver(arm.chain, params);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(7);
  EXPECT_FALSE(solver.Compute(q, Eigen::Vector3d(2.0, 0.0, 0.0), dq));  // 2 m: unreachable
  EXPECT_EQ(solver.last_iterations(), 37);
  Eigen::VectorXd first(7), again(7);
  ASSERT_TRUE(solver.Compute(q, Eigen::Vector3d(0.01, -0.005, 0.004), first));
  const int iterations = solver.last_iterations();
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(solver.Compute(q, Eigen::Vector3d(0.01, -0.005, 0.004), again));
    EXPECT_EQ(solver.last_iterations(), iterations);
    EXPECT_EQ(again, first);  // bitwise
  }
}

}  // namespace
}  // namespace ambidex::execution
