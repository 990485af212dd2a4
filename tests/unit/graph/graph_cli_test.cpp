// The shipped example graphs against the real example plugin, and the `ambidex graph
// validate` / `plugins` / `run` commands end to end (exit codes and messages).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <regex>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace ambidex::graph {
namespace {

const std::string kScenes = AMBIDEX_SOURCE_DIR "/scenes";
const std::string kTool = AMBIDEX_BINARY_DIR "/bin/ambidex";

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

/// Runs `ambidex ARGS` with the environment assignments `env` ("NAME=VALUE ...") in front.
Result RunTool(const std::string& args, const std::string& env = "") {
  Result r;
  FILE* pipe = ::popen((env + " " + kTool + " " + args + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr)
    r.output += buf.data();
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class ExampleGraphs : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto errors = registry_.LoadAll(plugin::PluginSearchPath());
    for (const auto& e : errors)
      ADD_FAILURE() << e.what();
    ASSERT_NE(registry_.Find("example::Talker"), nullptr)
        << "is AMBIDEX_PLUGIN_PATH set (ctest sets it)?";
  }
  plugin::ComponentRegistry registry_;
};

TEST_F(ExampleGraphs, YamlAndXmlAreValidAndTheSame) {
  for (const std::string base : {"example", "example_two_process"}) {
    const CheckedGraph yaml = LoadAndValidate(kScenes + "/" + base + ".yaml", {}, registry_);
    const CheckedGraph xml = LoadAndValidate(kScenes + "/" + base + ".xml", {}, registry_);
    for (const auto& d : yaml.errors)
      ADD_FAILURE() << d.ToString();
    for (const auto& d : xml.errors)
      ADD_FAILURE() << d.ToString();
    EXPECT_EQ(Describe(yaml.model), Describe(xml.model)) << base;
  }
  const CheckedGraph g = LoadAndValidate(kScenes + "/example.yaml", {{"rate", "250"}}, registry_);
  ASSERT_EQ(g.model.processes.size(), 1u);
  EXPECT_EQ(g.model.processes[0].name, "main");
  const auto options = MakeOptions(g.model.processes[0].components[0], registry_, nullptr);
  EXPECT_EQ(options.name, "talker");
  // "250" is an int in the file's syntax; the options carry the declared double.
  EXPECT_EQ(options.parameters.at("rate_hz"), component::ParamValue(250.0));
  EXPECT_EQ(options.remaps.at("out"), "counter");
}

TEST(GraphCli, ValidateReportsEveryErrorWithLocationAndExits2) {
  const std::string file = std::string(AMBIDEX_GRAPH_TEST_DIR) + "/invalid_example.yaml";
  const Result r = RunTool("graph validate " + file);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file + ":7:31: error: parameter 'rate_hz'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(
                file + ":10:18: error: component 'listener' (example::Listener) has no port 'inn'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(file + ":11:15: error: unknown component type 'example::Nope'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("3 errors"), std::string::npos) << r.output;
}

TEST(GraphCli, ValidateAcceptsTheExamplesAndJson) {
  Result r = RunTool("graph validate " + kScenes + "/example.xml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("valid (1 processes, 2 components)"), std::string::npos) << r.output;
  r = RunTool("graph validate --json " + kScenes + "/example.yaml --arg rate=0");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("\"valid\": false"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outside (0, 10000]"), std::string::npos) << r.output;
  r = RunTool("graph validate " + kScenes + "/example.yaml --arg undeclared=1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("argument 'undeclared' given on the command line is not declared"),
            std::string::npos);
  // --arg repeats: the second one is parsed too (and is the one that is wrong here).
  r = RunTool("graph validate " + kScenes + "/example.yaml --arg rate=50 --arg undeclared=1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("argument 'undeclared' given on the command line is not declared"),
            std::string::npos)
      << r.output;
}

TEST(GraphCli, PluginsListsTypesParamsAndPorts) {
  Result r = RunTool("plugins");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("example::Talker  (plugin example)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("param rate_hz: double = 10 in (0, 10000]"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("output out: ambidex::msgs::Counter on \"counter\""), std::string::npos)
      << r.output;
  r = RunTool("plugins --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"type\": \"example::Listener\""), std::string::npos) << r.output;
}

TEST(GraphCli, PluginsReportsBrokenPluginsAndExits1) {
  const Result r = RunTool("plugins 2>&1");
  ASSERT_EQ(r.exit_code, 0);
  const Result broken =
      RunTool("plugins", std::string("AMBIDEX_PLUGIN_PATH=") + AMBIDEX_TEST_PLUGIN_DIR);
  EXPECT_EQ(broken.exit_code, 1) << broken.output;
  EXPECT_NE(broken.output.find("ABI version mismatch: built against plugin ABI 99, this Ambidex "
                               "loads ABI 2; rebuild the plugin"),
            std::string::npos)
      << broken.output;
  EXPECT_NE(broken.output.find("libv1_only.so: ABI version mismatch: built against plugin ABI 1, "
                               "this Ambidex loads ABI 2; rebuild the plugin"),
            std::string::npos)
      << broken.output;
  EXPECT_NE(broken.output.find("undefined symbol: broken::MissingHelper"), std::string::npos)
      << broken.output;
  EXPECT_NE(broken.output.find("test::Source  (plugin duplicate_type)"), std::string::npos)
      << broken.output;
}

TEST(GraphCli, RunStartsTheExampleAndStopsCleanlyAfterTheDuration) {
  const auto lease = transport::DomainLease::Acquire();
  const Result r =
      RunTool("run " + kScenes + "/example.yaml --duration 1.5 --arg rate=50 --domain " +
              std::to_string(lease.id()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("all components active"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing 0"), std::string::npos) << r.output;
}

TEST(GraphCli, RunRejectsAnInvalidGraphAndAnUnknownProcess) {
  Result r =
      RunTool("run " + std::string(AMBIDEX_GRAPH_TEST_DIR) + "/invalid_example.yaml --duration 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown component type 'example::Nope'"), std::string::npos) << r.output;
  // Each error is printed once, as the diagnostic it is; an unreadable file has no follow-on
  // errors.
  r = RunTool("run /nonexistent/graph.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.output,
            "/nonexistent/graph.yaml:1:1: error: cannot read graph file "
            "'/nonexistent/graph.yaml'\n");
  r = RunTool("run " + kScenes + "/example.yaml --process nowhere --duration 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no process 'nowhere' (processes: main)"), std::string::npos) << r.output;
}

TEST(GraphCli, AnUnknownTypeNamesThePluginsThatDidNotLoad) {
  // The loader's broken test plugins first on the path: example::Nope is in no plugin, and the
  // error says which plugins were skipped, and why (the type may well be in one of them).
  const std::string broken = std::string("AMBIDEX_PLUGIN_PATH=") + AMBIDEX_TEST_PLUGIN_DIR;
  Result r = RunTool("graph validate " AMBIDEX_GRAPH_TEST_DIR "/invalid_example.yaml", broken);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown component type 'example::Nope'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plugin(s) on the search path did not load: "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("libundefined_symbol.so: undefined symbol"), std::string::npos)
      << r.output;
  // With every plugin loading, the error names the folders searched instead.
  r = RunTool("graph validate " AMBIDEX_GRAPH_TEST_DIR "/invalid_example.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no plugin in "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("provides it; is its folder on AMBIDEX_PLUGIN_PATH?"), std::string::npos)
      << r.output;
}

// `ambidex launch` as a child of the test, its output collected by a thread.
class LaunchProcess {
 public:
  explicit LaunchProcess(const std::vector<std::string>& args) {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      ::dup2(fds[1], STDERR_FILENO);
      ::close(fds[0]);
      std::vector<char*> argv{const_cast<char*>(kTool.c_str())};
      for (const auto& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    reader_ = std::thread([this, fd = fds[0]] {
      char buf[4096];
      ssize_t n;
      while ((n = ::read(fd, buf, sizeof(buf))) > 0) {
        std::lock_guard<std::mutex> lock(mutex_);
        output_.append(buf, static_cast<std::size_t>(n));
      }
      ::close(fd);
    });
  }
  ~LaunchProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (reader_.joinable()) reader_.join();
  }
  std::string output() {
    std::lock_guard<std::mutex> lock(mutex_);
    return output_;
  }
  // Waits until `pattern` occurs `count` times in the output.
  bool WaitFor(const std::string& pattern, int count = 1, double timeout_s = 20) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      const std::string out = output();
      int found = 0;
      for (std::size_t pos = out.find(pattern); pos != std::string::npos;
           pos = out.find(pattern, pos + 1))
        ++found;
      if (found >= count) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }
  int Interrupt() {
    ::kill(pid_, SIGINT);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    reaped_ = true;
    if (reader_.joinable()) reader_.join();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  std::thread reader_;
  std::mutex mutex_;
  std::string output_;
};

TEST(GraphCli, LaunchRestartsAKilledProcessForwardsLogsAndStopsInOrder) {
  const auto lease = transport::DomainLease::Acquire();
  LaunchProcess launch({"launch", kScenes + "/example_two_process.yaml", "--arg", "rate=100",
                        "--domain", std::to_string(lease.id())});
  ASSERT_TRUE(launch.WaitFor("] all components active", 2)) << launch.output();
  // Logs of each process come prefixed with its name.
  EXPECT_TRUE(launch.WaitFor("[listener] ")) << launch.output();
  EXPECT_TRUE(launch.WaitFor("[talker] ")) << launch.output();
  std::smatch m;
  const std::string out = launch.output();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("started process 'talker' \\(pid ([0-9]+)\\)")))
      << out;
  const pid_t talker = static_cast<pid_t>(std::stoi(m[1]));
  ASSERT_EQ(::kill(talker, SIGKILL), 0);
  EXPECT_TRUE(
      launch.WaitFor("process 'talker' was killed by signal 9; restarting in 0.2 s (1 of 3)"))
      << launch.output();
  EXPECT_TRUE(launch.WaitFor("started process 'talker'", 2)) << launch.output();
  EXPECT_TRUE(launch.WaitFor("] all components active", 3)) << launch.output();
  EXPECT_EQ(launch.Interrupt(), 0) << launch.output();
  const std::string final_out = launch.output();
  const auto listener_stopped = final_out.find("process 'listener' stopped");
  const auto talker_stopped = final_out.find("process 'talker' stopped");
  ASSERT_NE(listener_stopped, std::string::npos) << final_out;
  ASSERT_NE(talker_stopped, std::string::npos) << final_out;
  EXPECT_LT(listener_stopped, talker_stopped) << "reverse start order\n" << final_out;
  EXPECT_NE(final_out.find("process 'talker' stopped (exited with code 0)"), std::string::npos)
      << final_out;
}

TEST(GraphCli, EveryCommandHasHelp) {
  for (const char* cmd :
       {"graph validate --help", "plugins --help", "run --help", "launch --help"}) {
    const Result r = RunTool(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("Usage:"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace ambidex::graph
