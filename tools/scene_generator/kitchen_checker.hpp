#pragma once
/// @file
/// What a generated kitchen promises, checked on the robot model: the start is collision-free,
/// the head does or does not see the target, which grasps have a collision-free IK solution, and
/// whether the target is provably out of reach.
///
/// Reachability is what the planner itself would find: IK with the planner's own task checker
/// (planning::GraspPlanningProblem::MakeSetup: margins, the hand's allowed touch of the target)
/// and many restarts. Out of reach is a proof, not a failed search (model::TipReach).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::scenegen {

class KitchenChecker final {
 public:
  /// Loads the robot. @throws ambidex::InputError for bad robot files (file:line).
  KitchenChecker(const std::string& urdf, const std::string& end_effectors);

  /// The robot at the scene's start touches nothing (world bodies within `margin`, self pairs).
  bool StartIsFree(const scene::Scene& scene, double margin) const;
  /// Both eye cameras see the target's origin from the start configuration (what makes the
  /// perception component report the scene).
  bool TargetInView(const scene::Scene& scene) const;
  /// The grasps of `eef` on the target with a collision-free IK solution of the arm chain.
  std::vector<std::string> ReachableGrasps(const scene::Scene& scene, const std::string& eef,
                                           int attempts, std::uint64_t seed) const;
  /// Every grasp of every end effector lies beyond the reach of its chain with the prefix
  /// joints (the hip) in front, plus `margin` [m].
  bool OutOfReach(const scene::Scene& scene, double margin) const;

  const model::KinematicTree& tree() const { return *tree_; }
  const model::EndEffectorSet& end_effectors() const { return *eefs_; }

 private:
  std::unique_ptr<model::KinematicTree> tree_;
  std::unique_ptr<model::EndEffectorSet> eefs_;
};

}  // namespace ambidex::scenegen
