// The ARMAR-III collision model (URDF + eef file through the adapter) in the kitchen scenes: the
// scenes load and validate against the robot, the start is collision-free, and the grasps are
// reachable as each scene promises (checked with a small damped-least-squares IK here, so that the
// scene numbers do not depend on the planner's IK).
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/unit/collision/armar3_robot.hpp"

namespace ambidex::collision {
namespace {

const std::string& kRoot = testing::kSourceRoot;
using Robot = testing::Armar3;

const Robot& GetRobot() {
  return testing::GetArmar3();
}

std::vector<std::string> EefNames(const Robot& r) {
  std::vector<std::string> names;
  for (const auto& e : r.eefs.end_effectors())
    names.push_back(e.name);
  return names;
}

/// Damped least squares on the arm chain from `q0`, then random restarts; returns every
/// joint-limit-respecting solution within 1 mm / 0.02 rad (at most `max_solutions`).
std::vector<Eigen::VectorXd> SolveIk(const model::Chain& chain,
                                     const Eigen::Isometry3d& target_in_root, std::mt19937& rng,
                                     int restarts, int max_solutions) {
  std::vector<Eigen::VectorXd> solutions;
  const int n = chain.size();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int attempt = 0; attempt < restarts && static_cast<int>(solutions.size()) < max_solutions;
       ++attempt) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const double lo = chain.lower_limits()[i], hi = chain.upper_limits()[i];
      q[i] = attempt == 0 ? std::clamp(0.0, lo, hi) : lo + u(rng) * (hi - lo);
    }
    for (int it = 0; it < 150; ++it) {
      Eigen::Isometry3d tip;
      chain.Jacobian(q, jac, &tip);
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = target_in_root.translation() - tip.translation();
      const Eigen::AngleAxisd aa(target_in_root.linear() * tip.linear().transpose());
      e.tail<3>() = aa.axis() * aa.angle();
      if (e.head<3>().norm() < 1e-3 && e.tail<3>().norm() < 0.02) {
        solutions.push_back(q);
        break;
      }
      const Eigen::Matrix<double, 6, 6> a =
          jac * jac.transpose() + 0.01 * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::VectorXd dq = jac.transpose() * a.ldlt().solve(e);
      if (dq.norm() > 0.3) dq *= 0.3 / dq.norm();
      q = (q + dq).cwiseMax(chain.lower_limits()).cwiseMin(chain.upper_limits());
    }
  }
  return solutions;
}

/// Number of grasps of `eef` on the target for which a collision-free IK solution was found.
int ReachableGrasps(const std::string& scene_file, const std::string& eef, bool with_hip,
                    std::vector<std::string>* names) {
  const Robot& r = GetRobot();
  const scene::Scene scene = scene::LoadScene(kRoot + "/scenes/" + scene_file);
  CollisionChecker checker(MakeRobotCollisionModel(r.tree, &r.eefs),
                           CollisionWorld::FromScene(scene));
  AllowHandTouch(checker, r.tree, r.eefs, eef, *checker.world().Find(scene.target().name));
  const model::Chain chain = r.eefs.MakeChain(r.tree, eef, with_hip);
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(r.tree.num_dofs());
  std::vector<Eigen::Isometry3d> poses(r.tree.num_links());
  r.tree.ForwardKinematics(q_full, poses);
  const Eigen::Isometry3d root = poses[chain.root_link()];
  const Eigen::Isometry3d object_in_base = scene.robot_pose.inverse() * scene.target().shape.pose;
  std::mt19937 rng(3);
  int reachable = 0;
  for (const scene::Grasp& g : scene.target().GraspsFor(eef)->grasps) {
    const Eigen::Isometry3d target = root.inverse() * object_in_base * g.tcp_in_object;
    bool ok = false;
    const auto solutions = SolveIk(chain, target, rng, 40, 10);
    std::string why;
    for (const Eigen::VectorXd& q : solutions) {
      chain.Scatter(q, q_full);
      r.tree.ForwardKinematics(q_full, poses);
      const CollisionPair hit = checker.FirstCollision(poses);
      if (hit.kind == CollisionKind::kNone) {
        ok = true;
        break;
      }
      why += checker.Describe(hit) + "; ";
    }
    if (std::getenv("AMBIDEX_DEBUG_IK")) {
      std::printf("%s %s: %zu IK solutions, %s %s\n", scene_file.c_str(), g.name.c_str(),
                  solutions.size(), ok ? "free" : "blocked:", why.c_str());
    }
    if (ok) {
      ++reachable;
      if (names) names->push_back(g.name);
    }
  }
  return reachable;
}

TEST(Armar3Kitchen, AdapterKeepsEveryUrdfShapeAndTheEefIgnoredPairs) {
  const Robot& r = GetRobot();
  const RobotCollisionModel m = MakeRobotCollisionModel(r.tree, &r.eefs);
  EXPECT_EQ(m.num_links, static_cast<std::size_t>(r.tree.num_links()));
  std::size_t shapes = 0;
  for (const auto& link : r.tree.links())
    shapes += link.collision.size();
  EXPECT_EQ(m.shapes.size(), shapes);
  EXPECT_EQ(m.ignored_pairs.size(), r.eefs.disabled_pairs().size());
  const auto hand = HandLinkIndices(r.tree, r.eefs, "left");
  ASSERT_EQ(hand.size(), 2u);
  EXPECT_EQ(r.tree.link(static_cast<int>(hand[0])).name, "hand_left");
  EXPECT_THROW(HandLinkIndices(r.tree, r.eefs, "middle"), InputError);
}

// The hand's contact shapes (the eef file's contact_shapes: fingers and thumb) may touch the
// target, its palm may not; HandLinkIndices (every hand link, today's rule for an end effector
// without contact shapes) lets the palm touch too.
TEST(Armar3Kitchen, OnlyTheContactShapesOfTheHandMayTouchTheTarget) {
  const Robot& r = GetRobot();
  std::vector<Eigen::Isometry3d> poses(r.tree.num_links());
  r.tree.ForwardKinematics(Eigen::VectorXd::Zero(r.tree.num_dofs()), poses);
  const Eigen::Isometry3d hand = poses[r.tree.LinkIndex("hand_left")];
  // A 2 cm cube at a point of the hand frame (the URDF's boxes: palm z 0..0.104 around
  // (-0.009, -0.023), fingers z 0.104..0.192, thumb around (-0.082, 0, 0.065)).
  const auto checker_with_cube_at = [&](double x, double y, double z, bool contact_shapes) {
    CollisionWorld world;
    Eigen::Isometry3d at = hand;
    at.translate(Eigen::Vector3d(x, y, z));
    world.AddObject("target", {geometry::Shape::Box(0.02, 0.02, 0.02), at});
    CollisionChecker checker(MakeRobotCollisionModel(r.tree, &r.eefs), std::move(world));
    if (contact_shapes) {
      AllowHandTouch(checker, r.tree, r.eefs, "left", 0);
    } else {
      checker.AllowTouch(HandLinkIndices(r.tree, r.eefs, "left"), 0);
    }
    return checker;
  };
  const std::vector<double> speed(poses.size(), 1.0);
  for (const bool contact_shapes : {true, false}) {
    CollisionChecker fingers = checker_with_cube_at(-0.009, -0.023, 0.148, contact_shapes);
    EXPECT_FALSE(fingers.InCollision(poses)) << fingers.Describe(fingers.FirstCollision(poses));
    EXPECT_GE(fingers.FreeTime(poses, speed, 0.1), 0.0);
    CollisionChecker thumb = checker_with_cube_at(-0.082, 0.0, 0.065, contact_shapes);
    EXPECT_FALSE(thumb.InCollision(poses)) << thumb.Describe(thumb.FirstCollision(poses));
    CollisionChecker palm = checker_with_cube_at(-0.009, -0.023, 0.052, contact_shapes);
    EXPECT_EQ(palm.InCollision(poses), contact_shapes);
    EXPECT_EQ(palm.FreeTime(poses, speed, 0.1) < 0.0, contact_shapes);
    if (contact_shapes) {
      EXPECT_EQ(palm.Describe(palm.FirstCollision(poses)), "link 'hand_left' vs body 'target'");
    }
  }
  // The other hand never touches: the right hand's shapes are not allowed for 'left'.
  CollisionWorld world;
  Eigen::Isometry3d at = poses[r.tree.LinkIndex("hand_right")];
  at.translate(Eigen::Vector3d(-0.009, 0.023, 0.148));
  world.AddObject("target", {geometry::Shape::Box(0.02, 0.02, 0.02), at});
  CollisionChecker other(MakeRobotCollisionModel(r.tree, &r.eefs), std::move(world));
  AllowHandTouch(other, r.tree, r.eefs, "left", 0);
  EXPECT_TRUE(other.InCollision(poses));
  EXPECT_THROW(AllowHandTouch(other, r.tree, r.eefs, "middle", 0), InputError);
}

TEST(Armar3Kitchen, ScenesLoadAndValidateAgainstTheRobot) {
  const Robot& r = GetRobot();
  std::vector<std::string> joints;
  for (int i = 0; i < r.tree.num_dofs(); ++i)
    joints.push_back(r.tree.dof_joint(i).name);
  for (const char* file :
       {"kitchen.yaml", "kitchen_right_blocked.yaml", "kitchen_unreachable.yaml"}) {
    const scene::Scene s = scene::LoadScene(kRoot + "/scenes/" + file);
    EXPECT_NO_THROW(scene::ValidateEndEffectors(s, EefNames(r))) << file;
    EXPECT_NO_THROW(scene::ValidateJoints(s, joints)) << file;
    EXPECT_EQ(s.robot,
              std::filesystem::path(kRoot + "/robots/armar3/armar3.urdf").lexically_normal())
        << file;
    EXPECT_EQ(s.target().name, "mashed_potatoes");
    EXPECT_GE(s.obstacles.size(), 4u) << file;  // the sideboard and three obstacles near the target
    EXPECT_EQ(s.target().GraspsFor("left")->grasps.size(), 10u) << file;
    EXPECT_EQ(s.target().GraspsFor("right")->grasps.size(), 10u) << file;
  }
}

TEST(Armar3Kitchen, StartConfigurationIsCollisionFree) {
  const Robot& r = GetRobot();
  for (const char* file :
       {"kitchen.yaml", "kitchen_right_blocked.yaml", "kitchen_unreachable.yaml"}) {
    const scene::Scene s = scene::LoadScene(kRoot + "/scenes/" + file);
    CollisionChecker checker(MakeRobotCollisionModel(r.tree, &r.eefs),
                             CollisionWorld::FromScene(s));
    Eigen::VectorXd q = Eigen::VectorXd::Zero(r.tree.num_dofs());
    for (const auto& jv : s.start)
      q[r.tree.DofIndex(jv.joint)] = jv.value;
    std::vector<Eigen::Isometry3d> poses(r.tree.num_links());
    r.tree.ForwardKinematics(q, poses);
    std::string all;
    for (const auto& c : checker.AllCollisions(poses))
      all += checker.Describe(c) + "; ";
    EXPECT_EQ(all, "") << file;
  }
}

TEST(Armar3Kitchen, BothHandsReachTheTargetInTheKitchen) {
  std::vector<std::string> left, right;
  EXPECT_GE(ReachableGrasps("kitchen.yaml", "left", false, &left), 8);
  EXPECT_GE(ReachableGrasps("kitchen.yaml", "right", false, &right), 8);
  std::string msg;
  for (const auto& n : left)
    msg += n + " ";
  for (const auto& n : right)
    msg += n + " ";
  RecordProperty("reachable", msg);
  std::printf("kitchen.yaml reachable grasps: %s\n", msg.c_str());
}

TEST(Armar3Kitchen, OnlyTheLeftHandReachesWhenTheRightSideIsBlocked) {
  std::vector<std::string> left;
  EXPECT_GE(ReachableGrasps("kitchen_right_blocked.yaml", "left", false, &left), 8);
  EXPECT_EQ(ReachableGrasps("kitchen_right_blocked.yaml", "right", false, nullptr), 0);
  EXPECT_EQ(ReachableGrasps("kitchen_right_blocked.yaml", "right", /*with_hip=*/true, nullptr), 0);
}

TEST(Armar3Kitchen, NeitherHandReachesTheUnreachableTarget) {
  EXPECT_EQ(ReachableGrasps("kitchen_unreachable.yaml", "left", false, nullptr), 0);
  EXPECT_EQ(ReachableGrasps("kitchen_unreachable.yaml", "right", false, nullptr), 0);
  EXPECT_EQ(ReachableGrasps("kitchen_unreachable.yaml", "left", /*with_hip=*/true, nullptr), 0);
  EXPECT_EQ(ReachableGrasps("kitchen_unreachable.yaml", "right", /*with_hip=*/true, nullptr), 0);
}

TEST(Armar3Kitchen, ChainFkMatchesFullFkAndClonesAreIndependent) {
  const Robot& r = GetRobot();
  const scene::Scene s = scene::LoadScene(kRoot + "/scenes/kitchen.yaml");
  const model::Chain chain = r.eefs.MakeChain(r.tree, "left", false);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(r.tree.num_dofs());
  ForwardKinematics fk = MakeChainForwardKinematics(r.tree, chain, q0);
  std::vector<Eigen::Isometry3d> fast(r.tree.num_links()), full(r.tree.num_links());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    std::vector<double> q(chain.size());
    for (double& v : q)
      v = 0.5 * u(rng);
    fk(q, fast);
    Eigen::VectorXd qf = q0;
    chain.Scatter(Eigen::Map<const Eigen::VectorXd>(q.data(), chain.size()), qf);
    r.tree.ForwardKinematics(qf, full);
    for (int l = 0; l < r.tree.num_links(); ++l)
      ASSERT_TRUE(fast[l].isApprox(full[l], 1e-12)) << l;
  }
  // The validator on the chain: q = 0 is valid; its clone gives the same answers.
  CollisionChecker checker(MakeRobotCollisionModel(r.tree, &r.eefs), CollisionWorld::FromScene(s));
  RobotStateValidator v(chain.size(), fk, std::move(checker));
  std::vector<double> zero(chain.size(), 0.0);
  EXPECT_TRUE(v.IsValid(zero));
  auto clone = v.Clone();
  for (int i = 0; i < 200; ++i) {
    std::vector<double> q(chain.size());
    for (double& x : q)
      x = 1.5 * u(rng);
    EXPECT_EQ(v.IsValid(q), clone->IsValid(q));
  }
  // Restricting the checker to the links the chain moves gives the same answers (from a valid
  // start).
  RobotStateValidator restricted(
      chain.size(), fk,
      CollisionChecker(MakeRobotCollisionModel(r.tree, &r.eefs), CollisionWorld::FromScene(s)));
  restricted.checker().SetMovingLinks(MovingLinks(r.tree, chain));
  for (int i = 0; i < 300; ++i) {
    std::vector<double> q(chain.size());
    for (double& x : q)
      x = 1.5 * u(rng);
    EXPECT_EQ(v.IsValid(q), restricted.IsValid(q));
  }
}

}  // namespace
}  // namespace ambidex::collision
