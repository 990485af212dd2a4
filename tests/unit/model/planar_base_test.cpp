// The holonomic base of an end-effector file (planar_base.hpp): ARMAR-III's platform block, the
// tree with the base above base_link (FK and Jacobians of the whole chain against the
// fixed-base tree, for random configurations), and malformed blocks refused naming the place.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/planar_base.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::model {
namespace {

const std::string kDir = AMBIDEX_SOURCE_DIR "/robots/armar3";
const std::string kUrdf = kDir + "/armar3.urdf";
const std::string kEef = kDir + "/armar3.eef.yaml";

PlanarBase Armar3Base() {
  const auto base = ReadPlanarBase(kEef);
  EXPECT_TRUE(base.has_value());
  return base.value_or(PlanarBase{});
}

// A uniform configuration within the limits (the yaw of the base over its whole range).
Eigen::VectorXd Random(const KinematicTree& tree, std::mt19937& rng) {
  Eigen::VectorXd q(tree.num_dofs());
  for (int i = 0; i < tree.num_dofs(); ++i) {
    std::uniform_real_distribution<double> u(tree.lower_limits()[i], tree.upper_limits()[i]);
    q[i] = u(rng);
  }
  return q;
}

TEST(PlanarBase, Armar3DeclaresThePlatformOfTheSimoxModel) {
  const PlanarBase base = Armar3Base();
  EXPECT_EQ(base.parent_frame, "odom");
  EXPECT_EQ(base.joints(),
            (std::array<std::string, 3>{"platform_x", "platform_y", "platform_yaw"}));
  // Simox: X_Platform 5 m and Y_Platform 10 m of travel, Yaw_Platform +-360 deg at 1 rad/s.
  EXPECT_DOUBLE_EQ(base.x.limits.upper - base.x.limits.lower, 5.0);
  EXPECT_DOUBLE_EQ(base.y.limits.upper - base.y.limits.lower, 10.0);
  EXPECT_DOUBLE_EQ(base.yaw.limits.upper, 2.0 * M_PI);
  EXPECT_DOUBLE_EQ(base.yaw.limits.velocity, 1.0);
  // The end-effector set reads the same block.
  const auto tree = KinematicTree::FromUrdfFile(kUrdf);
  const auto set = EndEffectorSet::Load(kEef, tree);
  ASSERT_TRUE(set.platform().has_value());
  EXPECT_EQ(set.platform()->joints(), base.joints());
}

TEST(PlanarBase, TheTreeWithTheBaseMovesTheFixedBaseTreeRigidly) {
  const auto fixed = KinematicTree::FromUrdfFile(kUrdf);
  const PlanarBase base = Armar3Base();
  const auto mobile = LoadWithPlanarBase(kUrdf, base);
  ASSERT_EQ(mobile.num_dofs(), fixed.num_dofs() + 3);
  EXPECT_EQ(mobile.link(0).name, "odom");
  EXPECT_EQ(mobile.num_links(), fixed.num_links() + 3);
  for (int i = 0; i < 3; ++i) {
    const Joint& j = mobile.dof_joint(i);
    EXPECT_EQ(j.name, base.joints()[static_cast<std::size_t>(i)]);
    EXPECT_EQ(j.type, i < 2 ? JointType::kPrismatic : JointType::kRevolute);
  }
  EXPECT_DOUBLE_EQ(mobile.velocity_limits()[0], base.x.limits.velocity);
  EXPECT_DOUBLE_EQ(mobile.lower_limits()[1], base.y.limits.lower);

  std::mt19937 rng(7);
  std::vector<Eigen::Isometry3d> fixed_poses(fixed.num_links()), mobile_poses(mobile.num_links());
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = Random(mobile, rng);
    Eigen::VectorXd q_fixed(fixed.num_dofs());
    for (int d = 0; d < fixed.num_dofs(); ++d)
      q_fixed[d] = q[mobile.DofIndex(fixed.dof_joint(d).name)];
    fixed.ForwardKinematics(q_fixed, fixed_poses);
    mobile.ForwardKinematics(q, mobile_poses);
    const Eigen::Isometry3d odom_base =
        Eigen::Translation3d(q[0], q[1], 0.0) * Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitZ());
    for (int l = 0; l < fixed.num_links(); ++l) {
      const Eigen::Isometry3d want = odom_base * fixed_poses[static_cast<std::size_t>(l)];
      const Eigen::Isometry3d& got =
          mobile_poses[static_cast<std::size_t>(mobile.LinkIndex(fixed.link(l).name))];
      ASSERT_LT((got.matrix() - want.matrix()).norm(), 1e-9) << fixed.link(l).name;
    }
  }
}

TEST(PlanarBase, TheJacobianOfTheWholeChainMatchesFiniteDifferences) {
  const auto mobile = LoadWithPlanarBase(kUrdf, Armar3Base());
  const auto set = EndEffectorSet::Load(kEef, mobile);
  std::vector<std::string> joints = {"platform_x", "platform_y", "platform_yaw"};
  const auto& left = set.Get("left");
  joints.insert(joints.end(), left.prefix_joints.begin(), left.prefix_joints.end());
  joints.insert(joints.end(), left.chain.begin(), left.chain.end());
  const Chain chain = Chain::FromJoints(mobile, joints, left.tcp_link);
  ASSERT_EQ(chain.size(), 13);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(chain.size());
    for (int i = 0; i < chain.size(); ++i) {
      std::uniform_real_distribution<double> u(chain.lower_limits()[i], chain.upper_limits()[i]);
      q[i] = u(rng);
    }
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, chain.size());
    chain.Jacobian(q, jacobian);
    const Eigen::Isometry3d tip = chain.TipPose(q);
    // The base's columns in closed form: x and y translate, yaw turns about the base's z axis.
    EXPECT_LT(
        (jacobian.col(0) - (Eigen::Matrix<double, 6, 1>() << 1, 0, 0, 0, 0, 0).finished()).norm(),
        1e-9);
    EXPECT_LT(
        (jacobian.col(1) - (Eigen::Matrix<double, 6, 1>() << 0, 1, 0, 0, 0, 0).finished()).norm(),
        1e-9);
    const Eigen::Vector3d r = tip.translation() - Eigen::Vector3d(q[0], q[1], 0.0);
    EXPECT_NEAR(jacobian(0, 2), -r.y(), 1e-9);
    EXPECT_NEAR(jacobian(1, 2), r.x(), 1e-9);
    EXPECT_NEAR(jacobian(5, 2), 1.0, 1e-12);
    // Every column's linear part against a central difference of the tip position.
    for (int i = 0; i < chain.size(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd a = q, b = q;
      a[i] += h;
      b[i] -= h;
      const Eigen::Vector3d numeric =
          (chain.TipPose(a).translation() - chain.TipPose(b).translation()) / (2 * h);
      EXPECT_LT((jacobian.col(i).head<3>() - numeric).norm(), 1e-6) << joints[i];
    }
  }
}

// The platform block `block` in place of the ARMAR-III one; what ReadPlanarBase says.
std::string ErrorOf(const std::string& block) {
  const std::string path = (test_support::TestTempDir() / "planar_base.eef.yaml").string();
  std::ofstream(path) << "robot: armar3\n" << block << "end_effectors: {}\n";
  try {
    (void)ReadPlanarBase(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PlanarBase, AMalformedBlockIsRefusedNamingTheFileLineAndField) {
  const std::string x = "  x: {joint: px, lower: -1, upper: 1, velocity: 1}\n";
  const std::string y = "  y: {joint: py, lower: -1, upper: 1, velocity: 1}\n";
  const std::string yaw = "  yaw: {joint: pyaw, lower: -3, upper: 3, velocity: 1}\n";
  EXPECT_EQ(ErrorOf("platform:\n" + x + y + yaw), "");
  EXPECT_NE(ErrorOf("platform:\n" + x + y).find(":3:3: 'platform' is missing the key 'yaw'"),
            std::string::npos)
      << ErrorOf("platform:\n" + x + y);
  EXPECT_NE(ErrorOf("platform:\n  x: {joint: px, lower: 1, upper: -1, velocity: 1}\n" + y + yaw)
                .find(":3:6: 'platform.x': lower 1 must be below upper -1"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("platform:\n" + x + "  y: {joint: py, lower: -1, upper: 1, velocity: 0}\n" + yaw)
          .find("'platform.y': velocity must be positive, got 0"),
      std::string::npos);
  EXPECT_NE(ErrorOf("platform:\n" + x + y +
                    "  yaw: {joint: pyaw, lower: .nan, upper: 3, "
                    "velocity: 1}\n")
                .find("'platform.yaw'.lower must be finite"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("platform:\n" + x + "  y: {joint: px, lower: -1, upper: 1, velocity: 1}\n" + yaw)
          .find("four different names"),
      std::string::npos);
  EXPECT_NE(ErrorOf("platform:\n  z: 1\n" + x + y + yaw).find("unknown key 'z' in 'platform'"),
            std::string::npos);
  // The link between x and y is px_link: a joint of that name would clash with it in the URDF.
  EXPECT_NE(
      ErrorOf("platform:\n" + x + "  y: {joint: px_link, lower: -1, upper: 1, velocity: 1}\n" + yaw)
          .find("another's name + '_link'"),
      std::string::npos);
  EXPECT_NE(ErrorOf("platform:\n" + x + y +
                    "  yaw: {joint: 'a\"b', lower: -3, upper: 3, "
                    "velocity: 1}\n")
                .find("is no link or joint name"),
            std::string::npos);
}

TEST(PlanarBase, ANameTheUrdfHasAlreadyIsRefused) {
  PlanarBase base = Armar3Base();
  base.yaw.joint = "hip_yaw";
  std::ifstream in(kUrdf);
  const std::string xml((std::istreambuf_iterator<char>(in)), {});
  try {
    (void)WithPlanarBase(xml, kUrdf, base);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'hip_yaw' is in the URDF"), std::string::npos)
        << e.what();
  }
  base = Armar3Base();
  base.parent_frame = "base_link";
  EXPECT_THROW((void)WithPlanarBase(xml, kUrdf, base), InputError);
}

}  // namespace
}  // namespace ambidex::model
