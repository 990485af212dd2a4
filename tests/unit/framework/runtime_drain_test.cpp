// Topic-aware draining in the executor and the reader's reused sample buffers: a component
// with two inputs gets only the callback of the input that was written, no message of a burst
// on both is lost, order per topic is kept, more topics than the write log holds still arrive,
// and samples with strings and sequences are delivered intact through reused buffers.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "framework/runtime/transport/write_log.hpp"
#include "tests/unit/framework/probe_component.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;
using component::OutputPort;
using component::Qos;
using component::Runtime;

ambidex_msgs_Counter Count(std::uint64_t seq) {
  ambidex_msgs_Counter c{};
  c.seq = seq;
  return c;
}

// Spins a caller-driven runtime until `done()` or 20 s (a generous bound for a loaded machine;
// the assertions are on what arrived, never on how long it took).
template <class F>
void SpinUntil(Runtime& runtime, F&& done) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (!done() && std::chrono::steady_clock::now() < deadline)
    runtime.SpinOnce(100ms);
}

TEST(WriteLog, RecordsEachTopicOnceInOrderAndOverflowsBeyondItsCapacity) {
  transport::ClearWrittenTopics();
  transport::NoteWrite(7);
  transport::NoteWrite(3);
  transport::NoteWrite(7);
  transport::WrittenTopics log;
  transport::TakeWrittenTopics(log);
  ASSERT_EQ(log.count, 2u);
  EXPECT_EQ(log.ids[0], 7u);
  EXPECT_EQ(log.ids[1], 3u);
  EXPECT_FALSE(log.overflow);
  transport::TakeWrittenTopics(log);  // taking cleared it
  EXPECT_TRUE(log.empty());

  for (std::uint32_t id = 0; id < transport::WrittenTopics::kMax + 1; ++id)
    transport::NoteWrite(id);
  transport::TakeWrittenTopics(log);
  EXPECT_TRUE(log.overflow);
  EXPECT_EQ(log.count, transport::WrittenTopics::kMax);

  // Per thread: another thread's writes are not in this thread's log.
  std::thread([] { transport::NoteWrite(42); }).join();
  transport::TakeWrittenTopics(log);
  EXPECT_TRUE(log.empty());
}

TEST(WriteLog, TopicIdsAreStablePerNameAndSharedByReadersAndWriters) {
  const std::uint32_t a = transport::TopicId("drain_id_a");
  const std::uint32_t b = transport::TopicId("drain_id_b");
  EXPECT_NE(a, b);
  EXPECT_EQ(transport::TopicId("drain_id_a"), a);
  auto lease = transport::DomainLease::Acquire();
  transport::Participant participant(lease.id());
  transport::Publisher<ambidex_msgs_Counter> pub(participant, "drain_id_a", Qos::Reliable(1));
  transport::Subscriber<ambidex_msgs_Counter> sub(participant, "drain_id_a", Qos::Reliable(1));
  EXPECT_EQ(pub.topic_id(), a);
  EXPECT_EQ(sub.topic_id(), a);
  transport::ClearWrittenTopics();
  pub.Publish(Count(1));
  transport::WrittenTopics log;
  transport::TakeWrittenTopics(log);
  ASSERT_EQ(log.count, 1u);
  EXPECT_EQ(log.ids[0], a);
}

// relay (in: drain_in) -> drain_a -> target.a; target.b (drain_b) is never written; eight idle
// components with three inputs each stand for the rest of a process. Each hop is one take:
// no reader that was not written is taken from (the previous drain took from all 27).
TEST(TopicAwareDrain, OnlyTheWrittenInputsCallbackRunsAndNoIdleReaderIsTaken) {
  auto lease = transport::DomainLease::Acquire();
  Runtime runtime({.domain_id = lease.id(), .status_topic = "", .executor_thread = false});
  auto relay = std::make_unique<Probe>(Options("relay", &runtime));
  OutputPort<ambidex_msgs_Counter> to_a =
      relay->DeclareOutputPort<ambidex_msgs_Counter>("out", "drain_a", Qos::Reliable(100));
  relay->DeclareInputPort<ambidex_msgs_Counter>(
      "in", "drain_in", Qos::Reliable(100),
      [&](const ambidex_msgs_Counter& m) { to_a.Publish(Count(m.seq * 10)); });
  std::vector<std::uint64_t> got_a;
  int got_b = 0;
  auto target = std::make_unique<Probe>(Options("target", &runtime));
  target->DeclareInputPort<ambidex_msgs_Counter>(
      "a", "drain_a", Qos::Reliable(100),
      [&](const ambidex_msgs_Counter& m) { got_a.push_back(m.seq); });
  target->DeclareInputPort<ambidex_msgs_Counter>("b", "drain_b", Qos::Reliable(100),
                                                 [&](const ambidex_msgs_Counter&) { ++got_b; });
  runtime.AddComponent(std::move(relay));
  runtime.AddComponent(std::move(target));
  int idle_calls = 0;
  for (int i = 0; i < 8; ++i) {
    auto idle = std::make_unique<Probe>(Options("idle" + std::to_string(i), &runtime));
    for (int k = 0; k < 3; ++k) {
      idle->DeclareInputPort<ambidex_msgs_Counter>(
          "in" + std::to_string(k), "drain_idle_" + std::to_string(i) + "_" + std::to_string(k),
          Qos::Reliable(10), [&](const ambidex_msgs_Counter&) { ++idle_calls; });
    }
    runtime.AddComponent(std::move(idle));
  }
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(runtime.ActivateAll());
  transport::Publisher<ambidex_msgs_Counter> pub(runtime.participant(), "drain_in",
                                                 Qos::Reliable(100));
  ASSERT_TRUE(pub.WaitForReaders(1, 10s));
  constexpr std::uint64_t kCount = 30;
  const component::ExecutorStats before = runtime.executor_stats();
  for (std::uint64_t i = 1; i <= kCount; ++i)
    pub.Publish(Count(i));
  SpinUntil(runtime, [&] { return got_a.size() >= kCount; });
  const component::ExecutorStats after = runtime.executor_stats();
  ASSERT_EQ(got_a.size(), kCount);
  for (std::uint64_t i = 1; i <= kCount; ++i)
    EXPECT_EQ(got_a[i - 1], 10 * i);
  EXPECT_EQ(got_b, 0);
  EXPECT_EQ(idle_calls, 0);
  EXPECT_EQ(after.messages - before.messages, 2 * kCount);
  EXPECT_EQ(after.empty_takes, before.empty_takes);
  runtime.ShutdownAll();
}

// A component that writes a burst interleaved on two topics, read by one component with two
// inputs: every message arrives once, in order per topic, and the two callbacks never overlap.
void BurstOnBothInputs(bool executor_thread) {
  auto lease = transport::DomainLease::Acquire();
  Runtime runtime(
      {.domain_id = lease.id(), .status_topic = "", .executor_thread = executor_thread});
  constexpr std::uint64_t kBurst = 200;
  const Qos qos = Qos::Reliable(static_cast<int>(kBurst));
  auto source = std::make_unique<Probe>(Options("source", &runtime));
  OutputPort<ambidex_msgs_Counter> out_a =
      source->DeclareOutputPort<ambidex_msgs_Counter>("a", "burst_a", qos);
  OutputPort<ambidex_msgs_Counter> out_b =
      source->DeclareOutputPort<ambidex_msgs_Counter>("b", "burst_b", qos);
  source->DeclareInputPort<ambidex_msgs_Counter>("go", "burst_go", Qos::Reliable(10),
                                                 [&](const ambidex_msgs_Counter&) {
                                                   for (std::uint64_t i = 1; i <= kBurst; ++i) {
                                                     out_a.Publish(Count(i));
                                                     out_b.Publish(Count(1000 + i));
                                                   }
                                                 });
  std::vector<std::uint64_t> got_a, got_b;
  std::atomic<int> inside{0};
  std::atomic<bool> overlapped{false};
  std::atomic<std::size_t> total{0};
  const auto guarded = [&](std::vector<std::uint64_t>& into) {
    return [&](const ambidex_msgs_Counter& m) {
      if (inside.fetch_add(1) != 0) overlapped = true;
      into.push_back(m.seq);
      inside.fetch_sub(1);
      total.fetch_add(1);
    };
  };
  auto sink = std::make_unique<Probe>(Options("sink", &runtime));
  sink->DeclareInputPort<ambidex_msgs_Counter>("a", "burst_a", qos, guarded(got_a));
  sink->DeclareInputPort<ambidex_msgs_Counter>("b", "burst_b", qos, guarded(got_b));
  runtime.AddComponent(std::move(source));
  runtime.AddComponent(std::move(sink));
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(runtime.ActivateAll());
  transport::Publisher<ambidex_msgs_Counter> go(runtime.participant(), "burst_go",
                                                Qos::Reliable(10));
  ASSERT_TRUE(go.WaitForReaders(1, 10s));
  go.Publish(Count(1));
  const auto done = [&] { return total.load() >= 2 * kBurst; };
  if (executor_thread) {
    runtime.Spin(20s, done);
  } else {
    SpinUntil(runtime, done);
  }
  runtime.DeactivateAll();  // no callback runs after this: the vectors are ours to read
  ASSERT_EQ(got_a.size(), kBurst);
  ASSERT_EQ(got_b.size(), kBurst);
  for (std::uint64_t i = 1; i <= kBurst; ++i) {
    EXPECT_EQ(got_a[i - 1], i);
    EXPECT_EQ(got_b[i - 1], 1000 + i);
  }
  EXPECT_FALSE(overlapped.load());
  runtime.ShutdownAll();
}

TEST(TopicAwareDrain, BurstOnBothInputsLosesNothingAndKeepsOrderPerTopicCallerDriven) {
  BurstOnBothInputs(false);
}

TEST(TopicAwareDrain, BurstOnBothInputsLosesNothingAndKeepsOrderPerTopicExecutorThread) {
  BurstOnBothInputs(true);
}

// One callback writes more distinct topics than the write log holds: the executor falls back to
// a pass over every reader, and every sink gets its message exactly once.
TEST(TopicAwareDrain, MoreWrittenTopicsThanTheLogHoldsStillReachEveryReader) {
  auto lease = transport::DomainLease::Acquire();
  Runtime runtime({.domain_id = lease.id(), .status_topic = "", .executor_thread = false});
  constexpr int kTopics = static_cast<int>(transport::WrittenTopics::kMax) + 4;
  auto fan = std::make_unique<Probe>(Options("fan", &runtime));
  std::vector<OutputPort<ambidex_msgs_Counter>> outs;
  for (int i = 0; i < kTopics; ++i) {
    outs.push_back(fan->DeclareOutputPort<ambidex_msgs_Counter>(
        "out" + std::to_string(i), "fan_" + std::to_string(i), Qos::Reliable(10)));
  }
  fan->DeclareInputPort<ambidex_msgs_Counter>(
      "go", "fan_go", Qos::Reliable(10), [&](const ambidex_msgs_Counter& m) {
        for (int i = 0; i < kTopics; ++i)
          outs[static_cast<std::size_t>(i)].Publish(Count(m.seq * 100 + i));
      });
  runtime.AddComponent(std::move(fan));
  std::vector<std::vector<std::uint64_t>> got(kTopics);
  for (int i = 0; i < kTopics; ++i) {
    auto sink = std::make_unique<Probe>(Options("sink" + std::to_string(i), &runtime));
    sink->DeclareInputPort<ambidex_msgs_Counter>(
        "in", "fan_" + std::to_string(i), Qos::Reliable(10),
        [&got, i](const ambidex_msgs_Counter& m) {
          got[static_cast<std::size_t>(i)].push_back(m.seq);
        });
    runtime.AddComponent(std::move(sink));
  }
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(runtime.ActivateAll());
  transport::Publisher<ambidex_msgs_Counter> go(runtime.participant(), "fan_go", Qos::Reliable(10));
  ASSERT_TRUE(go.WaitForReaders(1, 10s));
  go.Publish(Count(1));
  go.Publish(Count(2));
  const auto all = [&] {
    for (const auto& g : got)
      if (g.size() < 2) return false;
    return true;
  };
  SpinUntil(runtime, all);
  for (int i = 0; i < kTopics; ++i) {
    EXPECT_EQ(got[static_cast<std::size_t>(i)],
              (std::vector<std::uint64_t>{static_cast<std::uint64_t>(100 + i),
                                          static_cast<std::uint64_t>(200 + i)}))
        << "topic fan_" << i;
  }
  runtime.ShutdownAll();
}

// Strings and sequences that grow and shrink from sample to sample come out intact from the
// reader's reused buffers, also across several takes, and a Take() nested in a Take() callback
// (which must not share those buffers) sees the following samples intact too.
TEST(ReaderBuffers, SamplesWithStringsAndSequencesSurviveBufferReuseAndNestedTakes) {
  auto lease = transport::DomainLease::Acquire();
  transport::Participant participant(lease.id());
  const Qos qos = Qos::Reliable(100);
  transport::Publisher<ambidex_msgs_JointState> pub(participant, "buffers_js", qos);
  transport::Subscriber<ambidex_msgs_JointState> sub(participant, "buffers_js", qos);
  ASSERT_TRUE(pub.WaitForReaders(1, 10s));
  const auto names_of = [](int n, int round) {
    std::vector<std::string> names;
    for (int k = 0; k < n; ++k)
      names.push_back(std::string(static_cast<std::size_t>(1 + (k * 7 + round) % 40),
                                  static_cast<char>('a' + k)) +
                      std::to_string(round));
    return names;
  };
  const auto sizes = std::vector<int>{5, 1, 9, 0, 3, 12, 2, 7};
  const auto publish = [&](int round) {
    const int n = sizes[static_cast<std::size_t>(round) % sizes.size()];
    msgs::Sample<ambidex_msgs_JointState> js;
    msgs::Assign(js->names, names_of(n, round));
    std::vector<double> q;
    for (int k = 0; k < n; ++k)
      q.push_back(round + 0.25 * k);
    msgs::Assign(js->position, q);
    pub.Publish(*js);
  };
  const auto check = [&](const ambidex_msgs_JointState& js, int round) {
    const int n = sizes[static_cast<std::size_t>(round) % sizes.size()];
    EXPECT_EQ(msgs::ToStrings(js.names), names_of(n, round)) << "round " << round;
    ASSERT_EQ(js.position._length, static_cast<std::uint32_t>(n)) << "round " << round;
    for (int k = 0; k < n; ++k)
      EXPECT_EQ(js.position._buffer[k], round + 0.25 * k);
  };
  // 40 samples: more than one take of 16, in three takes of different sizes.
  int round = 0;
  for (int i = 0; i < 40; ++i)
    publish(i);
  int taken = 0;
  for (const int max : {7, 16, 64})
    taken += sub.Take([&](const ambidex_msgs_JointState& js) { check(js, round++); }, max);
  EXPECT_EQ(taken, 40);

  for (int i = 40; i < 50; ++i)
    publish(i);
  int nested = 0;
  const int outer = sub.Take(
      [&](const ambidex_msgs_JointState& js) {
        check(js, round++);
        nested += sub.Take([&](const ambidex_msgs_JointState& inner) { check(inner, round++); });
        check(js, 40);  // the outer sample is untouched by the nested take
      },
      1);
  EXPECT_EQ(outer, 1);
  EXPECT_EQ(nested, 9);
  EXPECT_EQ(round, 50);
}

// Two threads taking from one reader at the same time (one of them then on Cyclone's loans):
// every sample is delivered exactly once, intact.
TEST(ReaderBuffers, ConcurrentTakesDeliverEverySampleOnceAndIntact) {
  auto lease = transport::DomainLease::Acquire();
  transport::Participant participant(lease.id());
  constexpr int kCount = 600;
  const Qos qos = Qos::Reliable(kCount);
  transport::Publisher<ambidex_msgs_JointState> pub(participant, "buffers_concurrent", qos);
  transport::Subscriber<ambidex_msgs_JointState> sub(participant, "buffers_concurrent", qos);
  ASSERT_TRUE(pub.WaitForReaders(1, 10s));
  for (int i = 0; i < kCount; ++i) {
    msgs::Sample<ambidex_msgs_JointState> js;
    msgs::Assign(js->names, std::vector<std::string>(static_cast<std::size_t>(1 + i % 5),
                                                     "joint" + std::to_string(i)));
    msgs::Assign(js->position, std::vector<double>(static_cast<std::size_t>(1 + i % 5), i));
    pub.Publish(*js);
  }
  std::vector<std::atomic<int>> seen(kCount);
  std::atomic<int> bad{0};
  std::atomic<int> total{0};
  const auto deadline = std::chrono::steady_clock::now() + 20s;  // a lost sample must not hang
  const auto consume = [&] {
    while (total.load() < kCount && std::chrono::steady_clock::now() < deadline) {
      total += sub.Take(
          [&](const ambidex_msgs_JointState& js) {
            if (js.position._length == 0) {
              ++bad;
              return;
            }
            const int i = static_cast<int>(js.position._buffer[0]);
            const auto n = static_cast<std::uint32_t>(1 + i % 5);
            bool ok = i >= 0 && i < kCount && js.position._length == n && js.names._length == n;
            for (std::uint32_t k = 0; ok && k < n; ++k)
              ok = js.position._buffer[k] == i &&
                   msgs::View(js.names._buffer[k]) == "joint" + std::to_string(i);
            if (!ok) {
              ++bad;
              return;
            }
            seen[static_cast<std::size_t>(i)].fetch_add(1);
          },
          7);
    }
  };
  std::thread other(consume);
  consume();
  other.join();
  EXPECT_EQ(total.load(), kCount);
  EXPECT_EQ(bad.load(), 0);
  for (int i = 0; i < kCount; ++i)
    EXPECT_EQ(seen[static_cast<std::size_t>(i)].load(), 1) << "sample " << i;
}

}  // namespace
}  // namespace ambidex::test
