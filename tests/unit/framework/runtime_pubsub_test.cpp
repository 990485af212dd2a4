// Publish/subscribe through the transport and through components, in one process, each test on
// its own DDS domain.
#include <gtest/gtest.h>

#include <thread>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "plugins/example/listener.hpp"
#include "plugins/example/talker.hpp"
#include "tests/unit/framework/probe_component.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;
using component::Qos;
using component::Runtime;
using component::State;
using transport::Participant;
using transport::Publisher;
using transport::Subscriber;

template <class F>
bool WaitFor(F&& condition, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

class DdsTest : public ::testing::Test {
 protected:
  transport::DomainLease lease_ = transport::DomainLease::Acquire();
};

TEST_F(DdsTest, TransportRoundTripKeepsStringsAndSequences) {
  Participant participant(lease_.id());
  Publisher<ambidex_msgs_JointState> pub(participant, "/robot/joint_state", Qos::Reliable());
  Subscriber<ambidex_msgs_JointState> sub(participant, "/robot/joint_state", Qos::Reliable());
  ASSERT_TRUE(pub.WaitForReaders(1, 5s));
  msgs::Sample<ambidex_msgs_JointState> msg;
  msgs::SetString(msg->header.frame_id, "base_link");
  msgs::Assign(msg->names, std::vector<std::string>{"elbow_left", "wrist_1_left"});
  msgs::Assign(msg->position, std::vector<double>{0.5, -1.25});
  msg->header.stamp = msgs::ToTime(1'500'000'001ns);
  pub.Publish(*msg);

  std::vector<std::string> names;
  std::vector<double> position;
  std::string frame;
  std::chrono::nanoseconds stamp{0};
  ASSERT_TRUE(WaitFor([&] {
    return sub.Take([&](const ambidex_msgs_JointState& s) {
      names = msgs::ToStrings(s.names);
      auto p = msgs::View(s.position);
      position.assign(p.begin(), p.end());
      frame = msgs::View(s.header.frame_id);
      stamp = msgs::FromTime(s.header.stamp);
    }) > 0;
  }));
  EXPECT_EQ(names, (std::vector<std::string>{"elbow_left", "wrist_1_left"}));
  EXPECT_EQ(position, (std::vector<double>{0.5, -1.25}));
  EXPECT_EQ(frame, "base_link");
  EXPECT_EQ(stamp, 1'500'000'001ns);
  EXPECT_EQ(msgs::View(msg->velocity).size(), 0u);
}

TEST_F(DdsTest, ReliableLosesNoneOfThousandMessages) {
  Participant participant(lease_.id());
  Publisher<ambidex_msgs_Counter> pub(participant, "counter", Qos::Reliable(1000));
  Subscriber<ambidex_msgs_Counter> sub(participant, "counter", Qos::Reliable(1000));
  ASSERT_TRUE(pub.WaitForReaders(1, 5s));
  std::vector<std::uint64_t> seen;
  for (std::uint64_t i = 1; i <= 1000; ++i) {
    ambidex_msgs_Counter c{};
    c.seq = i;
    pub.Publish(c);
    sub.Take([&](const ambidex_msgs_Counter& m) { seen.push_back(m.seq); });
  }
  ASSERT_TRUE(WaitFor([&] {
    sub.Take([&](const ambidex_msgs_Counter& m) { seen.push_back(m.seq); });
    return seen.size() >= 1000;
  }));
  ASSERT_EQ(seen.size(), 1000u);
  for (std::uint64_t i = 0; i < 1000; ++i)
    ASSERT_EQ(seen[i], i + 1);
}

TEST_F(DdsTest, TalkerToListenerThroughTheRuntimeLosesNothing) {
  Runtime runtime({.domain_id = lease_.id()});
  component::ComponentOptions to = Options("talker", &runtime);
  to.parameters = {{"rate_hz", 5000.0}, {"max_count", std::int64_t{1000}}};
  auto& listener = static_cast<example::Listener&>(
      runtime.AddComponent(std::make_unique<example::Listener>(Options("listener", &runtime))));
  auto& talker =
      static_cast<example::Talker&>(runtime.AddComponent(std::make_unique<example::Talker>(to)));
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(runtime.ActivateAll());
  EXPECT_TRUE(runtime.Spin(20s, [&] { return listener.received() >= 1000; }));
  std::this_thread::sleep_for(20ms);  // nothing beyond max_count arrives
  EXPECT_EQ(talker.published(), 1000u);
  EXPECT_EQ(listener.received(), 1000u);
  EXPECT_EQ(listener.missing(), 0u);
  EXPECT_EQ(listener.last_seq(), 1000u);
}

TEST_F(DdsTest, QosMismatchMeansNoDeliveryAtDdsLevel) {
  // A best-effort writer and a reliable reader do not match: DDS delivers nothing and says
  // nothing. This is why the graph validator rejects such a pair (CheckCompatible).
  Participant participant(lease_.id());
  const Qos writer_qos = Qos::BestEffort(10);
  const Qos reader_qos = Qos::Reliable(10);
  ASSERT_NE(component::CheckCompatible(writer_qos, reader_qos), "");
  Publisher<ambidex_msgs_Counter> pub(participant, "mismatch", writer_qos);
  Subscriber<ambidex_msgs_Counter> reliable_sub(participant, "mismatch", reader_qos);
  // Control: a best-effort reader on the same topic does receive.
  Subscriber<ambidex_msgs_Counter> best_effort_sub(participant, "mismatch", Qos::BestEffort(10));
  ASSERT_TRUE(pub.WaitForReaders(1, 5s));
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(pub.matched_readers(), 1u);
  EXPECT_EQ(reliable_sub.matched_writers(), 0u);
  int reliable = 0, best_effort = 0;
  for (int i = 0; i < 20; ++i) {
    ambidex_msgs_Counter c{};
    c.seq = static_cast<std::uint64_t>(i + 1);
    pub.Publish(c);
  }
  ASSERT_TRUE(WaitFor([&] {
    best_effort += best_effort_sub.Take([](const ambidex_msgs_Counter&) {});
    return best_effort > 0;
  }));
  std::this_thread::sleep_for(50ms);
  reliable += reliable_sub.Take([](const ambidex_msgs_Counter&) {});
  EXPECT_EQ(reliable, 0);
  EXPECT_GT(best_effort, 0);
}

TEST_F(DdsTest, TransientLocalDeliversToLateJoiner) {
  Participant participant(lease_.id());
  Publisher<ambidex_msgs_Counter> pub(participant, "latched", Qos::Latched(1));
  ambidex_msgs_Counter c{};
  c.seq = 42;
  pub.Publish(c);
  Subscriber<ambidex_msgs_Counter> late(participant, "latched", Qos::Latched(1));
  std::uint64_t got = 0;
  ASSERT_TRUE(WaitFor([&] {
    late.Take([&](const ambidex_msgs_Counter& m) { got = m.seq; });
    return got != 0;
  }));
  EXPECT_EQ(got, 42u);
}

// A component whose message callback throws on the 5th message.
class Faulty final : public Probe {
 public:
  explicit Faulty(const component::ComponentOptions& o) : Probe(o) {
    DeclareInputPort<ambidex_msgs_Counter>("in", "counter", Qos::Reliable(1000),
                                           [this](const ambidex_msgs_Counter& m) {
                                             if (m.seq == 5) throw std::runtime_error("bad seq 5");
                                             ++handled;
                                           });
  }
  std::atomic<int> handled{0};
};

TEST_F(DdsTest, ThrowingCallbackEntersErrorWhileOthersKeepReceiving) {
  Runtime runtime({.domain_id = lease_.id()});
  Subscriber<ambidex_msgs_ComponentStatus> status(runtime.participant(), "ambidex/component_status",
                                                  Qos::Latched(100));
  component::ComponentOptions to = Options("talker", &runtime);
  to.parameters = {{"rate_hz", 2000.0}, {"max_count", std::int64_t{500}}};
  auto& faulty = static_cast<Faulty&>(
      runtime.AddComponent(std::make_unique<Faulty>(Options("faulty", &runtime))));
  auto& listener = static_cast<example::Listener&>(
      runtime.AddComponent(std::make_unique<example::Listener>(Options("listener", &runtime))));
  runtime.AddComponent(std::make_unique<example::Talker>(to));
  ASSERT_TRUE(runtime.ConfigureAll());
  ASSERT_TRUE(runtime.ActivateAll());
  EXPECT_TRUE(runtime.Spin(20s, [&] { return listener.received() >= 500; }));
  EXPECT_EQ(listener.received(), 500u);
  EXPECT_EQ(listener.missing(), 0u);
  EXPECT_EQ(faulty.state(), State::kError);
  EXPECT_EQ(faulty.handled, 4);
  EXPECT_NE(faulty.error_message().find("bad seq 5"), std::string::npos);
  EXPECT_NE(faulty.error_message().find("port 'in'"), std::string::npos);
  // The error was published as a ComponentStatus naming the component.
  bool reported = false;
  ASSERT_TRUE(WaitFor([&] {
    status.Take([&](const ambidex_msgs_ComponentStatus& s) {
      if (msgs::View(s.name) == "faulty" && msgs::View(s.state) == "error" &&
          msgs::View(s.message).find("bad seq 5") != std::string_view::npos)
        reported = true;
    });
    return reported;
  }));
}

TEST_F(DdsTest, InactiveComponentKeepsSamplesUntilActivated) {
  Runtime runtime({.domain_id = lease_.id()});
  auto& listener = static_cast<example::Listener&>(
      runtime.AddComponent(std::make_unique<example::Listener>(Options("listener", &runtime))));
  ASSERT_TRUE(listener.Configure());
  // The Listener requests transient-local durability: the writer must offer it.
  Publisher<ambidex_msgs_Counter> pub(
      runtime.participant(), "counter",
      Qos{component::Reliability::kReliable, component::Durability::kTransientLocal, 1000});
  ASSERT_TRUE(pub.WaitForReaders(1, 5s));
  for (std::uint64_t i = 1; i <= 10; ++i) {
    ambidex_msgs_Counter c{};
    c.seq = i;
    pub.Publish(c);
  }
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(listener.received(), 0u);  // no callbacks while inactive
  ASSERT_TRUE(listener.Activate());
  EXPECT_TRUE(runtime.Spin(5s, [&] { return listener.received() >= 10; }));
  EXPECT_EQ(listener.received(), 10u);
  EXPECT_EQ(listener.missing(), 0u);
}

}  // namespace
}  // namespace ambidex::test
