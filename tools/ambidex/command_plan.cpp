/// `ambidex plan SCENE [--eef any|left|right] [--grasp NAME] [--goal JOINT=VALUE...] [--hip]
/// [--platform | --no-platform] [--seed N] [--timeout-ms T] [--shortcuts N] [--threads N]
/// [--planner NAME] [--json]`
/// (docs/cli.md; JSON: docs/json-outputs.md). The scene -> planning-problem setup is
/// planning::GraspPlanningProblem (shared with `ambidex bench plan`); this runs MultiEEF-RRT on
/// it, or plain Bi-RRT for an exact --goal, and prints the smoothed path.
///
/// `--planner NAME` plans with a planner of the planner registry instead (plugins on the plugin
/// search path that export `ambidex_planners_v2`; `rrt_connect` ships in the ambidex_planners
/// plugin): the goal is the --goal configuration, or, without --goal, the IK goal set of each
/// selected end effector (bench::MakeIkGoalSet: one IkSolver solution per grasp), tried one end
/// effector after the other within the timeout. The JSON gains "planner".
///
/// Where the base may drive (the scene's `platform: free`, or --platform; --no-platform forbids
/// it), the platform's joints join the chains when the arm alone reaches no grasp
/// (planning::PlatformNeeded); the JSON's "chain" says which joints the plan moves.
///
/// The scene's grasp checks (planning::CheckGrasps, as `ambidex scene check`) are logged on stderr
/// as warnings. Grasps the planner refuses (GraspPlanningProblem::refused: the palm at the grasp
/// overlaps the target) are named when planning fails: "no plan: no_ik_solution (grasps refused:
/// l_center: palm 28 mm inside mashed_potatoes)", and in the JSON as "grasps_refused".
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/grasp_check.hpp"
#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "framework/common/error.hpp"
#include "framework/runtime/plugin/planner_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "plugins/planners/planner.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/ambidex/platform_option.hpp"
#include "tools/bench/ik_goals.hpp"

namespace ambidex::tools {
namespace {

using planning::PlannerStatus;

struct PlanOptions {
  std::string scene;
  std::string eef = "any";
  std::string grasp;
  std::vector<std::string> goal;
  bool hip = false;
  PlatformOption platform;
  std::uint64_t seed = 1;
  double timeout_ms = 5000;
  int shortcuts = 300;
  int threads = 0;
  double approach = planning::GraspProblemParams{}.approach_distance;
  std::string planner;  ///< empty: MultiEEF-RRT / Bi-RRT; else a planner-registry name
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
    if (const int pre = j.value("pre_grasp", -1); pre >= 0)
      std::printf("pre-grasp at waypoint %d, then a straight %.0f mm approach\n", pre,
                  o.approach * 1e3);
    std::printf("planning %.2f ms, smoothing %.2f ms, total %.2f ms, %d IK solutions\n",
                j.value("planning_ms", 0.0), j.value("smoothing_ms", 0.0), j.value("total_ms", 0.0),
                j.value("ik_solutions", 0));
  } else {
    std::string refused;
    for (const auto& r : j.value("grasps_refused", nlohmann::json::array()))
      refused += (refused.empty() ? "" : ", ") + r.get<std::string>();
    std::printf("no plan: %s%s\n", j.value("reason", "").c_str(),
                refused.empty() ? "" : (" (grasps refused: " + refused + ")").c_str());
  }
  return success ? kExitOk : kExitFailed;
}

/// The --goal JOINT=VALUE list as a chain-local configuration (joints not named keep the start).
/// @throws ambidex::InputError for a malformed entry or a joint outside the chain.
std::vector<double> ParseGoal(const planning::GraspPlanningProblem& problem,
                              const planning::EefSetup& s, const std::vector<std::string>& args) {
  const std::string& eef = s.task.eef;
  std::vector<double> goal = s.task.start;
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(fmt::format("--goal '{}': expected JOINT=VALUE", a));
    const std::string joint = a.substr(0, eq);
    const int column = s.task.chain->ColumnOfJoint(problem.tree().JointIndex(joint));
    if (column < 0) {
      throw InputError(
          fmt::format("--goal: joint '{}' is not in the chain of end effector '{}'", joint, eef));
    }
    std::string why;
    const std::optional<double> value = ParseNumber(a.substr(eq + 1), NumberRange<double>{}, why);
    if (!value) throw InputError(fmt::format("--goal '{}': {}", a, why));
    goal[static_cast<std::size_t>(column)] = *value;
  }
  return goal;
}

/// The refused grasps of `problem` as "grasps_refused" (nothing when there are none).
void AddRefused(const planning::GraspPlanningProblem& problem, nlohmann::json& j) {
  if (problem.refused().empty()) return;
  nlohmann::json list = nlohmann::json::array();
  for (const planning::RefusedGrasp& r : problem.refused())
    list.push_back(r.Describe(problem.params().world_margin));
  j["grasps_refused"] = list;
}

planning::TerminationCondition Timeout(double ms) {
  return planning::TerminationCondition::AfterMs(ms);
}

/// `--planner NAME`: a planner of the registry on the --goal configuration or on the IK goal
/// set of each selected end effector in turn; the path is shortcut-smoothed as usual.
int RunRegistryPlanner(const PlanOptions& o, const planning::GraspPlanningProblem& problem,
                       std::chrono::steady_clock::time_point t0) {
  const auto ms_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };
  plugin::PlannerRegistry registry;  // declared before any planner: it outlives them
  for (const auto& e : registry.LoadAll(plugin::PluginSearchPath()))
    std::fprintf(stderr, "warning: %s\n", e.what());
  registry.Factory(o.planner);  // throws InputError naming the known planners
  const auto ptc = Timeout(o.timeout_ms);
  nlohmann::json j;
  j["planner"] = o.planner;
  if (!o.goal.empty() && problem.selected().size() != 1)
    throw InputError("--goal needs exactly one end effector: give --eef left|right");
  int ik_solutions = 0;
  double ik_ms = 0.0;
  planning::PlannerStatus last = planning::PlannerStatus::kNoIkSolution;
  const auto t_plan = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < problem.selected().size(); ++i) {
    planning::EefSetup s = problem.MakeSetup(problem.selected()[i]);
    std::vector<std::vector<double>> goals;
    std::vector<int> grasps;
    if (!o.goal.empty()) {
      goals.push_back(ParseGoal(problem, s, o.goal));
    } else {
      if (s.task.goals.empty()) continue;
      planning::IkParams ik;
      ik.seed = o.seed + i;
      bench::IkGoalSet set = bench::MakeIkGoalSet(s.task, ik, ptc);
      ik_solutions += static_cast<int>(set.states.size());
      ik_ms += set.ms;
      goals = std::move(set.states);
      grasps = std::move(set.grasps);
      if (goals.empty()) continue;
    }
    planners::PlannerSetup setup;
    setup.space = &s.space;
    setup.states = s.task.state_checker.get();
    setup.motions = s.task.motion_checker.get();
    setup.seed = o.seed + i;
    std::unique_ptr<planners::Planner> planner = registry.Create(o.planner, setup);
    planners::PlannerSolution r = planner->Solve(s.task.start, goals, ptc);
    last = r.status;
    if (r.status != PlannerStatus::kExactSolution) {
      if (ptc()) break;
      continue;
    }
    j["planning_ms"] = ms_since(t_plan);
    j["ik_solutions"] = ik_solutions;
    j["ik_ms"] = ik_ms;
    j["raw_path_length"] = planning::PathLength(s.space, r.path);
    const auto t2 = std::chrono::steady_clock::now();
    planning::ShortcutParams sp;
    sp.cycles = o.shortcuts;
    sp.seed = o.seed + i;
    if (o.shortcuts > 0) {
      planning::ShortcutSmoother smoother(s.space, *s.task.motion_checker, sp);
      j["path_length"] = smoother.Smooth(r.path, ptc).length;
    } else {
      j["path_length"] = j["raw_path_length"];
    }
    j["smoothing_ms"] = ms_since(t2);
    j["eef"] = s.task.eef;
    j["grasp"] = grasps.empty()
                     ? nlohmann::json(nullptr)
                     : nlohmann::json(s.task.grasp_names[static_cast<std::size_t>(grasps[r.goal])]);
    j["joints"] = s.task.chain->joint_names();
    j["path"] = PathJson(r.path);
    j["collision_checks"] = s.task.state_checker->state_checks();
    j["total_ms"] = ms_since(t0);
    return Report(o, j, true);
  }
  j["reason"] = std::string(planning::ToString(ptc() ? planning::StatusOf(ptc.Check()) : last));
  AddRefused(problem, j);
  j["ik_solutions"] = ik_solutions;
  j["planning_ms"] = ms_since(t_plan);
  j["total_ms"] = ms_since(t0);
  return Report(o, j, false);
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
  params.approach_distance = o.approach;
  params.platform = o.goal.empty() && o.platform.Use(o.scene, params);
  const planning::GraspPlanningProblem problem(o.scene, params, /*require_grasps=*/o.goal.empty());
  for (const planning::GraspWarning& w :
       planning::CheckGrasps(problem.scene(), problem.tree(), problem.end_effectors()))
    std::fprintf(stderr, "warning: %s\n", w.Message().c_str());
  if (!o.planner.empty()) return RunRegistryPlanner(o, problem, t0);
  const auto ms_since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
  };

  if (!o.goal.empty()) {
    // Exact goal configuration: plain Bi-RRT on the chain of the (single) end effector.
    if (problem.selected().size() != 1)
      throw InputError("--goal needs exactly one end effector: give --eef left|right");
    const std::string& eef = problem.selected()[0];
    planning::EefSetup s = problem.MakeSetup(eef);
    const std::vector<double> goal = ParseGoal(problem, s, o.goal);
    const auto ptc = planning::TerminationCondition::AfterMs(o.timeout_ms);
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
  j["chain"] = planning::ChainName(params);
  if (r.status != PlannerStatus::kExactSolution) {
    j["reason"] = std::string(planning::ToString(r.status));
    AddRefused(problem, j);
    j["total_ms"] = ms_since(t0);
    return Report(o, j, false);
  }
  j["eef"] = r.eef;
  j["grasp"] = r.grasp;
  j["joints"] = r.joints;
  j["path"] = PathJson(r.path);
  j["pre_grasp"] = r.pre_grasp;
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
  o->platform.AddTo(*plan);
  AddNumber(*plan, "--seed", o->seed, "random seed (same seed, same path)", kSeeds);
  AddNumber(*plan, "--approach", o->approach,
            "the path ends with a straight approach along the grasp's axis from a pre-grasp "
            "this far back [m] (default 0.05; 0: none)",
            InRange(0.0, 0.3));
  AddNumber(*plan, "--timeout-ms", o->timeout_ms, "planning timeout in ms (steady clock)",
            kMilliseconds);
  AddNumber(*plan, "--shortcuts", o->shortcuts, "shortcut smoothing cycles (0: none)", kCycles);
  AddNumber(*plan, "--threads", o->threads, "TBB threads (0: default)", kThreads);
  plan->add_option("--planner", o->planner,
                   "plan with this planner of the planner registry (see `ambidex plugins`), "
                   "e.g. rrt_connect");
  plan->add_flag("--json", o->json, "print one JSON object");
  plan->callback([o, &exit_code] { exit_code = RunPlan(*o); });
}

}  // namespace

AMBIDEX_COMMAND(plan, Setup);

}  // namespace ambidex::tools
