/// `ambidex plan SCENE [--eef any|left|right] [--grasp NAME] [--goal JOINT=VALUE...] [--hip]
/// [--seed N] [--timeout-ms T] [--shortcuts N] [--threads N] [--json]` (DESIGN.md "ambidex plan").
/// Builds one planning task per selected end effector from the scene (chain, its own collision
/// checker with the hand allowed to touch the target, grasp poses in the chain root frame) and
/// runs MultiEEF-RRT, or plain Bi-RRT for an exact --goal. Prints the smoothed path.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/multi_eef_rrt.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "framework/collision/collision_checker.hpp"
#include "framework/collision/discrete_motion_validator.hpp"
#include "framework/collision/kinematic_tree_adapter.hpp"
#include "framework/collision/robot_state_validator.hpp"
#include "framework/common/error.hpp"
#include "framework/model/end_effector_set.hpp"
#include "framework/model/kinematic_tree.hpp"
#include "framework/scene/scene_loader.hpp"
#include "tools/ambidex/command.hpp"

namespace ambidex::tools {
namespace {

using planning::PlannerStatus;

struct PlanOptions {
  std::string scene;
  std::string eef = "any";
  std::string grasp;
  std::vector<std::string> goal;
  bool hip = false;
  std::uint64_t seed = 1;
  double timeout_ms = 5000;
  int shortcuts = 300;
  int threads = 0;
  bool json = false;
};

constexpr double kEdgeResolution = 0.01;  // rad, max joint step (DESIGN.md)
// Safety margins of the planner's checker (m). Edges are checked at 0.01 rad steps; the margin
// keeps thin collisions between two checked states out of the result (an arm point moves a few
// mm per half step), so paths also pass a margin-free check at a finer resolution.
constexpr double kWorldMargin = 0.01;
constexpr double kSelfMargin = 0.005;

/// What the command needs from the scene for one end effector.
struct EefSetup {
  planning::EefTask task;
  planning::StateSpace space;
};

planning::StateSpace SpaceOf(const model::Chain& chain) {
  const auto& lo = chain.lower_limits();
  const auto& hi = chain.upper_limits();
  return planning::StateSpace({lo.data(), lo.data() + lo.size()},
                              {hi.data(), hi.data() + hi.size()}, {}, chain.joint_names());
}

EefSetup MakeSetup(const scene::Scene& scene, const model::KinematicTree& tree,
                   const model::EndEffectorSet& eefs, const std::string& eef, bool hip,
                   const Eigen::VectorXd& q_full, const std::string& only_grasp) {
  auto chain = std::make_shared<const model::Chain>(eefs.MakeChain(tree, eef, hip));
  collision::CollisionCheckerParams margins;
  margins.world_margin = kWorldMargin;
  margins.self_margin = kSelfMargin;
  collision::CollisionChecker checker(collision::MakeRobotCollisionModel(tree, &eefs),
                                      collision::CollisionWorld::FromScene(scene), margins);
  if (const auto body = checker.world().Find(scene.target().name)) {
    checker.AllowTouch(collision::HandLinkIndices(tree, eefs, eef), *body);
  }
  // Check the start with every link once; then only pairs the chain can change are checked
  // (the others keep this state). A start in collision is reported by the planner.
  std::vector<Eigen::Isometry3d> start_poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q_full, start_poses);
  const bool start_free = !checker.InCollision(start_poses);
  if (start_free) {
    const std::vector<std::size_t> moving = collision::MovingLinks(tree, *chain);
    checker.SetMovingLinks(moving);
  }
  collision::RobotStateValidatorParams limits;
  limits.lower.assign(chain->lower_limits().data(), chain->lower_limits().data() + chain->size());
  limits.upper.assign(chain->upper_limits().data(), chain->upper_limits().data() + chain->size());
  auto validator = std::make_unique<collision::RobotStateValidator>(
      static_cast<std::size_t>(chain->size()),
      collision::MakeChainForwardKinematics(tree, *chain, q_full), std::move(checker), limits);
  auto motion = std::make_unique<collision::DiscreteMotionValidator>(
      *validator, collision::DiscreteMotionValidatorParams{kEdgeResolution});

  planning::EefTask task;
  task.eef = eef;
  task.chain = chain;
  Eigen::VectorXd start(chain->size());
  chain->Gather(q_full, start);
  task.start.assign(start.data(), start.data() + start.size());
  // Grasp poses: world -> robot base -> chain root (at the start configuration).
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q_full, poses);
  const Eigen::Isometry3d root_in_world =
      scene.robot_pose * poses[static_cast<std::size_t>(chain->root_link())];
  if (const scene::GraspSet* set = scene.target().GraspsFor(eef)) {
    for (const scene::Grasp& g : set->grasps) {
      if (!only_grasp.empty() && g.name != only_grasp) continue;
      task.grasp_names.push_back(g.name);
      task.goals.push_back(root_in_world.inverse() * scene.target().shape.pose * g.tcp_in_object);
    }
  }
  task.state_checker = std::move(validator);
  task.motion_checker = std::move(motion);
  return {std::move(task), SpaceOf(*chain)};
}

nlohmann::json PathJson(const planning::Path& path) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < path.size(); ++i) {
    out.push_back(std::vector<double>(path[i].begin(), path[i].end()));
  }
  return out;
}

int Report(const PlanOptions& o, nlohmann::json j, bool success) {
  j["success"] = success;
  j["seed"] = o.seed;
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
  } else if (success) {
    std::printf("plan found: eef %s, grasp %s, %zu waypoints, length %.3f (raw %.3f)\n",
                j.value("eef", "").c_str(), j.value("grasp", "").c_str(), j["path"].size(),
                j.value("path_length", 0.0), j.value("raw_path_length", 0.0));
    std::printf("planning %.2f ms, smoothing %.2f ms, total %.2f ms, %d IK solutions\n",
                j.value("planning_ms", 0.0), j.value("smoothing_ms", 0.0), j.value("total_ms", 0.0),
                j.value("ik_solutions", 0));
  } else {
    std::printf("no plan: %s\n", j.value("reason", "").c_str());
  }
  return success ? kExitOk : kExitFailed;
}

int RunPlan(const PlanOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.timeout_ms <= 0)
    throw InputError(fmt::format("--timeout-ms must be > 0, got {}", o.timeout_ms));
  if (o.shortcuts < 0)
    throw InputError(fmt::format("--shortcuts must be >= 0, got {}", o.shortcuts));
  if (o.threads < 0) throw InputError(fmt::format("--threads must be >= 0, got {}", o.threads));
  const scene::Scene scene = scene::LoadScene(o.scene);
  const auto tree = model::KinematicTree::FromUrdfFile(scene.robot.string());
  const auto eefs = model::EndEffectorSet::Load(scene.end_effectors.string(), tree);
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(tree.num_dofs());
  for (const scene::JointValue& v : scene.start)
    q_full[tree.DofIndex(v.joint)] = v.value;

  std::vector<std::string> selected;
  if (o.eef == "any") {
    for (const auto& e : eefs.end_effectors()) {
      if (!o.goal.empty() || scene.target().GraspsFor(e.name) != nullptr)
        selected.push_back(e.name);
    }
  } else {
    eefs.Get(o.eef);  // throws InputError naming the known end effectors
    selected.push_back(o.eef);
  }
  if (!o.grasp.empty() && selected.size() != 1) {
    throw InputError("--grasp needs exactly one end effector: give --eef left|right");
  }
  const auto ptc = planning::TerminationCondition::After(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double, std::milli>(o.timeout_ms)));
  const auto ms_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };

  if (!o.goal.empty()) {
    // Exact goal configuration: plain Bi-RRT on the chain of the (single) end effector.
    if (selected.size() != 1)
      throw InputError("--goal needs exactly one end effector: give --eef left|right");
    EefSetup s = MakeSetup(scene, tree, eefs, selected[0], o.hip, q_full, "");
    std::vector<double> goal = s.task.start;
    for (const std::string& a : o.goal) {
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(fmt::format("--goal '{}': expected JOINT=VALUE", a));
      const std::string joint = a.substr(0, eq);
      const int column = s.task.chain->ColumnOfJoint(tree.JointIndex(joint));
      if (column < 0) {
        throw InputError(fmt::format("--goal: joint '{}' is not in the chain of end effector '{}'",
                                     joint, selected[0]));
      }
      try {
        goal[static_cast<std::size_t>(column)] = std::stod(a.substr(eq + 1));
      } catch (const std::exception&) {
        throw InputError(fmt::format("--goal '{}': '{}' is not a number", a, a.substr(eq + 1)));
      }
    }
    planning::RRTConnectParams params;
    params.seed = o.seed;
    planning::RRTConnect planner(s.space, *s.task.state_checker, *s.task.motion_checker, params);
    const auto t1 = std::chrono::steady_clock::now();
    planning::PlanResult r = planner.Solve(s.task.start, goal, ptc);
    nlohmann::json j;
    j["planning_ms"] = ms_since(t1);
    if (r.status != PlannerStatus::kExactSolution) {
      j["reason"] = std::string(planning::ToString(r.status));
      return Report(o, j, false);
    }
    j["raw_path_length"] = planning::PathLength(s.space, r.path);
    const auto t2 = std::chrono::steady_clock::now();
    planning::ShortcutParams sp;
    sp.cycles = o.shortcuts;
    sp.seed = o.seed;
    planning::ShortcutSmoother smoother(s.space, *s.task.motion_checker, sp);
    j["path_length"] =
        o.shortcuts > 0 ? smoother.Smooth(r.path, ptc).length : j["raw_path_length"].get<double>();
    j["smoothing_ms"] = ms_since(t2);
    j["eef"] = selected[0];
    j["grasp"] = nullptr;
    j["joints"] = s.task.chain->joint_names();
    j["path"] = PathJson(r.path);
    j["ik_solutions"] = 0;
    j["collision_checks"] = s.task.state_checker->state_checks();
    j["total_ms"] = ms_since(t0);
    return Report(o, j, true);
  }

  std::vector<planning::EefTask> tasks;
  for (const std::string& eef : selected) {
    EefSetup s = MakeSetup(scene, tree, eefs, eef, o.hip, q_full, o.grasp);
    if (s.task.goals.empty()) {
      if (!o.grasp.empty()) {
        throw InputError(
            fmt::format("--grasp: the target '{}' has no grasp '{}' for end effector '{}'",
                        scene.target().name, o.grasp, eef));
      }
      continue;
    }
    tasks.push_back(std::move(s.task));
  }
  if (tasks.empty()) {
    throw InputError(fmt::format("{}: the target '{}' has no grasps for the selected end effectors",
                                 o.scene, scene.target().name));
  }
  planning::MultiEefParams params;
  params.seed = o.seed;
  params.shortcut.cycles = o.shortcuts;
  params.threads = o.threads;
  planning::MultiEefRrt planner(params);
  const planning::MultiEefResult r = planner.Solve(tasks, ptc);
  std::uint64_t checks = 0;
  for (const auto& t : tasks)
    checks += t.state_checker->state_checks();
  nlohmann::json j;
  j["ik_solutions"] = r.ik_solutions;
  j["planning_ms"] = r.planning_ms;
  j["collision_checks"] = checks;
  if (r.status != PlannerStatus::kExactSolution) {
    j["reason"] = std::string(planning::ToString(r.status));
    j["total_ms"] = ms_since(t0);
    return Report(o, j, false);
  }
  j["eef"] = r.eef;
  j["grasp"] = r.grasp;
  j["joints"] = r.joints;
  j["path"] = PathJson(r.path);
  j["raw_path_length"] = r.raw_path_length;
  j["path_length"] = r.path_length;
  j["smoothing_ms"] = r.smoothing_ms;
  j["total_ms"] = ms_since(t0);
  return Report(o, j, true);
}

void Setup(CLI::App& root, int& exit_code) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* plan =
      root.add_subcommand("plan", "Plan one grasping motion in a scene (MultiEEF-RRT)");
  plan->add_option("scene", o->scene, "scene file (YAML)")->required();
  plan->add_option("--eef", o->eef, "end effector: any (default) or one of the robot's");
  plan->add_option("--grasp", o->grasp, "grasp name (needs one --eef)");
  plan->add_option("--goal", o->goal, "exact goal JOINT=VALUE (plain Bi-RRT)")->take_all();
  plan->add_flag("--hip", o->hip, "plan with the hip joints too");
  plan->add_option("--seed", o->seed, "random seed (same seed, same path)");
  plan->add_option("--timeout-ms", o->timeout_ms, "planning timeout in ms (steady clock)");
  plan->add_option("--shortcuts", o->shortcuts, "shortcut smoothing cycles (0: none)");
  plan->add_option("--threads", o->threads, "TBB threads (0: default)");
  plan->add_flag("--json", o->json, "print one JSON object");
  plan->callback([o, &exit_code] { exit_code = RunPlan(*o); });
}

}  // namespace

AMBIDEX_COMMAND(plan, Setup);

}  // namespace ambidex::tools
