// Round trip ping -> pong -> back in one process: raw Cyclone DDS (an echo thread on a waitset)
// against the same exchange through two Ambidex components on the runtime's executor.
// The raw side calls dds_* directly on purpose: it is the baseline the framework is measured
// against. Target (issue 2): framework median <= 1.10 x raw median.
#include <benchmark/benchmark.h>
#include <dds/dds.h>

#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "framework/executor/runtime.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/transport/publisher.hpp"
#include "framework/transport/subscriber.hpp"
#include "framework/transport/waitset.hpp"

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

// Sends pings (from the benchmark thread) and records the seq of the last pong.
class Pinger final : public ambidex::component::Component {
 public:
  explicit Pinger(const ComponentOptions& o) : Component(o) {
    ping_ = DeclareOutputPort<ambidex_msgs_Counter>("ping", "bench_ping", Qos::Reliable(10));
    DeclareInputPort<ambidex_msgs_Counter>("pong", "bench_pong", Qos::Reliable(10),
                                           [this](const ambidex_msgs_Counter& m) {
                                             last_pong.store(m.seq);
                                             last_pong.notify_one();
                                           });
  }
  void Send(std::uint64_t seq) {
    ambidex_msgs_Counter m{};
    m.seq = seq;
    ping_.Publish(m);
  }
  std::atomic<std::uint64_t> last_pong{0};

 private:
  OutputPort<ambidex_msgs_Counter> ping_;
};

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
  std::uint64_t seq = 0;
  for (auto _ : state) {
    pinger.Send(++seq);
    std::uint64_t seen = pinger.last_pong.load();
    while (seen != seq) {
      pinger.last_pong.wait(seen);
      seen = pinger.last_pong.load();
    }
  }
  runtime.ShutdownAll();
}

BENCHMARK(BM_RawCycloneRoundTrip)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_TransportWrappersRoundTrip)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_TwoComponentsRoundTrip)->UseRealTime()->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
