/// The kinematics hot paths (tree FK, sub-chain FK, chain FK, Jacobians, limit checks) do not
/// allocate: counted with a replaced global operator new in this test binary only.
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::model {
namespace {

TEST(NoAllocationTest, KinematicsHotPaths) {
  const std::string dir = AMBIDEX_SOURCE_DIR "/robots/armar3";
  const auto tree = KinematicTree::FromUrdfFile(dir + "/armar3.urdf");
  const auto eefs = EndEffectorSet::Load(dir + "/armar3.eef.yaml", tree);
  const Chain chain = eefs.MakeChain(tree, "left", true);
  std::vector<Eigen::Isometry3d> poses(tree.num_links());
  std::vector<Eigen::Isometry3d> joint_poses(chain.size() + 1);
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, chain.size());
  Eigen::VectorXd q = tree.NeutralConfiguration();
  Eigen::VectorXd qc(chain.size());
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.3, 0.3);

  const long before = test_support::AllocationCount();
  double sink = 0.0;
  for (int i = 0; i < 100; ++i) {
    for (int d = 0; d < q.size(); ++d)
      q[d] = u(rng);
    tree.ForwardKinematics(q, poses);
    tree.ForwardKinematics(chain, q, poses);
    tree.Jacobian(chain, chain.tip_link(), poses, j);
    chain.Gather(q, qc);
    chain.Scatter(qc, q);
    const Eigen::Isometry3d tip = chain.TipPose(qc);
    chain.Jacobian(qc, j);
    chain.JointLinkPoses(qc, joint_poses);
    sink += tip.translation().x() + j(0, 0) + (tree.WithinLimits(q) ? 1.0 : 0.0) +
            (eefs.IsDisabled(1, 2) ? 1.0 : 0.0);
  }
  EXPECT_EQ((test_support::AllocationCount() - before), 0);
  EXPECT_TRUE(std::isfinite(sink));
  // The counter works: a vector allocates.
  std::vector<int>* v = new std::vector<int>(10);
  EXPECT_GT((test_support::AllocationCount() - before), 0);
  delete v;
}

}  // namespace
}  // namespace ambidex::model
