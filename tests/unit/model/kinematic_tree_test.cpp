/// KinematicTree and Chain: URDF loading and its errors, limits, forward kinematics consistency,
/// and Jacobians against finite differences. Robot-agnostic checks run on small inline URDFs and
/// on ARMAR-III.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/model/toy_urdf.hpp"

namespace ambidex::model {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kArmar = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";

using test_support::WriteTempFile;

TEST(KinematicTreeTest, LoadsLinksJointsAndLimits) {
  const auto tree = KinematicTree::FromUrdfString(kToyUrdf, "toy.urdf");
  EXPECT_EQ(tree.name(), "toy");
  EXPECT_EQ(tree.num_links(), 6);
  EXPECT_EQ(tree.num_joints(), 5);
  EXPECT_EQ(tree.num_dofs(), 4);
  EXPECT_EQ(tree.link(0).name, "base");
  for (int l = 1; l < tree.num_links(); ++l) {
    EXPECT_LT(tree.link(l).parent_link, l);  // parents first
  }
  const Joint& j1 = tree.joint(tree.JointIndex("j1"));
  EXPECT_EQ(j1.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(j1.limits.lower, -1.0);
  EXPECT_DOUBLE_EQ(j1.limits.upper, 2.0);
  EXPECT_DOUBLE_EQ(j1.limits.velocity, 1.5);
  EXPECT_DOUBLE_EQ(j1.limits.effort, 10.0);
  EXPECT_NEAR(j1.axis.norm(), 1.0, 1e-12);
  const Joint& j2 = tree.joint(tree.JointIndex("j2"));
  EXPECT_EQ(j2.type, JointType::kContinuous);
  EXPECT_TRUE(std::isinf(j2.limits.lower) && j2.limits.lower < 0);
  EXPECT_TRUE(std::isinf(j2.limits.upper) && j2.limits.upper > 0);
  EXPECT_EQ(tree.joint(tree.JointIndex("j3")).type, JointType::kPrismatic);
  EXPECT_EQ(tree.joint(tree.JointIndex("fix")).dof, -1);
  EXPECT_EQ(tree.DofIndex("j1"), 0);
  EXPECT_EQ(tree.DofIndex("j4"), 3);
  EXPECT_THROW(tree.DofIndex("fix"), InputError);
  EXPECT_THROW(tree.LinkIndex("nope"), InputError);
  EXPECT_EQ(tree.FindJoint("nope"), -1);

  Eigen::VectorXd q(4);
  q << 0.5, 100.0, 0.1, 0.0;  // continuous joints have no position limit
  EXPECT_TRUE(tree.WithinLimits(q));
  q[2] = 0.31;
  EXPECT_FALSE(tree.WithinLimits(q));
  EXPECT_TRUE(tree.WithinLimits(q, 0.02));
  EXPECT_DOUBLE_EQ(tree.velocity_limits()[2], 0.5);
  EXPECT_DOUBLE_EQ(tree.effort_limits()[2], 100.0);
}

TEST(KinematicTreeTest, CollisionShapesAndInertials) {
  const auto tree = KinematicTree::FromUrdfString(kToyUrdf, "toy.urdf");
  const Link& a = tree.link(tree.LinkIndex("a"));
  ASSERT_EQ(a.collision.size(), 1u);
  EXPECT_EQ(a.collision[0].shape.type, geometry::ShapeType::kBox);
  EXPECT_TRUE(a.collision[0].shape.size.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(a.collision[0].pose.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
  const Link& c = tree.link(tree.LinkIndex("c"));
  ASSERT_EQ(c.collision.size(), 2u);
  EXPECT_EQ(c.collision[0].shape.type, geometry::ShapeType::kSphere);
  EXPECT_DOUBLE_EQ(c.collision[0].shape.size.x(), 0.05);
  EXPECT_EQ(c.collision[1].shape.type, geometry::ShapeType::kCylinder);
  EXPECT_DOUBLE_EQ(c.collision[1].shape.size.y(), 0.4);
  const Link& b = tree.link(tree.LinkIndex("b"));
  EXPECT_DOUBLE_EQ(b.inertial.mass, 2.0);
  EXPECT_TRUE(b.inertial.com.isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_DOUBLE_EQ(b.inertial.inertia(2, 2), 3.0);
}

// The toy FK by hand: composing the URDF origins and joint motions with Eigen's own types.
TEST(KinematicTreeTest, ForwardKinematicsMatchesHandComposition) {
  const auto tree = KinematicTree::FromUrdfString(kToyUrdf, "toy.urdf");
  Eigen::VectorXd q(4);
  q << 0.7, -1.2, 0.15, 2.0;
  std::vector<Eigen::Isometry3d> poses(tree.num_links());
  tree.ForwardKinematics(q, poses);
  // Every factor as an Isometry3d (Eigen's mixed Translation * Matrix3d products are not
  // rigid-transform compositions).
  auto origin = [](double x, double y, double z, double r, double p, double w) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z);
    t.linear() = Eigen::Matrix3d(Eigen::AngleAxisd(w, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()));
    return t;
  };
  auto rot = [](double q, const Eigen::Vector3d& axis) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix();
    return t;
  };
  Eigen::Isometry3d t = origin(0, 0, 0.5, 0.1, 0.2, 0.3) * rot(0.7, Eigen::Vector3d(1, 1, 0));
  EXPECT_TRUE(poses[tree.LinkIndex("a")].isApprox(t, 1e-12));
  t = t * origin(0.3, 0, 0, 0, 1.5707963, 0) * rot(-1.2, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(poses[tree.LinkIndex("b")].isApprox(t, 1e-12));
  t = t * origin(0, 0.2, 0, 0, 0, 0) * origin(0, 0.15, 0, 0, 0, 0);
  EXPECT_TRUE(poses[tree.LinkIndex("c")].isApprox(t, 1e-12));
  t = t * origin(0.05, 0, 0.1, 0.5, 0, 0);
  EXPECT_TRUE(poses[tree.LinkIndex("d")].isApprox(t, 1e-12));
  t = t * origin(0, 0, 0.2, 0, 0, 0) * rot(2.0, -Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(poses[tree.LinkIndex("e")].isApprox(t, 1e-12));
}

// ---------------------------------------------------------------- bad URDFs

void ExpectLoadError(const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = WriteTempFile("bad.urdf", text);
  try {
    (void)KinematicTree::FromUrdfFile(path);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    for (const auto& p : parts)
      EXPECT_THAT(e.what(), HasSubstr(p));
  }
}

TEST(KinematicTreeTest, MissingFileIsAnInputError) {
  try {
    (void)KinematicTree::FromUrdfFile("/nonexistent/robot.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/nonexistent/robot.urdf"), HasSubstr("cannot open")));
  }
}

TEST(KinematicTreeTest, BrokenXmlNamesTheLine) {
  ExpectLoadError("<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n", {":2", "not a valid XML"});
}

TEST(KinematicTreeTest, UnknownParentLinkNamesTheJoint) {
  ExpectLoadError(R"(<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="j" type="fixed">
    <parent link="ghost"/><child link="b"/>
  </joint>
</robot>)",
                  {":4:", "joint 'j'", "unknown parent link 'ghost'"});
}

TEST(KinematicTreeTest, JointWithoutLimitsNamesTheJoint) {
  ExpectLoadError(R"(<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="elbow" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
  </joint>
</robot>)",
                  {":3:", "joint 'elbow'", "no <limit"});
}

TEST(KinematicTreeTest, OtherStructuralErrors) {
  ExpectLoadError("<notarobot/>", {"no <robot>"});
  ExpectLoadError(R"(<robot name="r"><link name="a"/><link name="b"/>
  <joint name="j" type="floating"><parent link="a"/><child link="b"/></joint></robot>)",
                  {"joint 'j'", "type 'floating'"});
  ExpectLoadError(R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="j2" type="fixed"><parent link="b"/><child link="c"/></joint></robot>)",
                  {"joint 'j2'", "already has a parent"});
  ExpectLoadError(R"(<robot name="r"><link name="a"><collision><geometry><mesh filename="x.stl"/>
  </geometry></collision></link></robot>)",
                  {"link 'a'", "mesh"});
}

// The toy robot with its text `from` replaced by `to` (which must occur once).
std::string ToyWith(const std::string& from, const std::string& to) {
  std::string text = kToyUrdf;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The line of `needle` in the toy robot, as ":<line>:".
std::string ToyLine(const std::string& needle) {
  const std::string text = kToyUrdf;
  const auto at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return ":" + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n')) + ":";
}

// Physically meaningless numbers are refused with the file, the line, the element and why
// (urdfdom accepted them all: the demo even ran on a robot with a negative mass).
TEST(KinematicTreeTest, MeaninglessNumbersNameTheLineAndElement) {
  struct Case {
    std::string from, to, line_of, why;
  };
  const std::vector<Case> cases = {
      {R"(<mass value="2"/>)", R"(<mass value="nan"/>)", "<mass", "'nan' is not finite"},
      {R"(<mass value="2"/>)", R"(<mass value="-2"/>)", "<mass", "must not be negative"},
      {R"(<mass value="2"/>)", R"(<mass/>)", "<mass", "<mass> has no value attribute"},
      {R"(<mass value="2"/>)", R"(<mass value="2kg"/>)", "<mass", "'2kg' is not a number"},
      {R"(ixx="1")", R"(ixx="NaN")", "<inertia", "not finite"},
      {R"(iyy="2")", R"(iyy="-2")", "<inertia", "must not be negative"},
      {R"(ixy="0")", R"(ixy="inf")", "<inertia", "not finite"},
      {R"(<box size="0.1 0.2 0.3"/>)", R"(<box size="0.1 -0.2 0.3"/>)", "<box", "must be positive"},
      {R"(<box size="0.1 0.2 0.3"/>)", R"(<box size="0.1 0.2"/>)", "<box", "2 numbers, not 3"},
      {R"(<sphere radius="0.05"/>)", R"(<sphere radius="0"/>)", "<sphere", "must be positive"},
      {R"(<cylinder radius="0.02" length="0.4"/>)", R"(<cylinder radius="0.02" length="-1"/>)",
       "<cylinder", "must be positive"},
      {R"(<cylinder radius="0.02" length="0.4"/>)", R"(<cylinder radius="nan" length="0.4"/>)",
       "<cylinder", "not finite"},
      {R"(<origin xyz="0 0 0.5" rpy="0.1 0.2 0.3"/>)",
       R"(<origin xyz="0 0 inf" rpy="0.1 0.2 0.3"/>)", "<origin xyz=\"0 0 0.5\"",
       "'inf' is not finite"},
      {R"(<origin xyz="0.1 0 0"/>)", R"(<origin xyz="0.1 0 0" rpy="0 nan 0"/>)",
       "<origin xyz=\"0.1 0 0\"", "'nan' is not finite"},
      {R"(lower="-1" upper="2")", R"(lower="2" upper="-1")", "lower=\"-1\"",
       "lower 2 is above upper -1"},
      {R"(lower="-1" upper="2")", R"(lower="nan" upper="2")", "lower=\"-1\"", "not finite"},
      {R"(velocity="1.5")", R"(velocity="nan")", "velocity=\"1.5\"", "not finite"},
      {R"(velocity="1.5")", R"(velocity="-1.5")", "velocity=\"1.5\"", "must not be negative"},
      {R"(effort="10")", R"(effort="-10")", "effort=\"10\"", "must not be negative"},
      {R"(<axis xyz="1 1 0"/>)", R"(<axis xyz="0 0 0"/>)", "<axis xyz=\"1 1 0\"",
       "the axis is zero"},
      {R"(<axis xyz="1 1 0"/>)", R"(<axis xyz="1 nan 0"/>)", "<axis xyz=\"1 1 0\"", "not finite"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.to);
    ExpectLoadError(ToyWith(c.from, c.to), {ToyLine(c.line_of), c.why});
  }
  // Owner and element are named: "link 'b': <mass value="-2">: must not be negative".
  ExpectLoadError(ToyWith(R"(<mass value="2"/>)", R"(<mass value="-2"/>)"),
                  {"link 'b': <mass value=\"-2\">: must not be negative"});
  ExpectLoadError(ToyWith(R"(velocity="1.5")", R"(velocity="nan")"),
                  {"joint 'j1': <limit velocity=\"nan\">"});
  // Zero mass, a continuous joint without position limits and a fixed joint's unused zero axis
  // stay accepted.
  EXPECT_NO_THROW(KinematicTree::FromUrdfString(
      ToyWith(R"(<origin xyz="0.05 0 0.1" rpy="0.5 0 0"/>)",
              R"(<origin xyz="0.05 0 0.1" rpy="0.5 0 0"/><axis xyz="0 0 0"/>)"),
      "fixed_zero_axis.urdf"));
  EXPECT_NO_THROW(KinematicTree::FromUrdfString(
      ToyWith(R"(<mass value="2"/>)", R"(<mass value="0"/>)"), "zero_mass.urdf"));
}

// urdfdom's own refusals (several roots, a loop, no robot name) are found first, with the line:
// urdfdom's messages named a line of its own source file.
TEST(KinematicTreeTest, TreeErrorsNameTheUrdfLine) {
  ExpectLoadError(R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
</robot>)",
                  {":3:", "2 root links", "'a' (line 2), 'b' (line 3)"});
  ExpectLoadError(R"(<robot name="r">
  <link name="root"/><link name="a"/>
  <joint name="up" type="fixed"><parent link="root"/><child link="root"/></joint>
</robot>)",
                  {":3:", "joint 'up' is part of a loop", "link 'root'"});
  ExpectLoadError(R"(<robot name="r">
  <link name="root"/><link name="a"/><link name="b"/>
  <joint name="j0" type="fixed"><parent link="root"/><child link="c"/></joint>
  <link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint>
</robot>)",
                  {":6:", "joint 'j2' is part of a loop", "link 'a'"});
  ExpectLoadError("<robot>\n  <link name=\"a\"/>\n</robot>", {":1:", "<robot> without a name"});
  // No urdfdom source path in any message.
  try {
    (void)KinematicTree::FromUrdfString(
        R"(<robot name="r"><link name="a"/><link name="b"/></robot>)", "two_roots.urdf");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), Not(HasSubstr(".cpp")));
  }
}

// ---------------------------------------------------------------- chains

TEST(ChainTest, FromJointsValidatesThePath) {
  const auto tree = KinematicTree::FromUrdfFile(kArmar);
  const std::vector<std::string> arm = {"shoulder_1_left", "shoulder_2_left", "upperarm_left",
                                        "elbow_left",      "underarm_left",   "wrist_1_left",
                                        "wrist_2_left"};
  const Chain chain = Chain::FromJoints(tree, arm, "tcp_left");
  EXPECT_EQ(chain.size(), 7);
  EXPECT_EQ(tree.link(chain.root_link()).name, "hip_yaw_link");
  EXPECT_EQ(chain.joint_names(), arm);
  EXPECT_EQ(tree.link(chain.tip_link()).name, "tcp_left");
  EXPECT_EQ(chain.ColumnOfJoint(tree.JointIndex("hip_yaw")), -1);
  EXPECT_EQ(chain.ColumnOfJoint(tree.JointIndex("elbow_left")), 3);
  EXPECT_NEAR(chain.lower_limits()[3], -2.1461, 1e-4);

  std::vector<std::string> skip = arm;
  skip.erase(skip.begin() + 2);
  EXPECT_THROW(Chain::FromJoints(tree, skip, "tcp_left"), InputError);
  EXPECT_THROW(Chain::FromJoints(tree, arm, "tcp_right"), InputError);
  const std::vector<std::string> nope = {"nope"};
  EXPECT_THROW(Chain::FromJoints(tree, nope, "tcp_left"), InputError);
  EXPECT_THROW(Chain::FromLinks(tree, "hand_left", "tcp_right"), InputError);
  const Chain whole = Chain::FromLinks(tree, "base_link", "tcp_right");
  EXPECT_EQ(whole.size(), 10);
  EXPECT_EQ(whole.joint_names().front(), "hip_pitch");
}

Eigen::VectorXd RandomConfiguration(const KinematicTree& tree, std::mt19937& rng) {
  Eigen::VectorXd q(tree.num_dofs());
  for (int d = 0; d < tree.num_dofs(); ++d) {
    const double lo = std::isfinite(tree.lower_limits()[d]) ? tree.lower_limits()[d] : -3.0;
    const double hi = std::isfinite(tree.upper_limits()[d]) ? tree.upper_limits()[d] : 3.0;
    q[d] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

TEST(ChainTest, ChainFkAgreesWithTreeFk) {
  const auto tree = KinematicTree::FromUrdfFile(kArmar);
  const Chain chain = Chain::FromLinks(tree, "base_link", "tcp_left");
  const Chain arm = Chain::FromLinks(tree, "hip_yaw_link", "tcp_right");
  std::mt19937 rng(3);
  std::vector<Eigen::Isometry3d> poses(tree.num_links()), partial(tree.num_links());
  std::vector<Eigen::Isometry3d> joint_poses(chain.size() + 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(tree, rng);
    tree.ForwardKinematics(q, poses);
    Eigen::VectorXd qc(chain.size());
    chain.Gather(q, qc);
    EXPECT_TRUE(chain.TipPose(qc).isApprox(poses[chain.tip_link()], 1e-12));
    chain.JointLinkPoses(qc, joint_poses);
    for (int k = 0; k < chain.size(); ++k) {
      const int child = tree.joint(chain.joints()[k]).child_link;
      EXPECT_TRUE(joint_poses[k].isApprox(poses[child], 1e-12)) << k;
    }
    // Arm chain rooted at the torso: compose with the torso pose.
    Eigen::VectorXd qa(arm.size());
    arm.Gather(q, qa);
    EXPECT_TRUE((poses[arm.root_link()] * arm.TipPose(qa)).isApprox(poses[arm.tip_link()], 1e-12));
    // Sub-chain FK: only the path is updated, from a valid root pose.
    for (auto& p : partial)
      p.setIdentity();
    partial[0] = poses[0];
    tree.ForwardKinematics(chain, q, partial);
    for (int l : chain.path_links())
      EXPECT_TRUE(partial[l].isApprox(poses[l], 1e-12));
    EXPECT_TRUE(partial[tree.LinkIndex("tcp_right")].isApprox(Eigen::Isometry3d::Identity()));
    // Scatter is the inverse of Gather.
    Eigen::VectorXd back = Eigen::VectorXd::Zero(tree.num_dofs());
    chain.Scatter(qc, back);
    for (int k = 0; k < chain.size(); ++k)
      EXPECT_EQ(back[chain.dofs()[k]], q[chain.dofs()[k]]);
  }
}

/// Central finite differences of the tip pose: linear velocity and angular velocity (from the
/// rotation's log) per unit joint motion.
Eigen::Matrix<double, 6, Eigen::Dynamic> NumericJacobian(const Chain& chain,
                                                         const Eigen::VectorXd& q) {
  const double h = 1e-6;
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, chain.size());
  for (int k = 0; k < chain.size(); ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const Eigen::Isometry3d tp = chain.TipPose(qp), tm = chain.TipPose(qm);
    j.col(k).head<3>() = (tp.translation() - tm.translation()) / (2 * h);
    const Eigen::AngleAxisd d(tp.linear() * tm.linear().transpose());
    j.col(k).tail<3>() = d.axis() * d.angle() / (2 * h);
  }
  return j;
}

TEST(ChainTest, JacobianMatchesFiniteDifferences) {
  const auto tree = KinematicTree::FromUrdfFile(kArmar);
  const auto toy = KinematicTree::FromUrdfString(kToyUrdf, "toy.urdf");
  std::mt19937 rng(11);
  for (const auto* t : {&tree, &toy}) {
    const Chain chain = t == &tree ? Chain::FromLinks(tree, "base_link", "tcp_right")
                                   : Chain::FromLinks(toy, "base", "e");
    std::vector<Eigen::Isometry3d> poses(t->num_links());
    Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, chain.size()), jt(6, chain.size());
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(*t, rng);
      Eigen::VectorXd qc(chain.size());
      chain.Gather(q, qc);
      Eigen::Isometry3d tip;
      chain.Jacobian(qc, j, &tip);
      EXPECT_TRUE(tip.isApprox(chain.TipPose(qc), 1e-12));
      EXPECT_LT((j - NumericJacobian(chain, qc)).cwiseAbs().maxCoeff(), 1e-6) << trial;
      // The tree Jacobian of the same link agrees.
      t->ForwardKinematics(q, poses);
      t->Jacobian(chain, chain.tip_link(), poses, jt);
      EXPECT_LT((j - jt).cwiseAbs().maxCoeff(), 1e-12) << trial;
    }
  }
}

TEST(ChainTest, TreeJacobianOfAnyLinkAndPoint) {
  const auto tree = KinematicTree::FromUrdfFile(kArmar);
  const Chain chain = Chain::FromLinks(tree, "base_link", "tcp_left");
  const int elbow = tree.LinkIndex("elbow_left_link");
  const Eigen::Vector3d point(0.02, -0.05, 0.1);
  std::mt19937 rng(5);
  std::vector<Eigen::Isometry3d> poses(tree.num_links()), pp(tree.num_links()),
      pm(tree.num_links());
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, chain.size());
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(tree, rng);
    tree.ForwardKinematics(q, poses);
    tree.Jacobian(chain, elbow, poses, j, point);
    for (int k = 0; k < chain.size(); ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[chain.dofs()[k]] += 1e-6;
      qm[chain.dofs()[k]] -= 1e-6;
      tree.ForwardKinematics(qp, pp);
      tree.ForwardKinematics(qm, pm);
      const Eigen::Vector3d v = (pp[elbow] * point - pm[elbow] * point) / 2e-6;
      EXPECT_LT((j.col(k).head<3>() - v).norm(), 1e-6) << k;
    }
    // Joints after the elbow do not move it.
    for (int k = 7; k < chain.size(); ++k)
      EXPECT_TRUE(j.col(k).isZero()) << k;
    EXPECT_FALSE(j.col(6).isZero());
  }
}

}  // namespace
}  // namespace ambidex::model
