// The executor: periodic callbacks, error isolation, simulation time, async jobs with
// cancellation, serialization of one component's callbacks, stop, and the domain lease.
#include <gtest/gtest.h>

#include <csignal>
#include <thread>
#include <vector>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "tests/unit/framework/probe_component.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;
using component::Qos;
using component::Runtime;
using component::State;

class Executor : public ::testing::Test {
 protected:
  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  Runtime runtime_{{.domain_id = lease_.id()}};

  Probe& Add(std::unique_ptr<Probe> p) {
    return static_cast<Probe&>(runtime_.AddComponent(std::move(p)));
  }
};

TEST_F(Executor, PeriodicRunsOnlyWhileActive) {
  auto p = std::make_unique<Probe>(Options("ticker", &runtime_));
  std::atomic<int> ticks{0};
  p->DeclarePeriodic(2ms, [&] { ++ticks; });
  Probe& probe = Add(std::move(p));
  ASSERT_TRUE(probe.Configure());
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(ticks, 0);
  ASSERT_TRUE(probe.Activate());
  EXPECT_TRUE(runtime_.Spin(5s, [&] { return ticks >= 10; }));
  ASSERT_TRUE(probe.Deactivate());
  const int after = ticks;
  std::this_thread::sleep_for(30ms);
  EXPECT_EQ(ticks, after);
}

TEST_F(Executor, ThrowingPeriodicEntersErrorWhileOtherComponentsContinue) {
  auto bad = std::make_unique<Probe>(Options("bad", &runtime_));
  std::atomic<int> bad_ticks{0};
  bad->DeclarePeriodic(1ms, [&] {
    if (++bad_ticks == 3) throw std::runtime_error("third tick fails");
  });
  auto good = std::make_unique<Probe>(Options("good", &runtime_));
  std::atomic<int> good_ticks{0};
  good->DeclarePeriodic(1ms, [&] { ++good_ticks; });
  Probe& b = Add(std::move(bad));
  Add(std::move(good));
  ASSERT_TRUE(runtime_.ConfigureAll());
  ASSERT_TRUE(runtime_.ActivateAll());
  EXPECT_TRUE(runtime_.Spin(5s, [&] { return good_ticks >= 50; }));
  EXPECT_EQ(b.state(), State::kError);
  EXPECT_EQ(bad_ticks, 3);  // no tick after the error
  EXPECT_EQ(b.errors, 1);
  EXPECT_NE(b.error_message().find("third tick fails"), std::string::npos);
  runtime_.ShutdownAll();  // `good` still ticks on the executor thread; its counter is a local
}

TEST_F(Executor, SimTimeDrivesPeriodicAndNow) {
  component::ComponentOptions o = Options("sim", &runtime_);
  o.parameters = {{"use_sim_time", true}};
  auto p = std::make_unique<Probe>(o);
  std::atomic<int> ticks{0};
  p->DeclarePeriodic(100ms, [&] { ++ticks; });  // 100 ms of simulation time
  Probe& probe = Add(std::move(p));
  ASSERT_TRUE(probe.uses_sim_time());
  ASSERT_TRUE(probe.Configure());
  ASSERT_TRUE(probe.Activate());
  std::this_thread::sleep_for(150ms);  // wall time passes, no simulation time: no tick
  EXPECT_EQ(ticks, 0);
  transport::Publisher<ambidex_msgs_Clock> clock(runtime_.participant(), "clock",
                                                 Qos::Reliable(10));
  ASSERT_TRUE(clock.WaitForReaders(1, 5s));
  // 1 s of simulation time in 10 ms steps, each seen by the runtime before the next is sent: its
  // clock reader keeps only the latest sample, and a loaded executor that saw 0 and then 1000 ms
  // would rightly tick once (missed periods are skipped), which is not what this test is about.
  for (int ms = 0; ms <= 1000; ms += 10) {
    ambidex_msgs_Clock c{};
    c.sim_time = msgs::ToTime(std::chrono::milliseconds(ms));
    clock.Publish(c);
    ASSERT_TRUE(runtime_.Spin(20s, [&] { return probe.Now() == std::chrono::milliseconds(ms); }))
        << "sim time " << ms << " ms";
  }
  // Activation at sim time 0 -> ticks at 100, 200, ..., 1000 ms (the last one may still be
  // running when Now() reads 1000 ms).
  EXPECT_TRUE(runtime_.Spin(20s, [&] { return ticks >= 10; })) << ticks;
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(ticks, 10);
}

TEST_F(Executor, AsyncJobIsCancelledAndDonePostedBack) {
  Probe& probe = Add(std::make_unique<Probe>(Options("planner", &runtime_)));
  ASSERT_TRUE(probe.Configure());
  ASSERT_TRUE(probe.Activate());
  std::atomic<bool> started{false};
  std::atomic<bool> done_called{false};
  std::atomic<bool> saw_cancel{false};
  std::thread::id done_thread;
  auto job = probe.RunAsync(
      [&](const component::CancelToken& token) {
        started = true;
        while (!token.cancelled())
          std::this_thread::yield();
        saw_cancel = true;
      },
      [&](std::exception_ptr error) {
        EXPECT_EQ(error, nullptr);
        done_thread = std::this_thread::get_id();
        done_called = true;
      });
  ASSERT_TRUE(runtime_.Spin(5s, [&] { return started.load(); }));
  EXPECT_FALSE(job->done());
  const auto t0 = std::chrono::steady_clock::now();
  job->Cancel();
  job->Wait();
  // The job spins until cancelled: a bound that only a job ignoring the cancel exceeds (no
  // speed is measured; a loaded machine may take long to schedule it).
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s);
  EXPECT_TRUE(saw_cancel);
  EXPECT_TRUE(job->cancelled());
  EXPECT_TRUE(runtime_.Spin(5s, [&] { return done_called.load(); }));
  EXPECT_NE(done_thread, std::this_thread::get_id());  // ran on the executor
}

TEST_F(Executor, AsyncJobExceptionWithoutDoneEntersError) {
  Probe& probe = Add(std::make_unique<Probe>(Options("planner", &runtime_)));
  ASSERT_TRUE(probe.Configure());
  ASSERT_TRUE(probe.Activate());
  probe.RunAsync([](const component::CancelToken&) { throw std::runtime_error("no plan"); });
  EXPECT_TRUE(runtime_.Spin(5s, [&] { return probe.state() == State::kError; }));
  EXPECT_NE(probe.error_message().find("no plan"), std::string::npos);
}

TEST_F(Executor, CallbacksOfOneComponentNeverOverlap) {
  auto p = std::make_unique<Probe>(Options("busy", &runtime_));
  std::atomic<int> inside{0};
  std::atomic<int> overlaps{0};
  std::atomic<int> calls{0};
  auto body = [&] {
    if (inside.fetch_add(1) != 0) ++overlaps;
    std::this_thread::sleep_for(100us);
    inside.fetch_sub(1);
    ++calls;
  };
  p->DeclarePeriodic(1ms, body);
  p->DeclarePeriodic(1ms, body);
  p->DeclareInputPort<ambidex_msgs_Counter>("in", "busy_in", Qos::Reliable(100),
                                            [&](const ambidex_msgs_Counter&) { body(); });
  Probe& probe = Add(std::move(p));
  ASSERT_TRUE(probe.Configure());
  ASSERT_TRUE(probe.Activate());
  transport::Publisher<ambidex_msgs_Counter> pub(runtime_.participant(), "busy_in",
                                                 Qos::Reliable(100));
  ASSERT_TRUE(pub.WaitForReaders(1, 5s));
  std::thread poster([&] {
    for (int i = 0; i < 50; ++i) {
      probe.Post(body);
      ambidex_msgs_Counter c{};
      pub.Publish(c);
      std::this_thread::sleep_for(500us);
    }
  });
  poster.join();
  EXPECT_TRUE(runtime_.Spin(5s, [&] { return calls >= 150; }));
  EXPECT_EQ(overlaps, 0);
  // The executor thread keeps dispatching after Spin() returns: stop the callbacks before the
  // locals they capture go out of scope.
  runtime_.ShutdownAll();
}

// A runtime without an executor thread: callbacks run only inside SpinOnce()/Spin() on the
// calling thread, and a pipeline of two components in the process completes there.
TEST(CallerDrivenRuntime, PipelineRunsOnlyInsideSpinOnceOnTheCallingThread) {
  auto lease = transport::DomainLease::Acquire();
  Runtime runtime({.domain_id = lease.id(), .status_topic = "", .executor_thread = false});
  std::vector<std::thread::id> threads;
  std::vector<std::uint64_t> received;
  auto echo = std::make_unique<Probe>(Options("echo", &runtime));
  component::OutputPort<ambidex_msgs_Counter> out =
      echo->DeclareOutputPort<ambidex_msgs_Counter>("out", "caller_out", Qos::Reliable(100));
  echo->DeclareInputPort<ambidex_msgs_Counter>("in", "caller_in", Qos::Reliable(100),
                                               [&](const ambidex_msgs_Counter& m) {
                                                 threads.push_back(std::this_thread::get_id());
                                                 ambidex_msgs_Counter twice = m;
                                                 twice.seq = 2 * m.seq;
                                                 out.Publish(twice);
                                               });
  auto sink = std::make_unique<Probe>(Options("sink", &runtime));
  sink->DeclareInputPort<ambidex_msgs_Counter>("in", "caller_out", Qos::Reliable(100),
                                               [&](const ambidex_msgs_Counter& m) {
                                                 threads.push_back(std::this_thread::get_id());
                                                 received.push_back(m.seq);
                                               });
  runtime.AddComponent(std::move(echo));
  runtime.AddComponent(std::move(sink));
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(runtime.ActivateAll());
  transport::Publisher<ambidex_msgs_Counter> pub(runtime.participant(), "caller_in",
                                                 Qos::Reliable(100));
  ASSERT_TRUE(pub.WaitForReaders(1, 10s));
  for (std::uint64_t i = 1; i <= 5; ++i) {
    ambidex_msgs_Counter c{};
    c.seq = i;
    pub.Publish(c);
  }
  // No executor thread: nothing has been dispatched yet, however long that took.
  EXPECT_TRUE(threads.empty());
  std::size_t dispatched = 0;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (received.size() < 5 && std::chrono::steady_clock::now() < deadline)
    dispatched += runtime.SpinOnce(1s);
  EXPECT_EQ(received, (std::vector<std::uint64_t>{2, 4, 6, 8, 10}));
  EXPECT_EQ(dispatched, 10u);  // five at the echo, five at the sink
  ASSERT_EQ(threads.size(), 10u);
  for (const auto& id : threads)
    EXPECT_EQ(id, std::this_thread::get_id());
  runtime.ShutdownAll();
}

TEST(CallerDrivenRuntime, SpinRunsPeriodicAndPostedCallbacksAndSpinOnceNeedsNoThread) {
  auto lease = transport::DomainLease::Acquire();
  Runtime runtime({.domain_id = lease.id(), .status_topic = "", .executor_thread = false});
  auto p = std::make_unique<Probe>(Options("ticker", &runtime));
  int ticks = 0;
  int posted = 0;
  p->DeclarePeriodic(1ms, [&] { ++ticks; });
  Probe& probe = static_cast<Probe&>(runtime.AddComponent(std::move(p)));
  ASSERT_TRUE(probe.Configure());
  ASSERT_TRUE(probe.Activate());
  probe.Post([&] { ++posted; });
  EXPECT_EQ(posted, 0);
  EXPECT_TRUE(runtime.Spin(20s, [&] { return ticks >= 5 && posted == 1; }));
  EXPECT_EQ(posted, 1);
  runtime.ShutdownAll();
  const int after = ticks;
  runtime.SpinOnce(0ms);  // inactive: no more ticks
  EXPECT_EQ(ticks, after);

  Runtime threaded({.domain_id = lease.id(), .status_topic = ""});
  EXPECT_THROW(threaded.SpinOnce(0ms), Error);
}

Runtime* g_runtime = nullptr;
void OnSignal(int) {
  g_runtime->RequestStop();
}

TEST_F(Executor, RequestStopFromSignalHandlerEndsSpin) {
  g_runtime = &runtime_;
  auto previous = std::signal(SIGUSR1, OnSignal);
  std::thread raiser([] {
    std::this_thread::sleep_for(20ms);
    std::raise(SIGUSR1);
  });
  const auto t0 = std::chrono::steady_clock::now();
  runtime_.Spin();
  raiser.join();
  std::signal(SIGUSR1, previous);
  EXPECT_TRUE(runtime_.stop_requested());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 30s);  // Spin() ended by the stop, not a hang
  EXPECT_FALSE(runtime_.Spin(10ms));                      // returns at once while stop is requested
  runtime_.ResetStop();
  EXPECT_FALSE(runtime_.stop_requested());
}

TEST(DomainLease, ConcurrentLeasesGetDistinctIdsAndFreeOnRelease) {
  auto a = transport::DomainLease::Acquire();
  auto b = transport::DomainLease::Acquire();
  EXPECT_NE(a.id(), b.id());
  EXPECT_GE(a.id(), 1u);
  EXPECT_LE(b.id(), 230u);
  // Release and re-take an id from the top of the range: other test processes running at the
  // same time take the first free id from 1 up, so one of them could take a low id in the moment
  // it is free (a lease restricted to it would then fail for a reason that is not this test's).
  auto high = transport::DomainLease::Acquire(200, 230);
  const auto id = high.id();
  { transport::DomainLease moved(std::move(high)); }
  // The released id is free again: a lease restricted to exactly that id succeeds.
  auto c = transport::DomainLease::Acquire(id, id);
  EXPECT_EQ(c.id(), id);
  EXPECT_THROW(transport::DomainLease::Acquire(id, id), TransportError);
}

TEST(TransportErrors, BadTopicNameAndDomainAreReportedWithCycloneText) {
  auto lease = transport::DomainLease::Acquire();
  transport::Participant participant(lease.id());
  try {
    transport::Publisher<ambidex_msgs_Counter> bad(participant, "has space", Qos{});
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("'has space'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Bad Parameter"), std::string::npos) << e.what();
  }
  EXPECT_THROW(transport::Participant(231), TransportError);
}

}  // namespace
}  // namespace ambidex::test
