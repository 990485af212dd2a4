#pragma once
/// @file
/// The Ambidex system-test library (the role of ROS 2's launch_testing), for tests that run a
/// graph in several OS processes. A SystemTest
///  - leases a private DDS domain id (parallel ctest runs never cross-talk) and passes it to every
///    child through AMBIDEX_DOMAIN_ID and `--domain`;
///  - starts `ambidex run GRAPH --process P`, `ambidex launch GRAPH`, or any command;
///  - waits until the endpoints of a topic are discovered (Discovery), subscribes to topics and
///    waits for messages that satisfy a predicate, with timeouts;
///  - checks exit codes, and always stops its processes (SIGTERM, then SIGKILL) when destroyed,
///    even when an assertion failed; children also die with the test process (PDEATHSIG).
///
/// Example (GoogleTest):
/// @code
///   ambidex::testing::SystemTest st;
///   auto& listener = st.Run("scenes/example_two_process.yaml", "listener");
///   ASSERT_TRUE(st.WaitForEndpoints("counter", 0, 1, 10s));
///   auto& talker = st.Run("scenes/example_two_process.yaml", "talker", {"--duration", "2"});
///   auto probe = st.Subscribe<ambidex_msgs_Counter>("counter", Qos::Reliable(100));
///   EXPECT_TRUE(probe.WaitFor(5s, [](const ambidex_msgs_Counter& c) { return c.seq >= 10; }));
///   EXPECT_EQ(talker.Wait(10s), 0);
///   EXPECT_EQ(listener.Terminate(), 0);
/// @endcode
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "framework/runtime/testing/process.hpp"
#include "framework/runtime/transport/discovery.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::testing {

/// A subscription of the test itself; samples are handed to the predicate of WaitFor.
template <transport::Message T>
class TopicProbe {
 public:
  TopicProbe(const transport::Participant& participant, const std::string& topic,
             const component::Qos& qos)
      : reader_(std::make_unique<transport::Subscriber<T>>(participant, topic, qos)) {}

  /// Calls `done(sample)` for every received sample until it returns true (-> true) or
  /// `timeout` passes (-> false).
  template <class F>
  bool WaitFor(std::chrono::nanoseconds timeout, F&& done) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool finished = false;
    while (!finished) {
      reader_->Take([&](const T& sample) { finished = finished || done(sample); });
      if (finished) break;
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return true;
  }
  /// Waits until `count` writers are matched.
  bool WaitForWriters(std::uint32_t count, std::chrono::nanoseconds timeout) {
    return reader_->WaitForWriters(count, timeout);
  }

 private:
  std::unique_ptr<transport::Subscriber<T>> reader_;
};

struct SystemTestOptions {
  /// The `ambidex` executable; default: $AMBIDEX_EXE, else the one beside this library (its
  /// `../bin/ambidex`, in an installed prefix and in the build tree alike), else `ambidex` from
  /// PATH.
  std::string ambidex_exe = {};
  /// The folder relative graph paths are resolved in; default: $AMBIDEX_TEST_GRAPH_DIR (the
  /// test's source folder under ctest, see ambidex_add_system_test), else the working directory.
  std::string graph_dir = {};
  /// Where process logs go; default: a fresh directory under $TMPDIR (or /tmp).
  std::string log_dir = {};
  /// DDS Security for the test's own participant (its probes and discovery), e.g. the whole
  /// graph's identity of a secured graph: transport::SecurityFilesIn(dir, kWholeGraphIdentity).
  std::optional<transport::SecurityFiles> security = std::nullopt;
};

class SystemTest final {
 public:
  /// @throws TransportError when no domain id is free.
  explicit SystemTest(SystemTestOptions options = {});
  /// Stops every process still running (SIGTERM, SIGKILL after 3 s).
  ~SystemTest();
  SystemTest(const SystemTest&) = delete;
  SystemTest& operator=(const SystemTest&) = delete;

  std::uint32_t domain_id() const { return lease_.id(); }
  transport::Participant& participant() { return *participant_; }
  const std::string& log_dir() const { return log_dir_; }

  /// Starts any command with AMBIDEX_DOMAIN_ID set; `name` names its log file.
  Process& Start(const std::string& name, std::vector<std::string> argv,
                 std::map<std::string, std::string> env = {});
  /// `ambidex run GRAPH [--process PROCESS] --domain D EXTRA...` (a relative GRAPH is taken
  /// relative to SystemTestOptions::graph_dir).
  Process& Run(const std::string& graph, const std::string& process,
               std::vector<std::string> extra = {});
  /// `ambidex launch GRAPH --domain D EXTRA...`.
  Process& Launch(const std::string& graph, std::vector<std::string> extra = {});
  /// `ambidex ARGS...` of any command (`topic echo TOPIC`, `plugins`, ...), on the test's domain
  /// through AMBIDEX_DOMAIN_ID; `name` names its log file.
  Process& Ambidex(const std::string& name, std::vector<std::string> args);

  /// Waits until discovery shows >= writers writers and >= readers readers on `topic` in other
  /// processes.
  bool WaitForEndpoints(const std::string& topic, std::size_t writers, std::size_t readers,
                        std::chrono::nanoseconds timeout);
  transport::Discovery& discovery() { return *discovery_; }

  /// A subscription of the test on `topic`.
  template <transport::Message T>
  TopicProbe<T> Subscribe(const std::string& topic, const component::Qos& qos) {
    return TopicProbe<T>(*participant_, topic, qos);
  }

  /// Stops every process (reverse start order: SIGTERM, SIGKILL to its process group after
  /// `grace`) and returns whether all exited with code 0. The default grace exceeds what
  /// `ambidex launch` itself allows its children (5 s each, in reverse start order), so a
  /// launcher that is still stopping its graph on a loaded machine is not killed mid-way; the
  /// grace only catches a hang.
  bool StopAll(std::chrono::nanoseconds grace = std::chrono::seconds(30));

 private:
  std::string ResolveGraph(const std::string& graph) const;
  SystemTestOptions options_;
  transport::DomainLease lease_;
  std::string log_dir_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Discovery> discovery_;
  std::vector<std::unique_ptr<Process>> processes_;
};

}  // namespace ambidex::testing
