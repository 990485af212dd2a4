// The lift planner on ARMAR-III: the TCP rises by the lift height in even steps with its
// orientation kept, the path starts at the believed configuration, and unknown end effectors,
// missing joints and IK branch jumps are reported instead of producing a path.
#include "components/grasp_task/lift_planner.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/common/error.hpp"

namespace ambidex::grasp_task {
namespace {

const std::string kUrdf = std::string(AMBIDEX_SOURCE_DIR) + "/robots/armar3/armar3.urdf";
const std::string kEef = std::string(AMBIDEX_SOURCE_DIR) + "/robots/armar3/armar3.eef.yaml";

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
  ASSERT_TRUE(lp.Plan("left", arm_, state_.names, state_.positions, w, reason)) << reason;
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
  ASSERT_TRUE(lp.Plan("left", {}, state_.names, state_.positions, w, reason)) << reason;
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
  std::string reason;
  EXPECT_FALSE(lp.Plan("middle", arm_, state_.names, state_.positions, w, reason));
  EXPECT_NE(reason.find("unknown end effector 'middle'"), std::string::npos);

  State partial;
  partial.names.erase(partial.names.begin() + 4);  // elbow_left
  partial.positions.erase(partial.positions.begin() + 4);
  EXPECT_FALSE(lp.Plan("left", arm_, partial.names, partial.positions, w, reason));
  EXPECT_NE(reason.find("no 'elbow_left'"), std::string::npos);
  EXPECT_TRUE(w.empty());

  LiftParams tiny;
  tiny.max_joint_step = 1e-4;  // any real motion counts as a branch jump
  const LiftPlanner strict(kUrdf, kEef, tiny);
  EXPECT_FALSE(strict.Plan("left", arm_, state_.names, state_.positions, w, reason));
  EXPECT_NE(reason.find("IK jumped"), std::string::npos);
  EXPECT_TRUE(w.empty());

  LiftParams far;
  far.height = 0.5;  // half a metre up in one step from a bent arm: out of reach
  far.steps = 1;
  const LiftPlanner reach(kUrdf, kEef, far);
  EXPECT_FALSE(reach.Plan("left", arm_, state_.names, state_.positions, w, reason));
  EXPECT_FALSE(reason.empty());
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
  EXPECT_THROW(LiftPlanner("/nonexistent.urdf", kEef, LiftParams{}), InputError);
}

}  // namespace
}  // namespace ambidex::grasp_task
