// The unmatched-topic warnings: a misspelled remap is named at the remap with the topic it was
// probably meant to be; a topic listed under `external` (YAML, XML, or an included file) is not
// warned about; a component on simulated time reads the clock; warnings never make a graph
// invalid.
#include "framework/runtime/graph/topic_warnings.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/graph/graph_test_util.hpp"

namespace ambidex::graph {
namespace {

using testing::All;
using testing::Where;

class TopicWarnings : public ::testing::Test {
 protected:
  void SetUp() override { testing::FillRegistry(registry_); }

  std::vector<Diagnostic> OfYaml(const std::string& text) {
    std::vector<Diagnostic> errors;
    const GraphModel g = LoadYamlGraph(text, "g.yaml", {}, errors);
    EXPECT_TRUE(errors.empty()) << All(errors);
    EXPECT_TRUE(ValidateGraph(g, registry_).empty());
    return UnmatchedTopics(g, registry_);
  }

  plugin::ComponentRegistry registry_;
};

TEST_F(TopicWarnings, AMisspelledRemapIsNamedAtTheRemapWithTheTopicMeant) {
  const std::string text = R"(processes:
  - name: main
    components:
      - {type: test::Talker, name: t}
      - {type: test::Listener, name: l, remaps: {in: chater}}
)";
  const auto warnings = OfYaml(text);
  ASSERT_EQ(warnings.size(), 2u) << All(warnings);
  EXPECT_TRUE(warnings[0].warning);
  EXPECT_EQ(warnings[0].location.ToString(), Where("g.yaml", text, "{type: test::Talker"));
  EXPECT_NE(warnings[0].message.find("topic 'chatter' is written by t.out but read by no "
                                     "component of the graph; did you mean 'chater'?"),
            std::string::npos)
      << warnings[0].message;
  EXPECT_EQ(warnings[1].location.ToString(), Where("g.yaml", text, "in: chater"));
  EXPECT_NE(warnings[1].message.find("topic 'chater' is read by l.in but written by no component "
                                     "of the graph; did you mean 'chatter'?"),
            std::string::npos)
      << warnings[1].message;
  EXPECT_NE(warnings[1].ToString().find("g.yaml:5:"), std::string::npos);
  EXPECT_NE(warnings[1].ToString().find(": warning: "), std::string::npos);
}

TEST_F(TopicWarnings, AMatchedTopicOrAFarNameGetsNoSuggestion) {
  EXPECT_TRUE(OfYaml(R"(processes:
  - name: main
    components:
      - {type: test::Talker, name: t}
      - {type: test::Listener, name: l}
)")
                  .empty());
  const auto warnings = OfYaml(R"(processes:
  - name: main
    components:
      - {type: test::Talker, name: t, remaps: {out: robot/left}}
      - {type: test::Listener, name: l, remaps: {in: planning/result}}
)");
  ASSERT_EQ(warnings.size(), 2u) << All(warnings);
  for (const auto& w : warnings)
    EXPECT_EQ(w.message.find("did you mean"), std::string::npos) << w.message;
}

TEST_F(TopicWarnings, ExternalTopicsInYamlXmlAndIncludesAreExempt) {
  EXPECT_TRUE(OfYaml(R"(args:
  topic: {default: chatter}
external: [$(arg topic)]
processes:
  - name: main
    components:
      - {type: test::Talker, name: t}
)")
                  .empty());
  std::vector<Diagnostic> errors;
  const GraphModel xml = LoadXmlGraph(R"(<graph>
  <external topic="chatter"/>
  <process name="main"><component type="test::Listener" name="l"/></process>
</graph>
)",
                                      "g.xml", {}, errors);
  ASSERT_TRUE(errors.empty()) << All(errors);
  EXPECT_TRUE(UnmatchedTopics(xml, registry_).empty());
  ASSERT_EQ(xml.external.size(), 1u);
  EXPECT_EQ(xml.external[0].location.ToString(), "g.xml:2:3");

  // An included file's external topics count for the including graph.
  const std::filesystem::path dir = test_support::TestTempDir() / "topic_warnings";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "talker.yaml") << "external: [chatter]\nprocesses:\n  - name: main\n"
                                        "    components: [{type: test::Talker, name: t}]\n";
  std::ofstream(dir / "top.yaml") << "include: [{file: talker.yaml}]\n";
  const CheckedGraph g = LoadAndValidate(dir / "top.yaml", {}, registry_);
  EXPECT_TRUE(g.errors.empty()) << All(g.errors);
  EXPECT_TRUE(g.warnings.empty()) << All(g.warnings);
}

TEST_F(TopicWarnings, AComponentOnSimulatedTimeReadsTheClockAndWarningsKeepAGraphValid) {
  component::ComponentSchema clock;
  clock.type = "test::Clock";
  clock.ports = {
      testing::Port("clock", component::PortDirection::kOutput, "ambidex::msgs::Clock", "clock")};
  registry_.Add(clock);
  component::ComponentSchema timed;  // no ports: only its runtime reads the clock
  timed.type = "test::Timed";
  component::ParamSpec sim_time;
  sim_time.name = "use_sim_time";
  sim_time.type = component::ParamType::kBool;
  sim_time.default_value = false;
  timed.params = {sim_time};
  registry_.Add(timed);
  const std::string text = R"(processes:
  - name: main
    components:
      - {type: test::Clock, name: sim}
      - {type: test::Timed, name: t, parameters: {use_sim_time: true}}
)";
  EXPECT_TRUE(OfYaml(text).empty());
  const std::filesystem::path file = test_support::TestTempDir() / "lonely_clock.yaml";
  std::ofstream(file) << "processes:\n  - name: main\n    components: [{type: test::Clock, name: "
                         "sim}]\n";
  const CheckedGraph g = LoadAndValidate(file, {}, registry_);
  EXPECT_TRUE(g.errors.empty()) << All(g.errors);
  ASSERT_EQ(g.warnings.size(), 1u) << All(g.warnings);
  EXPECT_NE(g.warnings[0].message.find("topic 'clock' is written by sim.clock"), std::string::npos);
}

}  // namespace
}  // namespace ambidex::graph
