// Round trip ping -> pong -> back: raw Cyclone DDS (an echo on a waitset) against the same
// exchange through two Ambidex components (Pinger, Ponger) on the runtime's executor, in one
// process and in two processes (the echo side is this executable re-executed as a child).
// The raw side calls dds_* directly on purpose: it is the baseline the framework is measured
// against. Target (issue 2): framework median <= 1.10 x raw median. The two-process component
// exchange also runs secured (Arg 1: DDS Security with the builtin plugins, every message
// encrypted and signed): the cost of encryption is the ratio of /1 to /0.
#include <benchmark/benchmark.h>
#include <dds/dds.h>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/security/security_directory.hpp"
#include "framework/runtime/security/test_pki.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "framework/runtime/transport/waitset.hpp"

namespace {

using ambidex::component::CallbackReturn;
using ambidex::component::ComponentOptions;
using ambidex::component::OutputPort;
using ambidex::component::Qos;

void EnsureLoopback() {
  setenv("CYCLONEDDS_URI", "file://" AMBIDEX_SOURCE_DIR "/tests/dds/loopback.xml", 0);
}

dds_entity_t Check(dds_entity_t rc) {
  if (rc < 0) throw std::runtime_error(dds_strretcode(rc));
  return rc;
}

dds_qos_t* ReliableQos() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  return qos;
}

void BM_RawCycloneRoundTrip(benchmark::State& state) {
  EnsureLoopback();
  auto lease = ambidex::transport::DomainLease::Acquire();
  const dds_entity_t pp = Check(dds_create_participant(lease.id(), nullptr, nullptr));
  dds_qos_t* qos = ReliableQos();
  const dds_entity_t ping_topic =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench_raw_ping", nullptr, nullptr));
  const dds_entity_t pong_topic =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench_raw_pong", nullptr, nullptr));
  const dds_entity_t ping_w = Check(dds_create_writer(pp, ping_topic, qos, nullptr));
  const dds_entity_t ping_r = Check(dds_create_reader(pp, ping_topic, qos, nullptr));
  const dds_entity_t pong_w = Check(dds_create_writer(pp, pong_topic, qos, nullptr));
  const dds_entity_t pong_r = Check(dds_create_reader(pp, pong_topic, qos, nullptr));
  dds_delete_qos(qos);

  std::atomic<bool> quit{false};
  const dds_entity_t echo_ws = Check(dds_create_waitset(pp));
  const dds_entity_t echo_rc = Check(dds_create_readcondition(ping_r, DDS_ANY_STATE));
  const dds_entity_t echo_guard = Check(dds_create_guardcondition(pp));
  Check(dds_waitset_attach(echo_ws, echo_rc, 1));
  Check(dds_waitset_attach(echo_ws, echo_guard, 0));
  std::thread echo([&] {
    void* samples[16];
    dds_sample_info_t infos[16];
    dds_attach_t xs[2];
    while (!quit.load()) {
      if (dds_waitset_wait(echo_ws, xs, 2, DDS_SECS(1)) <= 0) continue;
      samples[0] = nullptr;
      const int n = dds_take(ping_r, samples, infos, 16, 16);
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data) dds_write(pong_w, samples[i]);
      }
      if (n > 0) dds_return_loan(ping_r, samples, n);
    }
  });
  const dds_entity_t ws = Check(dds_create_waitset(pp));
  const dds_entity_t rc = Check(dds_create_readcondition(pong_r, DDS_ANY_STATE));
  Check(dds_waitset_attach(ws, rc, 1));

  ambidex_msgs_Counter ping{};
  void* samples[16];
  dds_sample_info_t infos[16];
  dds_attach_t xs[1];
  for (auto _ : state) {
    ++ping.seq;
    dds_write(ping_w, &ping);
    bool got = false;
    while (!got) {
      dds_waitset_wait(ws, xs, 1, DDS_SECS(1));
      samples[0] = nullptr;
      const int n = dds_take(pong_r, samples, infos, 16, 16);
      for (int i = 0; i < n; ++i) {
        if (infos[i].valid_data &&
            static_cast<const ambidex_msgs_Counter*>(samples[i])->seq == ping.seq)
          got = true;
      }
      if (n > 0) dds_return_loan(pong_r, samples, n);
    }
  }
  quit = true;
  dds_set_guardcondition(echo_guard, true);
  echo.join();
  dds_delete(pp);
}

// The raw equivalent of the in-process component exchange: one thread, one waitset with both
// read conditions, ping and pong delivered locally (what the executor does for two components).
void BM_RawCycloneSameThread(benchmark::State& state) {
  EnsureLoopback();
  auto lease = ambidex::transport::DomainLease::Acquire();
  const dds_entity_t pp = Check(dds_create_participant(lease.id(), nullptr, nullptr));
  dds_qos_t* qos = ReliableQos();
  const dds_entity_t ping_t =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench_st_ping", nullptr, nullptr));
  const dds_entity_t pong_t =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench_st_pong", nullptr, nullptr));
  const dds_entity_t ping_w = Check(dds_create_writer(pp, ping_t, qos, nullptr));
  const dds_entity_t ping_r = Check(dds_create_reader(pp, ping_t, qos, nullptr));
  const dds_entity_t pong_w = Check(dds_create_writer(pp, pong_t, qos, nullptr));
  const dds_entity_t pong_r = Check(dds_create_reader(pp, pong_t, qos, nullptr));
  dds_delete_qos(qos);
  const dds_entity_t ws = Check(dds_create_waitset(pp));
  Check(dds_waitset_attach(ws, Check(dds_create_readcondition(ping_r, DDS_ANY_STATE)), 1));
  Check(dds_waitset_attach(ws, Check(dds_create_readcondition(pong_r, DDS_ANY_STATE)), 2));
  void* samples[16];
  dds_sample_info_t infos[16];
  dds_attach_t xs[2];
  ambidex_msgs_Counter ping{};
  for (auto _ : state) {
    ++ping.seq;
    dds_write(ping_w, &ping);
    bool got = false;
    while (!got) {
      dds_waitset_wait(ws, xs, 2, DDS_SECS(1));
      samples[0] = nullptr;
      int n = dds_take(ping_r, samples, infos, 16, 16);
      for (int i = 0; i < n; ++i)
        if (infos[i].valid_data) dds_write(pong_w, samples[i]);
      if (n > 0) dds_return_loan(ping_r, samples, n);
      samples[0] = nullptr;
      n = dds_take(pong_r, samples, infos, 16, 16);
      for (int i = 0; i < n; ++i)
        got = got || (infos[i].valid_data &&
                      static_cast<const ambidex_msgs_Counter*>(samples[i])->seq == ping.seq);
      if (n > 0) dds_return_loan(pong_r, samples, n);
    }
  }
  dds_delete(pp);
}

// The raw structure (echo thread on a waitset) with the framework's typed wrappers instead of
// dds_* calls: isolates the wrapper overhead from the executor design.
void BM_TransportWrappersRoundTrip(benchmark::State& state) {
  EnsureLoopback();
  namespace tp = ambidex::transport;
  auto lease = tp::DomainLease::Acquire();
  tp::Participant pp(lease.id());
  tp::Publisher<ambidex_msgs_Counter> ping_w(pp, "bench_tp_ping", Qos::Reliable(10));
  tp::Subscriber<ambidex_msgs_Counter> ping_r(pp, "bench_tp_ping", Qos::Reliable(10));
  tp::Publisher<ambidex_msgs_Counter> pong_w(pp, "bench_tp_pong", Qos::Reliable(10));
  tp::Subscriber<ambidex_msgs_Counter> pong_r(pp, "bench_tp_pong", Qos::Reliable(10));
  tp::WaitSet echo_ws(pp);
  tp::Entity echo_rc = echo_ws.AttachReader(ping_r, 1);
  std::atomic<bool> quit{false};
  std::thread echo([&] {
    std::intptr_t tokens[2];
    while (!quit.load()) {
      if (echo_ws.Wait(std::chrono::seconds(1), tokens) == 0) continue;
      ping_r.Take([&](const ambidex_msgs_Counter& m) { pong_w.Publish(m); });
    }
  });
  tp::WaitSet ws(pp);
  tp::Entity rc = ws.AttachReader(pong_r, 1);
  std::intptr_t tokens[1];
  ambidex_msgs_Counter ping{};
  for (auto _ : state) {
    ++ping.seq;
    ping_w.Publish(ping);
    bool got = false;
    while (!got) {
      ws.Wait(std::chrono::seconds(1), tokens);
      pong_r.Take([&](const ambidex_msgs_Counter& m) { got = got || m.seq == ping.seq; });
    }
  }
  quit = true;
  echo_ws.Wake();
  echo.join();
}

// Answers every ping with a pong carrying the same seq.
class Ponger final : public ambidex::component::Component {
 public:
  explicit Ponger(const ComponentOptions& o) : Component(o) {
    pong_ = DeclareOutputPort<ambidex_msgs_Counter>("pong", "bench_pong", Qos::Reliable(10));
    DeclareInputPort<ambidex_msgs_Counter>(
        "ping", "bench_ping", Qos::Reliable(10),
        [this](const ambidex_msgs_Counter& m) { pong_.Publish(m); });
  }

 private:
  OutputPort<ambidex_msgs_Counter> pong_;
};

// Drives batches of round trips: each pong with the expected seq sends the next ping from the
// pong callback (on the executor), so the benchmark thread is woken once per batch, not per
// round trip; the per-iteration time is then the port-to-port round trip.
class Pinger final : public ambidex::component::Component {
 public:
  explicit Pinger(const ComponentOptions& o) : Component(o) {
    ping_ = DeclareOutputPort<ambidex_msgs_Counter>("ping", "bench_ping", Qos::Reliable(10));
    DeclareInputPort<ambidex_msgs_Counter>("pong", "bench_pong", Qos::Reliable(10),
                                           [this](const ambidex_msgs_Counter& m) { OnPong(m); });
  }
  /// Sends one ping (benchmark thread, no batch running).
  void Send(std::uint64_t seq) {
    ambidex_msgs_Counter m{};
    m.seq = seq;
    ping_.Publish(m);
  }
  /// Runs `n` round trips and returns when the last pong arrived.
  void RunBatch(std::uint64_t n) {
    const std::uint64_t done_before = batches_done_.load();
    remaining_.store(n);
    Send(seq_.fetch_add(1) + 1);
    std::uint64_t seen = batches_done_.load();
    while (seen == done_before) {
      batches_done_.wait(seen);
      seen = batches_done_.load();
    }
  }
  /// The same `n` round trips with the executor on the calling thread (a runtime without an
  /// executor thread): no thread switch at all, as in the raw same-thread loop.
  void RunBatchHere(ambidex::component::Runtime& runtime, std::uint64_t n) {
    const std::uint64_t done_before = batches_done_.load();
    remaining_.store(n);
    Send(seq_.fetch_add(1) + 1);
    while (batches_done_.load() == done_before)
      runtime.SpinOnce(std::chrono::seconds(1));
  }
  std::atomic<std::uint64_t> last_pong{0};

 private:
  void OnPong(const ambidex_msgs_Counter& m) {
    last_pong.store(m.seq);
    if (m.seq != seq_.load() || remaining_.load() == 0) return;
    if (remaining_.fetch_sub(1) > 1) {
      Send(seq_.fetch_add(1) + 1);
    } else {
      batches_done_.fetch_add(1);
      batches_done_.notify_one();
    }
  }
  OutputPort<ambidex_msgs_Counter> ping_;
  std::atomic<std::uint64_t> seq_{1000000};
  std::atomic<std::uint64_t> remaining_{0};
  std::atomic<std::uint64_t> batches_done_{0};
};

constexpr std::uint64_t kBatch = 100;

// Executor work per round trip (warm-up and discovery included, so slightly above the steady
// state): waitset waits and takes that found nothing (0 with topic-aware draining).
void ReportExecutorCounters(benchmark::State& state, const ambidex::component::ExecutorStats& s) {
  const double round_trips =
      static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
  state.counters["waits/rt"] = static_cast<double>(s.waits) / round_trips;
  state.counters["empty_takes/rt"] = static_cast<double>(s.empty_takes) / round_trips;
}

void BM_TwoComponentsRoundTrip(benchmark::State& state) {
  EnsureLoopback();
  auto lease = ambidex::transport::DomainLease::Acquire();
  ambidex::component::Runtime runtime({.domain_id = lease.id(), .status_topic = ""});
  ComponentOptions po;
  po.name = "pinger";
  auto& pinger = static_cast<Pinger&>(runtime.AddComponent(std::make_unique<Pinger>(po)));
  po.name = "ponger";
  runtime.AddComponent(std::make_unique<Ponger>(po));
  if (!runtime.ConfigureAll() || !runtime.ActivateAll()) {
    state.SkipWithError("activation failed");
    return;
  }
  // Arg: round trips per batch. The benchmark thread hands each batch to the executor and is
  // woken when it ends (two thread switches per batch, which the raw same-thread loop does not
  // pay); /1000 amortises that harness cost to ~1/10 of /100's.
  const auto batch = static_cast<std::uint64_t>(state.range(0));
  while (state.KeepRunningBatch(static_cast<benchmark::IterationCount>(batch)))
    pinger.RunBatch(batch);
  ReportExecutorCounters(state, runtime.executor_stats());
  runtime.ShutdownAll();
}

// Both components on a runtime without an executor thread, run by the benchmark thread with
// SpinOnce: the structure of BM_RawCycloneSameThread (one thread, one waitset over both
// readers), so the difference is the per-message cost of ports, executor and callbacks.
// Arg 1: one round trip per Send (one waitset wait each, as the raw loop); Arg 100: the pong
// callback sends the next ping, delivered by the executor's drain passes without a wait.
// Second arg of BM_TwoComponentsCallerThread: that many more components in the process,
// each with three inputs that nothing writes (a process like the demo's): topic-aware draining
// takes only from the readers of written topics, so their count should not matter.
class Idle final : public ambidex::component::Component {
 public:
  explicit Idle(const ComponentOptions& o) : Component(o) {
    for (int k = 0; k < 3; ++k) {
      DeclareInputPort<ambidex_msgs_Counter>(fmt::format("in{}", k),
                                             fmt::format("bench_idle_{}_{}", o.name, k),
                                             Qos::Reliable(10), [](const ambidex_msgs_Counter&) {});
    }
  }
};

void BM_TwoComponentsCallerThread(benchmark::State& state) {
  EnsureLoopback();
  auto lease = ambidex::transport::DomainLease::Acquire();
  ambidex::component::Runtime runtime(
      {.domain_id = lease.id(), .status_topic = "", .executor_thread = false});
  ComponentOptions po;
  po.name = "pinger";
  auto& pinger = static_cast<Pinger&>(runtime.AddComponent(std::make_unique<Pinger>(po)));
  po.name = "ponger";
  runtime.AddComponent(std::make_unique<Ponger>(po));
  const auto idle = state.range(1);
  for (std::int64_t i = 0; i < idle; ++i) {
    po.name = fmt::format("idle{}", i);
    runtime.AddComponent(std::make_unique<Idle>(po));
  }
  if (!runtime.ConfigureAll() || !runtime.ActivateAll()) {
    state.SkipWithError("activation failed");
    return;
  }
  const auto batch = static_cast<std::uint64_t>(state.range(0));
  while (state.KeepRunningBatch(static_cast<benchmark::IterationCount>(batch)))
    pinger.RunBatchHere(runtime, batch);
  ReportExecutorCounters(state, runtime.executor_stats());
  runtime.ShutdownAll();
}

// ---- two processes: the echo side runs in a child (this executable re-executed) ----

// "raw:<domain>", "components:<domain>" or "components:<domain>:<security directory>".
constexpr const char* kEchoEnv = "AMBIDEX_BENCH_ECHO";

// The security files of the two-process exchange: identities "pinger" (writes the pings, reads
// the pongs) and "ponger", made once per benchmark process and removed at its exit.
const std::string& BenchSecurityDir() {
  struct Dir {
    std::string path = fmt::format("/tmp/ambidex-bench-security-{}", ::getpid());
    Dir() {
      using ambidex::security::Grant;
      using ambidex::security::SubjectName;
      ambidex::security::InitSecurityDirectory(
          path, {Grant{"pinger", SubjectName("pinger"), {"bench2_ping"}, {"bench2_pong"}},
                 Grant{"ponger", SubjectName("ponger"), {"bench2_pong"}, {"bench2_ping"}}});
    }
    ~Dir() { std::filesystem::remove_all(path); }
  };
  static const Dir dir;
  return dir.path;
}

std::optional<ambidex::transport::SecurityFiles> BenchSecurity(const std::string& dir,
                                                               const char* identity) {
  if (dir.empty()) return std::nullopt;
  return ambidex::transport::SecurityFilesIn(dir, identity);
}

// Raw echo loop of the child; ends when the parent dies (PDEATHSIG) or sends SIGTERM.
[[noreturn]] void RawEchoChild(std::uint32_t domain) {
  const dds_entity_t pp = Check(dds_create_participant(domain, nullptr, nullptr));
  dds_qos_t* qos = ReliableQos();
  const dds_entity_t ping_t =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench2_raw_ping", nullptr, nullptr));
  const dds_entity_t pong_t =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench2_raw_pong", nullptr, nullptr));
  const dds_entity_t ping_r = Check(dds_create_reader(pp, ping_t, qos, nullptr));
  const dds_entity_t pong_w = Check(dds_create_writer(pp, pong_t, qos, nullptr));
  dds_delete_qos(qos);
  const dds_entity_t ws = Check(dds_create_waitset(pp));
  const dds_entity_t rc = Check(dds_create_readcondition(ping_r, DDS_ANY_STATE));
  Check(dds_waitset_attach(ws, rc, 1));
  void* samples[16];
  dds_sample_info_t infos[16];
  dds_attach_t xs[1];
  while (true) {
    if (dds_waitset_wait(ws, xs, 1, DDS_SECS(1)) <= 0) continue;
    samples[0] = nullptr;
    const int n = dds_take(ping_r, samples, infos, 16, 16);
    for (int i = 0; i < n; ++i)
      if (infos[i].valid_data) dds_write(pong_w, samples[i]);
    if (n > 0) dds_return_loan(ping_r, samples, n);
  }
}

std::atomic<ambidex::component::Runtime*> g_child_runtime{nullptr};
extern "C" void StopChild(int) {
  if (auto* r = g_child_runtime.load()) r->RequestStop();
}

[[noreturn]] void ComponentEchoChild(std::uint32_t domain, const std::string& security);

// Runs before main in the re-executed child.
const bool g_child_dispatch = [] {
  const char* env = std::getenv(kEchoEnv);
  if (env == nullptr) return false;
  const std::string spec = env;
  const auto colon = spec.find(':');
  const auto second = spec.find(':', colon + 1);
  const auto domain = static_cast<std::uint32_t>(std::stoul(spec.substr(colon + 1)));
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (spec.substr(0, colon) == "raw") RawEchoChild(domain);
  ComponentEchoChild(domain, second == std::string::npos ? "" : spec.substr(second + 1));
}();

/// Starts this executable again as the echo child; killed and reaped by the destructor.
class EchoChild {
 public:
  EchoChild(const char* kind, std::uint32_t domain, const std::string& security = "") {
    const std::string env =
        fmt::format("{}={}:{}{}{}", kEchoEnv, kind, domain, security.empty() ? "" : ":", security);
    pid_ = ::fork();
    if (pid_ == 0) {
      // Another host: the child joins the network namespace $AMBIDEX_BENCH_ECHO_NETNS
      // (tools/scripts/two_hosts_bench.sh).
      if (const char* ns = std::getenv("AMBIDEX_BENCH_ECHO_NETNS")) {
        const int fd = ::open(fmt::format("/run/netns/{}", ns).c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) ::_exit(126);
      }
      ::putenv(const_cast<char*>(env.c_str()));
      ::execl("/proc/self/exe", "port_roundtrip_bench_echo", static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~EchoChild() {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }

 private:
  pid_t pid_ = -1;
};

void BM_RawCycloneTwoProcesses(benchmark::State& state) {
  EnsureLoopback();
  auto lease = ambidex::transport::DomainLease::Acquire();
  EchoChild child("raw", lease.id());
  const dds_entity_t pp = Check(dds_create_participant(lease.id(), nullptr, nullptr));
  dds_qos_t* qos = ReliableQos();
  const dds_entity_t ping_t =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench2_raw_ping", nullptr, nullptr));
  const dds_entity_t pong_t =
      Check(dds_create_topic(pp, &ambidex_msgs_Counter_desc, "bench2_raw_pong", nullptr, nullptr));
  const dds_entity_t ping_w = Check(dds_create_writer(pp, ping_t, qos, nullptr));
  const dds_entity_t pong_r = Check(dds_create_reader(pp, pong_t, qos, nullptr));
  dds_delete_qos(qos);
  const dds_entity_t ws = Check(dds_create_waitset(pp));
  const dds_entity_t rc = Check(dds_create_readcondition(pong_r, DDS_ANY_STATE));
  Check(dds_waitset_attach(ws, rc, 1));
  void* samples[16];
  dds_sample_info_t infos[16];
  dds_attach_t xs[1];
  ambidex_msgs_Counter ping{};
  // One exchange; retries the ping every 100 ms until the first pong (discovery).
  auto exchange = [&](bool retry) {
    ++ping.seq;
    dds_write(ping_w, &ping);
    while (true) {
      if (dds_waitset_wait(ws, xs, 1, DDS_MSECS(100)) <= 0 && retry) {
        dds_write(ping_w, &ping);
        continue;
      }
      samples[0] = nullptr;
      const int n = dds_take(pong_r, samples, infos, 16, 16);
      bool got = false;
      for (int i = 0; i < n; ++i)
        got = got || (infos[i].valid_data &&
                      static_cast<const ambidex_msgs_Counter*>(samples[i])->seq == ping.seq);
      if (n > 0) dds_return_loan(pong_r, samples, n);
      if (got) return;
    }
  };
  exchange(true);
  for (auto _ : state)
    exchange(false);
  dds_delete(pp);
}

[[noreturn]] void ComponentEchoChild(std::uint32_t domain, const std::string& security) {
  ambidex::component::Runtime runtime(
      {.domain_id = domain, .security = BenchSecurity(security, "ponger"), .status_topic = ""});
  ComponentOptions o;
  o.name = "ponger";
  o.remaps = {{"ping", "bench2_ping"}, {"pong", "bench2_pong"}};
  runtime.AddComponent(std::make_unique<Ponger>(o));
  g_child_runtime = &runtime;
  std::signal(SIGTERM, StopChild);
  if (runtime.ConfigureAll() && runtime.ActivateAll()) runtime.Spin();
  runtime.ShutdownAll();
  std::_Exit(0);
}

// Arg 0: plain; Arg 1: secured (both processes authenticated, the data encrypted).
void BM_TwoComponentsTwoProcesses(benchmark::State& state) {
  EnsureLoopback();
  auto lease = ambidex::transport::DomainLease::Acquire();
  const std::string security = state.range(0) != 0 ? BenchSecurityDir() : "";
  EchoChild child("components", lease.id(), security);
  ambidex::component::Runtime runtime(
      {.domain_id = lease.id(), .security = BenchSecurity(security, "pinger"), .status_topic = ""});
  ComponentOptions o;
  o.name = "pinger";
  o.remaps = {{"ping", "bench2_ping"}, {"pong", "bench2_pong"}};
  auto& pinger = static_cast<Pinger&>(runtime.AddComponent(std::make_unique<Pinger>(o)));
  if (!runtime.ConfigureAll() || !runtime.ActivateAll()) {
    state.SkipWithError("activation failed");
    return;
  }
  std::uint64_t seq = 1;
  pinger.Send(seq);  // first exchange, retried until the child has been discovered
  while (pinger.last_pong.load() != seq) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (pinger.last_pong.load() != seq) pinger.Send(seq);
  }
  while (state.KeepRunningBatch(kBatch))
    pinger.RunBatch(kBatch);
  runtime.ShutdownAll();
}

BENCHMARK(BM_RawCycloneSameThread)->UseRealTime();
BENCHMARK(BM_RawCycloneRoundTrip)->UseRealTime();
BENCHMARK(BM_TransportWrappersRoundTrip)->UseRealTime();
// Executor thread, Arg = round trips per hand-off from the benchmark thread: /1 pays two thread
// wake-ups per round trip (compare with BM_RawCycloneRoundTrip, the raw echo thread), /100 and
// /1000 amortise them (compare with BM_RawCycloneSameThread).
BENCHMARK(BM_TwoComponentsRoundTrip)->Arg(1)->Arg(kBatch)->Arg(10 * kBatch)->UseRealTime();
// Caller thread, Args = {round trips per SpinOnce batch, idle components}; compare with
// BM_RawCycloneSameThread.
BENCHMARK(BM_TwoComponentsCallerThread)
    ->Args({1, 0})
    ->Args({kBatch, 0})
    ->Args({10 * kBatch, 0})
    ->Args({1, 16})
    ->UseRealTime();
BENCHMARK(BM_RawCycloneTwoProcesses)->UseRealTime();
BENCHMARK(BM_TwoComponentsTwoProcesses)->Arg(0)->Arg(1)->UseRealTime();

}  // namespace
