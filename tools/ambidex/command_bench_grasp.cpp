/// `ambidex bench grasp [--family F]... [--scenes N] [--first-scene S] [--seeds LIST]
/// [--report DIR] [--arg NAME=VALUE]... [--json]`: the grasp demo over generated kitchens
/// (tools/scene_generator): N scenes per family (seeds S..S+N-1), each run with every demo seed
/// of LIST. It prints the success rate, the final TCP error, the target's shift and the planning
/// time per family and pooled, and the failures by class, each with the command that reruns it
/// (tools/bench/grasp_sweep.hpp); it writes the scenes, every run's report, grasp_sweep.json and
/// grasp_sweep.svg to the report folder. An unreachable scene is as promised when its run fails
/// with no_ik_solution. Exit 0 when every run is as promised, 1 otherwise, 2 for bad input.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/bench/grasp_sweep.hpp"
#include "tools/bench/progress.hpp"
#include "tools/demo/data_path.hpp"
#include "tools/demo/demo_runner.hpp"
#include "tools/report/svg_plot.hpp"
#include "tools/scene_generator/kitchen_generator.hpp"
#include "tools/scene_generator/scene_yaml.hpp"

namespace ambidex::tools {
namespace {

struct GraspBenchOptions {
  std::vector<std::string> families;  // empty: every family
  int scenes = 10;
  std::uint64_t first_scene = 1;
  std::string seeds = "1";
  std::string report = "ambidex-report/grasp-bench";
  std::string record_failures;  // a folder for the MCAP files of the runs that failed
  std::vector<std::string> args;
  bool json = false;
  bool no_progress = false;
  demo::DemoRunOptions run;
  GraspBenchOptions() { run.realtime_factor = 50.0; }
};

/// One generated scene, written into the report folder.
struct SweepScene {
  scenegen::Family family;
  std::uint64_t seed;
  std::string file;
  bool target_in_view;
};

std::vector<SweepScene> GenerateScenes(const GraspBenchOptions& o,
                                       const std::vector<scenegen::Family>& families) {
  scenegen::KitchenParams params;
  params.robot = demo::DataPath("robots/armar3/armar3.urdf").string();
  params.end_effectors = demo::DataPath("robots/armar3/armar3.eef.yaml").string();
  std::vector<SweepScene> scenes;
  bench::ProgressBar bar(families.size() * static_cast<std::size_t>(o.scenes), stderr,
                         !o.no_progress);
  for (scenegen::Family f : families) {
    for (int i = 0; i < o.scenes; ++i) {
      const std::uint64_t seed = o.first_scene + static_cast<std::uint64_t>(i);
      bar.Update(scenes.size(), fmt::format("generating {} {}", ToString(f), seed));
      const scenegen::GeneratedScene g = scenegen::GenerateKitchen(f, seed, params);
      const std::filesystem::path file = std::filesystem::absolute(o.report) / "scenes" /
                                         fmt::format("{}_{}.yaml", ToString(f), seed);
      scenegen::WriteScene(g, file);
      scenes.push_back({f, seed, file.string(), g.target_in_view});
    }
  }
  bar.Update(scenes.size());
  return scenes;
}

int RunGraspBench(GraspBenchOptions o) {
  const std::vector<std::uint64_t> seeds = report::ParseSeedList(o.seeds);
  std::vector<scenegen::Family> families;
  for (const std::string& name : o.families) {
    families.push_back(scenegen::ParseFamily(name));
    if (families.back() == scenegen::Family::kFar) {
      throw InputError(
          "--family far: the grasp demo does not drive the platform yet; plan its "
          "scenes with `ambidex plan` (ambidex scene generate --family far)");
    }
  }
  if (families.empty())
    families.assign(std::begin(scenegen::kSweepFamilies), std::end(scenegen::kSweepFamilies));
  for (const std::string& a : o.args)
    graph::ParseArgumentAssignment(a, o.run.args);
  o.run.progress = false;

  const std::vector<SweepScene> scenes = GenerateScenes(o, families);
  if (!o.record_failures.empty()) std::filesystem::create_directories(o.record_failures);
  std::vector<bench::GraspSweepRun> runs;
  bench::ProgressBar bar(scenes.size() * seeds.size(), stderr, !o.no_progress);
  for (const SweepScene& s : scenes) {
    demo::DemoRunner runner(s.file, o.run);
    for (std::uint64_t seed : seeds) {
      bar.Update(runs.size(), fmt::format("{} {} seed {}", ToString(s.family), s.seed, seed));
      const std::string dir = (std::filesystem::absolute(o.report) / "runs" /
                               fmt::format("{}_{}_seed{}", ToString(s.family), s.seed, seed))
                                  .string();
      bench::GraspSweepRun r;
      r.family = std::string(ToString(s.family));
      r.scene_file = s.file;
      r.scene_seed = s.seed;
      r.target_in_view = s.target_in_view;
      r.expect_failure = s.family == scenegen::Family::kUnreachable;
      const std::string mcap =
          o.record_failures.empty()
              ? ""
              : (std::filesystem::absolute(o.record_failures) /
                 fmt::format("{}_{}_seed{}.mcap", ToString(s.family), s.seed, seed))
                    .string();
      r.run = runner.Run(seed, dir, mcap).run;
      // Every run is recorded; only the failures' recordings are kept.
      if (!mcap.empty() && bench::AsPromised(r)) {
        std::filesystem::remove(mcap);
      } else {
        r.recording = mcap;
      }
      runs.push_back(std::move(r));
    }
  }
  bar.Update(runs.size());
  bar.Finish();

  const nlohmann::json j = bench::GraspSweepJson(runs);
  std::ofstream(std::filesystem::path(o.report) / "grasp_sweep.json") << j.dump(1) << "\n";
  report::WriteSvg(bench::GraspSweepFigure(runs),
                   (std::filesystem::path(o.report) / "grasp_sweep.svg").string());
  if (o.json) {
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print("{}  report {}/ (grasp_sweep.json, grasp_sweep.svg, scenes/, runs/)\n",
               bench::GraspSweepText(runs), o.report);
  }
  return j["failures"].empty() ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* bench = root.get_subcommand("bench");
  auto o = std::make_shared<GraspBenchOptions>();
  CLI::App* grasp = bench->add_subcommand(
      "grasp", "The grasp demo over generated kitchens: success rate, errors, failure classes");
  grasp->add_option("--family", o->families,
                    "open, cluttered, one_side_blocked, narrow, unreachable (repeatable; default "
                    "all)");
  AddNumber(*grasp, "--scenes", o->scenes, "scenes per family (default 10)", InRange(1, 1000));
  AddNumber(*grasp, "--first-scene", o->first_scene, "seed of the first scene (default 1)", kSeeds);
  grasp->add_option("--seeds", o->seeds, "demo seeds per scene, e.g. 1-3 (default 1)");
  grasp->add_option("--report", o->report, "report folder (default ambidex-report/grasp-bench)");
  grasp->add_option("--record-failures", o->record_failures,
                    "record every run and keep the MCAP file of each run that failed in DIR "
                    "(docs/recording.md)");
  grasp->add_option("--arg", o->args, "NAME=VALUE: a demo graph argument, e.g. gaze=hand")
      ->allow_extra_args(false);
  grasp->add_option("--graph", o->run.graph, "the demo graph (default scenes/grasp_demo.yaml)");
  AddNumber(*grasp, "--timeout", o->run.timeout_s, "wall-clock limit per run [s] (default 120)",
            kSeconds);
  AddNumber(*grasp, "--realtime-factor", o->run.realtime_factor,
            "simulated seconds per wall second (default 50: as fast as the machine goes; "
            "lock-step runs give the same result at any factor)",
            kRealtimeFactors);
  grasp->add_flag("--json", o->json, "print the figures as one JSON object");
  grasp->add_flag("--no-progress", o->no_progress, "no progress bar on stderr");
  grasp->callback([o, &exit_code] { exit_code = RunGraspBench(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(bench_grasp, ambidex::tools::Setup);
