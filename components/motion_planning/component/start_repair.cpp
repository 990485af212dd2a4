#include "components/motion_planning/component/start_repair.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Core>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/random.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "framework/robotics/model/end_effector_set.hpp"

namespace ambidex::planning {
namespace {

std::string Describe(collision::CollisionChecker& checker,
                     const std::vector<Eigen::Isometry3d>& poses) {
  std::string out;
  for (const collision::CollisionPair& p : checker.AllCollisions(poses))
    out += (out.empty() ? "" : ", ") + checker.Describe(p);
  return out;
}

/// A checker of the whole robot in the problem's world with the given margins; the hand's contact
/// geometry of `eef` may touch the target, as in GraspPlanningProblem::MakeSetup.
collision::CollisionChecker MakeChecker(const GraspPlanningProblem& problem,
                                        const model::EndEffectorSet& eefs, const std::string& eef,
                                        double world_margin, double self_margin) {
  collision::CollisionCheckerParams margins;
  margins.world_margin = world_margin;
  margins.self_margin = self_margin;
  collision::CollisionChecker checker(collision::MakeRobotCollisionModel(problem.tree(), &eefs),
                                      collision::CollisionWorld::FromScene(problem.scene()),
                                      margins);
  if (const auto body = checker.world().Find(problem.scene().target().name))
    collision::AllowHandTouch(checker, problem.tree(), eefs, eef, *body);
  return checker;
}

}  // namespace

void StartRepairParams::Validate() const {
  if (!std::isfinite(max_offset) || max_offset <= 0.0 || max_offset > kMaxOffset)
    throw InputError(fmt::format("start repair: max_offset must be in (0, {}] rad (got {})",
                                 kMaxOffset, max_offset));
  if (samples < 1 || samples > 100000)
    throw InputError(fmt::format("start repair: samples must be in [1, 100000] (got {})", samples));
}

const char* ToString(StartRepairStatus status) {
  switch (status) {
    case StartRepairStatus::kValid:
      return "valid";
    case StartRepairStatus::kRepaired:
      return "repaired";
    case StartRepairStatus::kOutOfLimits:
      return "out_of_limits";
    case StartRepairStatus::kNotFound:
      return "not_found";
  }
  return "unknown";
}

StartRepairResult RepairStart(const GraspPlanningProblem& problem, EefTask& task,
                              const StartRepairParams& params) {
  params.Validate();
  if (task.chain == nullptr || task.state_checker == nullptr ||
      task.start.size() != static_cast<std::size_t>(task.chain->size())) {
    throw InputError(
        fmt::format("start repair: task '{}' has no chain, no checker or a start "
                    "of the wrong size",
                    task.eef));
  }
  StartRepairResult result;
  result.believed = task.start;
  if (task.state_checker->IsValid(task.start)) return result;

  const model::Chain& chain = *task.chain;
  const model::KinematicTree& tree = problem.tree();
  const auto n = static_cast<std::size_t>(chain.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (task.start[i] < chain.lower_limits()[k] || task.start[i] > chain.upper_limits()[k]) {
      result.status = StartRepairStatus::kOutOfLimits;
      result.detail =
          fmt::format("joint '{}' at {} is outside its limits [{}, {}]", chain.joint_names()[i],
                      task.start[i], chain.lower_limits()[k], chain.upper_limits()[k]);
      return result;
    }
  }

  // The full believed configuration, as GraspPlanningProblem builds it (scene start, 0 else).
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(tree.num_dofs());
  for (const scene::JointValue& v : problem.scene().start)
    q_full[tree.DofIndex(v.joint)] = v.value;
  for (std::size_t i = 0; i < n; ++i)
    q_full[chain.dofs()[i]] = task.start[i];
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q_full, poses);

  const model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(problem.scene().end_effectors.string(), tree);
  const GraspProblemParams& pp = problem.params();
  collision::CollisionChecker margin =
      MakeChecker(problem, eefs, task.eef, pp.world_margin, pp.self_margin);
  collision::CollisionChecker touch = MakeChecker(problem, eefs, task.eef, 0.0, 0.0);
  const std::vector<collision::CollisionPair> touching = touch.AllCollisions(poses);
  const std::string touching_text = Describe(touch, poses);
  const std::string margin_text = Describe(margin, poses);
  result.detail = touching_text.empty()
                      ? "inside the margin: " + margin_text
                      : "touching: " + touching_text + "; inside the margin: " + margin_text;

  // The first segment may leave the contacts of the believed start (and nothing else): a
  // zero-margin checker with those pairs allowed.
  collision::RobotCollisionModel model = collision::MakeRobotCollisionModel(tree, &eefs);
  for (const collision::CollisionPair& p : touching) {
    if (p.kind == collision::CollisionKind::kSelf)
      model.ignored_pairs.emplace_back(p.link, p.other);
  }
  collision::CollisionCheckerParams zero;
  collision::CollisionChecker leave(std::move(model),
                                    collision::CollisionWorld::FromScene(problem.scene()), zero);
  if (const auto body = leave.world().Find(problem.scene().target().name))
    collision::AllowHandTouch(leave, tree, eefs, task.eef, *body);
  for (const collision::CollisionPair& p : touching) {
    if (p.kind == collision::CollisionKind::kWorld) leave.AllowTouch(p.link, p.other);
  }

  // Both checkers from now on see only the pairs the chain can change: the others keep their
  // state at the believed start along the whole path.
  const std::vector<std::size_t> moving = collision::MovingLinks(tree, chain);
  margin.SetMovingLinks(moving);
  leave.SetMovingLinks(moving);
  collision::RobotStateValidatorParams limits;
  limits.lower.assign(chain.lower_limits().data(), chain.lower_limits().data() + n);
  limits.upper.assign(chain.upper_limits().data(), chain.upper_limits().data() + n);
  auto checker = std::make_unique<collision::RobotStateValidator>(
      n, collision::MakeChainForwardKinematics(tree, chain, q_full), std::move(margin), limits);
  collision::RobotStateValidator leaving(
      n, collision::MakeChainForwardKinematics(tree, chain, q_full), std::move(leave), limits);
  collision::DiscreteMotionValidator leaving_edge(
      leaving, collision::DiscreteMotionValidatorParams{pp.edge_resolution});

  std::vector<double> start = task.start;
  bool found = checker->IsValid(start);  // the first check caches the other links' poses
  if (!found && leaving.IsValid(result.believed)) {
    Rng rng(params.seed);
    std::vector<double> candidate(n);
    for (int k = 0; k < params.samples && !found; ++k) {
      const double radius = params.max_offset * (k + 1) / params.samples;
      for (std::size_t i = 0; i < n; ++i) {
        const auto j = static_cast<Eigen::Index>(i);
        candidate[i] = std::clamp(result.believed[i] + rng.Uniform(-radius, radius),
                                  chain.lower_limits()[j], chain.upper_limits()[j]);
      }
      if (checker->IsValid(candidate) && leaving_edge.IsValid(result.believed, candidate)) {
        start = candidate;
        found = true;
      }
    }
  }
  if (!found) {
    result.status = StartRepairStatus::kNotFound;
    return result;
  }
  result.status = StartRepairStatus::kRepaired;
  for (std::size_t i = 0; i < n; ++i)
    result.offset = std::max(result.offset, std::abs(start[i] - result.believed[i]));
  task.start = std::move(start);
  task.motion_checker = std::make_unique<collision::DiscreteMotionValidator>(
      *checker, collision::DiscreteMotionValidatorParams{pp.edge_resolution});
  task.state_checker = std::move(checker);
  if (task.approach) {  // the approach line checks its waypoints with the task's rules
    task.approach = std::make_unique<ApproachLine>(task.chain, task.state_checker->Clone(),
                                                   task.approach->params());
  }
  return result;
}

}  // namespace ambidex::planning
