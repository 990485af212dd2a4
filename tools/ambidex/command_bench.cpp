/// `ambidex bench <subcommand>`: benchmark commands. `bench mbm PROBLEMS.json [--scene NAME]
/// [--peer ompl|ompl-states] [--json] [--timeout-ms T] [--seed N]` runs the MotionBenchMaker
/// problem set (JSON: docs/json-outputs.md): Bi-RRT + shortcut simplification on the sphere
/// model of the robot, per scene and pooled figures, a progress bar on stderr. Further subcommands
/// (e.g. `bench plan`) add one Setup function below.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"
#include "tools/bench/progress.hpp"
#include "tools/demo/data_path.hpp"
#ifdef AMBIDEX_HAVE_OMPL
#include "tools/bench/ompl_peer.hpp"
#endif

namespace ambidex::tools {
namespace {

struct MbmOptions {
  std::string problems;
  std::string scene;
  std::string peer;
  std::string urdf = demo::DataPath("robots/panda/panda_spherized.urdf").string();
  std::string eef_file = demo::DataPath("robots/panda/panda.eef.yaml").string();
  std::string eef;
  bool json = false;
  bool no_progress = false;
  double timeout_ms = 1000.0;
  std::uint64_t seed = 1;
  double range = 1.0;
  int shortcuts = 300;
  int shortcut_idle = bench::MbmRunParams{}.shortcut_idle_cycles;
  std::size_t limit = 0;  ///< 0: every problem
};

void PrintSummaryLine(const char* what, const bench::Summary& s, const char* unit) {
  std::printf("  %-16s median %9.4f  mean %9.4f  p95 %9.4f  max %9.4f %s\n", what, s.median, s.mean,
              s.p95, s.max, unit);
}

void PrintGroup(const std::string& name, const bench::MbmGroup& g) {
  std::printf("%s: %zu/%zu valid problems solved (%zu problems)\n", name.c_str(), g.solved, g.valid,
              g.problems);
  if (g.repaired_segments > 0) {
    std::printf("  %zu segments failed the re-check at half the edge spacing and were repaired\n",
                g.repaired_segments);
  }
  if (g.rejected_paths > 0) {
    std::printf("  %zu paths failed the re-check and were re-planned\n", g.rejected_paths);
  }
  if (g.solved == 0) return;
  PrintSummaryLine("planning", g.planning_ms, "ms");
  PrintSummaryLine("simplify", g.simplify_ms, "ms");
  PrintSummaryLine("total", g.total_ms, "ms");
  PrintSummaryLine("raw length", g.raw_path_length, "rad");
  PrintSummaryLine("length", g.path_length, "rad");
}

/// Scenes in order of first appearance among the records.
std::vector<std::string> ScenesOf(const std::vector<bench::MbmRecord>& records) {
  std::vector<std::string> scenes;
  for (const auto& r : records) {
    if (scenes.empty() || scenes.back() != r.scene) {
      bool seen = false;
      for (const auto& s : scenes)
        seen = seen || s == r.scene;
      if (!seen) scenes.push_back(r.scene);
    }
  }
  return scenes;
}

int RunMbm(const MbmOptions& o) {
  // ompl: OMPL's planner and simplifier on our batched edge validator; ompl-states: OMPL's own
  // motion validator, asking our state validator state by state (ompl_rrt.hpp).
  if (!o.peer.empty() && o.peer != "ompl" && o.peer != "ompl-states") {
    throw InputError(fmt::format("--peer: unknown peer '{}' (known: ompl, ompl-states)", o.peer));
  }
  const std::string peer_name = o.peer == "ompl-states" ? "ompl-states" : "ompl-rrtconnect";
#ifndef AMBIDEX_HAVE_OMPL
  if (!o.peer.empty())
    throw InputError(fmt::format(
        "--peer {}: this build has no OMPL peer (OMPL or Boost was not found at configure time)",
        o.peer));
#endif
  const bench::MbmRobot robot = bench::MbmRobot::Load(o.urdf, o.eef_file, o.eef);
  // A configuration of another size than the chain's is named in the file (start, goals[0]).
  std::vector<bench::MbmProblem> problems =
      bench::LoadMbmProblems(o.problems, static_cast<std::size_t>(robot.chain->size()));
  if (!o.scene.empty()) {
    std::vector<bench::MbmProblem> kept;
    std::vector<std::string> known;
    for (auto& p : problems) {
      if (known.empty() || known.back() != p.scene) known.push_back(p.scene);
      if (p.scene == o.scene) kept.push_back(std::move(p));
    }
    if (kept.empty()) {
      throw InputError(fmt::format("--scene: no problem of scene '{}' in {} (scenes: {})", o.scene,
                                   o.problems, fmt::join(known, ", ")));
    }
    problems = std::move(kept);
  }
  if (o.limit > 0 && problems.size() > o.limit) problems.resize(o.limit);
  bench::MbmRunParams params;
  params.timeout_ms = o.timeout_ms;
  params.seed = o.seed;
  params.range = o.range;
  params.shortcut_cycles = o.shortcuts;
  params.shortcut_idle_cycles = o.shortcut_idle;
  bench::MbmRunner runner(robot, params);
#ifdef AMBIDEX_HAVE_OMPL
  std::unique_ptr<bench::OmplPeer> peer;
  if (!o.peer.empty()) {
    peer = std::make_unique<bench::OmplPeer>(
        robot, params,
        o.peer == "ompl-states" ? bench::OmplEdges::kOmplStates : bench::OmplEdges::kOurs);
  }
#endif

  std::vector<bench::MbmRecord> records, peer_records;
  records.reserve(problems.size());
  {
    bench::ProgressBar bar(problems.size(), stderr, !o.no_progress);
    for (std::size_t k = 0; k < problems.size(); ++k) {
      records.push_back(runner.Run(problems[k], k));
#ifdef AMBIDEX_HAVE_OMPL
      if (peer) peer_records.push_back(peer->Run(problems[k], k));
#endif
      bar.Update(k + 1, problems[k].scene);
    }
  }
  const bench::MbmGroup pooled = bench::SummarizeGroup(records);
  const std::vector<std::string> scenes = ScenesOf(records);
  const bool have_peer = !peer_records.empty();
  const bench::MbmGroup peer_pooled = bench::SummarizeGroup(peer_records);
  const auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };

  if (o.json) {
    nlohmann::json out = {{"problems", pooled.problems},
                          {"valid", pooled.valid},
                          {"solved", pooled.solved},
                          {"pooled", bench::ToJson(pooled)}};
    nlohmann::json per_scene = nlohmann::json::object();
    for (const auto& s : scenes)
      per_scene[s] = bench::ToJson(bench::SummarizeGroup(records, s));
    out["scenes"] = per_scene;
    if (have_peer) {
      nlohmann::json pj = bench::ToJson(peer_pooled);
      out["peer"] = {{"name", peer_name}, {"solved", peer_pooled.solved}, {"pooled", pj}};
      out["speedup_total_median"] = ratio(peer_pooled.total_ms.median, pooled.total_ms.median);
    }
    std::printf("%s\n", out.dump().c_str());
  } else {
    std::printf("MotionBenchMaker %s: timeout %.0f ms, seed %llu, edges <= %.5f rad (L2)\n",
                o.problems.c_str(), o.timeout_ms, static_cast<unsigned long long>(o.seed),
                params.edge_spacing);
    for (const auto& s : scenes)
      PrintGroup(s, bench::SummarizeGroup(records, s));
    PrintGroup("pooled", pooled);
    for (const auto& r : records) {
      if (r.valid && !r.solved) {
        std::printf("  unsolved: %s #%d (%s, %.1f ms)\n", r.scene.c_str(), r.index,
                    std::string(planning::ToString(r.status)).c_str(), r.total_ms);
      }
    }
    if (have_peer) {
      PrintGroup(peer_name + " pooled", peer_pooled);
      std::printf("%-10s %-6s %12s %16s %8s\n", "pooled", "", "ambidex", peer_name.c_str(),
                  "ratio");
      const auto row = [&](const char* what, const bench::Summary& a, const bench::Summary& b) {
        std::printf("%-10s median %12.4f %16.4f %7.2fx\n", what, a.median, b.median,
                    ratio(b.median, a.median));
        std::printf("%-10s p95    %12.4f %16.4f %7.2fx\n", "", a.p95, b.p95, ratio(b.p95, a.p95));
      };
      row("planning", pooled.planning_ms, peer_pooled.planning_ms);
      row("simplify", pooled.simplify_ms, peer_pooled.simplify_ms);
      row("total", pooled.total_ms, peer_pooled.total_ms);
      row("length", pooled.path_length, peer_pooled.path_length);
      std::printf(
          "speedup (OMPL / Ambidex): total median %.2fx, p95 %.2fx; planning median %.2fx,"
          " p95 %.2fx\n",
          ratio(peer_pooled.total_ms.median, pooled.total_ms.median),
          ratio(peer_pooled.total_ms.p95, pooled.total_ms.p95),
          ratio(peer_pooled.planning_ms.median, pooled.planning_ms.median),
          ratio(peer_pooled.planning_ms.p95, pooled.planning_ms.p95));
    }
  }
  return pooled.solved == pooled.valid ? kExitOk : kExitFailed;
}

void SetupMbm(CLI::App& bench, int& exit_code) {
  auto o = std::make_shared<MbmOptions>();
  CLI::App* mbm = bench.add_subcommand("mbm", "MotionBenchMaker problem set (Bi-RRT + shortcuts)");
  mbm->add_option("problems", o->problems, "problem file (scenes/mbm/panda_problems.json)")
      ->required();
  mbm->add_option("--scene", o->scene, "only this scene");
  mbm->add_option("--peer", o->peer,
                  "also run a peer planner on the same problems: ompl (OMPL on our batched edge "
                  "check) or ompl-states (OMPL's own motion validator, state by state)");
  mbm->add_flag("--json", o->json, "print one JSON object");
  AddNumber(*mbm, "--timeout-ms", o->timeout_ms, "planning budget per problem (default 1000)",
            kMilliseconds);
  AddNumber(*mbm, "--seed", o->seed, "random seed (problem k uses seed + k)", kSeeds);
  AddNumber(*mbm, "--range", o->range, "RRTConnect extension step, rad (default 1.0)",
            Positive(1e3));
  AddNumber(*mbm, "--shortcuts", o->shortcuts, "shortcut cycles (default 300)", kCycles);
  AddNumber(*mbm, "--shortcut-idle", o->shortcut_idle,
            "stop shortcutting after this many cycles without a gain (default 5; 0: never)",
            kCycles);
  mbm->add_option("--urdf", o->urdf, "robot URDF with sphere collision shapes (default: Panda)");
  mbm->add_option("--eef-file", o->eef_file, "end-effector file of the robot");
  mbm->add_option("--eef", o->eef, "end effector whose chain plans (default: the first)");
  AddNumber(*mbm, "--limit", o->limit, "only the first N problems (after --scene; 0: all)",
            NumberRange<std::size_t>{});
  mbm->add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  mbm->callback([o, &exit_code] { exit_code = RunMbm(*o); });
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks: mbm (MotionBenchMaker)");
  bench->require_subcommand(1);
  SetupMbm(*bench, exit_code);
}

}  // namespace

AMBIDEX_COMMAND(bench, Setup);

}  // namespace ambidex::tools
