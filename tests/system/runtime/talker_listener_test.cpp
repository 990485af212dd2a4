// Talker and Listener as separate OS processes (`ambidex run --process`), and `ambidex launch`
// restarting a killed Talker; written with the system-test library.
#include <gtest/gtest.h>
#include <signal.h>

#include <signal.h>
#include <algorithm>
#include <cstdint>
#include <string>
#include <thread>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/testing/system_test.hpp"

namespace ambidex::testing {
namespace {

using namespace std::chrono_literals;
using component::Qos;

constexpr const char* kGraph = "tests/system/runtime/talker_listener.yaml";

TEST(RuntimeSystem, TwoProcessesLoseNoMessageAt1kHzFor5s) {
  SystemTest st;
  Process& listener = st.Run(kGraph, "listener");
  ASSERT_TRUE(st.WaitForEndpoints("counter", 0, 1, 30s)) << listener.Output();
  // The test watches the topic too. Its probe subscribes before the Talker starts, and the
  // Talker holds back its first message until both readers are matched: with one, the probe
  // could be the reader it waits for and the Listener match after the first samples (seen under
  // load: "gap: seq 3 after 0 (2 missing)").
  auto probe = st.Subscribe<ambidex_msgs_Counter>("counter", Qos::Reliable(1000));
  Process& talker = st.Run(kGraph, "talker", {"--arg", "readers=2"});
  std::uint64_t last = 0;
  EXPECT_TRUE(probe.WaitFor(60s,
                            [&](const ambidex_msgs_Counter& c) {
                              last = c.seq;
                              return c.seq >= 5000;
                            }))
      << "last seq " << last << "\n"
      << talker.Output();
  // The Listener reports its count every second; wait for the last sample to reach it however
  // long a loaded machine takes (no --duration: the Talker's wall-clock run time is not what is
  // tested), then both stop on SIGTERM with exit code 0 (a generous grace: a loaded machine may
  // take seconds to stop a process).
  for (int i = 0; i < 600 && listener.Output().find("received 5000 (") == std::string::npos; ++i)
    std::this_thread::sleep_for(100ms);
  EXPECT_EQ(talker.Terminate(20s), 0) << talker.Output();
  EXPECT_EQ(listener.Terminate(20s), 0) << listener.Output();
  const std::string out = listener.Output();
  EXPECT_NE(out.find("final: received 5000, missing 0, last seq 5000"), std::string::npos) << out;
}

TEST(RuntimeSystem, LaunchRestartsAKilledTalker) {
  SystemTest st;
  // The Talker waits for two readers (the Listener and this probe) before its first message, so
  // the probe sees every sample of each Talker incarnation.
  Process& launch = st.Launch(kGraph, {"--arg", "readers=2"});
  auto probe = st.Subscribe<ambidex_msgs_Counter>("counter", Qos::Reliable(1000));
  std::uint64_t max_seq = 0;
  ASSERT_TRUE(probe.WaitFor(30s, [&](const ambidex_msgs_Counter& c) {
    max_seq = std::max<std::uint64_t>(max_seq, c.seq);
    return c.seq >= 20;
  })) << launch.Output();
  std::vector<pid_t> talkers = launch.ChildrenMatching("--process talker");
  ASSERT_EQ(talkers.size(), 1u) << launch.Output();
  ASSERT_EQ(::kill(talkers[0], SIGKILL), 0);
  // A restarted Talker counts again from 1 (from its activation); the killed one was past 20.
  EXPECT_TRUE(probe.WaitFor(30s,
                            [&](const ambidex_msgs_Counter& c) {
                              if (c.seq < max_seq) return true;
                              max_seq = c.seq;
                              return false;
                            }))
      << "max seq " << max_seq << "\n"
      << launch.Output();
  std::vector<pid_t> restarted;
  for (int i = 0; i < 100 && restarted.empty(); ++i) {
    restarted = launch.ChildrenMatching("--process talker");
    if (restarted.empty()) std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(restarted.size(), 1u);
  EXPECT_NE(restarted[0], talkers[0]);
  EXPECT_EQ(launch.Terminate(10s), 0) << launch.Output();
}

}  // namespace
}  // namespace ambidex::testing
