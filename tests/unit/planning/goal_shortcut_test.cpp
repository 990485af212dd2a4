#include "components/motion_planning/goal_shortcut.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/unit/planning/arm_box_checker.hpp"

namespace ambidex::planning {
namespace {

using testing::ArmBoxChecker;

StateSpace SpaceOf(const model::Chain& chain) {
  const auto& lo = chain.lower_limits();
  const auto& hi = chain.upper_limits();
  return StateSpace({lo.data(), lo.data() + lo.size()}, {hi.data(), hi.data() + hi.size()}, {},
                    chain.joint_names());
}

TEST(GoalShortcutTest, MovesTheEndToANearerSolutionOfTheSamePose) {
  // ARMAR-III's 7-joint arm is redundant: from the start, the IK descent to a grasp pose finds a
  // posture nearer than a random configuration with that TCP pose. The grasp pose is kept, the
  // path only gets shorter and stays valid.
  const auto tree =
      model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf");
  const auto eefs =
      model::EndEffectorSet::Load(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml", tree);
  const model::Chain chain = eefs.MakeChain(tree, "right", false);
  const StateSpace space = SpaceOf(chain);
  const std::size_t n = space.dimension();
  // The arm's own checker against a box out of reach: joint limits and the checker's rules, no
  // obstacle in the way (the goal shortcut's job is the redundancy, not the avoidance).
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Constant(50.0), Eigen::Vector3d::Constant(51.0));
  ArmBoxChecker checker(chain, box, 0.03);
  DiscreteMotionChecker motion(checker, 0.01);
  IkParams ik_params;
  ik_params.max_attempts = 1;
  IkSolver ik(chain, ik_params, &checker);
  Rng rng(7);
  std::vector<double> start(n), q(n), scratch(n);
  for (std::size_t i = 0; i < n; ++i)
    start[i] = std::clamp(0.0, space.lower()[i], space.upper()[i]);
  ASSERT_TRUE(checker.IsValid(start));
  int moved = 0, tried = 0;
  double before_sum = 0.0, after_sum = 0.0;
  while (tried < 20) {
    space.SampleUniform(rng, q);
    if (!checker.IsValid(q) || !motion.IsValid(start, q)) continue;
    ++tried;
    const Eigen::Map<const Eigen::VectorXd> qv(q.data(), static_cast<Eigen::Index>(n));
    const Eigen::Isometry3d goal = chain.TipPose(qv);
    Path path(n);
    path.Append(start);
    path.Append(q);
    const double before = PathLength(space, path);
    const GoalShortcutResult r = ShortcutToGoalPose(space, motion, ik, goal, path, scratch);
    EXPECT_GE(r.ik_calls, 1);
    EXPECT_LE(r.length, before);
    EXPECT_DOUBLE_EQ(r.length, PathLength(space, path));
    ASSERT_EQ(path.size(), 2u);
    EXPECT_EQ(std::vector<double>(path[0].begin(), path[0].end()), start);
    const auto [pos, rot] = ik.PoseError(goal, path.back());
    EXPECT_LE(pos, ik_params.position_tolerance + 1e-12);
    EXPECT_LE(rot, ik_params.orientation_tolerance + 1e-12);
    // Re-checked finer without the margin (the end itself as returned: an IK solution may sit
    // exactly on a joint limit, which re-interpolating it could round past).
    ArmBoxChecker exact(chain, box, 0.0);
    DiscreteMotionChecker fine(exact, 0.002);
    EXPECT_TRUE(fine.IsValid(path[0], path[1]));
    moved += r.moved ? 1 : 0;
    before_sum += before;
    after_sum += r.length;
  }
  EXPECT_GE(moved, 5);
  EXPECT_LT(after_sum, 0.95 * before_sum);
  Path wrong(n + 1);
  EXPECT_THROW(ShortcutToGoalPose(space, motion, ik, Eigen::Isometry3d::Identity(), wrong, scratch),
               InputError);
}

}  // namespace
}  // namespace ambidex::planning
