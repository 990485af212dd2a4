// The plugin loader: one deliberately broken plugin per failure class (built in test_plugins/),
// each must give its classified PluginError; a good plugin gives its schemas and factories.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "framework/component/component.hpp"
#include "framework/plugin/component_registry.hpp"
#include "framework/plugin/plugin_library.hpp"
#include "framework/plugin/plugin_search.hpp"

namespace ambidex::plugin {
namespace {

namespace fs = std::filesystem;

fs::path TestPlugin(const std::string& name) {
  return fs::path(AMBIDEX_TEST_PLUGIN_DIR) / ("lib" + name + ".so");
}

// Runs `fn`, expects a PluginError of `kind` whose message contains every `needles`.
template <class Fn>
void ExpectPluginError(Fn fn, PluginErrorKind kind, std::initializer_list<std::string> needles) {
  try {
    fn();
    ADD_FAILURE() << "no PluginError thrown";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << "\n lacks: " << n;
  }
}

TEST(PluginLoader, FileNotFound) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("does_not_exist")); },
                    PluginErrorKind::kFileNotFound, {"libdoes_not_exist.so", "file not found"});
  ExpectPluginError([] { FindPlugin("nowhere", {fs::path(AMBIDEX_TEST_PLUGIN_DIR)}); },
                    PluginErrorKind::kFileNotFound, {"nowhere", AMBIDEX_TEST_PLUGIN_DIR});
}

TEST(PluginLoader, NotAPluginWithoutEntryPoint) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("not_a_plugin")); },
                    PluginErrorKind::kNotAPlugin, {"not an Ambidex plugin", "ambidex_plugin_v1"});
}

TEST(PluginLoader, NotAPluginWhenNotASharedLibrary) {
  const fs::path junk = fs::temp_directory_path() / fmt::format("ambidex_junk_{}.so", ::getpid());
  std::ofstream(junk) << "this is text, not ELF\n";
  ExpectPluginError([&] { PluginLibrary::Open(junk); }, PluginErrorKind::kNotAPlugin,
                    {"not a shared library"});
  fs::remove(junk);
}

TEST(PluginLoader, AbiVersionMismatchReportsExpectedAndGot) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("abi_mismatch")); },
                    PluginErrorKind::kAbiMismatch, {"expected ABI version 1, got 99"});
}

TEST(PluginLoader, LaterAbiEntryPointIsAnAbiMismatch) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("future_abi")); },
                    PluginErrorKind::kAbiMismatch,
                    {"expected ABI version 1, got 2", "ambidex_plugin_v2"});
}

TEST(PluginLoader, UndefinedSymbolIsDemangled) {
  ExpectPluginError(
      [] { PluginLibrary::Open(TestPlugin("undefined_symbol")); },
      PluginErrorKind::kUndefinedSymbol,
      {"broken::MissingHelper(std::__cxx11::basic_string<char, std::char_traits<char>, "
       "std::allocator<char> > const&, int)",
       "_ZN6broken13MissingHelper"});
}

TEST(PluginLoader, FactoryThrewCarriesTheMessage) {
  ComponentRegistry registry;
  ExpectPluginError([&] { registry.LoadPlugin(TestPlugin("factory_throws")); },
                    PluginErrorKind::kFactoryThrew,
                    {"test::Throws", "the calibration table is missing"});
  EXPECT_EQ(registry.Find("test::Throws"), nullptr);
}

TEST(PluginLoader, DuplicateTypeNamesBothPlugins) {
  ComponentRegistry registry;
  registry.LoadPlugin(TestPlugin("good"));
  ExpectPluginError([&] { registry.LoadPlugin(TestPlugin("duplicate_type")); },
                    PluginErrorKind::kDuplicateType,
                    {"test::Source", "plugin 'good'", "plugin 'duplicate_type'"});
  // All or nothing: the good plugin's entry is untouched.
  ASSERT_NE(registry.Find("test::Source"), nullptr);
  EXPECT_EQ(registry.Find("test::Source")->plugin, "good");
}

TEST(PluginLoader, GoodPluginGivesSchemasFromTheConstructor) {
  ComponentRegistry registry;
  registry.LoadPlugin(TestPlugin("good"));
  const auto* source = registry.Find("test::Source");
  ASSERT_NE(source, nullptr);
  EXPECT_EQ(source->description, "Publishes counters (test plugin).");
  EXPECT_EQ(source->plugin, "good");
  const auto* rate = source->FindParam("rate_hz");
  ASSERT_NE(rate, nullptr);
  EXPECT_EQ(rate->type, component::ParamType::kDouble);
  EXPECT_EQ(rate->max, 1000.0);
  const auto* out = source->FindPort("out");
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(out->type_name, "ambidex::msgs::Counter");
  EXPECT_EQ(out->direction, component::PortDirection::kOutput);
  // Without kType the macro's spelling names the type.
  const auto* sink = registry.Find("test_plugins::Sink");
  ASSERT_NE(sink, nullptr);
  EXPECT_NE(sink->FindPort("in"), nullptr);
  EXPECT_EQ(registry.Schemas().size(), 3u);
  EXPECT_EQ(registry.plugins().at("good"), TestPlugin("good"));
}

TEST(PluginLoader, CreateBuildsAComponentWithOptions) {
  ComponentRegistry registry;
  registry.LoadPlugin(TestPlugin("good"));
  component::ComponentOptions options;
  options.name = "src";
  options.parameters["rate_hz"] = 50.0;
  auto c = registry.Create("test::Source", options);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->name(), "src");
  EXPECT_EQ(c->type_name(), "test::Source");
  EXPECT_DOUBLE_EQ(c->GetParam<double>("rate_hz"), 50.0);
  EXPECT_THROW(registry.Create("test::Nope", options), InputError);
}

TEST(PluginLoader, FrameworkExceptionsThrownInAPluginAreCaughtByType) {
  ComponentRegistry registry;
  registry.LoadPlugin(TestPlugin("good"));
  component::ComponentOptions options;
  options.name = "strict";
  options.parameters["fail"] = true;
  try {
    registry.Create("test::Strict", options);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("asked to fail"), std::string::npos);
  }
}

TEST(PluginLoader, LoadAllCollectsEveryFailureAndKeepsTheGoodOnes) {
  ComponentRegistry registry;
  const auto errors = registry.LoadAll({fs::path(AMBIDEX_TEST_PLUGIN_DIR)});
  // abi_mismatch, duplicate_type or good (whichever loads second), factory_throws, future_abi,
  // not_a_plugin, undefined_symbol.
  EXPECT_EQ(errors.size(), 6u);
  EXPECT_NE(registry.Find("test::Source"), nullptr);
}

TEST(PluginSearch, EnvironmentComesFirstAndShadowsLaterFiles) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("ambidex_search_{}", ::getpid());
  fs::create_directories(dir);
  fs::copy_file(TestPlugin("good"), dir / "libgood.so", fs::copy_options::overwrite_existing);
  ::setenv("AMBIDEX_PLUGIN_PATH", (dir.string() + ":" + AMBIDEX_TEST_PLUGIN_DIR).c_str(), 1);
  const auto path = PluginSearchPath();
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path[0], dir);
  EXPECT_EQ(path[1], fs::path(AMBIDEX_TEST_PLUGIN_DIR));
  EXPECT_EQ(FindPlugin("good", path), dir / "libgood.so");
  const auto files = ListPluginFiles(path);
  EXPECT_EQ(std::count_if(files.begin(), files.end(),
                          [](const fs::path& f) { return f.filename() == "libgood.so"; }),
            1);
  EXPECT_EQ(files.front(), dir / "libgood.so");
  fs::remove_all(dir);
}

TEST(PluginLibraryHelpers, DemangleAndClassify) {
  EXPECT_EQ(Demangle("_ZN7ambidex3fooEv"), "ambidex::foo()");
  EXPECT_EQ(Demangle("plain_c_symbol"), "plain_c_symbol");
  const PluginError e = ClassifyDlopenError("x.so", "x.so: undefined symbol: _ZN7ambidex3fooEv");
  EXPECT_EQ(e.kind(), PluginErrorKind::kUndefinedSymbol);
  EXPECT_NE(std::string(e.what()).find("ambidex::foo()"), std::string::npos);
  EXPECT_EQ(ClassifyDlopenError("x.so", "libdep.so: cannot open shared object file").kind(),
            PluginErrorKind::kLoadFailed);
}

}  // namespace
}  // namespace ambidex::plugin
