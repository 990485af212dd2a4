/// `ambidex demo [SCENE] [--seed N] [--report DIR] [--no-visual-correction] [--json]`: the whole
/// grasping scenario of issue 5 in simulation, in this OS process. It loads the graph
/// scenes/grasp_demo.yaml (simulation, perception, planning, execution, reactive, grasp task)
/// with the scene, seed and visual-correction arguments, runs every component on a private DDS
/// domain, prints the task's phases and progress on stderr, stops when the task succeeded or
/// failed (or after --timeout), then prints the summary (DESIGN.md's JSON with --json) and
/// writes the report folder (SVG plots and summary.json). The figures come from the simulated
/// truth: the TCP-to-grasp error at the moment the hand closes (sim/true_joint_state FK and
/// sim/true_objects) and whether the target rose (sim/true_objects).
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
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "framework/msgs/messages.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/report/demo_report.hpp"
#include "tools/report/demo_sweep.hpp"

namespace ambidex::tools {
namespace {

using component::Qos;
using SteadyClock = std::chrono::steady_clock;

static_assert(ambidex_msgs_EXEC_SUCCEEDED == 3, "tools/report/demo_report.cpp's kExecSucceeded");

struct DemoOptions {
  std::string scene = "scenes/kitchen.yaml";
  std::uint64_t seed = 1;
  std::string seeds;  // --seeds: a sweep instead of one run
  std::string report = "ambidex-report";
  bool no_visual_correction = false;
  bool json = false;
  std::string graph;             // default: scenes/grasp_demo.yaml (cwd, then source tree)
  double timeout_s = 120.0;      // wall clock
  double realtime_factor = 0.0;  // 0: the graph's default
  int domain = -1;               // -1: a private (leased) domain
  bool verbose = false;
  bool free_running = false;  // false: lock-step (deterministic per seed)
};

/// Simulated time recorded after the task finished (the lift settles; 0.3 s of wall time at the
/// demo's default realtime factor of 4). The recording is cut there, so it does not depend on
/// how soon the main thread notices the end.
constexpr double kTailS = 1.2;
/// A stamp matches a truth sample up to half a servo period (stamps are rounded nanoseconds).
constexpr double kStampSlackS = 5e-4;

std::atomic<component::Runtime*> g_runtime{nullptr};
extern "C" void StopDemoOnSignal(int) {
  if (component::Runtime* r = g_runtime.load()) r->RequestStop();
}

std::string FindGraph(const std::string& option) {
  if (!option.empty()) return option;
  const std::filesystem::path local = "scenes/grasp_demo.yaml";
  if (std::filesystem::exists(local)) return local.string();
  return (std::filesystem::path(AMBIDEX_SOURCE_DIR) / local).string();
}

double Seconds(const ambidex_msgs_Time& t) {
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
}

/// The demo's own readers on the topics of the run; Poll() moves their samples into the
/// recording and prints the task's progress. Runs on the main thread only.
class Recorder final {
 public:
  Recorder(transport::Participant& p, std::string target, report::DemoRecording& rec)
      : target_(std::move(target)),
        rec_(rec),
        status_(p, "task/status", Qos::Latched(100)),
        plan_(p, "planning/plan_result", Qos::Reliable(100)),
        execute_(p, "execution/request", Qos::Reliable(100)),
        exec_status_(p, "execution/status", Qos::BestEffort(1000)),
        hand_(p, "robot/hand_command", Qos::Reliable(100)),
        truth_(p, "sim/true_joint_state", Qos::BestEffort(1000)),
        objects_(p, "sim/true_objects", Qos::BestEffort(1000)),
        markers_(p, "perception/hand_markers", Qos::BestEffort(1000)),
        start_(SteadyClock::now()) {}

  void Poll() {
    truth_.Take(
        [this](const ambidex_msgs_JointState& m) {
          if (rec_.truth_names.empty()) rec_.truth_names = msgs::ToStrings(m.names);
          report::JointSample s;
          s.t = Seconds(m.header.stamp);
          const auto p = msgs::View(m.position);
          const auto v = msgs::View(m.velocity);
          s.position.assign(p.begin(), p.end());
          s.velocity.assign(v.begin(), v.end());
          rec_.truth.push_back(std::move(s));
        },
        1000);
    objects_.Take(
        [this](const ambidex_msgs_ObjectList& m) {
          for (const auto& o : msgs::View(m.objects)) {
            if (msgs::View(o.name) != target_) continue;
            rec_.target.push_back({Seconds(m.header.stamp), msgs::ToIsometry(o.pose)});
          }
        },
        1000);
    markers_.Take(
        [this](const ambidex_msgs_HandMarkerObservation& m) {
          rec_.markers.push_back(
              {Seconds(m.header.stamp), std::string(msgs::View(m.eef)), m.visible});
        },
        1000);
    plan_.Take([this](const ambidex_msgs_PlanResult& m) {
      rec_.plan_received = true;
      rec_.plan_success = m.success;
      rec_.plan_reason = msgs::View(m.reason);
      rec_.planning_ms = m.timings.planning_ms;
      rec_.smoothing_ms = m.timings.smoothing_ms;
      rec_.plan_total_ms = m.timings.total_ms;
      if (m.success) {
        rec_.eef = msgs::View(m.eef);
        rec_.grasp = msgs::View(m.grasp);
        rec_.plan_joints = msgs::ToStrings(m.path.names);
        const auto w = msgs::View(m.path.waypoints);
        rec_.plan_waypoints.assign(w.begin(), w.end());
      }
    });
    execute_.Take([this](const ambidex_msgs_ExecuteRequest& m) {
      if (rec_.approach_id == 0) {
        rec_.approach_id = m.id;
      } else if (rec_.lift_id == 0 && m.id != rec_.approach_id) {
        rec_.lift_id = m.id;
      }
    });
    exec_status_.Take(
        [this](const ambidex_msgs_ExecutionStatus& m) {
          if (m.id == 0 || (m.id != rec_.approach_id && m.id != rec_.lift_id)) return;
          if (rec_.exec_names.empty()) rec_.exec_names = msgs::ToStrings(m.names);
          report::ExecSample s;
          s.t = Seconds(m.header.stamp);
          s.id = m.id;
          s.state = static_cast<int>(m.state);
          s.progress = m.progress;
          const auto g = msgs::View(m.temporary_goal);
          s.temporary_goal.assign(g.begin(), g.end());
          for (int k = 0; k < 3; ++k)
            s.visual_error[static_cast<std::size_t>(k)] = m.visual_error[k];
          s.visual_correction_active = m.visual_correction_active;
          rec_.exec.push_back(std::move(s));
        },
        1000);
    hand_.Take([this](const ambidex_msgs_HandCommand& m) {
      if (m.action != ambidex_msgs_HAND_CLOSE || close_stamp_ >= 0.0) return;
      close_stamp_ = Seconds(m.header.stamp);
    });
    status_.Take([this](const ambidex_msgs_ComponentStatus& m) {
      rec_.task_state = msgs::View(m.state);
      rec_.task_message = msgs::View(m.message);
      if (finished()) finish_t_ = Seconds(m.header.stamp);
      fmt::print(stderr, "[demo {:6.1f} s] {:<17} {}\n", WallSeconds(), rec_.task_state,
                 rec_.task_message);
      std::fflush(stderr);
    });
  }

  bool finished() const { return rec_.task_state == "succeeded" || rec_.task_state == "failed"; }
  /// The task finished and the truth has been recorded kTailS of simulated time beyond.
  bool tail_recorded() const {
    return finished() && !rec_.truth.empty() && rec_.truth.back().t >= finish_t_ + kTailS;
  }

  /// After the run: cuts the recording kTailS after the task finished and takes the truth and
  /// the target at the HAND_CLOSE stamp (the latest samples not after it).
  void Finish() {
    if (finished()) {
      const double end = finish_t_ + kTailS + kStampSlackS;
      std::erase_if(rec_.truth, [&](const report::JointSample& s) { return s.t > end; });
      std::erase_if(rec_.target, [&](const report::ObjectSample& s) { return s.t > end; });
      std::erase_if(rec_.exec, [&](const report::ExecSample& s) { return s.t > end; });
      std::erase_if(rec_.markers, [&](const report::MarkerFrame& s) { return s.t > end; });
    }
    if (close_stamp_ < 0.0) return;
    const report::JointSample* truth = nullptr;
    for (const report::JointSample& s : rec_.truth)
      if (s.t <= close_stamp_ + kStampSlackS) truth = &s;
    const report::ObjectSample* target = nullptr;
    for (const report::ObjectSample& s : rec_.target)
      if (s.t <= close_stamp_ + kStampSlackS) target = &s;
    if (truth == nullptr || target == nullptr) return;
    rec_.close_truth = *truth;
    rec_.close_time = truth->t;
    rec_.close_target = target->pose;
  }
  double WallSeconds() const {
    return std::chrono::duration<double>(SteadyClock::now() - start_).count();
  }

 private:
  std::string target_;
  report::DemoRecording& rec_;
  transport::Subscriber<ambidex_msgs_ComponentStatus> status_;
  transport::Subscriber<ambidex_msgs_PlanResult> plan_;
  transport::Subscriber<ambidex_msgs_ExecuteRequest> execute_;
  transport::Subscriber<ambidex_msgs_ExecutionStatus> exec_status_;
  transport::Subscriber<ambidex_msgs_HandCommand> hand_;
  transport::Subscriber<ambidex_msgs_JointState> truth_;
  transport::Subscriber<ambidex_msgs_ObjectList> objects_;
  transport::Subscriber<ambidex_msgs_HandMarkerObservation> markers_;
  SteadyClock::time_point start_;
  double close_stamp_ = -1.0;  ///< simulated time of the first HAND_CLOSE
  double finish_t_ = 0.0;      ///< simulated time of the task's final status
};

/// FNV-1a over the bits of the recorded true trajectory (time and joint positions) and the
/// target's poses: equal for two runs exactly when they simulated the same world.
std::string TrajectoryChecksum(const report::DemoRecording& rec) {
  std::uint64_t h = 1469598103934665603ull;
  const auto add = [&h](double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int k = 0; k < 8; ++k) {
      h ^= (bits >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (const report::JointSample& s : rec.truth) {
    add(s.t);
    for (double q : s.position)
      add(q);
  }
  for (const report::ObjectSample& s : rec.target) {
    add(s.t);
    for (int k = 0; k < 16; ++k)
      add(s.pose.matrix().data()[k]);
  }
  return fmt::format("{:016x}", h);
}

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
  fmt::print("  report             {}/\n", report_dir);
}

/// What the single runs share: the scene, the robot, the plugins and the checked graph.
struct DemoSetup {
  std::string scene_file;
  scene::Scene scene;
  std::optional<model::KinematicTree> tree;
  std::optional<model::EndEffectorSet> eefs;
  std::string graph_file;
  plugin::ComponentRegistry registry;
};

/// One run of the scenario with `seed`; writes the report to `report_dir`.
report::SweepRun RunOnce(const DemoOptions& o, DemoSetup& setup, std::uint64_t seed,
                         const std::string& report_dir);

int RunDemo(const DemoOptions& o) {
  if (!(o.timeout_s > 0.0) || !std::isfinite(o.timeout_s))
    throw InputError(fmt::format("--timeout must be > 0 (got {})", o.timeout_s));
  if (o.realtime_factor < 0.0 || !std::isfinite(o.realtime_factor))
    throw InputError(fmt::format("--realtime-factor must be > 0 (got {})", o.realtime_factor));
  // The scene first: a bad file is bad input, reported with file:line:col. The default scene is
  // also found in the source tree, so the demo runs from any directory.
  std::vector<std::uint64_t> seeds = {o.seed};
  const bool sweep = !o.seeds.empty();
  if (sweep) seeds = report::ParseSeedList(o.seeds);
  if (sweep && o.domain >= 0)
    throw InputError("--seeds runs each seed on its own private domain: drop --domain");
  DemoSetup setup;
  setup.scene_file = o.scene;
  if (setup.scene_file == DemoOptions{}.scene && !std::filesystem::exists(setup.scene_file))
    setup.scene_file = (std::filesystem::path(AMBIDEX_SOURCE_DIR) / setup.scene_file).string();
  if (!std::filesystem::exists(setup.scene_file))
    throw InputError(fmt::format("{}: scene file not found", o.scene));
  setup.scene = scene::LoadScene(setup.scene_file);
  setup.tree.emplace(model::KinematicTree::FromUrdfFile(setup.scene.robot.string()));
  setup.eefs.emplace(model::EndEffectorSet::Load(setup.scene.end_effectors.string(), *setup.tree));
  setup.graph_file = FindGraph(o.graph);
  if (!o.verbose) spdlog::set_level(spdlog::level::warn);
  for (const auto& e : setup.registry.LoadAll(plugin::PluginSearchPath()))
    spdlog::warn("plugin skipped: {}", e.what());

  if (!sweep) {
    const report::SweepRun run = RunOnce(o, setup, o.seed, o.report);
    return run.lifted ? kExitOk : kExitFailed;
  }
  std::vector<report::SweepRun> runs;
  for (std::uint64_t seed : seeds) {
    fmt::print(stderr, "[demo] seed {} ({} of {})\n", seed, runs.size() + 1, seeds.size());
    runs.push_back(RunOnce(
        o, setup, seed, (std::filesystem::path(o.report) / fmt::format("seed_{}", seed)).string()));
    fmt::print(stderr, "[demo] seed {}: {}\n", seed, runs.back().outcome);
  }
  if (o.json) {
    fmt::print("{}\n", report::SweepJson(setup.scene_file, runs).dump());
  } else {
    fmt::print("{}", report::SweepText(setup.scene_file, runs));
  }
  return report::SuccessRate(runs) == 1.0 ? kExitOk : kExitFailed;
}

report::SweepRun RunOnce(const DemoOptions& o, DemoSetup& setup, std::uint64_t seed,
                         const std::string& report_dir) {
  const std::string& scene_file = setup.scene_file;
  const scene::Scene& scene = setup.scene;
  const model::KinematicTree& tree = *setup.tree;
  const model::EndEffectorSet& eefs = *setup.eefs;
  const std::string& graph_file = setup.graph_file;
  plugin::ComponentRegistry& registry = setup.registry;

  graph::ArgumentValues args;
  args["scene"] = std::filesystem::absolute(scene_file).lexically_normal().string();
  args["seed"] = std::to_string(seed);
  args["visual_correction"] = o.no_visual_correction ? "false" : "true";
  if (o.realtime_factor > 0.0) args["realtime_factor"] = fmt::format("{}", o.realtime_factor);
  graph::CheckedGraph g = graph::LoadAndValidate(graph_file, args, registry);
  if (!g.errors.empty()) throw graph::GraphError(std::move(g.errors));

  std::optional<transport::DomainLease> lease;
  component::RuntimeOptions ro;
  if (o.domain >= 0) {
    ro.domain_id = static_cast<std::uint32_t>(o.domain);
  } else {
    lease.emplace(transport::DomainLease::Acquire());
    ro.domain_id = lease->id();
  }
  ro.process_name = "demo";
  ro.lock_step = !o.free_running;
  report::DemoRecording rec;
  rec.scene_file = scene_file;
  rec.seed = seed;
  rec.visual_correction = !o.no_visual_correction;
  {
    component::Runtime runtime(ro);
    const std::size_t added = graph::AddComponents(g.model, "", registry, runtime);
    fmt::print(stderr, "[demo] {} with {}: {} components on DDS domain {}{}\n", graph_file,
               scene_file, added, ro.domain_id, ro.lock_step ? ", lock-step" : ", free-running");
    Recorder recorder(runtime.participant(), scene.target().name, rec);

    g_runtime.store(&runtime);
    struct sigaction sa {};
    sa.sa_handler = StopDemoOnSignal;
    sigemptyset(&sa.sa_mask);
    struct sigaction old_int {
    }, old_term{};
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);

    if (!runtime.ConfigureAll() || !runtime.ActivateAll()) {
      for (component::Component* c : runtime.components()) {
        if (c->state() == component::State::kError || c->state() == component::State::kUnconfigured)
          fmt::print(stderr, "[demo] component '{}' is {}: {}\n", c->name(), ToString(c->state()),
                     c->error_message());
      }
      rec.task_state = "failed";
      rec.task_message = "not every component could be configured and activated";
    } else {
      std::optional<SteadyClock::time_point> finished_at;
      std::string failed_component;
      runtime.Spin(std::chrono::nanoseconds(static_cast<std::int64_t>(o.timeout_s * 1e9)), [&] {
        recorder.Poll();
        if (!finished_at && recorder.finished()) finished_at = SteadyClock::now();
        if (!finished_at) {
          for (component::Component* c : runtime.components()) {
            if (c->state() != component::State::kError) continue;
            failed_component =
                fmt::format("component '{}' failed: {}", c->name(), c->error_message());
            return true;
          }
          return false;
        }
        // A little longer, so the truth after the lift is recorded too (kTailS of simulated
        // time; a stalled simulation gives up after 5 s).
        return recorder.tail_recorded() ||
               SteadyClock::now() - *finished_at > std::chrono::seconds(5);
      });
      recorder.Poll();
      if (!failed_component.empty()) {
        fmt::print(stderr, "[demo] {}\n", failed_component);
        rec.task_state = "failed";
        rec.task_message = failed_component;
      } else if (!recorder.finished()) {
        fmt::print(stderr, "[demo] stopped after {:.0f} s without a result\n",
                   recorder.WallSeconds());
        rec.task_message = fmt::format("timeout: no result within {} s (last phase: {})",
                                       o.timeout_s, rec.task_state);
        rec.task_state = "failed";
      }
    }
    rec.wall_s = recorder.WallSeconds();
    recorder.Finish();
    runtime.DeactivateAll();
    runtime.ShutdownAll();
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    g_runtime.store(nullptr);
  }

  const report::DemoAnalysis analysis = report::Analyze(rec, scene, tree, eefs);
  const std::vector<std::string> files =
      report::WriteReport(report_dir, rec, analysis, scene, tree, eefs);
  report::SweepRun run;
  run.seed = seed;
  run.lifted = analysis.object_lifted;
  run.eef = rec.eef;
  run.grasp = rec.grasp;
  run.outcome =
      run.lifted ? "lifted" : (rec.task_message.empty() ? "object not lifted" : rec.task_message);
  run.final_tcp_error_mm =
      std::isfinite(analysis.final_tcp_error_mm) ? analysis.final_tcp_error_mm : -1.0;
  run.wall_s = rec.wall_s;
  run.summary = report::SummaryJson(rec, analysis);
  run.summary["lock_step"] = !o.free_running;
  run.summary["trajectory_checksum"] = TrajectoryChecksum(rec);
  if (!o.seeds.empty()) return run;  // the sweep prints its own summary
  if (o.json) {
    fmt::print("{}\n", run.summary.dump());
  } else {
    PrintText(rec, analysis, report_dir);
  }
  return run;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand(
      "demo",
      "The whole grasping scenario in simulation, in one process: plan, execute with visual "
      "correction, close the hand, lift; prints progress and a summary, writes a report");
  auto o = std::make_shared<DemoOptions>();
  cmd->add_option("SCENE", o->scene, "the scene file (default scenes/kitchen.yaml)");
  auto* seed = cmd->add_option("--seed", o->seed,
                               "seed of the simulation's errors and the planner (default 1)");
  cmd->add_option("--seeds", o->seeds,
                  "a sweep: run once per seed of LIST (\"1-8\", \"1,3,5\"), print each outcome "
                  "and the success rate; reports in DIR/seed_N")
      ->excludes(seed);
  cmd->add_option("--report", o->report, "report folder (default ./ambidex-report)");
  cmd->add_flag("--no-visual-correction", o->no_visual_correction,
                "execute the approach without visual correction");
  cmd->add_flag("--json", o->json, "print the summary as one JSON object on stdout");
  cmd->add_option("--graph", o->graph, "the demo graph (default scenes/grasp_demo.yaml)");
  cmd->add_option("--timeout", o->timeout_s, "give up after S wall-clock seconds (default 120)");
  cmd->add_option("--realtime-factor", o->realtime_factor,
                  "simulated seconds per wall second (default: the graph's)");
  cmd->add_option("--domain", o->domain, "DDS domain id (default: a free private one)");
  cmd->add_flag("--verbose", o->verbose, "show the components' logs");
  cmd->add_flag("--free-running", o->free_running,
                "dispatch samples as they arrive instead of lock-step (simulated time then "
                "passes while the planner runs and results vary in the low digits per run)");
  cmd->callback([o, &exit_code] { exit_code = RunDemo(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(demo, ambidex::tools::Setup);
