// GazeController on ARMAR-III's head: it centres a point within the deadband without overshoot,
// never leaves the joint, velocity or acceleration limits, and rejects bad input with a zero
// command.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "components/execution/gaze_controller.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/execution/armar3_fixture.hpp"

namespace ambidex::execution {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Head {
  testing::Armar3RightArm arm;
  GazeController gaze{arm.tree};
  Eigen::VectorXd q = arm.tree.NeutralConfiguration();

  Head() {
    // The kitchen scenes' start: the head looks down at the sideboard.
    q[arm.tree.DofIndex("neck_1_pitch")] = -0.4;
    q[arm.tree.DofIndex("head_tilt")] = -0.4;
  }

  /// A point `distance` from the rig's centre, `angle` off the optical axis.
  Eigen::Vector3d PointOffAxis(double angle, double distance, const Eigen::Vector3d& across) {
    Eigen::Vector3d centre, axis;
    gaze.Rig(q, centre, axis);
    const Eigen::Vector3d turn = axis.cross(across).normalized();
    return centre + distance * (Eigen::AngleAxisd(angle, turn) * axis);
  }

  /// Runs `steps` loops of dt with a perfect servo; checks the limits of every step.
  struct Run {
    int steps = 0;
    int sign_changes = 0;
    double final_error = 0.0;
    double max_error_rise = 0.0;  ///< largest step-to-step increase of the pointing error [rad]
  };
  Run Servo(const Eigen::Vector3d& point, int steps, double dt) {
    Run run;
    const GazeParams& p = gaze.params();
    Eigen::VectorXd v(gaze.num_joints()), previous = Eigen::VectorXd::Zero(gaze.num_joints());
    double last_error = -1.0;
    for (int k = 0; k < steps; ++k) {
      EXPECT_NE(gaze.Update(dt, q, point, v), GazeResult::kRejected) << gaze.reason();
      if (last_error >= 0.0)
        run.max_error_rise = std::max(run.max_error_rise, gaze.pointing_error() - last_error);
      last_error = gaze.pointing_error();
      for (int i = 0; i < gaze.num_joints(); ++i) {
        const int dof = gaze.dofs()[static_cast<std::size_t>(i)];
        const double vmax = p.velocity_scale * arm.tree.velocity_limits()[dof];
        EXPECT_LE(std::abs(v[i]), vmax + 1e-12) << "step " << k << " joint " << i;
        if (v[i] * previous[i] < 0.0) ++run.sign_changes;
        q[dof] += v[i] * dt;
        // The rate limit holds, except in the one step that lands on a limit margin (the
        // position limit wins there, by less than one more a dt).
        const double lo = arm.tree.lower_limits()[dof] + p.limit_margin;
        const double hi = arm.tree.upper_limits()[dof] - p.limit_margin;
        const bool lands = std::abs(q[dof] - lo) < 1e-9 || std::abs(q[dof] - hi) < 1e-9;
        EXPECT_LE(std::abs(v[i] - previous[i]),
                  (lands ? 2.0 : 1.0) * p.max_acceleration * dt + 1e-9)
            << "step " << k << " joint " << i;
        EXPECT_GE(q[dof], arm.tree.lower_limits()[dof] + p.limit_margin - 1e-9);
        EXPECT_LE(q[dof], arm.tree.upper_limits()[dof] - p.limit_margin + 1e-9);
      }
      previous = v;
      ++run.steps;
    }
    run.final_error = gaze.pointing_error();
    return run;
  }
};

TEST(GazeControllerTest, CentresAnOffAxisPointWithoutOvershoot) {
  for (const Eigen::Vector3d& across :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1, 1, 1)}) {
    Head h;
    const Eigen::Vector3d point = h.PointOffAxis(0.3, 0.7, across);
    const Eigen::VectorXd start = h.q;
    const Head::Run run = h.Servo(point, 600, 0.01);
    EXPECT_LE(run.final_error, h.gaze.params().deadband) << across.transpose();
    // No oscillation: the error only falls (no overshoot through the centre), and each joint
    // reverses at most once (the least-squares split between the two pitch joints shifts as the
    // head turns).
    EXPECT_LE(run.max_error_rise, 1e-6) << across.transpose();
    EXPECT_LE(run.sign_changes, h.gaze.num_joints()) << across.transpose();
    // Only the gaze joints moved, and they did move.
    double moved = 0.0;
    for (int d = 0; d < h.q.size(); ++d) {
      bool gaze_joint = false;
      for (int i = 0; i < h.gaze.num_joints(); ++i)
        gaze_joint = gaze_joint || h.gaze.dofs()[static_cast<std::size_t>(i)] == d;
      if (!gaze_joint) {
        EXPECT_EQ(h.q[d], start[d]);
      }
      moved += std::abs(h.q[d] - start[d]);
    }
    EXPECT_GT(moved, 0.2);
    // Centred: the command has come to rest.
    Eigen::VectorXd v(h.gaze.num_joints());
    EXPECT_EQ(h.gaze.Update(0.01, h.q, point, v), GazeResult::kCentred);
    EXPECT_LT(v.cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(GazeControllerTest, FollowsAMovingPoint) {
  Head h;
  Eigen::Vector3d centre, axis;
  h.gaze.Rig(h.q, centre, axis);
  const Eigen::Vector3d start = centre + 0.7 * axis;
  const Eigen::Vector3d sideways = axis.unitOrthogonal();
  Eigen::VectorXd v(h.gaze.num_joints());
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {  // 3 s at 0.1 m/s: 17 deg at 1 m
    const Eigen::Vector3d point = start + 0.1 * (0.01 * k) * sideways;
    ASSERT_NE(h.gaze.Update(0.01, h.q, point, v), GazeResult::kRejected);
    for (int i = 0; i < h.gaze.num_joints(); ++i)
      h.q[h.gaze.dofs()[static_cast<std::size_t>(i)]] += v[i] * 0.01;
    if (k > 100) worst = std::max(worst, h.gaze.pointing_error());
  }
  // Steady lag: the point's angular rate / gain plus the deadband, far inside the half field of
  // view (0.39 rad vertically).
  EXPECT_LT(worst, 0.1);
}

TEST(GazeControllerTest, StopsAtTheJointMarginsForAnUnreachablePoint) {
  Head h;
  // Straight behind the robot, level with the cameras: the neck yaw runs to its margin and
  // stays there.
  Eigen::Vector3d centre, axis;
  h.gaze.Rig(h.q, centre, axis);
  Eigen::Vector3d back = -axis;
  back.z() = 0.0;
  const Eigen::Vector3d point = centre + 1.0 * back.normalized();
  const Head::Run run = h.Servo(point, 800, 0.01);
  EXPECT_GT(run.final_error, 0.5);
  int at_margin = 0;
  for (int i = 0; i < h.gaze.num_joints(); ++i) {
    const int dof = h.gaze.dofs()[static_cast<std::size_t>(i)];
    const double m = h.gaze.params().limit_margin;
    if (h.q[dof] <= h.arm.tree.lower_limits()[dof] + m + 1e-3 ||
        h.q[dof] >= h.arm.tree.upper_limits()[dof] - m - 1e-3)
      ++at_margin;
  }
  EXPECT_GE(at_margin, 1);
}

TEST(GazeControllerTest, RejectsBadInputWithAZeroCommand) {
  Head h;
  const Eigen::Vector3d point = h.PointOffAxis(0.3, 0.7, Eigen::Vector3d(0, 0, 1));
  Eigen::VectorXd v = Eigen::VectorXd::Constant(h.gaze.num_joints(), 7.0);
  ASSERT_EQ(h.gaze.Update(0.01, h.q, point, v), GazeResult::kTracking);
  EXPECT_GT(v.cwiseAbs().maxCoeff(), 0.0);

  Eigen::VectorXd bad_q = h.q;
  bad_q[h.arm.tree.DofIndex("neck_3_yaw")] = kNaN;
  Eigen::Vector3d centre, axis;
  h.gaze.Rig(h.q, centre, axis);
  struct Case {
    double dt;
    const Eigen::VectorXd* q;
    Eigen::Vector3d point;
  };
  const Case cases[] = {
      {0.01, &bad_q, point},                          // NaN encoder
      {0.01, &h.q, Eigen::Vector3d(kNaN, 0.0, 1.0)},  // NaN point
      {0.01, &h.q, Eigen::Vector3d(1.0, std::numeric_limits<double>::infinity(), 1.0)},
      {kNaN, &h.q, point},                  // NaN dt
      {0.0, &h.q, point},                   // zero dt
      {0.01, &h.q, centre},                 // at the cameras
      {0.01, &h.q, centre + 100.0 * axis},  // out of range
  };
  for (const Case& c : cases) {
    v.setConstant(7.0);
    EXPECT_EQ(h.gaze.Update(c.dt, *c.q, c.point, v), GazeResult::kRejected);
    EXPECT_EQ(v.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_STRNE(h.gaze.reason(), "");
  }
  // A wrong-size configuration is rejected too.
  EXPECT_EQ(h.gaze.Update(0.01, h.q.head(3), point, v), GazeResult::kRejected);
  // Valid input again: tracking resumes from rest (the rate limit restarts at zero).
  EXPECT_EQ(h.gaze.Update(0.01, h.q, point, v), GazeResult::kTracking);
  EXPECT_STREQ(h.gaze.reason(), "");
  EXPECT_LE(v.cwiseAbs().maxCoeff(), h.gaze.params().max_acceleration * 0.01 + 1e-12);
}

TEST(GazeControllerTest, BadParametersAreInputErrors) {
  testing::Armar3RightArm arm;
  GazeParams p;
  p.joints = {"neck_3_yaw", "no_such_joint"};
  EXPECT_THROW(GazeController(arm.tree, p), InputError);
  p.joints = {"elbow_right"};  // does not turn the cameras
  EXPECT_THROW(GazeController(arm.tree, p), InputError);
  p.joints = {"neck_3_yaw", "neck_3_yaw"};
  EXPECT_THROW(GazeController(arm.tree, p), InputError);
  p = GazeParams{};
  p.gain = kNaN;
  EXPECT_THROW(GazeController(arm.tree, p), InputError);
  p = GazeParams{};
  p.left_camera_link = "no_camera";
  EXPECT_THROW(GazeController(arm.tree, p), InputError);
  EXPECT_EQ(ParseGazeMode("hand"), GazeMode::kHand);
  EXPECT_EQ(ParseGazeMode("fixed"), GazeMode::kFixed);
  EXPECT_THROW(ParseGazeMode("target"), InputError);
}

}  // namespace
}  // namespace ambidex::execution
