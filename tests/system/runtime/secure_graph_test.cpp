// The talker/listener graph secured with DDS Security (`security: DIR`, made by `ambidex security
// init`), launched over two OS processes: the graph still delivers every message, and a
// participant without an identity, or with an identity of another CA, neither reads the graph's
// topics nor gets a message into them.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::testing {
namespace {

using namespace std::chrono_literals;
using component::Qos;
namespace fs = std::filesystem;

constexpr const char* kGraph = AMBIDEX_SOURCE_DIR "/tests/system/runtime/talker_listener.yaml";

// `ambidex security init DIR --graph kGraph` as a user runs it.
void InitSecurity(const fs::path& dir) {
  const test_support::ToolResult init =
      test_support::RunAmbidex(fmt::format("security init {} --graph {}", dir.string(), kGraph),
                               test_support::Stderr::kMerge);
  ASSERT_EQ(init.exit_code, 0) << init.out;
  EXPECT_NE(init.out.find("talker: publishes ambidex/component_status, counter"), std::string::npos)
      << init.out;
}

TEST(SecureGraph, DeliversEveryMessageAndOutsidersNeitherReadNorWrite) {
  const fs::path dir = test_support::TestTempDir() / "sec",
                 other = test_support::TestTempDir() / "other";
  InitSecurity(dir);
  InitSecurity(other);
  ASSERT_FALSE(HasFatalFailure());
  // The test watches with the whole graph's identity, which may read every topic.
  SystemTest st({.security = transport::SecurityFilesIn(dir, transport::kWholeGraphIdentity)});
  // The outsiders are `ambidex topic` processes, each reading or writing the graph's topic the
  // whole time: unauthenticated ones, and ones authenticated by another CA. (In one process they
  // could not be: Cyclone delivers between the participants of a process without the plugins.)
  const auto outside = [&](const std::string& name, std::vector<std::string> args,
                           const fs::path& security) -> Process& {
    std::vector<std::string> argv{AMBIDEX_BINARY_DIR "/bin/ambidex", "topic"};
    argv.insert(argv.end(), args.begin(), args.end());
    for (const char* a : {"--type", "ambidex::msgs::Counter", "--timeout", "100000"})
      argv.push_back(a);
    if (!security.empty()) {
      argv.push_back("--security");
      argv.push_back(security.string());
    }
    return st.Start(name, argv);
  };
  const std::vector<std::string> echo_args{"echo", "counter", "--json"};
  const std::vector<std::string> pub_args{"pub", "counter", "{seq: 1000000}", "--rate",
                                          "50",  "--count", "1000000"};
  Process& plain_echo = outside("plain-echo", echo_args, {});
  Process& plain_pub = outside("plain-pub", pub_args, {});
  Process& foreign_echo = outside("foreign-echo", echo_args, other);
  Process& foreign_pub = outside("foreign-pub", pub_args, other);
  // Each outsider pair talks before the graph starts (their publishers publish only to a matched
  // reader): they are live the whole time. On a loaded machine that takes a while.
  for (Process* echo : {&plain_echo, &foreign_echo}) {
    bool heard = false;
    for (int i = 0; i < 1200 && !heard; ++i) {
      heard = echo->Output().find("{\"seq\":1000000") != std::string::npos;
      if (!heard) std::this_thread::sleep_for(50ms);
    }
    ASSERT_TRUE(heard) << echo->name() << ":\n" << echo->Output();
  }

  // 200 messages at 100 Hz; the Talker waits for the Listener and the test's probe.
  auto probe = st.Subscribe<ambidex_msgs_Counter>("counter", Qos::Reliable(1000));
  Process& launch = st.Launch(kGraph, {"--arg", "security=" + dir.string(), "--arg", "rate=100",
                                       "--arg", "count=200", "--arg", "readers=2"});
  std::uint64_t last = 0;
  std::size_t foreign_seen = 0;
  const bool all = probe.WaitFor(120s, [&](const ambidex_msgs_Counter& c) {
    last = c.seq;
    foreign_seen += c.seq > 200;
    return c.seq >= 200;
  });
  ASSERT_TRUE(all) << "last seq " << last << "\n" << launch.Output();
  EXPECT_EQ(foreign_seen, 0u) << "the graph's topic carried an outsider's message";
  // No outsider saw any of the Talker's messages.
  for (Process* pub : {&plain_pub, &foreign_pub})
    EXPECT_TRUE(pub->Running()) << pub->Output();
  for (Process* echo : {&plain_echo, &foreign_echo}) {
    echo->Terminate(20s);
    const std::string out = echo->Output();
    for (std::size_t at = out.find("\"seq\":"); at != std::string::npos;
         at = out.find("\"seq\":", at + 1)) {
      EXPECT_EQ(out.compare(at, 13, "\"seq\":1000000"), 0)
          << echo->name() << " read the graph's topic:\n"
          << out.substr(at, 40);
    }
  }
  // The Listener saw exactly the Talker's 200 messages: no injected seq 1000000. It reports its
  // count every second; wait for the report however long a loaded machine takes.
  for (int i = 0; i < 600 && launch.Output().find("received 200 (") == std::string::npos; ++i)
    std::this_thread::sleep_for(100ms);
  EXPECT_EQ(launch.Terminate(60s), 0) << launch.Output();
  EXPECT_NE(launch.Output().find("final: received 200, missing 0, last seq 200"), std::string::npos)
      << launch.Output();
  EXPECT_NE(launch.Output().find("(DDS Security)"), std::string::npos) << launch.Output();
}

TEST(SecureGraph, AGraphWhoseDirectoryLacksAFileIsRefusedBeforeItRuns) {
  const fs::path dir = test_support::TestTempDir() / "sec";
  InitSecurity(dir);
  ASSERT_FALSE(HasFatalFailure());
  fs::remove(dir / "identities" / "listener.key.pem");
  SystemTest st;
  Process& run = st.Run(kGraph, "listener", {"--arg", "security=" + dir.string()});
  EXPECT_EQ(run.Wait(60s), 2) << run.Output();
  EXPECT_NE(run.Output().find("talker_listener.yaml:8:11: DDS Security: " +
                              (dir / "identities" / "listener.key.pem").string() +
                              " of identity 'listener' is missing"),
            std::string::npos)
      << run.Output();
}

}  // namespace
}  // namespace ambidex::testing
