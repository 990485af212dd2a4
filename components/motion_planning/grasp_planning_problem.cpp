#include "components/motion_planning/grasp_planning_problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "components/motion_planning/clearance.hpp"
#include "components/motion_planning/grasp_check.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::planning {
namespace {

StateSpace SpaceOf(const model::Chain& chain) {
  const auto& lo = chain.lower_limits();
  const auto& hi = chain.upper_limits();
  return StateSpace({lo.data(), lo.data() + lo.size()}, {hi.data(), hi.data() + hi.size()}, {},
                    chain.joint_names());
}

/// The grasps of `eef` on the target that the planner refuses (RefusedGrasp), with `grasp` selected
/// only (empty: all).
std::vector<RefusedGrasp> RefusedGraspsOf(const scene::Scene& scene,
                                          const model::KinematicTree& tree,
                                          const model::EndEffectorSet& eefs, const std::string& eef,
                                          const std::string& grasp, const Eigen::VectorXd& q_start,
                                          double margin) {
  std::vector<RefusedGrasp> out;
  const scene::GraspSet* set = scene.target().GraspsFor(eef);
  if (set == nullptr) return out;
  const std::vector<HandShape> hand = HandShapes(tree, eefs, eef, q_start);
  for (const scene::Grasp& g : set->grasps) {
    if (!grasp.empty() && g.name != grasp) continue;
    const std::vector<HandOverlap> overlaps =
        NonContactOverlaps(hand, scene.target().shape.shape, g.tcp_in_object, margin);
    if (!overlaps.empty())
      out.push_back({eef, g.name, overlaps.front().shape->Label(), overlaps.front().depth});
  }
  return out;
}

}  // namespace

std::string RefusedGrasp::Describe(const std::string& object, double margin) const {
  if (depth > 0.0)
    return fmt::format("{}: {} {:.0f} mm inside {}", grasp, shape, depth * 1e3, object);
  return fmt::format("{}: {} within {:.0f} mm of {}", grasp, shape, margin * 1e3, object);
}

void GraspProblemParams::Validate() const {
  if (!(world_margin >= 0.0))
    throw InputError(fmt::format("world_margin must be >= 0, got {}", world_margin));
  if (!(clearance >= world_margin) || !std::isfinite(clearance))
    throw InputError(
        fmt::format("clearance must be >= world_margin ({}), got {}", world_margin, clearance));
  if (!(self_margin >= 0.0))
    throw InputError(fmt::format("self_margin must be >= 0, got {}", self_margin));
  if (!(edge_resolution > 0.0))
    throw InputError(fmt::format("edge_resolution must be > 0, got {}", edge_resolution));
}

void GraspQuery::Validate() const {
  if (!(timeout_ms > 0.0))
    throw InputError(fmt::format("--timeout-ms must be > 0, got {}", timeout_ms));
  if (shortcuts < 0) throw InputError(fmt::format("--shortcuts must be >= 0, got {}", shortcuts));
  if (shortcut_idle < 0)
    throw InputError(fmt::format("--shortcut-idle must be >= 0, got {}", shortcut_idle));
  if (!(shortcut_min_gain >= 0.0 && shortcut_min_gain < 1.0))
    throw InputError(fmt::format("shortcut_min_gain must be in [0, 1), got {}", shortcut_min_gain));
  if (threads < 0) throw InputError(fmt::format("--threads must be >= 0, got {}", threads));
  if (!(partial_shortcuts >= 0.0 && partial_shortcuts <= 1.0))
    throw InputError(fmt::format("--partial must be in [0, 1], got {}", partial_shortcuts));
}

GraspPlanningProblem::GraspPlanningProblem(const std::string& scene_file, GraspProblemParams params,
                                           bool require_grasps)
    : GraspPlanningProblem(scene::LoadScene(scene_file), std::move(params), require_grasps) {}

GraspPlanningProblem::GraspPlanningProblem(scene::Scene scene, GraspProblemParams params,
                                           bool require_grasps)
    : params_(std::move(params)), scene_(std::move(scene)) {
  params_.Validate();
  GrowNonTargets(scene_, params_.clearance - params_.world_margin);
  tree_ = std::make_unique<const model::KinematicTree>(
      model::KinematicTree::FromUrdfFile(scene_.robot.string()));
  eefs_ = std::make_unique<const model::EndEffectorSet>(
      model::EndEffectorSet::Load(scene_.end_effectors.string(), *tree_));
  q_start_ = Eigen::VectorXd::Zero(tree_->num_dofs());
  for (const scene::JointValue& v : scene_.start)
    q_start_[tree_->DofIndex(v.joint)] = v.value;

  if (params_.eef == "any") {
    for (const auto& e : eefs_->end_effectors()) {
      if (!require_grasps || scene_.target().GraspsFor(e.name) != nullptr)
        selected_.push_back(e.name);
    }
  } else {
    eefs_->Get(params_.eef);  // throws InputError naming the known end effectors
    selected_.push_back(params_.eef);
  }
  if (!params_.grasp.empty() && selected_.size() != 1) {
    throw InputError("--grasp needs exactly one end effector: give --eef left|right");
  }
  for (const std::string& eef : selected_) {
    for (RefusedGrasp& r : RefusedGraspsOf(scene_, *tree_, *eefs_, eef, params_.grasp, q_start_,
                                           params_.world_margin))
      refused_.push_back(std::move(r));
  }
  if (!require_grasps) return;
  if (!params_.grasp.empty()) {
    const scene::GraspSet* set = scene_.target().GraspsFor(selected_[0]);
    bool found = false;
    if (set != nullptr) {
      for (const scene::Grasp& g : set->grasps)
        found = found || g.name == params_.grasp;
    }
    if (!found) {
      throw InputError(
          fmt::format("--grasp: the target '{}' has no grasp '{}' for end effector '{}'",
                      scene_.target().name, params_.grasp, selected_[0]));
    }
  }
  bool any = false;
  for (const std::string& eef : selected_) {
    const scene::GraspSet* set = scene_.target().GraspsFor(eef);
    any = any || (set != nullptr && !set->grasps.empty());
  }
  if (!any) {
    throw InputError(fmt::format("{}: the target '{}' has no grasps for the selected end effectors",
                                 scene_.file.string(), scene_.target().name));
  }
}

EefSetup GraspPlanningProblem::MakeSetup(const std::string& eef) const {
  const model::KinematicTree& tree = *tree_;
  auto chain = std::make_shared<const model::Chain>(eefs_->MakeChain(tree, eef, params_.hip));
  collision::CollisionCheckerParams margins;
  margins.world_margin = params_.world_margin;
  margins.self_margin = params_.self_margin;
  collision::CollisionChecker checker(collision::MakeRobotCollisionModel(tree, eefs_.get()),
                                      collision::CollisionWorld::FromScene(scene_), margins);
  if (const auto body = checker.world().Find(scene_.target().name))
    collision::AllowHandTouch(checker, tree, *eefs_, eef, *body);
  // Check the start with every link once; then only pairs the chain can change are checked
  // (the others keep this state). A start in collision is reported by the planner.
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q_start_, poses);
  if (!checker.InCollision(poses)) {
    checker.SetMovingLinks(collision::MovingLinks(tree, *chain));
  }
  collision::RobotStateValidatorParams limits;
  limits.lower.assign(chain->lower_limits().data(), chain->lower_limits().data() + chain->size());
  limits.upper.assign(chain->upper_limits().data(), chain->upper_limits().data() + chain->size());
  if (params_.clearance_edges) limits.motion_bound = collision::ChainMotionBounds(tree, *chain);
  auto validator = std::make_unique<collision::RobotStateValidator>(
      static_cast<std::size_t>(chain->size()),
      collision::MakeChainForwardKinematics(tree, *chain, q_start_), std::move(checker), limits);
  auto motion = std::make_unique<collision::DiscreteMotionValidator>(
      *validator, collision::DiscreteMotionValidatorParams{params_.edge_resolution});

  EefTask task;
  task.eef = eef;
  task.chain = chain;
  Eigen::VectorXd start(chain->size());
  chain->Gather(q_start_, start);
  task.start.assign(start.data(), start.data() + start.size());
  // Grasp poses: world -> robot base -> chain root (at the start configuration).
  const Eigen::Isometry3d root_in_world =
      scene_.robot_pose * poses[static_cast<std::size_t>(chain->root_link())];
  if (const scene::GraspSet* set = scene_.target().GraspsFor(eef)) {
    for (const scene::Grasp& g : set->grasps) {
      if (!params_.grasp.empty() && g.name != params_.grasp) continue;
      const bool refused =
          std::any_of(refused_.begin(), refused_.end(),
                      [&](const RefusedGrasp& r) { return r.eef == eef && r.grasp == g.name; });
      if (refused) continue;
      task.grasp_names.push_back(g.name);
      task.goals.push_back(root_in_world.inverse() * scene_.target().shape.pose * g.tcp_in_object);
    }
  }
  task.state_checker = std::move(validator);
  task.motion_checker = std::move(motion);
  return {std::move(task), SpaceOf(*chain)};
}

std::string GraspPlanningProblem::FailureReason(PlannerStatus status) const {
  std::string out(ToString(status));
  if (refused_.empty()) return out;
  out += " (grasps refused: ";
  for (std::size_t i = 0; i < refused_.size(); ++i) {
    out += (i == 0 ? "" : ", ") + refused_[i].Describe(scene_.target().name, params_.world_margin);
  }
  return out + ")";
}

std::vector<EefTask> GraspPlanningProblem::MakeTasks() const {
  std::vector<EefTask> tasks;
  for (const std::string& eef : selected_) {
    EefSetup s = MakeSetup(eef);
    if (!s.task.goals.empty()) tasks.push_back(std::move(s.task));
  }
  return tasks;
}

GraspQueryResult GraspPlanningProblem::Solve(const GraspQuery& query) const {
  query.Validate();
  std::vector<EefTask> tasks = MakeTasks();
  MultiEefParams params;
  params.seed = query.seed;
  params.shortcut.cycles = query.shortcuts;
  params.shortcut.max_idle_cycles = query.shortcut_idle;
  params.shortcut.min_relative_gain = query.shortcut_min_gain;
  params.shortcut.partial_probability = query.partial_shortcuts;
  params.threads = query.threads;
  params.goal_choice = query.goal_choice;
  if (planner_) {
    planner_->SetParams(params);
  } else {
    planner_ = std::make_unique<MultiEefRrt>(params);
  }
  MultiEefRrt& planner = *planner_;
  const auto ptc =
      TerminationCondition::After(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double, std::milli>(query.timeout_ms)));
  GraspQueryResult out;
  if (tasks.empty()) {  // every grasp refused
    out.plan.status = PlannerStatus::kNoIkSolution;
    return out;
  }
  out.plan = planner.Solve(tasks, ptc);
  for (const EefTask& t : tasks)
    out.collision_checks += t.state_checker->state_checks();
  return out;
}

}  // namespace ambidex::planning
