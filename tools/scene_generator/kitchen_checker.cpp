#include "tools/scene_generator/kitchen_checker.hpp"

#include <cmath>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/ik_solver.hpp"
#include "components/perception/stereo_head.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/collision_world.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/model/chain_reach.hpp"

namespace ambidex::scenegen {
namespace {

Eigen::VectorXd StartConfiguration(const model::KinematicTree& tree, const scene::Scene& scene) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(tree.num_dofs());
  for (const scene::JointValue& j : scene.start)
    q[tree.DofIndex(j.joint)] = j.value;
  return q;
}

}  // namespace

KitchenChecker::KitchenChecker(const std::string& urdf, const std::string& end_effectors)
    : tree_(std::make_unique<model::KinematicTree>(model::KinematicTree::FromUrdfFile(urdf))),
      eefs_(std::make_unique<model::EndEffectorSet>(
          model::EndEffectorSet::Load(end_effectors, *tree_))) {}

bool KitchenChecker::StartIsFree(const scene::Scene& scene, double margin) const {
  collision::CollisionCheckerParams params;
  params.world_margin = margin;
  collision::CollisionChecker checker(collision::MakeRobotCollisionModel(*tree_, eefs_.get()),
                                      collision::CollisionWorld::FromScene(scene), params);
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_->num_links()));
  tree_->ForwardKinematics(StartConfiguration(*tree_, scene), poses);
  return !checker.InCollision(poses);
}

bool KitchenChecker::TargetInView(const scene::Scene& scene) const {
  perception::StereoHeadParams params;
  params.pixel_noise_std = 0.0;
  perception::StereoHead head(*tree_, params);
  const Eigen::VectorXd q = StartConfiguration(*tree_, scene);
  head.Update(q, q);
  const Eigen::Vector3d target =
      scene.robot_pose.inverse() * scene.target().shape.pose.translation();
  return head.ObservePoint(target).has_value();
}

std::vector<std::string> KitchenChecker::ReachableGrasps(const scene::Scene& scene,
                                                         const std::string& eef, int attempts,
                                                         std::uint64_t seed) const {
  planning::GraspProblemParams gp;
  gp.eef = eef;
  gp.refuse_unreachable = false;  // a search of its own, independent of the planner's refusals
  const planning::GraspPlanningProblem problem(scene, gp, /*require_grasps=*/false);
  planning::EefSetup setup = problem.MakeSetup(eef);
  planning::IkParams ik;
  ik.max_attempts = attempts;
  ik.limit_margin = gp.ik_limit_margin;
  ik.seed = seed;
  // Reachable as the planner means it: with the approach line when the task has one.
  planning::StateChecker* validity =
      setup.task.approach ? setup.task.approach.get() : setup.task.state_checker.get();
  planning::IkSolver solver(*setup.task.chain, ik, validity);
  std::vector<std::string> reachable;
  for (std::size_t g = 0; g < setup.task.goals.size(); ++g) {
    if (planning::IsSuccess(solver.Solve(setup.task.goals[g], setup.task.start).status))
      reachable.push_back(setup.task.grasp_names[g]);
  }
  return reachable;
}

bool KitchenChecker::OutOfReach(const scene::Scene& scene, double margin) const {
  std::vector<Eigen::Isometry3d> link_poses(static_cast<std::size_t>(tree_->num_links()));
  tree_->ForwardKinematics(StartConfiguration(*tree_, scene), link_poses);
  for (const model::EndEffector& e : eefs_->end_effectors()) {
    const scene::GraspSet* set = scene.target().GraspsFor(e.name);
    if (set == nullptr) continue;
    const model::Chain chain = eefs_->MakeChain(*tree_, e.name, /*with_prefix=*/true);
    const model::ReachBall reach = model::TipReach(chain);
    // The chain root stays where the start puts it.
    const Eigen::Isometry3d root_in_world =
        scene.robot_pose * link_poses[static_cast<std::size_t>(chain.root_link())];
    for (const scene::Grasp& g : set->grasps) {
      const Eigen::Vector3d tcp = (scene.target().shape.pose * g.tcp_in_object).translation();
      if (reach.Contains(root_in_world.inverse() * tcp, margin)) return false;
    }
  }
  return true;
}

}  // namespace ambidex::scenegen
