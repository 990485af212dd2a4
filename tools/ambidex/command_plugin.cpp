/// `ambidex plugin new NAME [--component TYPE] [--dir DIR]`: writes a minimal plugin project, the
/// way `ros2 pkg create --node-name` does: one component with a ranged parameter, an input and an
/// output port, the plugin's own message type for its output (an IDL file and the line that
/// declares its fields), a CMakeLists.txt of eight lines against the installed package, a graph
/// over two processes (the installed example::Talker feeds the component), and a system test
/// that launches that graph and checks the component's output, typed and through `ambidex topic
/// echo`. Nothing is overwritten: a DIR that
/// exists and is not empty is bad input (exit 2), as are a NAME or TYPE that are no identifiers.
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"
#include "tools/ambidex/command.hpp"

namespace ambidex::tools {
namespace {

namespace fs = std::filesystem;

struct NewOptions {
  std::string name;
  std::string type;  ///< "ns::Class"; default "<name>::<Name>"
  std::string dir;   ///< default ./<name>
};

struct Names {
  std::string plugin, type, ns, cls;
};

constexpr std::string_view kCMakeLists = R"(cmake_minimum_required(VERSION 3.22)
project(@PLUGIN@ LANGUAGES C CXX)
find_package(Ambidex REQUIRED)
ambidex_add_messages(TARGET @PLUGIN@_msgs IDL @PLUGIN@.idl)
ambidex_add_plugin(NAME @PLUGIN@ SOURCES @PLUGIN@.cpp DEPS @PLUGIN@_msgs)
enable_testing()
ambidex_add_system_test(NAME @PLUGIN@_test SOURCES @PLUGIN@_test.cpp PLUGINS @PLUGIN@
  DEPS @PLUGIN@_msgs)
)";

constexpr std::string_view kIdl =
    R"(// The message @TYPE@ publishes (`ambidex topic echo counter_scaled` prints it).
#include "framework/msgs/common.idl"

module @NS@ {
module msgs {
@appendable struct Scaled {
  ambidex::msgs::Time stamp;  // the counter's stamp
  unsigned long long seq;     // the counter's sequence number
  double gain;
  double value;               // seq times gain
};
};
};
)";

constexpr std::string_view kMessages = R"(#pragma once
// The C++ side of @PLUGIN@.idl: the generated struct's fields, for ports and `ambidex topic`.
#include "@PLUGIN@.h"
#include "framework/msgs/messages.hpp"

AMBIDEX_MESSAGE_TYPE(@NS@_msgs_Scaled, "@NS@::msgs::Scaled", stamp, seq, gain, value);
)";

constexpr std::string_view kComponent =
    R"(// @TYPE@: each Counter from `in`, its sequence number times `gain`, on `out`.
#include "@PLUGIN@_msgs.hpp"
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/register.hpp"
#include "framework/runtime/plugin/register_messages.hpp"

namespace @NS@ {

using ambidex::component::Qos;

class @CLASS@ final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "@TYPE@";
  static constexpr const char kDescription[] = "a Counter's sequence number times a gain";

  explicit @CLASS@(const ambidex::component::ComponentOptions& options) : Component(options) {
    DeclareParam(ambidex::component::ReadOnlyNumber("gain", 2.0, "factor on the sequence number",
                                                    0.0, false, 1000.0));
    gain_ = GetParam<double>("gain");
    out_ = DeclareOutputPort<@NS@_msgs_Scaled>("out", "counter_scaled", Qos::Reliable(100));
    DeclareInputPort<ambidex_msgs_Counter>(
        "in", "counter", Qos::Reliable(100),
        [this](const ambidex_msgs_Counter& in) { OnCounter(in); });
  }

 private:
  void OnCounter(const ambidex_msgs_Counter& in) {
    @NS@_msgs_Scaled out{};
    out.stamp = in.stamp;
    out.seq = in.seq;
    out.gain = gain_;
    out.value = static_cast<double>(in.seq) * gain_;
    out_.Publish(out);
  }

  double gain_ = 2.0;
  ambidex::component::OutputPort<@NS@_msgs_Scaled> out_;
};

}  // namespace @NS@

AMBIDEX_REGISTER_PLUGIN(@PLUGIN@, @TYPE@);
AMBIDEX_REGISTER_MESSAGES(@NS@_msgs_Scaled);
)";

constexpr std::string_view kGraph =
    R"(# @TYPE@ fed by the installed example::Talker, over two processes:
#   ambidex launch graph.yaml --arg gain=3
args:
  gain: {default: 2.0, description: "the factor of @TYPE@"}
# Read outside the graph: by the system test, or `ambidex topic echo counter_scaled`.
external: [counter_scaled]
processes:
  - name: source
    components:
      - type: example::Talker
        name: talker
        parameters: {rate_hz: 50.0}
  - name: @PLUGIN@
    components:
      - type: @TYPE@
        name: @PLUGIN@
        parameters: {gain: $(arg gain)}
)";

constexpr std::string_view kTest =
    R"(// The graph launched over its two processes: @TYPE@ publishes each counter times the gain.
#include <gtest/gtest.h>

#include <chrono>
#include <optional>

#include "@PLUGIN@_msgs.hpp"
#include "framework/runtime/testing/system_test.hpp"

using namespace std::chrono_literals;

TEST(@CLASS@, ScalesEveryCounterByTheGain) {
  ambidex::testing::SystemTest st;  // a private DDS domain; relative graphs: this folder
  auto& launch = st.Launch("graph.yaml", {"--arg", "gain=3"});
  auto scaled = st.Subscribe<@NS@_msgs_Scaled>("counter_scaled",
                                                 ambidex::component::Qos::Reliable(100));
  int wrong = 0;
  ASSERT_TRUE(scaled.WaitFor(20s, [&](const @NS@_msgs_Scaled& s) {
    wrong += s.gain != 3.0 || s.value != 3.0 * static_cast<double>(s.seq);
    return s.seq >= 10;
  })) << launch.Output();
  EXPECT_EQ(wrong, 0);
  // The plugin's own type, printed by the command line.
  auto& echo = st.Ambidex("echo", {"topic", "echo", "counter_scaled", "--count", "1", "--json"});
  EXPECT_EQ(echo.Wait(30s), std::optional<int>(0)) << echo.Output();
  EXPECT_NE(echo.Output().find("\"gain\":3"), std::string::npos) << echo.Output();
  EXPECT_EQ(launch.Terminate(), 0) << launch.Output();
}
)";

constexpr std::string_view kReadme = R"(# @PLUGIN@

An Ambidex plugin with one component, `@TYPE@`, written by `ambidex plugin new`.

    cmake -S . -B build -DCMAKE_PREFIX_PATH=<the Ambidex prefix>
    cmake --build build && ctest --test-dir build --output-on-failure
    AMBIDEX_PLUGIN_PATH=build ambidex launch graph.yaml --arg gain=3

`@PLUGIN@.cpp` is the component, `@PLUGIN@.idl` and `@PLUGIN@_msgs.hpp` its own message type,
`graph.yaml` runs it over two processes, and `@PLUGIN@_test.cpp` is its system test.
)";

std::string Fill(std::string_view text, const Names& n) {
  std::string s(text);
  const std::pair<std::string_view, const std::string*> keys[] = {
      {"@PLUGIN@", &n.plugin}, {"@TYPE@", &n.type}, {"@NS@", &n.ns}, {"@CLASS@", &n.cls}};
  for (const auto& [key, value] : keys) {
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at)) {
      s.replace(at, key.size(), *value);
      at += value->size();
    }
  }
  return s;
}

Names CheckNames(const NewOptions& o) {
  static const std::regex kPlugin("[a-z][a-z0-9_]*");
  static const std::regex kType("([A-Za-z_][A-Za-z0-9_]*)::([A-Za-z_][A-Za-z0-9_]*)");
  AMBIDEX_THROW_UNLESS(std::regex_match(o.name, kPlugin), InputError,
                       "plugin new: NAME '{}' must be lower case letters, digits and '_', "
                       "starting with a letter (it names the library and the CMake target)",
                       o.name);
  Names n;
  n.plugin = o.name;
  n.type = o.type;
  if (n.type.empty()) {
    std::string cls = o.name;
    cls[0] = static_cast<char>(cls[0] - 'a' + 'A');
    n.type = o.name + "::" + cls;
  }
  std::smatch m;
  AMBIDEX_THROW_UNLESS(std::regex_match(n.type, m, kType), InputError,
                       "plugin new: --component '{}' must be NAMESPACE::Class, two C++ identifiers",
                       n.type);
  n.ns = m[1];
  n.cls = m[2];
  return n;
}

int New(const NewOptions& o) {
  const Names n = CheckNames(o);
  const fs::path dir = o.dir.empty() ? fs::path(o.name) : fs::path(o.dir);
  std::error_code ec;
  AMBIDEX_THROW_UNLESS(
      !fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::is_empty(dir, ec)), InputError,
      "plugin new: '{}' exists and is not an empty folder; nothing written", dir.string());
  fs::create_directories(dir, ec);
  AMBIDEX_THROW_UNLESS(!ec, InputError, "plugin new: cannot create '{}': {}", dir.string(),
                       ec.message());
  const std::pair<std::string, std::string_view> files[] = {{"CMakeLists.txt", kCMakeLists},
                                                            {n.plugin + ".idl", kIdl},
                                                            {n.plugin + "_msgs.hpp", kMessages},
                                                            {n.plugin + ".cpp", kComponent},
                                                            {"graph.yaml", kGraph},
                                                            {n.plugin + "_test.cpp", kTest},
                                                            {"README.md", kReadme}};
  for (const auto& [file, text] : files) {
    const fs::path path = dir / file;
    std::ofstream out(path);
    out << Fill(text, n);
    AMBIDEX_THROW_UNLESS(out.good(), InputError, "plugin new: cannot write '{}'", path.string());
    fmt::print("wrote {}\n", path.string());
  }
  fmt::print(
      "build and test it against an installed Ambidex:\n"
      "  cmake -S {0} -B {0}/build -DCMAKE_PREFIX_PATH=<the Ambidex prefix>\n"
      "  cmake --build {0}/build && ctest --test-dir {0}/build\n",
      dir.string());
  return kExitOk;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* plugin = root.add_subcommand("plugin", "plugin projects: new");
  plugin->require_subcommand(1);
  CLI::App* create = plugin->add_subcommand(
      "new", "Write a minimal plugin project: a component, its CMakeLists, a graph and a test");
  auto o = std::make_shared<NewOptions>();
  create->add_option("NAME", o->name, "the plugin (library and CMake target) name")->required();
  create->add_option("--component", o->type,
                     "the component type, NAMESPACE::Class (default NAME::Name)");
  create->add_option("--dir", o->dir, "the folder to write (default ./NAME; must be new or empty)");
  create->callback([o, &exit_code] { exit_code = New(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(plugin, ambidex::tools::Setup);
