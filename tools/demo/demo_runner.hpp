#pragma once
/// @file
/// One run of the grasping scenario in this OS process: the demo graph (scenes/grasp_demo.yaml)
/// with a scene, a seed and the graph arguments, every component in one Runtime on a private
/// DDS domain, recorded by the runner's own readers until the task has finished (plus a tail of
/// simulated time), then analysed and written as a report folder.
///
/// Why a library: `ambidex demo` (one run, or one scene over many seeds) and `ambidex bench
/// grasp` (many generated scenes) run exactly the same scenario. Lock-step by default, so the
/// same scene and seed give the same result (RuntimeOptions::lock_step).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "tools/report/demo_report.hpp"
#include "tools/report/demo_sweep.hpp"

namespace ambidex::demo {

/// How the scenario runs.
struct DemoRunOptions {
  std::string graph;             ///< empty: scenes/grasp_demo.yaml (cwd, then the source tree)
  double timeout_s = 120.0;      ///< wall clock
  double realtime_factor = 0.0;  ///< 0: the graph's default
  int domain = -1;               ///< -1: a private (leased) domain
  bool verbose = false;          ///< show the components' logs
  bool progress = true;          ///< print the task's phases on stderr
  bool free_running = false;     ///< false: lock-step (deterministic per seed)
  bool visual_correction = true;
  graph::ArgumentValues args;  ///< further graph arguments (e.g. gaze=hand)

  /// @throws ambidex::InputError naming the option for a non-finite or non-positive value.
  void Validate() const;
};

/// What one run gives.
struct DemoRun {
  report::DemoRecording recording;
  report::DemoAnalysis analysis;
  report::SweepRun run;  ///< the outcome and the summary JSON
};

/// The scene, the robot, the plugins and the graph file that the runs of one scene share.
class DemoRunner final {
 public:
  /// Loads the scene (file:line:col errors), its robot and the plugins.
  /// @throws ambidex::InputError for a bad scene or option.
  DemoRunner(const std::string& scene_file, DemoRunOptions options);
  DemoRunner(const DemoRunner&) = delete;
  DemoRunner& operator=(const DemoRunner&) = delete;

  /// One run with `seed`; writes the report to `report_dir` (none when empty) and records every
  /// topic into the MCAP file `mcap_path` (none when empty; docs/recording.md).
  /// @throws graph::GraphError when the graph does not validate with these arguments; Error when
  /// the MCAP file cannot be created.
  DemoRun Run(std::uint64_t seed, const std::string& report_dir, const std::string& mcap_path = "");

  const std::string& scene_file() const { return scene_file_; }
  const scene::Scene& scene() const { return scene_; }
  const std::string& graph_file() const { return graph_file_; }

 private:
  DemoRunOptions options_;
  std::string scene_file_;
  scene::Scene scene_;
  std::optional<model::KinematicTree> tree_;
  std::optional<model::EndEffectorSet> eefs_;
  std::string graph_file_;
  plugin::ComponentRegistry registry_;
};

}  // namespace ambidex::demo
