#include "framework/runtime/executor/runtime.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <span>
#include <thread>

#include <fmt/format.h>
#include <oneapi/tbb/task_arena.h>
#include <spdlog/spdlog.h>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "framework/runtime/transport/waitset.hpp"
#include "framework/runtime/transport/write_log.hpp"

namespace ambidex::component {

namespace {
constexpr std::intptr_t kClockToken = 1;  // slot pointers are aligned, never 1
constexpr auto kMaxIdle = std::chrono::milliseconds(100);
/// Upper bound of drain passes per executor iteration (see Drain), so that posted closures and
/// periodic callbacks stay timely under a busy pipeline; one pass is typically one hop.
constexpr int kMaxDrainPasses = 128;

std::chrono::nanoseconds SteadyNow() {
  return std::chrono::steady_clock::now().time_since_epoch();
}
}  // namespace

struct Runtime::Impl {
  explicit Impl(RuntimeOptions o)
      : options(std::move(o)),
        participant(options.domain_id, options.security),
        waitset(participant),
        arena(options.worker_threads > 0 ? options.worker_threads
                                         : oneapi::tbb::task_arena::automatic) {}

  RuntimeOptions options;
  transport::Participant participant;
  transport::WaitSet waitset;
  clock::Clock wall{clock::ClockSource::kWall};
  clock::Clock sim{clock::ClockSource::kSimulation};

  std::mutex status_mutex;
  std::unique_ptr<transport::Publisher<ambidex_msgs_ComponentStatus>> status;
  std::mutex clock_mutex;
  std::unique_ptr<transport::Subscriber<ambidex_msgs_Clock>> clock_reader;
  transport::Entity clock_condition;

  mutable std::mutex components_mutex;
  std::vector<std::unique_ptr<Component>> components;  // destroyed before the entities above
  std::atomic<std::uint64_t> components_version{0};

  std::mutex post_mutex;
  std::deque<std::pair<Component*, std::function<void()>>> posted;
  std::atomic<bool> has_posted{false};  ///< `posted` may be non-empty

  oneapi::tbb::task_arena arena;
  std::mutex jobs_mutex;
  std::condition_variable jobs_cv;
  int jobs_running = 0;
  std::vector<std::weak_ptr<AsyncJob>> jobs;

  std::atomic<bool> quit{false};
  std::thread thread;

  /// ExecutorStats, written only by the loop's thread (load + store, no read-modify-write).
  struct Counters {
    std::atomic<std::uint64_t> waits{0}, takes{0}, empty_takes{0}, messages{0}, steps{0};
    static void Add(std::atomic<std::uint64_t>& c, std::uint64_t n) {
      c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
    }
  } counters;

  /// State of the executor loop, touched only by the thread running it (the executor thread,
  /// or the SpinOnce caller).
  struct Loop {
    std::vector<Component*> snapshot;
    std::uint64_t version = ~std::uint64_t{0};
    std::intptr_t tokens[64] = {};
    /// Input slots of the snapshot's components by reader topic id (TopicId(spec.topic)), for
    /// topic-aware draining; rebuilt with the snapshot.
    std::vector<std::vector<internal::InputSlot*>> by_topic;
    transport::WrittenTopics written;
    std::deque<std::pair<Component*, std::function<void()>>> posted;
    std::chrono::nanoseconds timeout = kMaxIdle;  ///< until the next periodic deadline
    /// Lock-step: the snapshot's clock drivers (components writing the clock topic), and
    /// whether the last iteration did anything (then the next wait does not block).
    std::vector<Component*> drivers;
    bool busy = false;
  } loop;
  std::uint32_t clock_topic_id = 0;  ///< TopicId(options.clock_topic)

  /// Takes the runtime's clock reader (if any) into the simulation clock.
  void TakeClock() {
    std::lock_guard lock(clock_mutex);
    if (clock_reader) {
      clock_reader->Take(
          [&](const ambidex_msgs_Clock& c) { sim.SetSimTime(msgs::FromTime(c.sim_time)); });
    }
  }

  /// Lock-step: every component active (or stopped for good), no arena job running and no
  /// closure posted. Jobs first: a job posts its completion before it counts as finished.
  bool Quiescent(const std::vector<Component*>& snapshot) {
    for (const Component* c : snapshot) {
      const State s = c->state();
      if (s == State::kUnconfigured || s == State::kInactive) return false;
    }
    {
      std::lock_guard lock(jobs_mutex);
      if (jobs_running > 0) return false;
    }
    return !has_posted.load(std::memory_order_acquire);
  }

  std::vector<Component*> Snapshot() const {
    std::lock_guard lock(components_mutex);
    std::vector<Component*> out;
    for (const auto& c : components)
      out.push_back(c.get());
    return out;
  }
};

Runtime::Runtime(RuntimeOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->clock_topic_id = transport::TopicId(impl_->options.clock_topic);
  if (!impl_->options.status_topic.empty()) {
    impl_->status = std::make_unique<transport::Publisher<ambidex_msgs_ComponentStatus>>(
        impl_->participant, impl_->options.status_topic,
        Qos{Reliability::kReliable, Durability::kTransientLocal, 100});
  }
  if (impl_->options.executor_thread) {
    impl_->thread = std::thread([this] {
      while (!impl_->quit.load())
        RunExecutorOnce(kMaxIdle);
    });
  }
}

std::size_t Runtime::RunExecutorOnce(std::chrono::nanoseconds max_wait) {
  Impl& impl = *impl_;
  Impl::Loop& loop = impl.loop;
  const bool lock_step = impl.options.lock_step;
  // Lock-step: after an iteration that did something, look again without blocking, so that
  // the graph is known to be quiescent before the next step.
  const auto wait =
      lock_step && loop.busy ? std::chrono::nanoseconds(0) : std::min(loop.timeout, max_wait);
  const std::size_t n = impl.waitset.Wait(wait, std::span<std::intptr_t>(loop.tokens));
  Impl::Counters::Add(impl.counters.waits, 1);
  if (impl.quit.load()) return 0;
  // Writes made before the wait (e.g. by the SpinOnce caller) are seen by the wait itself.
  transport::ClearWrittenTopics();
  if (impl.components_version.load() != loop.version) {
    loop.version = impl.components_version.load();
    loop.snapshot = impl.Snapshot();
    loop.by_topic.clear();
    loop.drivers.clear();
    for (Component* c : loop.snapshot) {
      for (auto& slot : c->inputs_) {
        const std::uint32_t id = transport::TopicId(slot->spec.topic);
        if (id >= loop.by_topic.size()) loop.by_topic.resize(id + 1);
        loop.by_topic[id].push_back(slot.get());
      }
      if (std::any_of(c->outputs_.begin(), c->outputs_.end(), [&](const auto& out) {
            return out->spec.topic == impl.options.clock_topic;
          })) {
        loop.drivers.push_back(c);
      }
    }
  }
  std::vector<Component*>& snapshot = loop.snapshot;
  std::intptr_t* tokens = loop.tokens;
  auto& posted = loop.posted;
  std::size_t dispatched = 0;
  std::size_t ran = 0;  // posted closures and periodic callbacks run
  const auto dispatch = [&counters = impl.counters](internal::InputSlot& slot) -> std::size_t {
    Component& c = *slot.owner;
    std::lock_guard lock(c.mutex_);
    if (c.state() != State::kActive || !slot.reader) return 0;
    Impl::Counters::Add(counters.takes, 1);
    try {
      const auto taken = static_cast<std::size_t>(slot.dispatch(*slot.reader));
      Impl::Counters::Add(taken == 0 ? counters.empty_takes : counters.messages,
                          taken == 0 ? 1 : taken);
      return taken;
    } catch (const std::exception& e) {
      c.EnterErrorLocked(
          fmt::format("message callback of port '{}' threw: {}", slot.spec.name, e.what()));
    } catch (...) {
      c.EnterErrorLocked(fmt::format("message callback of port '{}' threw", slot.spec.name));
    }
    return 0;
  };
  // Topic-aware draining: a callback that publishes to a reader of this process (a pipeline of
  // components on this executor) makes that reader ready after Wait() returned. Each pass takes
  // from the readers of exactly the topics that the previous callbacks wrote on this thread
  // (write_log.hpp), so a hop costs one take and no waitset wait, and an idle reader costs
  // nothing. A write from another thread, or a hop cut off by the pass limit, is seen by the
  // next Wait(), read conditions being level-triggered, so nothing is lost. More distinct topics
  // than the log holds (overflow) fall back to one pass over every reader. In lock-step the
  // clock topic is read here too, so a step's samples are handled at the step's time.
  const auto drain = [&] {
    transport::WrittenTopics& written = loop.written;
    for (int pass = 0; pass < kMaxDrainPasses && !impl.quit.load(); ++pass) {
      transport::TakeWrittenTopics(written);
      if (written.empty()) return;
      if (written.overflow) {
        if (lock_step) impl.TakeClock();
        for (Component* c : snapshot) {
          if (c->state() != State::kActive) continue;
          for (auto& slot : c->inputs_)
            dispatched += dispatch(*slot);
        }
        continue;
      }
      for (std::size_t k = 0; k < written.count; ++k) {
        const std::uint32_t id = written.ids[k];
        if (lock_step && id == impl.clock_topic_id) impl.TakeClock();
        if (id >= loop.by_topic.size()) continue;
        for (internal::InputSlot* slot : loop.by_topic[id])
          dispatched += dispatch(*slot);
      }
    }
  };
  const auto is_driver = [&](const Component* c) {
    return lock_step && !c->use_sim_time_ &&
           std::find(loop.drivers.begin(), loop.drivers.end(), c) != loop.drivers.end();
  };
  // Reader data: the triggered readers, then the hops their callbacks caused.
  for (std::size_t i = 0; i < n; ++i) {
    if (tokens[i] == kClockToken) {
      impl.TakeClock();
      continue;
    }
    dispatched += dispatch(*reinterpret_cast<internal::InputSlot*>(tokens[i]));
  }
  drain();
  // Posted closures (Post sets has_posted under post_mutex, then wakes the waitset).
  if (impl.has_posted.load(std::memory_order_acquire)) {
    std::lock_guard lock(impl.post_mutex);
    impl.has_posted.store(false, std::memory_order_relaxed);
    posted.swap(impl.posted);
  }
  for (auto& [component, fn] : posted) {
    std::lock_guard lock(component->mutex_);
    const State s = component->state();
    if (s != State::kActive && s != State::kInactive) continue;
    ++ran;
    try {
      fn();
    } catch (const std::exception& e) {
      component->EnterErrorLocked(fmt::format("posted callback threw: {}", e.what()));
    } catch (...) {
      component->EnterErrorLocked("posted callback threw");
    }
  }
  posted.clear();
  drain();
  // Periodic callbacks; the next wall deadline bounds the next wait. Without an active
  // component that has one (a pure message pipeline) no clock is read. In lock-step the clock
  // driver's callbacks are left to the step below; their deadlines (`driver_deadline`) bound
  // the wait only while the graph can step.
  const auto has_periodics = [](const Component* c) {
    return c->state() == State::kActive && !c->periodics_.empty();
  };
  auto next_deadline = std::chrono::nanoseconds::max();
  auto driver_deadline = std::chrono::nanoseconds::max();
  const auto run_periodic = [&](Component& c, internal::PeriodicSlot& p,
                                std::chrono::nanoseconds now) {
    p.next += p.period;
    if (p.next <= now) p.next = now + p.period;  // overrun: skip missed periods
    try {
      p.callback();
    } catch (const std::exception& e) {
      c.EnterErrorLocked(fmt::format("periodic callback threw: {}", e.what()));
    } catch (...) {
      c.EnterErrorLocked("periodic callback threw");
    }
  };
  // Lock-step: a simulation-time callback due at this step runs only once everything the step's
  // samples caused has been handled, including an arena job they started (a planner whose
  // result arrives after 0.2 ms or 3 ms of wall time), so what a tick sees does not depend on
  // thread timing. Until then the loop comes back without blocking (busy) or is woken by the
  // job's posted completion.
  const bool sim_periodics_may_run =
      !lock_step || (n == 0 && dispatched == 0 && ran == 0 && impl.Quiescent(snapshot));
  if (std::any_of(snapshot.begin(), snapshot.end(), has_periodics)) {
    const auto steady_now = SteadyNow();
    const auto sim_now = impl.sim.Now();
    next_deadline = steady_now + kMaxIdle;
    for (Component* c : snapshot) {
      if (!has_periodics(c)) continue;
      std::lock_guard lock(c->mutex_);
      const bool sim = c->use_sim_time_;
      if (sim && (!impl.sim.ready() || !sim_periodics_may_run)) continue;
      const bool driver = is_driver(c);
      const auto now = sim ? sim_now : steady_now;
      for (auto& p : c->periodics_) {
        if (c->state() != State::kActive) break;
        if (!driver && now >= p.next) {
          ++ran;
          run_periodic(*c, p, now);
        }
        if (sim) continue;
        if (driver) {
          driver_deadline = std::min(driver_deadline, p.next);
        } else {
          next_deadline = std::min(next_deadline, p.next);
        }
      }
    }
    drain();
  }
  if (lock_step) {
    // Step when this iteration found nothing to do: every sample written so far was handled,
    // no periodic callback is due at the current simulation time, and no job runs.
    const bool idle = n == 0 && dispatched == 0 && ran == 0;
    bool stepped = false;
    const bool quiescent = idle && !loop.drivers.empty() && impl.Quiescent(snapshot);
    if (quiescent) {
      const auto steady_now = SteadyNow();
      for (Component* c : loop.drivers) {
        if (!has_periodics(c) || !is_driver(c)) continue;
        std::lock_guard lock(c->mutex_);
        for (auto& p : c->periodics_) {
          if (c->state() != State::kActive) break;
          if (steady_now >= p.next) {
            run_periodic(*c, p, steady_now);
            Impl::Counters::Add(impl.counters.steps, 1);
            stepped = true;
          }
          driver_deadline = std::min(driver_deadline, p.next);
        }
      }
      drain();
    }
    loop.busy = !idle || stepped;
    if (quiescent && !stepped) next_deadline = std::min(next_deadline, driver_deadline);
  } else {
    next_deadline = std::min(next_deadline, driver_deadline);
  }
  if (next_deadline == std::chrono::nanoseconds::max()) {
    loop.timeout = kMaxIdle;
  } else {
    loop.timeout = std::min<std::chrono::nanoseconds>(next_deadline - SteadyNow(), kMaxIdle);
    if (loop.timeout.count() < 0) loop.timeout = std::chrono::nanoseconds(0);
  }
  return dispatched;
}

Runtime::~Runtime() {
  impl_->quit.store(true);
  try {
    impl_->waitset.Wake();
  } catch (...) {
  }
  if (impl_->thread.joinable()) impl_->thread.join();
  {
    std::unique_lock lock(impl_->jobs_mutex);
    for (auto& weak : impl_->jobs)
      if (auto job = weak.lock()) job->Cancel();
    impl_->jobs_cv.wait(lock, [this] { return impl_->jobs_running == 0; });
  }
  ShutdownAll();
  std::lock_guard lock(impl_->components_mutex);
  impl_->components.clear();
}

Component& Runtime::AddComponent(std::unique_ptr<Component> component) {
  if (!component) throw Error("AddComponent: null component");
  if (component->runtime_ != nullptr && component->runtime_ != this) {
    throw Error(fmt::format("component '{}' belongs to another runtime", component->name()));
  }
  component->CheckOptions();
  std::lock_guard lock(impl_->components_mutex);
  for (const auto& c : impl_->components) {
    if (c->name() == component->name()) {
      throw InputError(fmt::format("two components are named '{}'", component->name()));
    }
  }
  component->runtime_ = this;
  impl_->components.push_back(std::move(component));
  impl_->components_version.fetch_add(1);
  return *impl_->components.back();
}

Component* Runtime::Find(std::string_view name) const {
  std::lock_guard lock(impl_->components_mutex);
  for (const auto& c : impl_->components)
    if (c->name() == name) return c.get();
  return nullptr;
}

std::vector<Component*> Runtime::components() const {
  return impl_->Snapshot();
}

namespace {
template <class F>
bool ForEachIn(const std::vector<Component*>& components, State from, F&& transition) {
  bool ok = true;
  for (Component* c : components) {
    if (c->state() != from) continue;
    ok = transition(*c) && ok;
  }
  return ok;
}
}  // namespace

bool Runtime::ConfigureAll() {
  return ForEachIn(components(), State::kUnconfigured, [](Component& c) { return c.Configure(); });
}
bool Runtime::ActivateAll() {
  return ForEachIn(components(), State::kInactive, [](Component& c) { return c.Activate(); });
}
bool Runtime::DeactivateAll() {
  return ForEachIn(components(), State::kActive, [](Component& c) { return c.Deactivate(); });
}
bool Runtime::CleanupAll() {
  return ForEachIn(components(), State::kInactive, [](Component& c) { return c.Cleanup(); });
}
void Runtime::ShutdownAll() {
  auto all = components();
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    if ((*it)->state() == State::kActive) (*it)->Deactivate();
  }
  for (auto it = all.rbegin(); it != all.rend(); ++it)
    (*it)->Shutdown();
}

bool Runtime::Spin(std::chrono::nanoseconds max_duration, const std::function<bool()>& until) {
  const auto deadline = std::chrono::steady_clock::now() + max_duration;
  const bool own_thread = impl_->options.executor_thread;
  while (!stop_requested()) {
    if (until && until()) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    if (own_thread) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    } else {
      RunExecutorOnce(std::min<std::chrono::nanoseconds>(deadline - now, kMaxIdle));
    }
  }
  return false;
}

void Runtime::Spin() {
  while (!stop_requested()) {
    if (impl_->options.executor_thread) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    } else {
      RunExecutorOnce(std::chrono::milliseconds(5));  // RequestStop is async-signal-safe: poll it
    }
  }
}

std::size_t Runtime::SpinOnce(std::chrono::nanoseconds max_wait) {
  if (impl_->options.executor_thread) {
    throw Error(
        "Runtime::SpinOnce: this runtime runs its own executor thread "
        "(RuntimeOptions::executor_thread)");
  }
  return RunExecutorOnce(max_wait);
}

ExecutorStats Runtime::executor_stats() const {
  const auto& c = impl_->counters;
  return {c.waits.load(std::memory_order_relaxed), c.takes.load(std::memory_order_relaxed),
          c.empty_takes.load(std::memory_order_relaxed), c.messages.load(std::memory_order_relaxed),
          c.steps.load(std::memory_order_relaxed)};
}

transport::Participant& Runtime::participant() {
  return impl_->participant;
}
std::uint32_t Runtime::domain_id() const {
  return impl_->participant.domain_id();
}
const std::string& Runtime::process_name() const {
  return impl_->options.process_name;
}
const clock::Clock& Runtime::wall_clock() const {
  return impl_->wall;
}
const clock::Clock& Runtime::sim_clock() const {
  return impl_->sim;
}

std::shared_ptr<AsyncJob> Runtime::Submit(std::function<void(const CancelToken&)> work) {
  auto job = std::make_shared<AsyncJob>();
  {
    std::lock_guard lock(impl_->jobs_mutex);
    ++impl_->jobs_running;
    std::erase_if(impl_->jobs, [](const std::weak_ptr<AsyncJob>& w) { return w.expired(); });
    impl_->jobs.push_back(job);
  }
  impl_->arena.enqueue([this, job, work = std::move(work)] {
    try {
      work(job->token());
    } catch (const std::exception& e) {
      spdlog::error("async job threw: {}", e.what());
    } catch (...) {
      spdlog::error("async job threw");
    }
    job->MarkDone();
    std::lock_guard lock(impl_->jobs_mutex);
    --impl_->jobs_running;
    impl_->jobs_cv.notify_all();
  });
  return job;
}

void Runtime::Attach(internal::InputSlot& slot) {
  slot.condition =
      impl_->waitset.AttachReader(*slot.reader, reinterpret_cast<std::intptr_t>(&slot));
}

void Runtime::Wake() {
  impl_->waitset.Wake();
}

void Runtime::Post(Component& component, std::function<void()> fn) {
  {
    std::lock_guard lock(impl_->post_mutex);
    impl_->posted.emplace_back(&component, std::move(fn));
    impl_->has_posted.store(true, std::memory_order_release);
  }
  impl_->waitset.Wake();
}

void Runtime::ReportStatus(const Component& component, const std::string& message) {
  const State state = component.state();
  component.logger().debug("state {}", ToString(state));
  if (!impl_->status) return;
  try {
    msgs::Sample<ambidex_msgs_ComponentStatus> status;
    status->header.stamp = msgs::ToTime(impl_->wall.Now());
    msgs::SetString(status->header.frame_id, impl_->options.process_name);
    msgs::SetString(status->name, component.name());
    msgs::SetString(status->type_name, component.type_name());
    msgs::SetString(status->state, ToString(state));
    msgs::SetString(status->message, message);
    std::lock_guard lock(impl_->status_mutex);
    impl_->status->Publish(*status);
  } catch (const std::exception& e) {
    spdlog::warn("publishing the status of '{}' failed: {}", component.name(), e.what());
  }
}

void Runtime::EnsureSimClock() {
  std::lock_guard lock(impl_->clock_mutex);
  if (impl_->clock_reader) return;
  impl_->clock_reader = std::make_unique<transport::Subscriber<ambidex_msgs_Clock>>(
      impl_->participant, impl_->options.clock_topic, Qos::BestEffort(1));
  impl_->clock_condition = impl_->waitset.AttachReader(*impl_->clock_reader, kClockToken);
}

}  // namespace ambidex::component
