// TrajectoryFollower on a pure C-space robot (q += v dt): completion, velocity limits, monotone
// temporary goals, changing loop times, the paper's fig. 8 stall, projection horizon, bad paths.
#include "components/execution/trajectory_follower.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/common/error.hpp"

namespace ambidex::execution {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

/// Distance from q to the polyline (all segments).
double DistanceToPath(const std::vector<VectorXd>& path, const VectorXd& q) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const VectorXd d = path[i + 1] - path[i];
    const double r = std::clamp((q - path[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (path[i] + r * d)).norm());
  }
  return best;
}

class FollowerTest : public ::testing::Test {
 protected:
  FollowerTest() {
    lower_ = VectorXd::Constant(3, -3.0);
    upper_ = VectorXd::Constant(3, 3.0);
    // Per-joint limits differ.
    vmax_ = Vector3d(0.5, 0.25, 1.0);
    path_ = {Vector3d(0.0, 0.0, 0.0), Vector3d(1.0, 0.5, 0.0), Vector3d(1.0, 0.5, 1.5)};
    params_.workspace_velocity_limit = 0.0;
  }
  TrajectoryFollower Make() const { return TrajectoryFollower(lower_, upper_, vmax_, params_); }

  /// Runs the follower on q += v dt with loop times dts[i % size]; checks the per-step
  /// invariants and returns the simulated time until done (or +inf).
  double Run(TrajectoryFollower& f, VectorXd& q, const std::vector<double>& dts, double max_time,
             double execution_factor = 1.0) {
    VectorXd v(3);
    double t = 0.0, last_goal_s = 0.0, last_progress = 0.0;
    for (size_t step = 0; t < max_time; ++step) {
      const double dt = dts[step % dts.size()];
      const FollowerStatus status = f.Update(q, dt, v);
      if (status == FollowerStatus::kDone) return t;
      EXPECT_EQ(status, FollowerStatus::kFollowing);
      for (int i = 0; i < 3; ++i)
        EXPECT_LE(std::abs(v[i]), vmax_[i] * (1 + 1e-12)) << i;
      EXPECT_GE(f.goal_arc_length(), last_goal_s - 1e-12) << "goal went backwards";
      EXPECT_GE(f.progress(), last_progress);
      last_goal_s = f.goal_arc_length();
      last_progress = f.progress();
      q += execution_factor * v * dt;
      t += dt;
    }
    return std::numeric_limits<double>::infinity();
  }

  VectorXd lower_, upper_, vmax_;
  std::vector<VectorXd> path_;
  TrajectoryFollowerParams params_;
};

TEST_F(FollowerTest, ReachesGoalWithinVelocityLimits) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  VectorXd q = path_.front();
  const double t = Run(f, q, {0.01}, 20.0);
  // The slowest joint bounds the time: joint 1 (0.5 rad at 0.25 rad/s) then joint 2 (1.5 at 1).
  EXPECT_GT(t, 2.0 + 1.5 - 0.05);
  EXPECT_LT(t, 2.0 + 1.5 + 0.5);
  EXPECT_LE((q - path_.back()).lpNorm<Eigen::Infinity>(), params_.goal_tolerance);
  EXPECT_TRUE(f.done());
  EXPECT_DOUBLE_EQ(f.progress(), 1.0);
}

TEST_F(FollowerTest, StaysOnTheStraightSegments) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  VectorXd q = path_.front(), v(3);
  double worst = 0.0;
  for (int step = 0; step < 2000 && f.Update(q, 0.01, v) == FollowerStatus::kFollowing; ++step) {
    q += v * 0.01;
    worst = std::max(worst, DistanceToPath(path_, q));
  }
  EXPECT_TRUE(f.done());
  EXPECT_LT(worst, 1e-9);  // deadbeat on a perfect robot: every goal is on the path and reached
}

TEST_F(FollowerTest, AlternatingLoopTimesStillComplete) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  VectorXd q = path_.front();
  const double t = Run(f, q, {0.005, 0.02}, 20.0);
  EXPECT_LT(t, 2.0 + 1.5 + 0.5);
  EXPECT_TRUE(f.done());
}

TEST_F(FollowerTest, CompletesWhenTheRobotUnderOrOvershootsTheCommand) {
  for (double factor : {0.8, 1.2}) {
    TrajectoryFollower f = Make();
    f.SetPath(path_);
    VectorXd q = path_.front();
    EXPECT_LT(Run(f, q, {0.01}, 30.0, factor), 30.0) << factor;
  }
}

// Paper fig. 8: the control loop stalls for 1000 ms mid-path while the robot runs on with the
// last velocity; afterwards the follower brings it back to the path and completes.
TEST_F(FollowerTest, RecoversFromAOneSecondStall) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  VectorXd q = path_.front(), v(3);
  const double dt = 0.01;
  for (int step = 0; step < 160; ++step) {  // 1.6 s: 80 % along the first segment
    ASSERT_EQ(f.Update(q, dt, v), FollowerStatus::kFollowing);
    q += v * dt;
  }
  const double goal_before = f.goal_arc_length();
  for (int ms = 0; ms < 1000; ++ms)
    q += v * 0.001;  // the stall: robot runs on, loop silent
  const double off_path = DistanceToPath(path_, q);
  EXPECT_GT(off_path, 0.05) << "the stall should push the robot off the path";
  double t = 0.0, recovered_at = -1.0;
  bool first = true;
  while (t < 20.0) {
    const FollowerStatus status = f.Update(q, first ? 1.0 : dt, v);  // measured loop time 1 s
    first = false;
    if (status == FollowerStatus::kDone) break;
    EXPECT_GE(f.goal_arc_length(), goal_before - 1e-12);
    for (int i = 0; i < 3; ++i)
      EXPECT_LE(std::abs(v[i]), vmax_[i] * (1 + 1e-12));
    q += v * dt;
    t += dt;
    if (recovered_at < 0 && DistanceToPath(path_, q) < 1e-3) recovered_at = t;
  }
  EXPECT_TRUE(f.done());
  ASSERT_GE(recovered_at, 0.0);
  EXPECT_LT(recovered_at, 1.5) << "back on the path quickly";
  std::printf("stall: %.3f rad off the path, back within 1e-3 rad after %.2f s\n", off_path,
              recovered_at);
}

TEST_F(FollowerTest, CompletesWithNoisyJointSensors) {
  params_.goal_tolerance = 4e-3;
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 1e-3);
  VectorXd q = path_.front(), measured(3), v(3);
  double t = 0.0, worst = 0.0;
  for (; t < 20.0; t += 0.01) {
    for (int i = 0; i < 3; ++i)
      measured[i] = q[i] + noise(rng);
    if (f.Update(measured, 0.01, v) == FollowerStatus::kDone) break;
    for (int i = 0; i < 3; ++i)
      ASSERT_LE(std::abs(v[i]), vmax_[i] * (1 + 1e-12));
    q += v * 0.01;
    worst = std::max(worst, DistanceToPath(path_, q));
  }
  EXPECT_TRUE(f.done());
  EXPECT_LT(t, 5.0);
  EXPECT_LT(worst, 0.01);
  EXPECT_LE((q - path_.back()).lpNorm<Eigen::Infinity>(), 4e-3 + 5e-3);
}

TEST_F(FollowerTest, ProjectionSearchesOnlyTheHorizon) {
  // Segment 3 crosses segment 0 at (1, 0): a robot there must not be put on segment 3 early.
  lower_ = VectorXd::Constant(2, -3.0);
  upper_ = VectorXd::Constant(2, 3.0);
  vmax_ = VectorXd::Constant(2, 1.0);
  const std::vector<VectorXd> path = {Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0),
                                      Eigen::Vector2d(2, 1), Eigen::Vector2d(1, 1),
                                      Eigen::Vector2d(1, -1)};
  VectorXd v(2);
  const Eigen::Vector2d near_crossing(1.0, 0.01);
  params_.horizon_segments = 3;
  TrajectoryFollower f = Make();
  f.SetPath(path);
  f.Update(near_crossing, 0.01, v);
  EXPECT_NEAR(f.projection_arc_length(), 1.0, 1e-12);  // equations 1-2 on segment 0
  EXPECT_NEAR(f.path_deviation(), 0.01, 1e-12);
  params_.horizon_segments = 4;
  TrajectoryFollower g = Make();
  g.SetPath(path);
  g.Update(near_crossing, 0.01, v);
  EXPECT_NEAR(g.projection_arc_length(), 4.99, 1e-12);
}

TEST_F(FollowerTest, RejectsNaNAndOutOfLimitWaypointsKeepingThePath) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  std::vector<VectorXd> bad = path_;
  bad[1][2] = std::nan("");
  EXPECT_THAT([&] { f.SetPath(bad); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("waypoint 1, joint 2")));
  bad = path_;
  bad[2][0] = 3.5;
  EXPECT_THAT([&] { f.SetPath(bad); }, ::testing::ThrowsMessage<InputError>(::testing::AllOf(
                                           ::testing::HasSubstr("waypoint 2, joint 0"),
                                           ::testing::HasSubstr("outside the joint limits"))));
  EXPECT_THROW(f.SetPath({Eigen::Vector2d(0, 0)}), InputError);
  EXPECT_THROW(f.SetPath({}), InputError);
  EXPECT_NEAR(f.path_length(), std::sqrt(1.25) + 1.5, 1e-12);  // the good path is kept
}

TEST_F(FollowerTest, ZeroCommandWithoutPathOrWithBadState) {
  TrajectoryFollower f = Make();
  VectorXd v = VectorXd::Ones(3);
  EXPECT_EQ(f.Update(Vector3d::Zero(), 0.01, v), FollowerStatus::kNoPath);
  EXPECT_EQ(v, VectorXd::Zero(3));
  f.SetPath(path_);
  v.setOnes();
  EXPECT_EQ(f.Update(Vector3d(0.1, std::nan(""), 0), 0.01, v), FollowerStatus::kInvalidState);
  EXPECT_EQ(v, VectorXd::Zero(3));
  EXPECT_THROW(f.Update(Vector3d::Zero(), 0.0, v), InputError);
  EXPECT_THROW(f.Update(Vector3d::Zero(), std::nan(""), v), InputError);
}

// The approach stall of the demo (kitchen seeds 3, 4, 7): a joint stops short of its goal (the
// true joint at its hard limit while the encoder offset puts the believed limit below the
// planned value). Without the blocked-joint rule the goal never advances past it and the path
// end is never reached; with it the joint is blocked, gets no command into its block, and the
// other joints complete the path.
TEST_F(FollowerTest, AJointHeldShortOfItsGoalIsBlockedAndThePathCompletes) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  VectorXd q = path_.front(), v(3);
  constexpr double kBlock = 0.98;  // joint 0 ends at 1.0 on the path: 20 mrad short
  double t = 0.0, blocked_at = -1.0;
  FollowerStatus status = FollowerStatus::kFollowing;
  for (; t < 20.0; t += 0.01) {
    status = f.Update(q, 0.01, v);
    if (status != FollowerStatus::kFollowing) break;
    if (f.blocked_joints() > 0 && blocked_at < 0.0) blocked_at = t;
    if (blocked_at >= 0.0) {
      EXPECT_LE(v[0], 0.0) << "a blocked joint is not pushed into its block";
    }
    q += v * 0.01;
    q[0] = std::min(q[0], kBlock);
  }
  ASSERT_EQ(status, FollowerStatus::kDone) << "at t = " << t << " s, progress " << f.progress();
  EXPECT_EQ(f.blocked_joints(), 1);
  EXPECT_EQ(f.blocked_direction(0), 1);
  EXPECT_EQ(f.blocked_direction(1), 0);
  EXPECT_LE(std::abs(q[1] - path_.back()[1]), params_.goal_tolerance);
  EXPECT_LE(std::abs(q[2] - path_.back()[2]), params_.goal_tolerance);
  EXPECT_LT(t, 6.0);  // ~3.5 s unblocked, plus the stall time
  std::printf("blocked joint: detected at %.2f s, path completed at %.2f s\n", blocked_at, t);
}

TEST_F(FollowerTest, AJointBlockedFarFromItsGoalStallsNamingIt) {
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  VectorXd q = path_.front(), v(3);
  double t = 0.0;
  FollowerStatus status = FollowerStatus::kFollowing;
  for (; t < 20.0; t += 0.01) {
    status = f.Update(q, 0.01, v);
    if (status != FollowerStatus::kFollowing) break;
    q += v * 0.01;
    q[0] = std::min(q[0], 0.8);  // 0.2 rad short: more than max_blocked_error
  }
  ASSERT_EQ(status, FollowerStatus::kStalled);
  EXPECT_EQ(v, VectorXd::Zero(3));
  EXPECT_EQ(f.stalled_joint(), 0);
  EXPECT_GT(f.stalled_error(), params_.max_blocked_error);
  EXPECT_LT(t, 10.0);
}

TEST_F(FollowerTest, NoProgressForTheTimeoutStalls) {
  params_.stall_time_s = 0.0;  // no blocked joints: only the progress timeout
  params_.progress_timeout_s = 1.0;
  TrajectoryFollower f = Make();
  f.SetPath(path_);
  const VectorXd q = path_.front();  // the robot never moves
  VectorXd v(3);
  int steps = 0;
  FollowerStatus status = FollowerStatus::kFollowing;
  for (; steps < 1000 && status == FollowerStatus::kFollowing; ++steps)
    status = f.Update(q, 0.01, v);
  EXPECT_EQ(status, FollowerStatus::kStalled);
  EXPECT_NEAR(steps * 0.01, 1.0, 0.05);
  EXPECT_GE(f.stalled_joint(), 0);
  EXPECT_GT(f.stalled_error(), 0.0);
  EXPECT_EQ(f.blocked_joints(), 0);
}

TEST_F(FollowerTest, InvalidParamsNameTheField) {
  params_.horizon_segments = 0;
  EXPECT_THAT([&] { Make(); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("horizon_segments")));
  params_.horizon_segments = 3;
  params_.cspace_velocity_limits = Eigen::Vector2d(1, 1);
  EXPECT_THAT([&] { Make(); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("cspace_velocity_limits")));
  params_.cspace_velocity_limits.resize(0);
  params_.stall_motion = 0.0;
  EXPECT_THAT([&] { Make(); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("stall_motion")));
  params_.stall_motion = 2e-3;
  params_.max_blocked_error = -1.0;
  EXPECT_THAT([&] { Make(); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("max_blocked_error")));
  params_.max_blocked_error = 0.05;
  params_.workspace_velocity_limit = 0.3;  // needs a chain
  EXPECT_THAT([&] { Make(); }, ::testing::ThrowsMessage<InputError>(
                                   ::testing::HasSubstr("workspace_velocity_limit")));
}

TEST_F(FollowerTest, CSpaceLimitsCapTheJointLimits) {
  params_.cspace_velocity_limits = Vector3d(0.1, 1.0, 0.2);
  TrajectoryFollower f = Make();
  EXPECT_EQ(f.cspace_velocity_limits(), Vector3d(0.1, 0.25, 0.2));
  f.SetPath(path_);
  VectorXd q = path_.front();
  vmax_ = f.cspace_velocity_limits();  // Run() checks against these
  EXPECT_LT(Run(f, q, {0.01}, 30.0), 30.0);
}

}  // namespace
}  // namespace ambidex::execution
