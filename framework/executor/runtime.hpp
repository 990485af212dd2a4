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
/// The executor thread starts in the constructor. It blocks on a DDS waitset and dispatches
/// reader data, periodic callbacks and posted closures to the components; each dispatch holds
/// the component's lock, so callbacks of one component never run concurrently (callbacks of
/// different components run one after another on the same thread). Long work goes to the TBB
/// arena (Component::RunAsync) and never blocks the executor.
///
/// Declared in namespace ambidex::component because ComponentOptions names it there; the alias
/// ambidex::executor::Runtime is the same class.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/clock/clock.hpp"
#include "framework/component/component.hpp"
#include "framework/executor/async_job.hpp"
#include "framework/transport/participant.hpp"

namespace ambidex::component {

struct RuntimeOptions {
  std::uint32_t domain_id = 0;  ///< DDS domain (tests: DomainLease::Acquire().id())
  std::string process_name = "ambidex";
  int worker_threads = 0;  ///< TBB arena concurrency; 0 = all cores
  /// Where component state changes are published (ambidex::msgs::ComponentStatus, reliable,
  /// transient-local, depth 100); "" disables it.
  std::string status_topic = "ambidex/component_status";
  /// Simulation time (ambidex::msgs::Clock) for components with use_sim_time.
  std::string clock_topic = "clock";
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
  /// millisecond) or `max_duration` passed. Returns true if stopped by `until`.
  bool Spin(std::chrono::nanoseconds max_duration, const std::function<bool()>& until = {});
  /// Blocks until RequestStop().
  void Spin();
  /// Makes Spin() return. Async-signal-safe (sets a lock-free atomic flag only).
  void RequestStop() noexcept { stop_requested_.store(true); }
  bool stop_requested() const noexcept { return stop_requested_.load(); }
  /// Clears a previous RequestStop() so that Spin() can be called again.
  void ResetStop() noexcept { stop_requested_.store(false); }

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

  std::atomic<bool> stop_requested_{false};
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::component

namespace ambidex::executor {
using Runtime = component::Runtime;
using RuntimeOptions = component::RuntimeOptions;
}  // namespace ambidex::executor
