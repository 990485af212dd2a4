// Graph validation against hand-made schemas: each class of invalid graph gives its error at the
// right file:line:col, in YAML and in XML, and all errors come out of one pass.
#include <gtest/gtest.h>

#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "tests/unit/graph/graph_test_util.hpp"

namespace ambidex::graph {
namespace {

using testing::All;
using testing::At;
using testing::Where;

class GraphValidator : public ::testing::Test {
 protected:
  void SetUp() override { testing::FillRegistry(registry_); }

  // Load and validation errors together, as `ambidex graph validate` prints them.
  std::vector<Diagnostic> ValidateYaml(const std::string& text) {
    std::vector<Diagnostic> errors;
    const GraphModel g = LoadYamlGraph(text, "g.yaml", {}, errors);
    for (auto& d : ValidateGraph(g, registry_))
      errors.push_back(std::move(d));
    return errors;
  }
  // Load and validation errors together, as `ambidex graph validate` prints them.
  std::vector<Diagnostic> ValidateXml(const std::string& text) {
    std::vector<Diagnostic> errors;
    const GraphModel g = LoadXmlGraph(text, "g.xml", {}, errors);
    for (auto& d : ValidateGraph(g, registry_))
      errors.push_back(std::move(d));
    return errors;
  }

  plugin::ComponentRegistry registry_;
};

// Every class of error in one graph: one pass must report all of them, each at its place.
const std::string kBadYaml = R"(processes:
  - name: main
    components:
      - type: test::Talker
        name: talker
        parameters: {rate_hz: 5000, label: 3, bogus: 1, gains: [1, 20]}
        remaps: {outt: chatter}
      - type: test::Nope
        name: nope
      - type: test::Listener
        name: talker
      - type: test::BestEffortTalker
        name: be
      - type: test::PoseListener
        name: pose
        remaps: {in: chatter}
  - name: main
    components: []
)";

const std::string kBadXml = R"(<graph>
  <process name="main">
    <component type="test::Talker" name="talker">
      <param name="rate_hz" value="5000"/><param name="label" value="3"/><param name="bogus" value="1"/>
      <param name="gains" value="[1, 20]"/>
      <remap from="outt" to="chatter"/>
    </component>
    <component type="test::Nope" name="nope"/>
    <component type="test::Listener" name="talker"/>
    <component type="test::BestEffortTalker" name="be"/>
    <component type="test::PoseListener" name="pose">
      <remap from="in" to="chatter"/>
    </component>
  </process>
  <process name="main"/>
</graph>
)";

struct Expected {
  std::string needle;  // where the error must be
  int nth;             // which occurrence of the needle
  std::string says;    // a part of its message
};

void ExpectAll(const std::vector<Diagnostic>& errors, const std::string& file,
               const std::string& text, const std::vector<Expected>& expected) {
  for (const auto& e : expected) {
    const std::string where = Where(file, text, e.needle, e.nth);
    const auto messages = At(errors, where);
    bool found = false;
    for (const auto& m : messages)
      found = found || m.find(e.says) != std::string::npos;
    EXPECT_TRUE(found) << "expected '" << e.says << "' at " << where << "\nall errors:\n"
                       << All(errors);
  }
  EXPECT_EQ(errors.size(), expected.size()) << All(errors);
}

TEST_F(GraphValidator, YamlEveryErrorClassInOnePassWithLineAndColumn) {
  ExpectAll(ValidateYaml(kBadYaml), "g.yaml", kBadYaml,
            {{"5000", 0, "5000 is outside [0.1, 1000]"},
             {"3, bogus", 0, "expected string, got int"},
             {"bogus", 0, "has no parameter 'bogus'"},
             {"[1, 20]", 0, "20 is outside [-10, 10]"},
             {"outt", 0, "has no port 'outt'"},
             {"test::Nope", 0, "unknown component type 'test::Nope'"},
             {"talker", 1, "duplicate component name 'talker'"},
             {"name: main", 1, "duplicate process name 'main'"},
             // the Pose reader on the Counter topic, at its remap
             {"in: chatter", 0, "message type mismatch"},
             // the reliable Listener reading the best-effort writer, at the listener
             {"type: test::Listener", 0, "incompatible QoS"}});
}

TEST_F(GraphValidator, XmlEveryErrorClassInOnePassWithLineAndColumn) {
  ExpectAll(ValidateXml(kBadXml), "g.xml", kBadXml,
            {{"value=\"5000\"", 0, "5000 is outside [0.1, 1000]"},
             {"value=\"3\"", 0, "expected string, got int"},
             {"name=\"bogus\"", 0, "has no parameter 'bogus'"},
             {"value=\"[1, 20]\"", 0, "20 is outside [-10, 10]"},
             {"from=\"outt\"", 0, "has no port 'outt'"},
             {"type=\"test::Nope\"", 0, "unknown component type 'test::Nope'"},
             {"name=\"talker\"", 1, "duplicate component name 'talker'"},
             {"<process name=\"main\"/>", 0, "duplicate process name 'main'"},
             {"from=\"in\"", 0, "message type mismatch"},
             {"<component type=\"test::Listener\"", 0, "incompatible QoS"}});
}

TEST_F(GraphValidator, ValidGraphHasNoError) {
  const std::string text = R"(processes:
  - name: main
    components:
      - {type: test::Talker, name: t, parameters: {rate_hz: 100, gains: [1, 2], names: [a], count: 3}}
      - {type: test::Listener, name: l, parameters: {expected: 10}}
)";
  const auto errors = ValidateYaml(text);
  EXPECT_TRUE(errors.empty()) << All(errors);
}

TEST_F(GraphValidator, IntForDoubleAndEmptyListAreCoerced) {
  const std::string text = R"(processes:
  - name: main
    components:
      - {type: test::Talker, name: t, parameters: {rate_hz: 100, names: []}}
)";
  EXPECT_TRUE(ValidateYaml(text).empty());
  const component::ParamSpec* rate = registry_.Find("test::Talker")->FindParam("rate_hz");
  EXPECT_EQ(CoerceToSpec(*rate, std::int64_t{3}), component::ParamValue(3.0));
}

TEST_F(GraphValidator, TransientLocalReaderNeedsTransientLocalWriter) {
  const std::string text = R"(processes:
  - name: a
    components:
      - {type: test::Talker, name: t}
  - name: b
    components:
      - {type: test::LatchedListener, name: late}
)";
  const auto errors = ValidateYaml(text);
  ASSERT_EQ(errors.size(), 1u) << All(errors);
  EXPECT_EQ(errors[0].location.ToString(), Where("g.yaml", text, "{type: test::LatchedListener"));
  EXPECT_NE(errors[0].message.find("transient-local"), std::string::npos) << errors[0].message;
  EXPECT_NE(errors[0].message.find("t.out"), std::string::npos) << errors[0].message;
}

TEST_F(GraphValidator, RemapsResolveTopics) {
  const std::string text = R"(processes:
  - name: main
    components:
      - {type: test::Talker, name: t, remaps: {out: other}}
      - {type: test::BestEffortTalker, name: be}
      - {type: test::Listener, name: l, remaps: {in: other}}
)";
  // The best-effort writer stays on "chatter", which nobody reads reliably: no error.
  EXPECT_TRUE(ValidateYaml(text).empty());
  std::vector<Diagnostic> errors;
  const GraphModel g = LoadYamlGraph(text, "g.yaml", {}, errors);
  const auto endpoints = ResolveEndpoints(g, registry_);
  ASSERT_EQ(endpoints.size(), 3u);
  EXPECT_EQ(endpoints[0].topic, "other");
  EXPECT_EQ(endpoints[1].topic, "chatter");
  EXPECT_EQ(endpoints[2].topic, "other");
}

// A required parameter (a component's scene file) left out is named at the component, set empty
// (as `--arg scene=` does) at its value: before, the component failed at configure with a
// message naming neither itself nor the graph file.
TEST_F(GraphValidator, RequiredParameterMissingOrEmptyNamesComponentAndLine) {
  component::ComponentSchema needs;
  needs.type = "test::NeedsScene";
  needs.params.push_back(component::RequiredString("scene", "scene file: robot and objects"));
  registry_.Add(needs);
  const std::string text = R"(processes:
  - name: main
    components:
      - type: test::NeedsScene
        name: left_out
      - type: test::NeedsScene
        name: empty
        parameters: {scene: ""}
      - type: test::NeedsScene
        name: given
        parameters: {scene: kitchen.yaml}
)";
  const auto errors = ValidateYaml(text);
  ExpectAll(
      errors, "g.yaml", text,
      {{"type: test::NeedsScene", 0,
        "component 'left_out' (test::NeedsScene) needs parameter 'scene' (scene file"},
       {"\"\"", 0, "parameter 'scene' of component 'empty': is required and must not be empty"}});
  EXPECT_EQ(errors.size(), 2u) << All(errors);
}

TEST_F(GraphValidator, DuplicateSchemaIsRejected) {
  component::ComponentSchema again;
  again.type = "test::Talker";
  EXPECT_THROW(registry_.Add(again), plugin::PluginError);
}

}  // namespace
}  // namespace ambidex::graph
