// The shipped example graphs against the real example plugin, and the `ambidex graph
// validate` / `plugins` / `run` commands end to end (exit codes and messages).
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "framework/graph/graph_builder.hpp"
#include "framework/plugin/component_registry.hpp"
#include "framework/plugin/plugin_search.hpp"
#include "framework/transport/participant.hpp"

namespace ambidex::graph {
namespace {

const std::string kScenes = std::string(AMBIDEX_SOURCE_DIR) + "/scenes";
const std::string kTool = std::string(AMBIDEX_BINARY_DIR) + "/bin/ambidex";

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

Result RunTool(const std::string& args) {
  Result r;
  FILE* pipe = ::popen((kTool + " " + args + " 2>&1").c_str(), "r");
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
  const std::string path = std::string("AMBIDEX_PLUGIN_PATH=") + AMBIDEX_TEST_PLUGIN_DIR + " ";
  Result broken;
  FILE* pipe = ::popen((path + kTool + " plugins 2>&1").c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr)
    broken.output += buf.data();
  const int status = ::pclose(pipe);
  EXPECT_EQ(WEXITSTATUS(status), 1) << broken.output;
  EXPECT_NE(broken.output.find("ABI version mismatch: expected ABI version 1, got 99"),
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
  r = RunTool("run " + kScenes + "/example.yaml --process nowhere --duration 1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no process 'nowhere' (processes: main)"), std::string::npos) << r.output;
}

TEST(GraphCli, EveryCommandHasHelp) {
  for (const char* cmd : {"graph validate --help", "plugins --help", "run --help"}) {
    const Result r = RunTool(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("Usage:"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace ambidex::graph
