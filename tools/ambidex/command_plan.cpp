/// `ambidex plan SCENE [--eef any|left|right] [--grasp NAME] [--goal JOINT=VALUE...] [--hip]
/// [--seed N] [--timeout-ms T] [--shortcuts N] [--threads N] [--json]` (DESIGN.md "ambidex plan").
/// The scene -> planning-problem setup is planning::GraspPlanningProblem (shared with `ambidex
/// bench plan`); this runs MultiEEF-RRT on it, or plain Bi-RRT for an exact --goal, and prints
/// the smoothed path.
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "framework/common/error.hpp"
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
  planning::GraspQuery query;
  query.seed = o.seed;
  query.timeout_ms = o.timeout_ms;
  query.shortcuts = o.shortcuts;
  query.threads = o.threads;
  query.Validate();
  planning::GraspProblemParams params;
  params.eef = o.eef;
  params.grasp = o.grasp;
  params.hip = o.hip;
  const planning::GraspPlanningProblem problem(o.scene, params, /*require_grasps=*/o.goal.empty());
  const auto ms_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };

  if (!o.goal.empty()) {
    // Exact goal configuration: plain Bi-RRT on the chain of the (single) end effector.
    if (problem.selected().size() != 1)
      throw InputError("--goal needs exactly one end effector: give --eef left|right");
    const std::string& eef = problem.selected()[0];
    planning::EefSetup s = problem.MakeSetup(eef);
    std::vector<double> goal = s.task.start;
    for (const std::string& a : o.goal) {
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(fmt::format("--goal '{}': expected JOINT=VALUE", a));
      const std::string joint = a.substr(0, eq);
      const int column = s.task.chain->ColumnOfJoint(problem.tree().JointIndex(joint));
      if (column < 0) {
        throw InputError(
            fmt::format("--goal: joint '{}' is not in the chain of end effector '{}'", joint, eef));
      }
      try {
        goal[static_cast<std::size_t>(column)] = std::stod(a.substr(eq + 1));
      } catch (const std::exception&) {
        throw InputError(fmt::format("--goal '{}': '{}' is not a number", a, a.substr(eq + 1)));
      }
    }
    const auto ptc = planning::TerminationCondition::After(
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double, std::milli>(o.timeout_ms)));
    planning::RRTConnectParams rrt;
    rrt.seed = o.seed;
    planning::RRTConnect planner(s.space, *s.task.state_checker, *s.task.motion_checker, rrt);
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
    j["eef"] = eef;
    j["grasp"] = nullptr;
    j["joints"] = s.task.chain->joint_names();
    j["path"] = PathJson(r.path);
    j["ik_solutions"] = 0;
    j["collision_checks"] = s.task.state_checker->state_checks();
    j["total_ms"] = ms_since(t0);
    return Report(o, j, true);
  }

  const planning::GraspQueryResult q = problem.Solve(query);
  const planning::MultiEefResult& r = q.plan;
  nlohmann::json j;
  j["ik_solutions"] = r.ik_solutions;
  j["planning_ms"] = r.planning_ms;
  j["collision_checks"] = q.collision_checks;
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
