// The worked example of docs/system-tests.md (the page quotes this file): a graph in two OS
// processes on a private DDS domain, discovery waits, a topic probe with a predicate and a
// timeout, exit codes, and a failing start-up that is checked by its exit code and log.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/testing/system_test.hpp"

namespace {

using namespace std::chrono_literals;
using ambidex::component::Qos;
using ambidex::testing::Process;
using ambidex::testing::SystemTest;

// Relative to the source tree (SystemTest::Run resolves it there).
constexpr const char* kGraph = "tests/system/guide/guide.yaml";

TEST(Guide, TalkerReachesListenerAndProbeWithoutLoss) {
  // Children inherit the test's environment: the Talker waits for two readers (the Listener and
  // the probe below) before its first message, so neither misses the start.
  ::setenv("GUIDE_READERS", "2", 1);
  ::setenv("GUIDE_TOPIC", "guide/counter", 1);

  SystemTest st;  // leases a free domain id; stops every process when it goes out of scope
  Process& listener = st.Run(kGraph, "listener");
  // Wait until the Listener's reader is discovered before starting the Talker.
  ASSERT_TRUE(st.WaitForEndpoints("guide/counter", 0, 1, 30s)) << listener.Output();

  auto probe = st.Subscribe<ambidex_msgs_Counter>("guide/counter", Qos::Reliable(100));
  Process& talker = st.Run(kGraph, "talker", {"--duration", "3", "--arg", "rate=200"});

  // Every sample reaches the probe, in order, up to the Talker's max_count.
  std::uint64_t expected = 1;
  EXPECT_TRUE(probe.WaitFor(20s, [&](const ambidex_msgs_Counter& c) {
    EXPECT_EQ(c.seq, expected);
    expected = c.seq + 1;
    return c.seq >= 100;
  })) << talker.Output();

  // `--duration 3` ends the Talker with exit code 0; the Listener stops on SIGTERM with 0 and
  // reports what it received.
  EXPECT_EQ(talker.Wait(20s), std::optional<int>(0)) << talker.Output();
  EXPECT_EQ(listener.Terminate(), 0) << listener.Output();
  EXPECT_NE(listener.Output().find("final: received 100, missing 0, last seq 100"),
            std::string::npos)
      << listener.Output();
}

TEST(Guide, OutOfRangeParameterIsBadInputWithFileLineColumn) {
  // A graph error is bad input: `ambidex run` exits 2 and names the place in the file
  // (here rate_hz = -1 through the argument, outside the Talker's declared range).
  SystemTest st;
  Process& run = st.Run(kGraph, "talker", {"--arg", "rate=-1"});
  EXPECT_EQ(run.Wait(20s), std::optional<int>(2)) << run.Output();
  EXPECT_NE(run.Output().find("guide.yaml:"), std::string::npos) << run.Output();
  EXPECT_NE(run.Output().find("rate_hz"), std::string::npos) << run.Output();
}

}  // namespace
