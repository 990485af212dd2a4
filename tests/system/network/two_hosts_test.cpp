// The grasp graph over two hosts: Linux network namespaces joined by a veth pair
// (tests/dds/two_hosts.sh), Cyclone on their interfaces (tests/dds/two_hosts.xml). The robot side
// (simulation, perception) runs on host a, the planning and control side and this test on host
// b, each graph process as `ambidex run GRAPH --process NAME`. The grasp completes across the
// link; and a link cut for 2 s mid-approach stops the arm through the simulation's watchdog,
// after which the task fails with a named cause or recovers. Needs root; skips without it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "tests/support/run_tool.hpp"

namespace ambidex::testing {
namespace {

using namespace std::chrono_literals;
using component::Qos;

const std::string kScript = AMBIDEX_SOURCE_DIR "/tests/dds/two_hosts.sh";
const std::string kGraph = AMBIDEX_SOURCE_DIR "/scenes/grasp_demo.yaml";
const std::string kKitchen = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";

// Both hosts for the lifetime of the object; this thread (and so every participant it creates,
// and every child it starts) is on host b.
class TwoHosts {
 public:
  TwoHosts() : id_(std::to_string(::getpid())) {
    const test_support::ToolResult up = Script("up");
    if (up.exit_code != 0) {
      error_ = "cannot make two network namespaces (needs root and CAP_NET_ADMIN): " + up.out;
      return;
    }
    const std::string b = "/run/netns/" + Namespace('b');
    const int fd = ::open(b.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::setns(fd, CLONE_NEWNET) != 0) error_ = "cannot enter " + b;
    if (fd >= 0) ::close(fd);
  }
  ~TwoHosts() { Script("down"); }
  TwoHosts(const TwoHosts&) = delete;
  TwoHosts& operator=(const TwoHosts&) = delete;

  const std::string& error() const { return error_; }
  std::string Namespace(char host) const { return "ambidex-" + id_ + "-" + host; }
  /// Brings host a's end of the link up or down.
  bool Link(bool up) { return Script("link", up ? " up" : " down").exit_code == 0; }

 private:
  test_support::ToolResult Script(const std::string& command, const std::string& rest = "") const {
    return test_support::RunShell("bash " + kScript + " " + command + " " + id_ + rest + " 2>&1");
  }
  std::string id_;
  std::string error_;
};

// The grasp graph's four processes, the robot side on host a, the rest on host b.
struct Graph {
  Process* simulation = nullptr;
  std::vector<Process*> all;

  std::string Logs() const {
    std::string out;
    for (const Process* p : all)
      out += "--- " + p->name() + "\n" + p->Output();
    return out;
  }
};

Graph StartTheGraph(SystemTest& st, const TwoHosts& hosts) {
  Graph graph;
  const std::vector<std::pair<std::string, char>> placement = {
      {"simulation", 'a'}, {"perception", 'a'}, {"planning", 'b'}, {"control", 'b'}};
  for (const auto& [process, host] : placement) {
    Process& p = st.Start(
        process, {"ip", "netns", "exec", hosts.Namespace(host), AMBIDEX_BINARY_DIR "/bin/ambidex",
                  "run", kGraph, "--process", process, "--domain", std::to_string(st.domain_id()),
                  "--arg", "scene=" + kKitchen, "--arg", "realtime_factor=1.0"});
    graph.all.push_back(&p);
    if (process == "simulation") graph.simulation = &p;
  }
  return graph;
}

// The task's last state and message once it is final, or `also`, or at the timeout.
struct TaskState {
  bool reached = false;
  std::string state, message;
};

TaskState WaitForTask(TopicProbe<ambidex_msgs_ComponentStatus>& status,
                      std::chrono::nanoseconds timeout, const std::string& also = "") {
  TaskState s;
  s.reached = status.WaitFor(timeout, [&](const ambidex_msgs_ComponentStatus& m) {
    s.state = msgs::View(m.state);
    s.message = msgs::View(m.message);
    return s.state == "succeeded" || s.state == "failed" || s.state == also;
  });
  return s;
}

class TwoHostsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hosts_.error().empty()) GTEST_SKIP() << hosts_.error();
    ::setenv("CYCLONEDDS_URI", "file://" AMBIDEX_SOURCE_DIR "/tests/dds/two_hosts.xml", 1);
  }
  TwoHosts hosts_;
};

TEST_F(TwoHostsTest, TheGraspCompletesAcrossTheLink) {
  SystemTest st;
  const Graph graph = StartTheGraph(st, hosts_);
  auto status = st.Subscribe<ambidex_msgs_ComponentStatus>("task/status", Qos::Latched(10));
  const TaskState end = WaitForTask(status, 120s);
  ASSERT_TRUE(end.reached) << end.state << " " << end.message << "\n" << graph.Logs();
  EXPECT_EQ(end.state, "succeeded") << end.message << "\n" << graph.Logs();
  EXPECT_TRUE(st.StopAll()) << graph.Logs();
}

TEST_F(TwoHostsTest, ALinkCutMidApproachStopsTheArmAndTheTaskEndsCleanly) {
  SystemTest st;
  const Graph graph = StartTheGraph(st, hosts_);
  auto status = st.Subscribe<ambidex_msgs_ComponentStatus>("task/status", Qos::Latched(10));
  const TaskState approach = WaitForTask(status, 120s, "approaching");
  ASSERT_EQ(approach.state, "approaching") << approach.message << "\n" << graph.Logs();
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(hosts_.Link(false));
  std::this_thread::sleep_for(2s);
  ASSERT_TRUE(hosts_.Link(true));
  const TaskState end = WaitForTask(status, 120s);
  ASSERT_TRUE(end.reached) << end.state << " " << end.message << "\n" << graph.Logs();
  if (end.state == "failed") {
    EXPECT_FALSE(end.message.empty()) << "a failure names its cause";
  }
  // The simulation on host a lost the commands mid-motion and its watchdog stopped the arm.
  const std::string sim = graph.simulation->Output();
  EXPECT_NE(sim.find("watchdog: no velocity command"), std::string::npos) << graph.Logs();
  std::smatch stop;
  ASSERT_TRUE(std::regex_search(sim, stop, std::regex("the joints stand still ([0-9.]+) s")))
      << graph.Logs();
  // watchdog_s (0.1 s) and braking from at most the velocity limit at max_acceleration.
  EXPECT_LT(std::stod(stop[1]), 1.0) << graph.Logs();
  std::cout << "task: " << end.state << " (" << end.message << "); the arm stood still " << stop[1]
            << " s after the last command\n";
  EXPECT_TRUE(st.StopAll()) << graph.Logs();
}

}  // namespace
}  // namespace ambidex::testing
