// HeadAim on ARMAR-III: the aimed configuration puts points all over the sideboard at the image
// centre (the cameras' mean optical axis through the point), moves only the given joints, stays
// inside the limits, and says when a point cannot be reached.
#include "components/grasp_task/head_aim.hpp"

#include <random>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"

namespace ambidex::grasp_task {
namespace {

class HeadAimTest : public ::testing::Test {
 protected:
  HeadAimTest()
      : tree_(model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf")),
        aim_(tree_, {"neck_1_pitch", "neck_3_yaw", "head_tilt"}) {}
  model::KinematicTree tree_;
  HeadAim aim_;
};

TEST_F(HeadAimTest, PointsOnTheSideboardEndAtTheImageCentre) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> x(0.4, 0.8), y(-0.35, 0.35), z(0.85, 1.15);
  const Eigen::VectorXd q0 = tree_.NeutralConfiguration();
  int far_off = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(x(rng), y(rng), z(rng));
    const HeadAimResult r = aim_.Solve(q0, p);
    ASSERT_TRUE(r.ok) << p.transpose() << ": error " << r.error;
    EXPECT_LE(aim_.Error(r.q, p), 0.01 + 1e-9);
    EXPECT_NEAR(r.initial_error, aim_.Error(q0, p), 1e-12);
    far_off += r.initial_error > 0.3 ? 1 : 0;
    for (int dof = 0; dof < tree_.num_dofs(); ++dof) {
      const std::string& name = tree_.dof_joint(dof).name;
      const bool aimed = name == "neck_1_pitch" || name == "neck_3_yaw" || name == "head_tilt";
      if (!aimed) {
        EXPECT_EQ(r.q[dof], q0[dof]) << name;
      }
      EXPECT_GE(r.q[dof], tree_.lower_limits()[dof]);
      EXPECT_LE(r.q[dof], tree_.upper_limits()[dof]);
    }
  }
  EXPECT_GT(far_off, 100) << "the points should start well off the centre";
}

TEST_F(HeadAimTest, APointBehindTheRobotCannotBeAimedAt) {
  const HeadAimResult r = aim_.Solve(tree_.NeutralConfiguration(), Eigen::Vector3d(-1.0, 0, 1.4));
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.error, 0.5);
}

TEST_F(HeadAimTest, AnUnknownJointOrCameraIsBadInput) {
  EXPECT_THROW(HeadAim(tree_, {"neck_9"}), InputError);
  EXPECT_THROW(HeadAim(tree_, {"neck_1_pitch"}, "no_camera"), InputError);
}

}  // namespace
}  // namespace ambidex::grasp_task
