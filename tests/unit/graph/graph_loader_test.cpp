// Graph loading: the YAML and the XML syntax give the same model; arguments, includes and
// every loader-level error with its file:line:col.
#include <gtest/gtest.h>

#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "tests/unit/graph/graph_test_util.hpp"

namespace ambidex::graph {
namespace {

using testing::All;
using testing::At;
using testing::Where;

const std::string kDir = AMBIDEX_GRAPH_TEST_DIR;

TEST(GraphLoader, YamlAndXmlOfTheSameGraphGiveTheSameModel) {
  std::vector<Diagnostic> yaml_errors, xml_errors;
  const GraphModel yaml = LoadGraph(kDir + "/pipeline.yaml", {}, yaml_errors);
  const GraphModel xml = LoadGraph(kDir + "/pipeline.xml", {}, xml_errors);
  ASSERT_TRUE(yaml_errors.empty()) << All(yaml_errors);
  ASSERT_TRUE(xml_errors.empty()) << All(xml_errors);
  EXPECT_EQ(Describe(yaml), Describe(xml));
  // And the content is what the files say.
  ASSERT_EQ(yaml.processes.size(), 2u);
  const ProcessDecl* sender = yaml.FindProcess("sender");
  ASSERT_NE(sender, nullptr);
  EXPECT_EQ(sender->restart, RestartPolicy::kOnFailure);
  EXPECT_EQ(sender->max_restarts, 2);
  const ComponentDecl& talker = sender->components.at(0);
  EXPECT_EQ(talker.type, "test::Talker");
  EXPECT_EQ(std::get<double>(talker.parameters.at("rate_hz").value), 20.0);
  EXPECT_EQ(std::get<std::string>(talker.parameters.at("label").value), "talker on chatter");
  EXPECT_EQ(std::get<std::vector<double>>(talker.parameters.at("gains").value),
            (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(std::get<std::vector<std::string>>(talker.parameters.at("names").value),
            (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(std::get<bool>(talker.parameters.at("verbose").value), true);
  EXPECT_EQ(std::get<std::int64_t>(talker.parameters.at("count").value), 42);
  EXPECT_EQ(talker.remaps.at("out").topic, "chatter");
  // The include merged its process "receiver" with this file's: monitor (included) first.
  const ProcessDecl* receiver = yaml.FindProcess("receiver");
  ASSERT_NE(receiver, nullptr);
  ASSERT_EQ(receiver->components.size(), 2u);
  EXPECT_EQ(receiver->components[0].name, "monitor");
  EXPECT_EQ(receiver->components[0].remaps.at("in").topic, "chatter");
  EXPECT_EQ(receiver->components[0].location.file, kDir + "/sub/monitor.yaml");
  EXPECT_EQ(receiver->components[1].name, "listener");
}

TEST(GraphLoader, ArgumentOverridesReachIncludedFiles) {
  std::vector<Diagnostic> errors;
  const GraphModel g =
      LoadGraph(kDir + "/pipeline.xml", {{"topic", "news"}, {"rate", "5"}}, errors);
  ASSERT_TRUE(errors.empty()) << All(errors);
  const auto all = g.AllComponents();
  for (const ComponentDecl* c : all) {
    for (const auto& [port, remap] : c->remaps)
      EXPECT_EQ(remap.topic, "news") << c->name;
  }
  // "5" is read as an int (a double parameter accepts it; CoerceToSpec converts).
  EXPECT_EQ(
      std::get<std::int64_t>(g.FindProcess("sender")->components[0].parameters.at("rate_hz").value),
      5);
}

TEST(GraphLoader, ArgumentErrorsAreReportedWithLocations) {
  const std::string text =
      "args:\n  needed: {description: no default}\nprocesses:\n  - name: $(arg missing)\n";
  std::vector<Diagnostic> errors;
  LoadYamlGraph(text, "a.yaml", {{"bogus", "1"}}, errors);
  EXPECT_EQ(At(errors, Where("a.yaml", text, "needed")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("a.yaml", text, "$(arg missing)")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, "a.yaml:1:1").size(), 1u) << All(errors);  // --arg bogus=1 is not declared
  EXPECT_EQ(errors.size(), 3u) << All(errors);
}

TEST(GraphLoader, YamlUnknownKeysAndMissingFields) {
  const std::string text = R"(processes:
  - name: main
    colour: red
    components:
      - type: test::Talker
        name: t
        paramters: {rate_hz: 1}
      - name: no_type
graph_version: 2
)";
  std::vector<Diagnostic> errors;
  LoadYamlGraph(text, "g.yaml", {}, errors);
  EXPECT_EQ(At(errors, Where("g.yaml", text, "colour")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("g.yaml", text, "paramters")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("g.yaml", text, "graph_version")).size(), 1u) << All(errors);
  const auto missing = At(errors, Where("g.yaml", text, "name: no_type"));
  ASSERT_EQ(missing.size(), 1u) << All(errors);
  EXPECT_NE(missing[0].find("no 'type'"), std::string::npos);
  EXPECT_EQ(errors.size(), 4u) << All(errors);
}

TEST(GraphLoader, XmlUnknownElementsAttributesAndMissingFields) {
  const std::string text = R"(<graph>
  <process name="main" colour="red">
    <component type="test::Talker" name="t">
      <paramter name="rate_hz" value="1"/>
      <param name="rate_hz"/>
    </component>
    <component name="no_type"/>
  </process>
  <graph_version/>
</graph>
)";
  std::vector<Diagnostic> errors;
  LoadXmlGraph(text, "g.xml", {}, errors);
  EXPECT_EQ(At(errors, Where("g.xml", text, "colour")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("g.xml", text, "<paramter")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("g.xml", text, "<graph_version")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("g.xml", text, "name=\"rate_hz\"/>")).size(), 1u)
      << All(errors);  // no value
  EXPECT_EQ(At(errors, Where("g.xml", text, "<component name=\"no_type\"")).size(), 1u)
      << All(errors);
  EXPECT_EQ(errors.size(), 5u) << All(errors);
}

TEST(GraphLoader, SyntaxErrorsGiveTheirLine) {
  std::vector<Diagnostic> errors;
  LoadYamlGraph("processes:\n  - name: [unclosed\n", "s.yaml", {}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].location.file, "s.yaml");
  EXPECT_GE(errors[0].location.line, 2);
  errors.clear();
  LoadXmlGraph("<graph>\n  <process name=\"a\">\n</graph>\n", "s.xml", {}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].location.file, "s.xml");
  EXPECT_GE(errors[0].location.line, 2);
}

TEST(GraphLoader, ErrorsInAnIncludedFileNameThatFile) {
  std::vector<Diagnostic> errors;
  LoadGraph(kDir + "/bad_include.yaml", {}, errors);
  ASSERT_EQ(errors.size(), 2u) << All(errors);
  // The unknown key inside the included file, at its own line:col.
  EXPECT_EQ(errors[0].location.ToString(), kDir + "/sub/bad.yaml:4:5") << All(errors);
  // An include that does not exist, at the include entry.
  EXPECT_EQ(errors[1].location.ToString(), kDir + "/bad_include.yaml:4:5") << All(errors);
}

TEST(GraphLoader, IncludeCycleIsAnErrorNotAHang) {
  std::vector<Diagnostic> errors;
  LoadGraph(kDir + "/cycle_a.yaml", {}, errors);
  ASSERT_EQ(errors.size(), 1u) << All(errors);
  EXPECT_NE(errors[0].message.find("include cycle"), std::string::npos);
}

/// An include of a device is refused before it is read: /dev/zero never ends, and reading it
/// would grow without bound (found while writing the graph fuzz target, tests/fuzz/).
TEST(GraphLoader, IncludeOfADeviceIsAnErrorNotAHang) {
  for (const char* syntax : {"yaml", "xml"}) {
    SCOPED_TRACE(syntax);
    std::vector<Diagnostic> errors;
    if (std::string(syntax) == "yaml")
      LoadYamlGraph("include:\n  - file: /dev/zero\n", kDir + "/device.yaml", {}, errors);
    else
      LoadXmlGraph("<graph>\n  <include file=\"/dev/zero\"/>\n</graph>\n", kDir + "/device.xml", {},
                   errors);
    ASSERT_EQ(errors.size(), 1u) << All(errors);
    EXPECT_NE(errors[0].message.find("'/dev/zero': not a regular file"), std::string::npos)
        << All(errors);
    EXPECT_EQ(errors[0].location.line, 2) << All(errors);
  }
}

TEST(GraphLoader, ValueTyping) {
  const std::string text = R"(processes:
  - name: p
    components:
      - type: t
        name: c
        parameters: {a: 1, b: 1.5, c: '1', d: true, e: [], f: [x, 2], g: {k: v}, h: 1e3, i: -7}
)";
  std::vector<Diagnostic> errors;
  const GraphModel g = LoadYamlGraph(text, "v.yaml", {}, errors);
  ASSERT_EQ(errors.size(), 2u) << All(errors);  // f (mixed list) and g (a map)
  EXPECT_EQ(At(errors, Where("v.yaml", text, "[x, 2]")).size(), 1u) << All(errors);
  EXPECT_EQ(At(errors, Where("v.yaml", text, "{k: v}")).size(), 1u) << All(errors);
  const auto& p = g.processes.at(0).components.at(0).parameters;
  EXPECT_EQ(std::get<std::int64_t>(p.at("a").value), 1);
  EXPECT_EQ(std::get<double>(p.at("b").value), 1.5);
  EXPECT_EQ(std::get<std::string>(p.at("c").value), "1");
  EXPECT_EQ(std::get<bool>(p.at("d").value), true);
  EXPECT_TRUE(std::get<std::vector<double>>(p.at("e").value).empty());
  EXPECT_EQ(std::get<double>(p.at("h").value), 1000.0);
  EXPECT_EQ(std::get<std::int64_t>(p.at("i").value), -7);
}

TEST(GraphLoader, ArgumentAssignmentSyntax) {
  ArgumentValues args;
  ParseArgumentAssignment("rate=10", args);
  ParseArgumentAssignment("topic=a=b", args);
  EXPECT_EQ(args.at("rate"), "10");
  EXPECT_EQ(args.at("topic"), "a=b");
  EXPECT_THROW(ParseArgumentAssignment("novalue", args), InputError);
  EXPECT_THROW(ParseArgumentAssignment("=x", args), InputError);
}

TEST(GraphLoader, UnreadableFileAndUnknownExtension) {
  std::vector<Diagnostic> errors;
  LoadGraph(kDir + "/does_not_exist.yaml", {}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("cannot read"), std::string::npos);
  EXPECT_THROW(LoadGraphOrThrow(kDir + "/does_not_exist.yaml", {}), GraphError);
  errors.clear();
  LoadGraph(kDir + "/sub/monitor.yaml", {}, errors);  // required argument 'monitored' missing
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].location.ToString(), kDir + "/sub/monitor.yaml:2:3");
}

}  // namespace
}  // namespace ambidex::graph
