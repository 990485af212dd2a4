// $(env NAME) and $(env NAME DEFAULT) in graphs, like ROS 2 launch: the value comes from the
// environment at load time, a default applies only when the variable is unset, and an unset
// variable without a default is an error at the value's file:line:col; YAML and XML alike.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "framework/runtime/graph/graph_loader.hpp"
#include "tests/unit/graph/graph_test_util.hpp"

namespace ambidex::graph {
namespace {

using testing::All;
using testing::At;
using testing::Where;

class GraphEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv("AMBIDEX_TEST_TOPIC", "news", 1);
    ::setenv("AMBIDEX_TEST_RATE", "25", 1);
    ::setenv("AMBIDEX_TEST_EMPTY", "", 1);
    ::unsetenv("AMBIDEX_TEST_UNSET");
  }
  void TearDown() override {
    ::unsetenv("AMBIDEX_TEST_TOPIC");
    ::unsetenv("AMBIDEX_TEST_RATE");
    ::unsetenv("AMBIDEX_TEST_EMPTY");
  }
};

const ComponentDecl& Only(const GraphModel& g) {
  return g.processes.at(0).components.at(0);
}

TEST_F(GraphEnv, YamlValuesComeFromTheEnvironmentAndAreTypedAfterwards) {
  const std::string text = R"g(processes:
  - name: main
    components:
      - type: test::Talker
        name: t
        parameters:
          rate_hz: $(env AMBIDEX_TEST_RATE)
          label: "on $(env AMBIDEX_TEST_TOPIC) via $(env AMBIDEX_TEST_UNSET fallback text)"
        remaps: {out: $(env AMBIDEX_TEST_TOPIC)}
)g";
  std::vector<Diagnostic> errors;
  const GraphModel g = LoadYamlGraph(text, "g.yaml", {}, errors);
  ASSERT_TRUE(errors.empty()) << All(errors);
  const ComponentDecl& t = Only(g);
  EXPECT_EQ(std::get<std::int64_t>(t.parameters.at("rate_hz").value), 25);
  EXPECT_EQ(std::get<std::string>(t.parameters.at("label").value), "on news via fallback text");
  EXPECT_EQ(t.remaps.at("out").topic, "news");
}

TEST_F(GraphEnv, XmlGivesTheSameValues) {
  const std::string text = R"g(<graph>
  <process name="main">
    <component type="test::Talker" name="t">
      <param name="rate_hz" value="$(env AMBIDEX_TEST_RATE)"/>
      <param name="label" value="x$(env AMBIDEX_TEST_EMPTY default)y $(env AMBIDEX_TEST_UNSET fallback text)"/>
      <remap from="out" to="$(env AMBIDEX_TEST_TOPIC)"/>
    </component>
  </process>
</graph>
)g";
  std::vector<Diagnostic> errors;
  const GraphModel g = LoadXmlGraph(text, "g.xml", {}, errors);
  ASSERT_TRUE(errors.empty()) << All(errors);
  const ComponentDecl& t = Only(g);
  EXPECT_EQ(std::get<std::int64_t>(t.parameters.at("rate_hz").value), 25);
  // A set but empty variable is the empty string, not the default.
  EXPECT_EQ(std::get<std::string>(t.parameters.at("label").value), "xy fallback text");
  EXPECT_EQ(t.remaps.at("out").topic, "news");
}

TEST_F(GraphEnv, UnsetVariableWithoutDefaultIsAnErrorAtItsLocation) {
  const std::string text = R"g(processes:
  - name: main
    components:
      - type: test::Talker
        name: t
        parameters: {label: $(env AMBIDEX_TEST_UNSET)}
        remaps: {out: $(env)}
)g";
  std::vector<Diagnostic> errors;
  LoadYamlGraph(text, "g.yaml", {}, errors);
  const auto unset = At(errors, Where("g.yaml", text, "$(env AMBIDEX_TEST_UNSET)"));
  ASSERT_EQ(unset.size(), 1u) << All(errors);
  EXPECT_NE(unset[0].find("environment variable 'AMBIDEX_TEST_UNSET' is not set"),
            std::string::npos)
      << unset[0];
  EXPECT_NE(unset[0].find("$(env AMBIDEX_TEST_UNSET DEFAULT)"), std::string::npos) << unset[0];
  const auto empty = At(errors, Where("g.yaml", text, "$(env)"));
  ASSERT_EQ(empty.size(), 1u) << All(errors);
  EXPECT_NE(empty[0].find("names no environment variable"), std::string::npos) << empty[0];
  EXPECT_EQ(errors.size(), 2u) << All(errors);
}

TEST_F(GraphEnv, XmlUnsetVariableIsAnErrorWithLineAndColumn) {
  const std::string text = R"g(<graph>
  <process name="main">
    <component type="test::Talker" name="t">
      <param name="label" value="$(env AMBIDEX_TEST_UNSET)"/>
    </component>
  </process>
</graph>
)g";
  std::vector<Diagnostic> errors;
  LoadXmlGraph(text, "g.xml", {}, errors);
  ASSERT_EQ(errors.size(), 1u) << All(errors);
  const std::string e = All(errors);
  EXPECT_NE(e.find("g.xml:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("'AMBIDEX_TEST_UNSET' is not set"), std::string::npos) << e;
}

TEST_F(GraphEnv, UnknownSubstitutionNamesTheSupportedOnes) {
  const std::string text = "processes:\n  - name: $(find pkg)\n";
  std::vector<Diagnostic> errors;
  LoadYamlGraph(text, "g.yaml", {}, errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(All(errors).find("$(env NAME DEFAULT)"), std::string::npos) << All(errors);
}

}  // namespace
}  // namespace ambidex::graph
