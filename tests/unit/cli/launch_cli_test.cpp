// `ambidex launch`'s supervision as a script sees it: restarts wait a doubling delay and stop at
// max_restarts, an unclean stop (a child that had to be killed) is exit 1, --duration stops it
// cleanly, and killing launch itself leaves no child behind. Timings are asserted only from below
// (a restart never comes before its delay), so a slow machine cannot fail these tests.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "framework/runtime/testing/system_test.hpp"

namespace ambidex::test {
namespace {

using namespace std::chrono_literals;

const std::string kTool = AMBIDEX_BINARY_DIR "/bin/ambidex";
const std::string kTwoProcesses = AMBIDEX_SOURCE_DIR "/scenes/example_two_process.yaml";

// The launch log's own lines ("[12:00:01.250] [warn] launch: ..."), as seconds of the day.
struct LogLine {
  double t;
  std::string text;
};
std::vector<LogLine> LaunchLines(const std::string& output) {
  static const std::regex stamp(R"(^\[(\d\d):(\d\d):(\d\d\.\d\d\d)\] .*launch: .*)");
  std::vector<LogLine> lines;
  std::istringstream in(output);
  std::smatch m;
  for (std::string line; std::getline(in, line);) {
    if (!std::regex_match(line, m, stamp)) continue;
    double t = std::stoi(m[1]) * 3600.0 + std::stoi(m[2]) * 60.0 + std::stod(m[3]);
    if (!lines.empty() && t < lines.back().t) t += 86400.0;  // past midnight
    lines.push_back({t, line});
  }
  return lines;
}

// Waits until `text` occurs `count` times in the output of `p`.
bool WaitForOutput(testing::Process& p, const std::string& text, int count = 1) {
  for (int i = 0; i < 600; ++i) {
    const std::string out = p.Output();
    int found = 0;
    for (auto pos = out.find(text); pos != std::string::npos; pos = out.find(text, pos + 1))
      ++found;
    if (found >= count) return true;
    std::this_thread::sleep_for(50ms);
  }
  return false;
}

// True while `pid` exists and is not a zombie.
bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto paren = all.rfind(')');
  return paren != std::string::npos && paren + 2 < all.size() && all[paren + 2] != 'Z';
}

// The two-process example under `ambidex launch`, both processes active.
class LaunchedExample : public ::testing::Test {
 protected:
  void SetUp() override {
    launch_ = &st_.Launch(kTwoProcesses, {"--arg", "rate=50"});
    ASSERT_TRUE(WaitForOutput(*launch_, "] all components active", 2)) << launch_->Output();
  }
  testing::SystemTest st_;
  testing::Process* launch_ = nullptr;
};

TEST(LaunchCli, RestartsWaitADoublingDelayAndStopAtMaxRestartsWithExit1) {
  testing::SystemTest st;
  // A Cyclone configuration that does not exist makes every child fail at once (exit 1): the
  // talker (on-failure, max_restarts 3) is restarted three times, the listener (never) is not.
  testing::Process& launch =
      st.Start("launch", {kTool, "launch", kTwoProcesses},
               {{"CYCLONEDDS_URI", "file:///nonexistent/ambidex-launch-test.xml"}});
  ASSERT_EQ(launch.Wait(120s), std::optional<int>(1)) << launch.Output();
  const std::string out = launch.Output();
  EXPECT_EQ(out.find("restarting in 1.6 s (4 of 3)"), std::string::npos) << out;
  EXPECT_NE(out.find("process 'talker' exited with code 1 (gave up after 3 restarts)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("process 'listener' exited with code 1 (restart policy: never)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("[listener] error: "), std::string::npos) << out;

  // Restart k is announced with its delay, and the talker starts again no earlier than that.
  const std::vector<LogLine> lines = LaunchLines(out);
  std::size_t at = 0;
  const double delays[] = {0.2, 0.4, 0.8};
  for (int k = 1; k <= 3; ++k) {
    const std::string announced = fmt::format(
        "process 'talker' exited with code 1; restarting in {:.1f} s ({} of 3)", delays[k - 1], k);
    while (at < lines.size() && lines[at].text.find(announced) == std::string::npos)
      ++at;
    ASSERT_LT(at, lines.size()) << "no '" << announced << "' in order\n" << out;
    const double failed_at = lines[at].t;
    while (at < lines.size() &&
           lines[at].text.find("started process 'talker'") == std::string::npos)
      ++at;
    ASSERT_LT(at, lines.size()) << "restart " << k << " never started\n" << out;
    // The log's stamps are whole milliseconds.
    EXPECT_GE(lines[at].t - failed_at, delays[k - 1] - 0.002) << "restart " << k << "\n" << out;
  }
  EXPECT_NE(out.find("not every process ended cleanly: 'talker' exited with code 1, 'listener' "
                     "exited with code 1"),
            std::string::npos)
      << out;
}

TEST_F(LaunchedExample, AChildThatHadToBeKilledMakesTheStopUncleanWithExit1) {
  testing::Process& launch = *launch_;
  const std::vector<pid_t> talker = launch.ChildrenMatching("--process talker");
  ASSERT_EQ(talker.size(), 1u) << launch.Output();
  // A stopped process does not act on SIGTERM: launch must kill it after its 5 s grace.
  ASSERT_EQ(::kill(talker[0], SIGSTOP), 0);
  launch.Signal(SIGINT);
  EXPECT_EQ(launch.Wait(60s), std::optional<int>(1)) << launch.Output();
  const std::string out = launch.Output();
  EXPECT_NE(out.find("process 'talker' did not stop within 5 s; killing it"), std::string::npos)
      << out;
  EXPECT_NE(out.find("process 'listener' stopped (exited with code 0)"), std::string::npos) << out;
  EXPECT_NE(out.find("not every process ended cleanly: 'talker' was killed by signal 9"),
            std::string::npos)
      << out;
  EXPECT_FALSE(Alive(talker[0]));
}

TEST_F(LaunchedExample, ACleanStopIsExit0) {
  EXPECT_EQ(launch_->Terminate(60s), 0) << launch_->Output();
  EXPECT_EQ(launch_->Output().find("not every process ended cleanly"), std::string::npos)
      << launch_->Output();
}

TEST_F(LaunchedExample, KillingLaunchLeavesNoChildBehind) {
  testing::Process& launch = *launch_;
  const std::vector<pid_t> children = launch.ChildrenMatching("--process");
  ASSERT_EQ(children.size(), 2u) << launch.Output();
  launch.Signal(SIGKILL);
  ASSERT_TRUE(launch.Wait(30s).has_value());
  for (const pid_t child : children) {
    bool gone = false;
    for (int i = 0; i < 200 && !gone; ++i) {
      gone = !Alive(child);
      if (!gone) std::this_thread::sleep_for(50ms);
    }
    EXPECT_TRUE(gone) << "child " << child << " outlived launch";
  }
}

TEST(LaunchCli, DurationStopsEveryProcessCleanlyWithExit0) {
  testing::SystemTest st;
  testing::Process& launch = st.Launch(kTwoProcesses, {"--arg", "rate=50", "--duration", "2"});
  ASSERT_EQ(launch.Wait(60s), std::optional<int>(0)) << launch.Output();
  const std::string out = launch.Output();
  EXPECT_NE(out.find("launch: --duration 2 s has passed"), std::string::npos) << out;
  EXPECT_NE(out.find("process 'listener' stopped (exited with code 0)"), std::string::npos) << out;
  // Component log lines name their component.
  EXPECT_NE(out.find("[info] [listener] final: received"), std::string::npos) << out;
}

}  // namespace
}  // namespace ambidex::test
