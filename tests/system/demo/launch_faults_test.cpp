// `ambidex launch` of the grasp graph with every process on `restart: on-failure`, and each of its
// four processes SIGKILLed in turn mid-approach. launch restarts the killed process; when the
// controller dies, the simulation's watchdog brings the moving arm to rest (its stop time is
// logged and bounded here); the task then ends: it succeeds, re-perceiving and re-planning from
// where the arm stopped, or fails naming its cause. No process outlives the launcher's stop.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/testing/system_test.hpp"

namespace ambidex::testing {
namespace {

using namespace std::chrono_literals;
using component::Qos;

const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";

// The pids of live processes whose command line contains every one of `needles`.
std::vector<pid_t> ProcessesWith(const std::vector<std::string>& needles) {
  std::vector<pid_t> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : cmdline)
      if (c == '\0') c = ' ';
    bool all = !cmdline.empty();
    for (const std::string& n : needles)
      all = all && cmdline.find(n) != std::string::npos;
    if (all) out.push_back(std::stoi(name));
  }
  return out;
}

class LaunchFaults : public ::testing::TestWithParam<const char*> {};

TEST_P(LaunchFaults, AProcessKilledMidApproachIsRestartedAndTheTaskEndsCleanly) {
  const std::string victim = GetParam();
  SystemTest st;
  Process& launch =
      st.Launch("scenes/grasp_demo.yaml", {"--arg", "scene=" + kKitchen, "--arg",
                                           "realtime_factor=1.0", "--arg", "restart=on-failure"});
  auto status = st.Subscribe<ambidex_msgs_ComponentStatus>("task/status", Qos::Latched(10));
  std::string state, message;
  const auto track = [&](const std::string& until) {
    return [&, until](const ambidex_msgs_ComponentStatus& m) {
      state = msgs::View(m.state);
      message = msgs::View(m.message);
      return state == until || state == "succeeded" || state == "failed";
    };
  };
  ASSERT_TRUE(status.WaitFor(120s, track("approaching"))) << launch.Output();
  ASSERT_EQ(state, "approaching") << message << "\n" << launch.Output();
  std::this_thread::sleep_for(300ms);
  const std::vector<pid_t> before = launch.ChildrenMatching("--process " + victim);
  ASSERT_EQ(before.size(), 1u) << launch.Output();
  ASSERT_EQ(::kill(before[0], SIGKILL), 0);

  // launch restarts it.
  std::vector<pid_t> after;
  for (int i = 0; i < 600 && (after.empty() || after[0] == before[0]); ++i) {
    std::this_thread::sleep_for(50ms);
    after = launch.ChildrenMatching("--process " + victim);
  }
  ASSERT_EQ(after.size(), 1u) << launch.Output();
  EXPECT_NE(after[0], before[0]);
  EXPECT_NE(
      launch.Output().find("launch: process '" + victim + "' was killed by signal 9; restarting"),
      std::string::npos)
      << launch.Output();

  // The task ends, either way with a named outcome.
  ASSERT_TRUE(status.WaitFor(180s, track("succeeded"))) << state << "\n" << launch.Output();
  if (state == "failed") {
    EXPECT_FALSE(message.empty()) << launch.Output();
  }
  if (victim == "control") {
    // The controller died while the arm moved: the simulation's watchdog stopped it.
    std::smatch stop;
    const std::string out = launch.Output();
    ASSERT_TRUE(std::regex_search(out, stop, std::regex("the joints stand still ([0-9.]+) s")))
        << out;
    EXPECT_LT(std::stod(stop[1]), 1.0) << out;
    std::cout << "control killed: the arm stood still " << stop[1] << " s after the last command\n";
  }
  std::cout << victim << " killed: the task " << state << " (" << message << ")\n";

  EXPECT_TRUE(st.StopAll()) << launch.Output();
  const std::string domain = "--domain " + std::to_string(st.domain_id());
  EXPECT_TRUE(ProcessesWith({"grasp_demo.yaml", domain}).empty())
      << "a process outlived the launcher";
}

INSTANTIATE_TEST_SUITE_P(EachProcess, LaunchFaults,
                         ::testing::Values("simulation", "perception", "planning", "control"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace ambidex::testing
