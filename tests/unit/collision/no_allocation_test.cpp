// Checks that the checking path does not allocate: operator new is counted in this binary.
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "tests/unit/collision/small_arm.hpp"

namespace ambidex::collision {
namespace {

using geometry::Shape;

TEST(NoAllocation, CheckerStateAndMotionValidators) {
  // The 3-link planar arm (boxes, capsules, cylinders: both the closed forms and libccd run).
  RobotStateValidator states = testing::MakeSmallArm();
  DiscreteMotionValidator motion(states);
  const double a[] = {0.0, 0.0, 0.0}, b[] = {1.5, -1.0, 0.8}, c[] = {-1.5, 1.0, 2.0};
  const long before = test_support::AllocationCount();
  int valid = 0;
  for (int i = 0; i < 100; ++i) {
    valid += states.IsValid(a) + states.IsValid(b) + states.IsValid(c);
    valid += motion.IsValid(a, b) + motion.IsValid(b, c);
  }
  EXPECT_EQ((test_support::AllocationCount() - before), 0);
  EXPECT_GT(states.checker().exact_tests(), 0u);
  EXPECT_GT(valid, 0);
  const long after = test_support::AllocationCount();
  std::vector<double> probe(16);
  EXPECT_GT(test_support::AllocationCount(), after);  // the counter itself works
  EXPECT_EQ(probe.size(), 16u);
}

}  // namespace
}  // namespace ambidex::collision

#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::collision {
namespace {

// The path the planner runs on ARMAR-III: chain FK through the adapter, a checker restricted to
// the arm's links, and edges of the motion validator.
TEST(NoAllocation, Armar3ChainValidatorInTheKitchen) {
  const std::string root = AMBIDEX_SOURCE_DIR;
  const auto tree = model::KinematicTree::FromUrdfFile(root + "/robots/armar3/armar3.urdf");
  const auto eefs = model::EndEffectorSet::Load(root + "/robots/armar3/armar3.eef.yaml", tree);
  const scene::Scene s = scene::LoadScene(root + "/scenes/kitchen.yaml");
  const model::Chain chain = eefs.MakeChain(tree, "right", false);
  CollisionChecker checker(MakeRobotCollisionModel(tree, &eefs), CollisionWorld::FromScene(s));
  checker.AllowTouch(HandLinkIndices(tree, eefs, "right"), *checker.world().Find(s.target().name));
  checker.SetMovingLinks(MovingLinks(tree, chain));
  RobotStateValidator states(
      chain.size(), MakeChainForwardKinematics(tree, chain, Eigen::VectorXd::Zero(tree.num_dofs())),
      std::move(checker));
  DiscreteMotionValidator motion(states);
  std::vector<double> a(chain.size(), 0.0), b(chain.size(), 0.4), c(chain.size(), -0.6);
  states.IsValid(a);  // first call: full FK into the validator's buffer
  const long before = test_support::AllocationCount();
  int valid = 0;
  for (int i = 0; i < 50; ++i)
    valid += motion.IsValid(a, b) + motion.IsValid(b, c) + states.IsValid(c);
  EXPECT_EQ((test_support::AllocationCount() - before), 0);
  EXPECT_GT(states.state_checks(), 100u);
  EXPECT_GE(valid, 0);
}

// The same with clearance-based edges (the planner's setting: ChainMotionBounds), on free and
// blocked edges of several lengths.
TEST(NoAllocation, Armar3ClearanceEdgesInTheKitchen) {
  const std::string root = AMBIDEX_SOURCE_DIR;
  const auto tree = model::KinematicTree::FromUrdfFile(root + "/robots/armar3/armar3.urdf");
  const auto eefs = model::EndEffectorSet::Load(root + "/robots/armar3/armar3.eef.yaml", tree);
  const scene::Scene s = scene::LoadScene(root + "/scenes/kitchen.yaml");
  const model::Chain chain = eefs.MakeChain(tree, "left", false);
  CollisionChecker checker(MakeRobotCollisionModel(tree, &eefs), CollisionWorld::FromScene(s));
  checker.SetMovingLinks(MovingLinks(tree, chain));
  RobotStateValidatorParams params;
  params.motion_bound = ChainMotionBounds(tree, chain);
  RobotStateValidator states(
      chain.size(), MakeChainForwardKinematics(tree, chain, Eigen::VectorXd::Zero(tree.num_dofs())),
      std::move(checker), params);
  DiscreteMotionValidator motion(states);
  std::vector<double> a(chain.size(), 0.0), b(chain.size(), 0.3), c(chain.size(), -0.6),
      d(chain.size(), 0.05);
  states.IsValid(a);
  const long before = test_support::AllocationCount();
  int valid = 0;
  for (int i = 0; i < 50; ++i)
    valid +=
        motion.IsValid(a, b) + motion.IsValid(b, c) + motion.IsValid(a, d) + motion.IsValid(c, a);
  EXPECT_EQ((test_support::AllocationCount() - before), 0);
  EXPECT_GT(states.state_checks(), 100u);
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace ambidex::collision
