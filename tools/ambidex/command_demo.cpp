/// `ambidex demo [SCENE] [--seed N] [--report DIR] [--no-visual-correction] [--json]`: the whole
/// grasping scenario of issue 5 in simulation, in this OS process. It loads the graph
/// scenes/grasp_demo.yaml (simulation, perception, planning, execution, reactive, grasp task)
/// with the scene, seed and visual-correction arguments, runs every component on a private DDS
/// domain, prints the task's phases and progress on stderr, stops when the task succeeded or
/// failed (or after --timeout), then prints the summary (with --json the object of
/// docs/json-outputs.md) and writes the report folder (SVG plots and summary.json). The figures
/// come from the simulated truth: the TCP-to-grasp error at the moment the hand closes
/// (sim/true_joint_state FK and sim/true_objects) and whether the target rose (sim/true_objects).
/// Exit 0 when the object was lifted, 1 otherwise, 2 for bad input.
/// `--seeds LIST` ("1-8", "1,3,5", "2-4,7") runs the same scenario once per seed (each on its own
/// private domain, the report of seed N in DIR/seed_N) and prints one line per seed and the
/// success rate (with --json one object: tools/report/demo_sweep.hpp); exit 0 when every seed
/// lifted the object, 1 otherwise.
///
/// Same seed, same result: by default the runtime runs lock-step (RuntimeOptions::lock_step:
/// the simulation steps only when every sample of the previous step has been handled, every
/// control loop due has run and the planner has answered, so planning takes no simulated time),
/// and MultiEEF-RRT's race between the hands is decided by work, not wall time (WorkRace in
/// components/motion_planning/termination_condition.hpp), on any number of threads. Everything the
/// recording reports is cut at the same simulated time after the task finished, and the
/// moment the hand closed is the HandCommand's own stamp, so two runs of a seed print the same
/// JSON apart from the wall-clock fields (planning_ms, smoothing_ms, plan_total_ms, wall_s).
/// `--free-running` turns this off (samples dispatched as they arrive, simulated time passing
/// while the planner runs: the low digits vary from run to run).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/domain_option.hpp"
#include "tools/demo/data_path.hpp"
#include "tools/demo/demo_runner.hpp"
#include "tools/report/demo_report.hpp"
#include "tools/report/demo_sweep.hpp"

namespace ambidex::tools {
namespace {

struct DemoOptions {
  std::string scene = "scenes/kitchen.yaml";
  std::uint64_t seed = 1;
  std::string seeds;  // --seeds: a sweep instead of one run
  std::string report = "ambidex-report";
  std::string record;  // --record: an MCAP file (a sweep: a folder of seed_N.mcap)
  bool no_visual_correction = false;
  bool no_report = false;  // --no-report: no report folder (a soak's long sweep)
  bool json = false;
  std::vector<std::string> args;  // --arg NAME=VALUE
  demo::DemoRunOptions run;
};

void PrintText(const report::DemoRecording& rec, const report::DemoAnalysis& a,
               const std::string& report_dir) {
  fmt::print("grasp demo on {}: {}\n", rec.scene_file, a.success ? "succeeded" : "FAILED");
  if (!a.success && !rec.task_message.empty())
    fmt::print("  task               {}: {}\n", rec.task_state, rec.task_message);
  fmt::print("  hand / grasp       {} / {}\n", rec.eef.empty() ? "-" : rec.eef,
             rec.grasp.empty() ? "-" : rec.grasp);
  fmt::print("  planning           {:.1f} ms (smoothing {:.1f} ms, request to result {:.1f} ms)\n",
             rec.planning_ms, rec.smoothing_ms, rec.plan_total_ms);
  fmt::print("  execution          {:.2f} s simulated approach{}, lift {:.2f} s\n", a.approach_s,
             rec.visual_correction ? " with visual correction" : " without visual correction",
             a.lift_s);
  if (std::isfinite(a.final_tcp_error_mm)) {
    fmt::print("  final TCP error    {:.1f} mm (true world, when the hand closed)\n",
               a.final_tcp_error_mm);
  } else if (std::isfinite(a.min_tcp_to_grasp_mm)) {
    fmt::print("  final TCP error    - (the hand never closed; closest {:.1f} mm)\n",
               a.min_tcp_to_grasp_mm);
  } else {
    fmt::print("  final TCP error    - (the hand never closed)\n");
  }
  fmt::print("  object lifted      {} ({:+.1f} cm)\n", a.object_lifted ? "yes" : "no",
             100.0 * a.object_rise_m);
  fmt::print("  wall time          {:.1f} s\n", rec.wall_s);
  if (!report_dir.empty()) fmt::print("  report             {}/\n", report_dir);
}

int RunDemo(DemoOptions o) {
  // The scene first: a bad file is bad input, reported with file:line:col. The default scene is
  // also found in the source tree, so the demo runs from any directory.
  std::vector<std::uint64_t> seeds = {o.seed};
  const bool sweep = !o.seeds.empty();
  if (sweep) seeds = report::ParseSeedList(o.seeds);
  if (sweep && o.run.domain >= 0)
    throw InputError("--seeds runs each seed on its own private domain: drop --domain");
  std::string scene_file = o.scene;
  if (scene_file == DemoOptions{}.scene && !std::filesystem::exists(scene_file))
    scene_file = demo::DataPath(scene_file).string();
  if (!std::filesystem::exists(scene_file))
    throw InputError(fmt::format("{}: scene file not found", o.scene));
  for (const std::string& a : o.args)
    graph::ParseArgumentAssignment(a, o.run.args);
  o.run.visual_correction = !o.no_visual_correction;
  demo::DemoRunner runner(scene_file, o.run);

  if (!sweep) {
    const demo::DemoRun r = runner.Run(o.seed, o.no_report ? "" : o.report, o.record);
    if (o.json) {
      fmt::print("{}\n", r.run.summary.dump());
    } else {
      PrintText(r.recording, r.analysis, o.no_report ? "" : o.report);
    }
    return r.run.lifted ? kExitOk : kExitFailed;
  }
  std::vector<report::SweepRun> runs;
  if (!o.record.empty()) std::filesystem::create_directories(o.record);
  for (std::uint64_t seed : seeds) {
    fmt::print(stderr, "[demo] seed {} ({} of {})\n", seed, runs.size() + 1, seeds.size());
    const std::string mcap =
        o.record.empty()
            ? ""
            : (std::filesystem::path(o.record) / fmt::format("seed_{}.mcap", seed)).string();
    runs.push_back(
        runner
            .Run(seed,
                 o.no_report
                     ? ""
                     : (std::filesystem::path(o.report) / fmt::format("seed_{}", seed)).string(),
                 mcap)
            .run);
    runs.back().process = report::CurrentProcessUsage();
    fmt::print(stderr, "[demo] seed {}: {}\n", seed, runs.back().outcome);
  }
  if (o.json) {
    fmt::print("{}\n", report::SweepJson(scene_file, runs).dump());
  } else {
    fmt::print("{}", report::SweepText(scene_file, runs));
  }
  return report::SuccessRate(runs) == 1.0 ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand(
      "demo",
      "The whole grasping scenario in simulation, in one process: plan, execute with visual "
      "correction, close the hand, lift; prints progress and a summary, writes a report");
  auto o = std::make_shared<DemoOptions>();
  cmd->add_option("SCENE", o->scene, "the scene file (default scenes/kitchen.yaml)");
  auto* seed = AddNumber(*cmd, "--seed", o->seed,
                         "seed of the simulation's errors and the planner (default 1)", kSeeds);
  cmd->add_option("--seeds", o->seeds,
                  "a sweep: run once per seed of LIST (\"1-8\", \"1,3,5\"), print each outcome "
                  "and the success rate; reports in DIR/seed_N")
      ->excludes(seed);
  cmd->add_option("--report", o->report, "report folder (default ./ambidex-report)");
  cmd->add_flag("--no-report", o->no_report,
                "write no report folder (the summary is still printed)");
  cmd->add_option("--record", o->record,
                  "record every topic into this MCAP file, the simulation's truth marked as "
                  "ground truth (with --seeds: a folder of seed_N.mcap)");
  cmd->add_flag("--no-visual-correction", o->no_visual_correction,
                "execute the approach without visual correction");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object on stdout");
  cmd->add_option("--graph", o->run.graph, "the demo graph (default scenes/grasp_demo.yaml)");
  AddNumber(*cmd, "--timeout", o->run.timeout_s, "give up after S wall-clock seconds (default 120)",
            kSeconds);
  AddNumber(*cmd, "--realtime-factor", o->run.realtime_factor,
            "simulated seconds per wall second (default: the graph's)", kRealtimeFactors);
  AddDomainOption(*cmd, o->run.domain, "DDS domain id (default: a free private one)");
  cmd->add_flag("--verbose", o->run.verbose, "show the components' logs");
  cmd->add_flag("--free-running", o->run.free_running,
                "dispatch samples as they arrive instead of lock-step (simulated time then "
                "passes while the planner runs and results vary in the low digits per run)");
  cmd->add_option("--arg", o->args, "NAME=VALUE: set a graph argument, e.g. gaze=hand (repeatable)")
      ->allow_extra_args(false);
  cmd->callback([o, &exit_code] { exit_code = RunDemo(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(demo, ambidex::tools::Setup);
