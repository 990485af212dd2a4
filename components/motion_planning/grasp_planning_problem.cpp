#include "components/motion_planning/grasp_planning_problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "components/motion_planning/clearance.hpp"
#include "components/motion_planning/grasp_check.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "framework/robotics/model/chain_reach.hpp"
#include "framework/robotics/model/planar_base.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::planning {
namespace {

StateSpace SpaceOf(const model::Chain& chain, std::vector<double> weights) {
  const auto& lo = chain.lower_limits();
  const auto& hi = chain.upper_limits();
  return StateSpace({lo.data(), lo.data() + lo.size()}, {hi.data(), hi.data() + hi.size()},
                    std::move(weights), chain.joint_names());
}

/// The robot of `scene`: its URDF, with the end-effector file's planar base when `platform`.
model::KinematicTree LoadRobot(const scene::Scene& scene, bool platform) {
  if (!platform) return model::KinematicTree::FromUrdfFile(scene.robot.string());
  const std::optional<model::PlanarBase> base = model::ReadPlanarBase(scene.end_effectors.string());
  if (!base) {
    throw InputError(fmt::format("{}: --platform: the end-effector file {} declares no platform",
                                 scene.file.string(), scene.end_effectors.string()));
  }
  return model::LoadWithPlanarBase(scene.robot.string(), *base);
}

/// Why the planner refuses grasp `g` of the target for a hand `hand` moved by `chain` (whose root
/// is at `root_in_world`), or nothing. The in-target check comes first: it is a mistake in the
/// scene file, which the user must hear about whatever else is wrong with the grasp.
std::optional<RefusedGrasp> Refuse(const scene::Scene& scene, const std::vector<HandShape>& hand,
                                   const model::ReachBall& reach,
                                   const Eigen::Isometry3d& root_in_world, const scene::Grasp& g,
                                   double margin, bool refuse_unreachable) {
  const scene::Object& target = scene.target();
  RefusedGrasp r;
  r.grasp = g.name;
  const std::vector<HandOverlap> overlaps =
      NonContactOverlaps(hand, target.shape.shape, g.tcp_in_object, margin);
  if (!overlaps.empty()) {
    r.shape = overlaps.front().shape->Label();
    r.body = target.name;
    r.depth = overlaps.front().depth;
    return r;
  }
  if (!refuse_unreachable) return std::nullopt;
  const Eigen::Isometry3d tcp_in_world = target.shape.pose * g.tcp_in_object;
  // IK accepts a TCP within its tolerances of the grasp: a TCP that close to the ball, or a hand
  // that close to clearing a body, may still be reached.
  const IkParams ik;
  const Eigen::Vector3d tcp_in_root = root_in_world.inverse() * tcp_in_world.translation();
  if (!reach.Contains(tcp_in_root, 2.0 * ik.position_tolerance)) {
    r.why = Refusal::kOutOfReach;
    r.beyond = (tcp_in_root - reach.centre).norm() - reach.radius;
    return r;
  }
  const PoseTolerance tolerance{ik.position_tolerance, ik.orientation_tolerance};
  if (const auto block = BlockingBody(hand, scene, target.name, tcp_in_world, margin, tolerance)) {
    r.why = Refusal::kBlocked;
    r.shape = block->shape->Label();
    r.body = block->body;
    return r;
  }
  return std::nullopt;
}

/// The grasps of `eef` on the target that the planner refuses (RefusedGrasp), with `grasp`
/// selected only (empty: all).
std::vector<RefusedGrasp> RefusedGraspsOf(const scene::Scene& scene,
                                          const model::KinematicTree& tree,
                                          const model::EndEffectorSet& eefs, const std::string& eef,
                                          const GraspProblemParams& params,
                                          const Eigen::VectorXd& q_start) {
  std::vector<RefusedGrasp> out;
  const scene::GraspSet* set = scene.target().GraspsFor(eef);
  if (set == nullptr) return out;
  const std::vector<HandShape> hand = HandShapes(tree, eefs, eef, q_start);
  const model::Chain chain =
      eefs.MakeChain(tree, eef, params.hip || params.platform, params.platform);
  const model::ReachBall reach = model::TipReach(chain);
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q_start, poses);
  const Eigen::Isometry3d root_in_world =
      scene.robot_pose * poses[static_cast<std::size_t>(chain.root_link())];
  for (const scene::Grasp& g : set->grasps) {
    if (!params.grasp.empty() && g.name != params.grasp) continue;
    if (auto r = Refuse(scene, hand, reach, root_in_world, g, params.world_margin,
                        params.refuse_unreachable)) {
      r->eef = eef;
      out.push_back(std::move(*r));
    }
  }
  return out;
}

}  // namespace

std::string RefusedGrasp::Describe(double margin) const {
  switch (why) {
    case Refusal::kOutOfReach:
      return fmt::format("{}: {:.0f} mm beyond the arm's reach", grasp, beyond * 1e3);
    case Refusal::kInTarget:
      if (depth > 0.0)
        return fmt::format("{}: {} {:.0f} mm inside {}", grasp, shape, depth * 1e3, body);
      break;
    case Refusal::kBlocked:
      break;
  }
  return fmt::format("{}: {} within {:.0f} mm of {}", grasp, shape, margin * 1e3, body);
}

std::vector<double> PlatformWeights(const model::EndEffectorSet& eefs,
                                    const model::KinematicTree& tree, const std::string& eef,
                                    const model::Chain& chain) {
  // A joint's unit moves the hand by about its lever: an arm radian by the arm's reach, a
  // platform metre by a metre, a platform radian by the reach of the rest of the robot from the
  // yaw axis. In units of arm radians: x, y weigh 1 / arm reach, yaw (yaw reach) / (arm reach).
  const double arm = model::TipReach(eefs.MakeChain(tree, eef, false)).radius;
  const auto& base = *eefs.platform();
  std::vector<std::string> from_yaw{base.yaw.joint};
  const model::EndEffector& e = eefs.Get(eef);
  from_yaw.insert(from_yaw.end(), e.prefix_joints.begin(), e.prefix_joints.end());
  from_yaw.insert(from_yaw.end(), e.chain.begin(), e.chain.end());
  const double yaw = model::TipReach(model::Chain::FromJoints(tree, from_yaw, e.tcp_link)).radius;
  std::vector<double> weights(static_cast<std::size_t>(chain.size()), 1.0);
  for (int i = 0; i < chain.size(); ++i) {
    const std::string& joint = chain.joint_names()[static_cast<std::size_t>(i)];
    if (joint == base.x.joint || joint == base.y.joint)
      weights[static_cast<std::size_t>(i)] = 1.0 / arm;
    if (joint == base.yaw.joint) weights[static_cast<std::size_t>(i)] = yaw / arm;
  }
  return weights;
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
  if (!(ik_limit_margin >= 0.0 && ik_limit_margin <= 0.2))
    throw InputError(
        fmt::format("ik_limit_margin must be in [0, 0.2] rad, got {}", ik_limit_margin));
  if (!(approach_distance >= 0.0 && approach_distance <= 0.3))
    throw InputError(
        fmt::format("approach_distance must be in [0, 0.3] m, got {}", approach_distance));
}

void GraspQuery::Validate() const {
  if (!(timeout_ms > 0.0 && timeout_ms <= TerminationCondition::kMaxTimeoutMs))
    throw InputError(fmt::format("--timeout-ms must be in (0, {}], got {}",
                                 TerminationCondition::kMaxTimeoutMs, timeout_ms));
  if (shortcuts < 0) throw InputError(fmt::format("--shortcuts must be >= 0, got {}", shortcuts));
  if (shortcut_idle < 0)
    throw InputError(fmt::format("--shortcut-idle must be >= 0, got {}", shortcut_idle));
  if (!(shortcut_min_gain >= 0.0 && shortcut_min_gain < 1.0))
    throw InputError(fmt::format("shortcut_min_gain must be in [0, 1), got {}", shortcut_min_gain));
  if (threads < 0) throw InputError(fmt::format("--threads must be >= 0, got {}", threads));
  if (ik_attempts_growth < 0)
    throw InputError(fmt::format("--ik-growth must be >= 0, got {}", ik_attempts_growth));
  if (!(partial_shortcuts >= 0.0 && partial_shortcuts <= 1.0))
    throw InputError(fmt::format("--partial must be in [0, 1], got {}", partial_shortcuts));
}

namespace {

/// Throws unless every start joint lies within its limits (file:line:col of the joint).
void CheckStartLimits(const scene::Scene& scene, const model::KinematicTree& tree) {
  for (const scene::JointValue& v : scene.start) {
    const int dof = tree.DofIndex(v.joint);
    const double lower = tree.lower_limits()[dof], upper = tree.upper_limits()[dof];
    if (!(v.value >= lower && v.value <= upper)) {
      throw InputError(fmt::format(
          "{}:{}:{}: start: joint '{}' at {} is outside its limits [{}, {}]", scene.file.string(),
          v.where.line, v.where.column, v.joint, v.value, lower, upper));
    }
  }
}

/// The file:line:col of the scene body called `name` (an obstacle or an object).
std::string WhereIs(const scene::Scene& scene, const std::string& name) {
  for (const scene::Obstacle& o : scene.obstacles) {
    if (o.name == name)
      return fmt::format("{}:{}:{}", scene.file.string(), o.where.line, o.where.column);
  }
  for (const scene::Object& o : scene.objects) {
    if (o.name == name)
      return fmt::format("{}:{}:{}", scene.file.string(), o.where.line, o.where.column);
  }
  return scene.file.string();
}

/// Throws if the robot at the start overlaps a body of the scene or itself.
void CheckStartClear(const scene::Scene& scene, const model::KinematicTree& tree,
                     const model::EndEffectorSet& eefs) {
  collision::CollisionCheckerParams exact;
  exact.world_margin = 0.0;
  exact.self_margin = 0.0;
  collision::CollisionChecker checker(collision::MakeRobotCollisionModel(tree, &eefs),
                                      collision::CollisionWorld::FromScene(scene), exact);
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(StartConfiguration(scene, tree), poses);
  const collision::CollisionPair pair = checker.FirstCollision(poses);
  if (pair.kind == collision::CollisionKind::kWorld) {
    const std::string& body = checker.world().bodies()[pair.other].name;
    throw InputError(fmt::format(
        "{}: '{}' overlaps the robot at its start (link '{}'): a body inside the robot cannot be "
        "planned around, perceived or grasped; move it or the robot (robot_pose, start)",
        WhereIs(scene, body), body, tree.link(static_cast<int>(pair.link)).name));
  }
  if (pair.kind == collision::CollisionKind::kSelf) {
    throw InputError(fmt::format("{}: start: the robot collides with itself ({})",
                                 scene.file.string(), checker.Describe(pair)));
  }
}

}  // namespace

void CheckScene(const scene::Scene& scene, const model::KinematicTree& tree,
                const model::EndEffectorSet& eefs) {
  ValidateNames(scene, tree, eefs);
  CheckStartLimits(scene, tree);
  CheckStartClear(scene, tree, eefs);
}

GraspPlanningProblem::GraspPlanningProblem(const std::string& scene_file, GraspProblemParams params,
                                           bool require_grasps)
    : GraspPlanningProblem(scene::LoadScene(scene_file), std::move(params), require_grasps,
                           /*check_scene=*/true) {}

GraspPlanningProblem::GraspPlanningProblem(scene::Scene scene, GraspProblemParams params,
                                           bool require_grasps)
    : GraspPlanningProblem(std::move(scene), std::move(params), require_grasps,
                           /*check_scene=*/false) {}

GraspPlanningProblem::GraspPlanningProblem(scene::Scene scene, GraspProblemParams params,
                                           bool require_grasps, bool check_scene)
    : params_(std::move(params)), scene_(std::move(scene)) {
  params_.Validate();
  tree_ = std::make_unique<const model::KinematicTree>(LoadRobot(scene_, params_.platform));
  eefs_ = std::make_unique<const model::EndEffectorSet>(
      model::EndEffectorSet::Load(scene_.end_effectors.string(), *tree_));
  if (check_scene) CheckScene(scene_, *tree_, *eefs_);  // the scene as written, not yet grown
  GrowNonTargets(scene_, params_.clearance - params_.world_margin);
  q_start_ = StartConfiguration(scene_, *tree_);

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
    for (RefusedGrasp& r : RefusedGraspsOf(scene_, *tree_, *eefs_, eef, params_, q_start_))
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
  auto chain = std::make_shared<const model::Chain>(
      eefs_->MakeChain(tree, eef, params_.hip || params_.platform, params_.platform));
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
  if (params_.approach_distance > 0.0) {
    ApproachParams approach;
    approach.distance = params_.approach_distance;
    approach.edge_resolution = params_.edge_resolution;
    approach.limit_margin = params_.ik_limit_margin;
    task.approach = std::make_unique<ApproachLine>(chain, validator->Clone(), approach);
  }
  task.state_checker = std::move(validator);
  task.motion_checker = std::move(motion);
  std::vector<double> weights;
  if (params_.platform) weights = PlatformWeights(*eefs_, tree, eef, *chain);
  return {std::move(task), SpaceOf(*chain, std::move(weights))};
}

std::string GraspPlanningProblem::FailureReason(PlannerStatus status) const {
  std::string out(ToString(status));
  if (refused_.empty()) return out;
  std::string named;
  const RefusedGrasp* first_blocked = nullptr;
  int blocked = 0;
  int far = 0;
  for (const RefusedGrasp& r : refused_) {
    if (r.why == Refusal::kInTarget) {
      named += (named.empty() ? "" : ", ") + r.Describe(params_.world_margin);
    } else if (r.why == Refusal::kBlocked) {
      if (blocked++ == 0) first_blocked = &r;
    } else {
      ++far;
    }
  }
  std::vector<std::string> parts;
  if (!named.empty()) parts.push_back(named);
  if (blocked > 0) {
    parts.push_back(fmt::format("{} blocked by other bodies, first {}", blocked,
                                first_blocked->Describe(params_.world_margin)));
  }
  if (far > 0) parts.push_back(fmt::format("{} beyond reach", far));
  return fmt::format("{} (grasps refused: {})", out, fmt::join(parts, "; "));
}

std::vector<EefTask> GraspPlanningProblem::MakeTasks() const {
  std::vector<EefTask> tasks;
  for (const std::string& eef : selected_) {
    EefSetup s = MakeSetup(eef);
    if (!s.task.goals.empty()) tasks.push_back(std::move(s.task));
  }
  return tasks;
}

void GraspPlanningProblem::ConfigurePlanner(MultiEefParams& params) const {
  params.ik.limit_margin = params_.ik_limit_margin;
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
  params.rrt.ik_attempts_growth = query.ik_attempts_growth;
  ConfigurePlanner(params);
  if (planner_) {
    planner_->SetParams(params);
  } else {
    planner_ = std::make_unique<MultiEefRrt>(params);
  }
  MultiEefRrt& planner = *planner_;
  const auto ptc = TerminationCondition::AfterMs(query.timeout_ms);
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

bool PlatformNeeded(const std::string& scene_file, GraspProblemParams params) {
  params.platform = false;
  const GraspPlanningProblem fixed(scene_file, params);
  std::size_t grasps = 0;
  for (const std::string& eef : fixed.selected()) {
    if (const scene::GraspSet* set = fixed.scene().target().GraspsFor(eef)) {
      for (const scene::Grasp& g : set->grasps)
        grasps += params.grasp.empty() || g.name == params.grasp;
    }
  }
  const auto& refused = fixed.refused();
  // Every grasp is refused, and some for their distance (the others, inside the target or
  // blocked at the grasp, stay refused wherever the base stands).
  return grasps > 0 && refused.size() == grasps &&
         std::any_of(refused.begin(), refused.end(),
                     [](const RefusedGrasp& r) { return r.why == Refusal::kOutOfReach; });
}

std::string ChainName(const GraspProblemParams& params) {
  if (params.platform) return "platform + hip + arm";
  return params.hip ? "hip + arm" : "arm";
}

}  // namespace ambidex::planning
