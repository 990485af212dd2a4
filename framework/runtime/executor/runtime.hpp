#pragma once
/// @file
/// The process runtime: one DDS participant, one executor thread, one TBB arena, and the
/// components of this process. `ambidex run` does
///
///   Runtime runtime({.domain_id = d});
///   runtime.AddComponent(factory(options));   // options.runtime = &runtime
///   if (!runtime.ConfigureAll() || !runtime.ActivateAll()) ...;
///   runtime.Spin();                            // until RequestStop() (e.g. from SIGINT)
///   runtime.ShutdownAll();
///
/// By default the executor thread starts in the constructor. With
/// RuntimeOptions::executor_thread = false no thread is started and the caller runs the same
/// executor loop itself, through SpinOnce() or Spin() (like rclcpp's spin_some on the caller's
/// thread): deterministic single-thread tests, or an application that owns its thread. The
/// executor thread, when there is one, blocks on a DDS waitset and dispatches reader data,
/// periodic callbacks and posted closures to the components; each dispatch holds
/// the component's lock, so callbacks of one component never run concurrently (callbacks of
/// different components run one after another on the same thread). Long work goes to the TBB
/// arena (Component::RunAsync) and never blocks the executor.
///
/// Declared in namespace ambidex::component because ComponentOptions names it there; the alias
/// ambidex::executor::Runtime is the same class.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/runtime/clock/clock.hpp"
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/executor/async_job.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace ambidex::component {

struct RuntimeOptions {
  std::uint32_t domain_id = 0;  ///< DDS domain (tests: DomainLease::Acquire().id())
  std::string process_name = "ambidex";
  /// DDS Security for the participant (transport::Participant); nullopt: none.
  std::optional<transport::SecurityFiles> security = std::nullopt;
  int worker_threads = 0;  ///< TBB arena concurrency; 0 = all cores
  /// Where component state changes are published (ambidex::msgs::ComponentStatus, reliable,
  /// transient-local, depth 100); "" disables it.
  std::string status_topic = "ambidex/component_status";
  /// Simulation time (ambidex::msgs::Clock) for components with use_sim_time.
  std::string clock_topic = "clock";
  /// true: the constructor starts the executor thread. false: no thread; the executor runs only
  /// inside SpinOnce() / Spin() on the calling thread.
  bool executor_thread = true;
  /// Lock-step simulation (deterministic runs of a graph in one process). The clock driver is
  /// every component of this runtime with an output port on `clock_topic` (the simulation); its
  /// periodic callbacks (the simulation steps) run only when the graph is quiescent:
  ///   - the executor's last iteration dispatched no reader data, ran no posted closure and no
  ///     periodic callback, and its waitset wait reported no ready reader (so every sample
  ///     written so far has been taken and handled by its readers' callbacks, and every
  ///     periodic callback due at the current simulation time has run);
  ///   - no job of this runtime's TBB arena (Component::RunAsync, e.g. the planner) is running
  ///     and no closure is posted: long work completes in zero simulated time;
  ///   - no component is unconfigured or inactive (stepping starts once all are active).
  /// A step still waits for its wall-clock deadline (the driver's period, so realtime_factor
  /// keeps pacing), or runs as soon as the graph is quiescent when it is late. The clock sample
  /// a step writes is read at once, so the callbacks of the samples of that step already see
  /// the new simulation time. Simulation-time periodic callbacks due at a step run once the
  /// step's samples, their hops and the jobs they started have all been handled (the same
  /// quiescence), so a controller tick sees a planner result of its own step on every run or on
  /// none. Other components' wall-clock periodic callbacks run as usual (they are not
  /// deterministic). false (default): every periodic callback runs when due, as samples
  /// arrive (free-running; what `ambidex run` and `ambidex launch` use).
  bool lock_step = false;
};

/// Counters of the executor loop since the runtime was created (diagnostics and tests; each is
/// written by the thread that runs the loop and may be read from any thread).
struct ExecutorStats {
  std::uint64_t waits = 0;        ///< waitset waits (one per executor iteration)
  std::uint64_t takes = 0;        ///< takes from a component's reader (each may deliver several)
  std::uint64_t empty_takes = 0;  ///< takes that delivered no message
  std::uint64_t messages = 0;     ///< messages delivered to message callbacks
  std::uint64_t steps = 0;        ///< lock-step: periodic callbacks of the clock driver run
};

class Runtime final {
 public:
  /// Creates the participant and starts the executor thread.
  /// @throws TransportError when the participant cannot be created.
  explicit Runtime(RuntimeOptions options = {});
  /// Stops the executor, shuts every component down, cancels and waits for async jobs.
  ~Runtime();
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  /// Takes ownership of a component constructed with options.runtime == this (or nullptr, which
  /// is then set) and checks its options (Component::CheckOptions).
  /// @throws InputError for a duplicate component name or bad options; Error when the component
  /// belongs to another runtime.
  Component& AddComponent(std::unique_ptr<Component> component);
  /// The component with this name, or nullptr.
  Component* Find(std::string_view name) const;
  std::vector<Component*> components() const;

  /// Each transition for every component in the right state (in the order added; ShutdownAll in
  /// reverse order). Components in another state are skipped. Returns true when every
  /// component that was asked succeeded; a failure of one does not stop the others.
  bool ConfigureAll();
  bool ActivateAll();
  bool DeactivateAll();
  bool CleanupAll();
  void ShutdownAll();

  /// Blocks the calling thread until RequestStop(), `until()` returns true (polled every
  /// millisecond, or after every SpinOnce() without an executor thread) or `max_duration`
  /// passed. Returns true if stopped by `until`. Without an executor thread it runs the executor
  /// (SpinOnce) meanwhile.
  bool Spin(std::chrono::nanoseconds max_duration, const std::function<bool()>& until = {});
  /// Blocks until RequestStop() (running the executor meanwhile if there is no executor thread).
  void Spin();
  /// One executor iteration on the calling thread: waits up to `max_wait` (less if a periodic
  /// callback is due sooner) for reader data, a wake-up or a posted closure, then dispatches
  /// reader data (and the hops it causes between this process's components), posted closures
  /// and due periodic callbacks. Returns the number of messages dispatched.
  /// @pre RuntimeOptions::executor_thread was false; one calling thread at a time.
  /// @throws Error when the runtime has its own executor thread.
  std::size_t SpinOnce(std::chrono::nanoseconds max_wait);
  /// Makes Spin() return. Async-signal-safe (sets a lock-free atomic flag only).
  void RequestStop() noexcept { stop_requested_.store(true); }
  bool stop_requested() const noexcept { return stop_requested_.load(); }
  /// Clears a previous RequestStop() so that Spin() can be called again.
  void ResetStop() noexcept { stop_requested_.store(false); }

  /// The executor loop's counters so far.
  ExecutorStats executor_stats() const;

  transport::Participant& participant();
  std::uint32_t domain_id() const;
  const std::string& process_name() const;
  /// The wall clock and the simulation clock (fed by the clock topic).
  const clock::Clock& wall_clock() const;
  const clock::Clock& sim_clock() const;

  /// Runs `work` in the TBB arena; see Component::RunAsync for component work.
  std::shared_ptr<AsyncJob> Submit(std::function<void(const CancelToken&)> work);

 private:
  friend class Component;
  struct Impl;
  // Used by Component (under its lock).
  void Attach(internal::InputSlot& slot);
  void Wake();
  void Post(Component& component, std::function<void()> fn);
  void ReportStatus(const Component& component, const std::string& message);
  void EnsureSimClock();
  // The executor loop body (executor thread, or SpinOnce on the caller).
  std::size_t RunExecutorOnce(std::chrono::nanoseconds max_wait);

  std::atomic<bool> stop_requested_{false};
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::component

namespace ambidex::executor {
using Runtime = component::Runtime;
using RuntimeOptions = component::RuntimeOptions;
using ExecutorStats = component::ExecutorStats;
}  // namespace ambidex::executor
