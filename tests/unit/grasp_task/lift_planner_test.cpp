// The lift planner on ARMAR-III: the TCP rises by the lift height in even steps with its
// orientation kept, the path starts at the believed configuration, and unknown end effectors,
// missing joints and joint jumps are reported instead of producing a path. The grasp states of
// `ambidex demo scenes/kitchen_right_blocked.yaml` seeds 1, 3 and 7 (next to the left wrist and
// shoulder limits; before: no IK solution, or a lift ending 1.5 mm from a wrist limit that the
// executor never reached) get a lift that keeps the limit margin.
#include "components/grasp_task/lift_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/common/error.hpp"

namespace ambidex::grasp_task {
namespace {

const std::string kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";
const std::string kEef = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml";

/// A bent left arm in front of the body, as at the end of a side grasp, plus a turned hip.
struct State {
  std::vector<std::string> names = {"hip_yaw",       "shoulder_1_left", "shoulder_2_left",
                                    "upperarm_left", "elbow_left",      "underarm_left",
                                    "wrist_1_left",  "wrist_2_left",    "shoulder_1_right"};
  std::vector<double> positions = {0.1, -0.6, -0.3, 0.2, -1.0, 0.1, 0.05, 0.1, 0.3};
};

class LiftPlannerTest : public ::testing::Test {
 protected:
  /// TCP pose in base_link of the chain-local waypoint `i`, the rest of the state as given.
  Eigen::Isometry3d TcpAt(const LiftPlanner& lp, const std::vector<std::string>& joints,
                          const std::vector<double>& w, std::size_t i) const {
    const model::KinematicTree& tree = lp.tree();
    Eigen::VectorXd q = tree.NeutralConfiguration();
    for (std::size_t k = 0; k < state_.names.size(); ++k)
      q[tree.DofIndex(state_.names[k])] = state_.positions[k];
    for (std::size_t j = 0; j < joints.size(); ++j)
      q[tree.DofIndex(joints[j])] = w[i * joints.size() + j];
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
    tree.ForwardKinematics(q, poses);
    return poses[static_cast<std::size_t>(tree.LinkIndex("tcp_left"))];
  }

  State state_;
  const std::vector<std::string> arm_ = {"shoulder_1_left", "shoulder_2_left", "upperarm_left",
                                         "elbow_left",      "underarm_left",   "wrist_1_left",
                                         "wrist_2_left"};
};

TEST_F(LiftPlannerTest, TcpRisesInEvenStepsWithItsOrientationKept) {
  LiftParams p;
  p.height = 0.05;
  p.steps = 5;
  const LiftPlanner lp(kUrdf, kEef, p);
  std::vector<double> w;
  std::string reason;
  std::vector<std::string> joints;
  ASSERT_TRUE(lp.Plan("left", arm_, state_.names, state_.positions, joints, w, reason)) << reason;
  EXPECT_EQ(joints, arm_) << "the planned chain lifts when it can";
  ASSERT_EQ(w.size(), arm_.size() * 6);
  for (std::size_t j = 0; j < arm_.size(); ++j)
    EXPECT_DOUBLE_EQ(w[j], state_.positions[j + 1]) << "the path starts at the believed state";
  const Eigen::Isometry3d t0 = TcpAt(lp, arm_, w, 0);
  for (std::size_t i = 1; i <= 5; ++i) {
    const Eigen::Isometry3d ti = TcpAt(lp, arm_, w, i);
    const Eigen::Vector3d d = ti.translation() - t0.translation();
    EXPECT_NEAR(d.z(), 0.01 * static_cast<double>(i), 2e-3) << "waypoint " << i;
    EXPECT_NEAR(std::hypot(d.x(), d.y()), 0.0, 2e-3) << "waypoint " << i;
    const double angle = Eigen::AngleAxisd(t0.linear().transpose() * ti.linear()).angle();
    EXPECT_LT(angle, 0.03) << "waypoint " << i;
    double step = 0.0;
    for (std::size_t j = 0; j < arm_.size(); ++j)
      step = std::max(step, std::abs(w[i * arm_.size() + j] - w[(i - 1) * arm_.size() + j]));
    EXPECT_LE(step, p.max_joint_step);
    EXPECT_GT(step, 0.0);
  }
}

TEST_F(LiftPlannerTest, UpIsTheGivenDirectionAndTheDefaultChainIsTheEefs) {
  LiftParams p;
  p.up = Eigen::Vector3d(0, 1, 1);  // normalized by the planner
  p.height = 0.03;
  p.steps = 3;
  const LiftPlanner lp(kUrdf, kEef, p);
  std::vector<double> w;
  std::string reason;
  std::vector<std::string> joints;
  ASSERT_TRUE(lp.Plan("left", {}, state_.names, state_.positions, joints, w, reason)) << reason;
  EXPECT_EQ(joints, arm_);
  ASSERT_EQ(w.size(), arm_.size() * 4) << "the eef's chain is the 7 arm joints";
  const Eigen::Vector3d d =
      TcpAt(lp, arm_, w, 3).translation() - TcpAt(lp, arm_, w, 0).translation();
  EXPECT_NEAR(d.x(), 0.0, 2e-3);
  EXPECT_NEAR(d.y(), 0.03 / std::sqrt(2.0), 2e-3);
  EXPECT_NEAR(d.z(), 0.03 / std::sqrt(2.0), 2e-3);
}

TEST_F(LiftPlannerTest, FailuresAreReportedWithAReason) {
  const LiftPlanner lp(kUrdf, kEef, LiftParams{});
  std::vector<double> w;
  std::vector<std::string> j;
  std::string reason;
  EXPECT_FALSE(lp.Plan("middle", arm_, state_.names, state_.positions, j, w, reason));
  EXPECT_NE(reason.find("unknown end effector 'middle'"), std::string::npos);

  State partial;
  partial.names.erase(partial.names.begin() + 4);  // elbow_left
  partial.positions.erase(partial.positions.begin() + 4);
  EXPECT_FALSE(lp.Plan("left", arm_, partial.names, partial.positions, j, w, reason));
  EXPECT_NE(reason.find("no 'elbow_left'"), std::string::npos);
  EXPECT_TRUE(w.empty());

  LiftParams tiny;
  tiny.max_joint_step = 1e-4;  // any real motion counts as a branch jump
  const LiftPlanner strict(kUrdf, kEef, tiny);
  EXPECT_FALSE(strict.Plan("left", arm_, state_.names, state_.positions, j, w, reason));
  EXPECT_NE(reason.find("moves a joint"), std::string::npos) << reason;
  EXPECT_TRUE(w.empty());
  EXPECT_TRUE(j.empty());

  LiftParams far;
  far.height = 0.5;  // half a metre up from a bent arm: out of reach, with the hip too
  far.min_height = 0.5;
  far.steps = 1;
  far.resolution = 0.01;
  const LiftPlanner reach(kUrdf, kEef, far);
  EXPECT_FALSE(reach.Plan("left", arm_, state_.names, state_.positions, j, w, reason));
  EXPECT_NE(reason.find("above the grasp"), std::string::npos) << reason;
  EXPECT_TRUE(w.empty());
}

/// robot/joint_state of `ambidex demo scenes/kitchen_right_blocked.yaml --seed N` when the left
/// hand closed on the box (grasp l_side_45_down20).
struct GraspState {
  int seed;
  std::vector<double> positions;
};
const std::vector<std::string> kDemoNames = {
    "hip_pitch",       "hip_roll",        "hip_yaw",          "neck_1_pitch",     "neck_2_roll",
    "neck_3_yaw",      "head_tilt",       "cameras",          "eye_left",         "eye_right",
    "shoulder_1_left", "shoulder_2_left", "upperarm_left",    "elbow_left",       "underarm_left",
    "wrist_1_left",    "wrist_2_left",    "shoulder_1_right", "shoulder_2_right", "upperarm_right",
    "elbow_right",     "underarm_right",  "wrist_1_right",    "wrist_2_right"};
const std::vector<GraspState> kBlockedGrasps = {
    {1, {0.0025, 0.0048,  -0.0069, -0.397, 0.0012,  0.0027, -0.4016, -0.001,
         0.0008, -0.0041, -0.162,  0.2177, -0.4139, 0.1047, 0.2022,  0.3424,
         0.6403, -0.0007, -0.0002, 0.0066, 0.0073,  0.0013, -0.0093, -0.0012}},
    {3, {0.0002, -0.0081, -0.0033, -0.3938, 0.0024,  0.0014, -0.3958, 0.0028,
         0.0008, -0.003,  -0.1646, 0.2172,  -0.4111, 0.0851, 0.2035,  0.3651,
         0.6048, -0.0039, 0.0029,  -0.0077, 0.0012,  0.0024, -0.0012, -0.0058}},
    {7, {0.0004,  0.0066,  -0.0079, -0.3993, -0.0004, 0.0026,  -0.4052, 0.0027,
         -0.0012, -0.0035, -0.1649, 0.2157,  -0.4124, 0.0583,  0.1899,  0.3527,
         0.5645,  0.0022,  -0.001,  -0.0052, 0.0063,  -0.0005, 0.0023,  -0.0059}}};

TEST_F(LiftPlannerTest, GraspsNextToTheWristLimitsGetALiftThatKeepsTheLimitMargin) {
  const LiftParams p;
  const LiftPlanner lp(kUrdf, kEef, p);
  const model::KinematicTree& tree = lp.tree();
  for (const GraspState& g : kBlockedGrasps) {
    SCOPED_TRACE("kitchen_right_blocked seed " + std::to_string(g.seed));
    std::vector<double> w;
    std::vector<std::string> joints;
    std::string reason;
    ASSERT_TRUE(lp.Plan("left", arm_, kDemoNames, g.positions, joints, w, reason)) << reason;
    ASSERT_FALSE(joints.empty());
    const std::size_t n = joints.size();
    ASSERT_EQ(w.size(), n * static_cast<std::size_t>(p.steps + 1));
    // FK of every waypoint over the full believed state.
    Eigen::VectorXd q = tree.NeutralConfiguration();
    for (std::size_t k = 0; k < kDemoNames.size(); ++k)
      q[tree.DofIndex(kDemoNames[k])] = g.positions[k];
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
    const auto tcp_at = [&](std::size_t i) {
      Eigen::VectorXd qi = q;
      for (std::size_t j = 0; j < n; ++j)
        qi[tree.DofIndex(joints[j])] = w[i * n + j];
      tree.ForwardKinematics(qi, poses);
      return poses[static_cast<std::size_t>(tree.LinkIndex("tcp_left"))];
    };
    const Eigen::Isometry3d t0 = tcp_at(0);
    const Eigen::Isometry3d tn = tcp_at(static_cast<std::size_t>(p.steps));
    EXPECT_GE(tn.translation().z() - t0.translation().z(), p.min_height - p.position_tolerance)
        << "the object rises at least min_height";
    EXPECT_LE(Eigen::AngleAxisd(t0.linear().transpose() * tn.linear()).angle(),
              p.orientation_tolerance + 1e-9);
    for (std::size_t j = 0; j < n; ++j) {
      const int dof = tree.DofIndex(joints[j]);
      const double lo = tree.lower_limits()[dof], hi = tree.upper_limits()[dof];
      const double start = w[j];
      for (std::size_t i = 1; i <= static_cast<std::size_t>(p.steps); ++i) {
        const double v = w[i * n + j];
        EXPECT_GE(v, std::min(start, lo + p.limit_margin) - 1e-12) << joints[j] << " wp " << i;
        EXPECT_LE(v, std::max(start, hi - p.limit_margin) + 1e-12) << joints[j] << " wp " << i;
      }
    }
  }
}

TEST_F(LiftPlannerTest, WithoutTheMarginTheSeed7LiftEndsAtTheWristLimit) {
  // What stalled the demo: the same lift with limit_margin 0 drives wrist_2_left to within a
  // few mm of its stop (the believed joint then cannot get there: the real one is at the stop).
  LiftParams p;
  p.limit_margin = 0.0;
  const LiftPlanner lp(kUrdf, kEef, p);
  std::vector<double> w;
  std::vector<std::string> joints;
  std::string reason;
  ASSERT_TRUE(lp.Plan("left", arm_, kDemoNames, kBlockedGrasps[2].positions, joints, w, reason))
      << reason;
  const std::size_t wrist = 6;  // wrist_2_left in arm_
  ASSERT_EQ(joints, arm_);
  double highest = -1e9;
  for (std::size_t i = 0; i * arm_.size() < w.size(); ++i)
    highest = std::max(highest, w[i * arm_.size() + wrist]);
  const double upper = lp.tree().upper_limits()[lp.tree().DofIndex("wrist_2_left")];
  EXPECT_GT(highest, upper - LiftParams{}.limit_margin)
      << "without the margin the lift goes into the last 0.05 rad of the wrist";
}

TEST_F(LiftPlannerTest, HipAndArmChainLiftsAndNeedsTheHipMeasured) {
  // The fallback chain (hip joints in front of the arm) lifts like the arm, here given as the
  // planned chain; without the hip joints in the state it is refused.
  const LiftPlanner lp(kUrdf, kEef, LiftParams{});
  const std::vector<std::string> hip_arm =
      lp.end_effectors().MakeChain(lp.tree(), "left", true).joint_names();
  ASSERT_EQ(hip_arm.size(), arm_.size() + 3);
  std::vector<double> w;
  std::vector<std::string> joints;
  std::string reason;
  ASSERT_TRUE(lp.Plan("left", hip_arm, kDemoNames, kBlockedGrasps[0].positions, joints, w, reason))
      << reason;
  EXPECT_EQ(joints, hip_arm);
  EXPECT_EQ(w.size(), hip_arm.size() * static_cast<std::size_t>(LiftParams{}.steps + 1));
  std::vector<std::string> names(kDemoNames.begin() + 3, kDemoNames.end());  // no hip
  std::vector<double> positions(kBlockedGrasps[0].positions.begin() + 3,
                                kBlockedGrasps[0].positions.end());
  EXPECT_FALSE(lp.Plan("left", hip_arm, names, positions, joints, w, reason));
  EXPECT_NE(reason.find("joint state has no 'hip"), std::string::npos) << reason;
}

TEST(LiftParamsTest, InvalidParamsNameTheField) {
  LiftParams p;
  p.height = -0.01;
  EXPECT_THROW(p.Validate(), InputError);
  p = LiftParams{};
  p.steps = 0;
  EXPECT_THROW(p.Validate(), InputError);
  p = LiftParams{};
  p.up = Eigen::Vector3d::Zero();
  EXPECT_THROW(p.Validate(), InputError);
  p = LiftParams{};
  p.min_height = 0.06;  // above height
  EXPECT_THROW(p.Validate(), InputError);
  p = LiftParams{};
  p.tilts = {0.3, -0.1};
  EXPECT_THROW(p.Validate(), InputError);
  p = LiftParams{};
  p.limit_margin = -0.01;
  EXPECT_THROW(p.Validate(), InputError);
  p = LiftParams{};
  p.resolution = 0.0;
  EXPECT_THROW(p.Validate(), InputError);
  EXPECT_NO_THROW(LiftParams{}.Validate());
  EXPECT_THROW(LiftPlanner("/nonexistent.urdf", kEef, LiftParams{}), InputError);
}

}  // namespace
}  // namespace ambidex::grasp_task
