#include "tools/demo/demo_runner.hpp"

#include "tools/demo/data_path.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/recording/recorder.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::demo {
namespace {

using component::Qos;
using SteadyClock = std::chrono::steady_clock;

static_assert(ambidex_msgs_EXEC_SUCCEEDED == 3, "tools/report/demo_report.cpp's kExecSucceeded");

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
  return DataPath(local.string()).string();
}

double Seconds(const ambidex_msgs_Time& t) {
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
}

/// The demo's own readers on the topics of the run; Poll() moves their samples into the
/// report's recording and prints the task's progress. Runs on the main thread only.
class RunObserver final {
 public:
  RunObserver(transport::Participant& p, std::string target, report::DemoRecording& rec,
              bool progress)
      : target_(std::move(target)),
        progress_(progress),
        rec_(rec),
        status_(p, "task/status", Qos::Latched(100)),
        plan_(p, "planning/plan_result", Qos::Reliable(100)),
        execute_(p, "execution/request", Qos::Reliable(100)),
        exec_status_(p, "execution/status", Qos::BestEffort(1000)),
        hand_(p, "robot/hand_command", Qos::Reliable(100)),
        truth_(p, "sim/true_joint_state", Qos::BestEffort(1000)),
        objects_(p, "sim/true_objects", Qos::BestEffort(1000)),
        markers_(p, "perception/hand_markers", Qos::BestEffort(1000)),
        faults_(p, "faults/status", Qos::Latched(10)),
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
    // Before the requests: the lift is the hand's path sent after the close.
    hand_.Take([this](const ambidex_msgs_HandCommand& m) {
      if (m.action != ambidex_msgs_HAND_CLOSE || close_stamp_ >= 0.0) return;
      close_stamp_ = Seconds(m.header.stamp);
    });
    execute_.Take([this](const ambidex_msgs_ExecuteRequest& m) {
      if (msgs::View(m.eef) == "head") return;  // the task's search or look, not a hand's path
      hand_ids_.push_back(m.id);
      if (!msgs::View(m.grasp).empty()) {  // an approach; after a recovery, the next one
        if (rec_.first_approach_id == 0) rec_.first_approach_id = m.id;
        rec_.approach_id = m.id;
        rec_.lift_id = 0;
      } else if (close_stamp_ >= 0.0 && rec_.lift_id == 0) {
        rec_.lift_id = m.id;  // not a recovery's back-off: that comes before any close
      }
    });
    exec_status_.Take(
        [this](const ambidex_msgs_ExecutionStatus& m) {
          if (m.id == 0 || std::find(hand_ids_.begin(), hand_ids_.end(), m.id) == hand_ids_.end())
            return;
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
    faults_.Take([this](const ambidex_msgs_ComponentStatus& m) {
      rec_.faults[std::string(msgs::View(m.name))] = msgs::View(m.message);
    });
    status_.Take([this](const ambidex_msgs_ComponentStatus& m) {
      rec_.task_state = msgs::View(m.state);
      rec_.task_message = msgs::View(m.message);
      if (rec_.task_message.rfind("retry ", 0) == 0) rec_.retries.push_back(rec_.task_message);
      RecordRecovery(rec_.task_message);
      if (finished()) finish_t_ = Seconds(m.header.stamp);
      if (!progress_) return;
      fmt::print(stderr, "[demo {:6.1f} s] {:<17} {}\n", WallSeconds(), rec_.task_state,
                 rec_.task_message);
      std::fflush(stderr);
    });
  }

  /// Keeps the latest "recovery <k> of <n>: ..." status of each attempt k.
  void RecordRecovery(const std::string& message) {
    unsigned k = 0;
    if (std::sscanf(message.c_str(), "recovery %u of", &k) != 1 || k == 0 || k > 1000) return;
    if (rec_.recoveries.size() < k) rec_.recoveries.resize(k);
    rec_.recoveries[k - 1] = message;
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
  bool progress_;
  report::DemoRecording& rec_;
  transport::Subscriber<ambidex_msgs_ComponentStatus> status_;
  transport::Subscriber<ambidex_msgs_PlanResult> plan_;
  transport::Subscriber<ambidex_msgs_ExecuteRequest> execute_;
  transport::Subscriber<ambidex_msgs_ExecutionStatus> exec_status_;
  transport::Subscriber<ambidex_msgs_HandCommand> hand_;
  std::vector<std::uint64_t> hand_ids_;  ///< every hand's execute request (not the head's)
  transport::Subscriber<ambidex_msgs_JointState> truth_;
  transport::Subscriber<ambidex_msgs_ObjectList> objects_;
  transport::Subscriber<ambidex_msgs_HandMarkerObservation> markers_;
  transport::Subscriber<ambidex_msgs_ComponentStatus> faults_;  ///< faults/status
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

/// SIGINT / SIGTERM stop the runtime while a run spins; the old handlers come back after.
class SignalStop {
 public:
  explicit SignalStop(component::Runtime& runtime) {
    g_runtime.store(&runtime);
    struct sigaction sa {};
    sa.sa_handler = StopDemoOnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalStop() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_runtime.store(nullptr);
  }
  SignalStop(const SignalStop&) = delete;
  SignalStop& operator=(const SignalStop&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// Spins the configured and active graph until the task finished and its tail is recorded, a
/// component failed, or the timeout; the failure (if any) goes into the recording.
void SpinUntilFinished(component::Runtime& runtime, RunObserver& observer,
                       report::DemoRecording& rec, double timeout_s) {
  std::optional<SteadyClock::time_point> finished_at;
  std::string failed_component;
  runtime.Spin(std::chrono::nanoseconds(static_cast<std::int64_t>(timeout_s * 1e9)), [&] {
    observer.Poll();
    if (!finished_at && observer.finished()) finished_at = SteadyClock::now();
    if (!finished_at) {
      for (component::Component* c : runtime.components()) {
        if (c->state() != component::State::kError) continue;
        failed_component = fmt::format("component '{}' failed: {}", c->name(), c->error_message());
        return true;
      }
      return false;
    }
    // A little longer, so the truth after the lift is recorded too (kTailS of simulated time;
    // a stalled simulation gives up after 5 s).
    return observer.tail_recorded() || SteadyClock::now() - *finished_at > std::chrono::seconds(5);
  });
  observer.Poll();
  if (!failed_component.empty()) {
    fmt::print(stderr, "[demo] {}\n", failed_component);
    rec.task_state = "failed";
    rec.task_message = failed_component;
  } else if (!observer.finished()) {
    fmt::print(stderr, "[demo] stopped after {:.0f} s without a result\n", observer.WallSeconds());
    rec.task_message =
        fmt::format("timeout: no result within {} s (last phase: {})", timeout_s, rec.task_state);
    rec.task_state = "failed";
  }
}

/// An MCAP recording of every topic of the run (docs/recording.md), by a recorder with its own
/// participant on the run's domain and its own thread; the simulator's truth ("sim/") is marked
/// as ground truth.
class McapCapture final {
 public:
  McapCapture(std::uint32_t domain, const std::string& path)
      : participant_(domain), recorder_(participant_, path, Options()), path_(path) {}
  ~McapCapture() { Stop(); }
  McapCapture(const McapCapture&) = delete;
  McapCapture& operator=(const McapCapture&) = delete;

  /// Subscribes to every topic the graph writes and waits until each reader has matched its
  /// writer (the components are configured, not yet active), then records in a thread.
  void Start(const graph::CheckedGraph& g, const plugin::ComponentRegistry& registry) {
    std::vector<std::string> topics;
    for (const auto& e : graph::ResolveEndpoints(g.model, registry))
      if (e.port->direction == component::PortDirection::kOutput) topics.push_back(e.topic);
    if (!recorder_.WaitForTopics(topics, std::chrono::seconds(30)))
      spdlog::warn(
          "record: not every topic of the graph was matched within 30 s; recording "
          "what was");
    thread_ = std::thread([this] { recorder_.Run([this] { return stop_.load(); }); });
  }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    recorder_.Close();
  }
  const recording::Recorder& recorder() const { return recorder_; }
  const std::string& path() const { return path_; }

 private:
  static recording::RecorderOptions Options() {
    recording::RecorderOptions o;
    o.all = true;
    o.ground_truth_prefixes = {"sim/"};
    o.writer.library = "ambidex demo";
    return o;
  }
  transport::Participant participant_;
  recording::Recorder recorder_;
  std::string path_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Runs the checked graph in one Runtime on `domain` and records it into `rec` (and into an
/// MCAP file at `mcap_path` unless empty).
void RunGraph(const graph::CheckedGraph& g, plugin::ComponentRegistry& registry,
              const DemoRunOptions& o, std::uint32_t domain, const std::string& target,
              const std::string& mcap_path, report::DemoRecording& rec) {
  component::RuntimeOptions ro;
  ro.domain_id = domain;
  ro.process_name = "demo";
  ro.lock_step = !o.free_running;
  component::Runtime runtime(ro);
  const std::size_t added = graph::AddComponents(g.model, "", registry, runtime);
  if (o.progress) {
    fmt::print(stderr, "[demo] {} with {}: {} components on DDS domain {}{}\n", g.model.file,
               rec.scene_file, added, ro.domain_id,
               ro.lock_step ? ", lock-step" : ", free-running");
  }
  RunObserver observer(runtime.participant(), target, rec, o.progress);
  const SignalStop signals(runtime);
  std::optional<McapCapture> capture;
  if (!mcap_path.empty()) capture.emplace(domain, mcap_path);
  const bool configured = runtime.ConfigureAll();
  if (configured && capture) capture->Start(g, registry);
  if (!configured || !runtime.ActivateAll()) {
    for (component::Component* c : runtime.components()) {
      if (c->state() == component::State::kError || c->state() == component::State::kUnconfigured)
        fmt::print(stderr, "[demo] component '{}' is {}: {}\n", c->name(), ToString(c->state()),
                   c->error_message());
    }
    rec.task_state = "failed";
    rec.task_message = "not every component could be configured and activated";
  } else {
    SpinUntilFinished(runtime, observer, rec, o.timeout_s);
  }
  rec.wall_s = observer.WallSeconds();
  observer.Finish();
  if (capture) {
    capture->Stop();
    const auto& stats = capture->recorder().statistics();
    if (o.progress)
      fmt::print(stderr, "[demo] recorded {} messages on {} topics into {} ({} bytes)\n",
                 stats.message_count, stats.channel_count, capture->path(),
                 capture->recorder().bytes_written());
  }
  runtime.DeactivateAll();
  runtime.ShutdownAll();
}

}  // namespace

void DemoRunOptions::Validate() const {
  if (!(timeout_s > 0.0) || !std::isfinite(timeout_s))
    throw InputError(fmt::format("--timeout must be > 0 (got {})", timeout_s));
  if (realtime_factor < 0.0 || !std::isfinite(realtime_factor))
    throw InputError(fmt::format("--realtime-factor must be > 0 (got {})", realtime_factor));
}

DemoRunner::DemoRunner(const std::string& scene_file, DemoRunOptions options)
    : options_(std::move(options)), scene_file_(scene_file) {
  options_.Validate();
  if (!std::filesystem::exists(scene_file_))
    throw InputError(fmt::format("{}: scene file not found", scene_file_));
  scene_ = scene::LoadScene(scene_file_);
  tree_.emplace(model::KinematicTree::FromUrdfFile(scene_.robot.string()));
  eefs_.emplace(model::EndEffectorSet::Load(scene_.end_effectors.string(), *tree_));
  // The check `ambidex plan` makes, before anything starts (a run would fail or wait on it).
  planning::CheckScene(scene_, *tree_, *eefs_);
  graph_file_ = FindGraph(options_.graph);
  if (!options_.verbose) spdlog::set_level(spdlog::level::warn);
  for (const auto& e : registry_.LoadAll(plugin::PluginSearchPath()))
    spdlog::warn("plugin skipped: {}", e.what());
}

DemoRun DemoRunner::Run(std::uint64_t seed, const std::string& report_dir,
                        const std::string& mcap_path) {
  const DemoRunOptions& o = options_;
  graph::ArgumentValues args = o.args;
  args["scene"] = std::filesystem::absolute(scene_file_).lexically_normal().string();
  args["seed"] = std::to_string(seed);
  args["visual_correction"] = o.visual_correction ? "true" : "false";
  if (o.realtime_factor > 0.0) args["realtime_factor"] = fmt::format("{}", o.realtime_factor);
  graph::CheckedGraph g = graph::LoadAndValidate(graph_file_, args, registry_);
  if (!g.errors.empty()) throw graph::GraphError(std::move(g.errors));

  std::optional<transport::DomainLease> lease;
  std::uint32_t domain = 0;
  if (o.domain >= 0) {
    domain = static_cast<std::uint32_t>(o.domain);
  } else {
    lease.emplace(transport::DomainLease::Acquire());
    domain = lease->id();
  }
  DemoRun out;
  report::DemoRecording& rec = out.recording;
  rec.scene_file = scene_file_;
  rec.seed = seed;
  rec.visual_correction = o.visual_correction;
  RunGraph(g, registry_, o, domain, scene_.target().name, mcap_path, rec);

  out.analysis = report::Analyze(rec, scene_, *tree_, *eefs_);
  if (!report_dir.empty())
    report::WriteReport(report_dir, rec, out.analysis, scene_, *tree_, *eefs_);
  report::SweepRun& run = out.run;
  run.seed = seed;
  run.lifted = out.analysis.object_lifted;
  run.eef = rec.eef;
  run.grasp = rec.grasp;
  run.outcome =
      run.lifted ? "lifted" : (rec.task_message.empty() ? "object not lifted" : rec.task_message);
  run.final_tcp_error_mm =
      std::isfinite(out.analysis.final_tcp_error_mm) ? out.analysis.final_tcp_error_mm : -1.0;
  run.wall_s = rec.wall_s;
  run.sim_s = rec.truth.empty() ? 0.0 : rec.truth.back().t;
  run.summary = report::SummaryJson(rec, out.analysis);
  run.summary["lock_step"] = !o.free_running;
  run.summary["trajectory_checksum"] = TrajectoryChecksum(rec);
  return out;
}

}  // namespace ambidex::demo
