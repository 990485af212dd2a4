// The plugin loader: one deliberately broken plugin per failure class (built in test_plugins/),
// each must give its classified PluginError; a good plugin gives its schemas and factories.
// The layout fingerprint (layout_fingerprint.hpp, abi_layout.hpp) changes with every listed
// layout, and a plugin carrying another one is rejected.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>

#include <dlfcn.h>
#include <elf.h>
#include <fmt/format.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/abi_layout.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/elf_symbols.hpp"
#include "framework/runtime/plugin/layout_fingerprint.hpp"
#include "framework/runtime/plugin/plugin_library.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/graph/expect_plugin_error.hpp"

namespace ambidex::plugin {
namespace {

namespace fs = std::filesystem;

fs::path TestPlugin(const std::string& name) {
  return fs::path(AMBIDEX_TEST_PLUGIN_DIR) / ("lib" + name + ".so");
}

using testing::ExpectPluginError;

TEST(PluginLoader, FileNotFound) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("does_not_exist")); },
                    PluginErrorKind::kFileNotFound, {"libdoes_not_exist.so", "file not found"});
  ExpectPluginError([] { FindPlugin("nowhere", {fs::path(AMBIDEX_TEST_PLUGIN_DIR)}); },
                    PluginErrorKind::kFileNotFound, {"nowhere", AMBIDEX_TEST_PLUGIN_DIR});
}

TEST(PluginLoader, NotAPluginWithoutEntryPoint) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("not_a_plugin")); },
                    PluginErrorKind::kNotAPlugin, {"not an Ambidex plugin", "ambidex_plugin_v2"});
}

TEST(PluginLoader, NotAPluginWhenNotASharedLibrary) {
  const std::string junk = test_support::WriteTempFile("junk.so", "this is text, not ELF\n");
  ExpectPluginError([&] { PluginLibrary::Open(junk); }, PluginErrorKind::kNotAPlugin,
                    {junk, "not a shared library"});
  const std::string empty = test_support::WriteTempFile("empty.so", "");
  ExpectPluginError([&] { PluginLibrary::Open(empty); }, PluginErrorKind::kNotAPlugin,
                    {empty, "not a shared library", "empty file"});
  ExpectPluginError([] { PluginLibrary::Open(test_support::TestTempDir()); },
                    PluginErrorKind::kFileNotFound, {test_support::TestTempDir().string()});
}

std::string ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Refused from the file before dlopen: a truncated copy of a good plugin (the loader would map
// it and could fault on the missing pages), an executable's type, another machine's ELF.
TEST(PluginLoader, CorruptOrForeignElfIsRefusedNamingTheFile) {
  const std::string good = ReadBytes(TestPlugin("good"));
  ASSERT_GT(good.size(), 4096u);
  for (const std::size_t length : {std::size_t{3}, std::size_t{40}, std::size_t{64},
                                   std::size_t{4096}, good.size() / 2, good.size() - 1}) {
    const std::string file =
        test_support::WriteTempFile(fmt::format("truncated_{}.so", length), good.substr(0, length));
    ExpectPluginError([&] { PluginLibrary::Open(file); }, PluginErrorKind::kNotAPlugin,
                      {file, "not a shared library", "truncated or corrupt ELF"});
  }
  std::string exec = good;
  const std::uint16_t et_exec = ET_EXEC;
  std::memcpy(exec.data() + offsetof(Elf64_Ehdr, e_type), &et_exec, 2);
  const std::string exec_file = test_support::WriteTempFile("exec.so", exec);
  ExpectPluginError([&] { PluginLibrary::Open(exec_file); }, PluginErrorKind::kNotAPlugin,
                    {exec_file, "not a shared library (an ELF executable (ET_EXEC))"});
#if defined(__x86_64__)
  std::string arm = good;
  const std::uint16_t aarch64 = EM_AARCH64;
  std::memcpy(arm.data() + offsetof(Elf64_Ehdr, e_machine), &aarch64, 2);
  const std::string arm_file = test_support::WriteTempFile("aarch64.so", arm);
  ExpectPluginError([&] { PluginLibrary::Open(arm_file); }, PluginErrorKind::kLoadFailed,
                    {arm_file,
                     "built for 64-bit little-endian AArch64, this is 64-bit "
                     "little-endian x86-64"});
#endif
}

// A plugin whose section headers were stripped (the dynamic linker never reads them) still
// loads: its entry point is found through PT_DYNAMIC.
TEST(PluginLoader, GoodPluginWithoutSectionHeadersLoads) {
  std::string bytes = ReadBytes(TestPlugin("good"));
  ASSERT_GE(bytes.size(), sizeof(Elf64_Ehdr));
  Elf64_Ehdr header;
  std::memcpy(&header, bytes.data(), sizeof header);
  header.e_shoff = 0;
  header.e_shnum = 0;
  header.e_shstrndx = SHN_UNDEF;
  std::memcpy(bytes.data(), &header, sizeof header);
  const std::string file = test_support::WriteTempFile("libgood_no_sections.so", bytes);
  const auto library = PluginLibrary::Open(file);
  EXPECT_EQ(library->name(), "good");
  EXPECT_EQ(library->descriptor().layout_fingerprint, kLayoutFingerprint);
}

TEST(PluginLoader, AbiVersionMismatchReportsExpectedAndGot) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("abi_mismatch")); },
                    PluginErrorKind::kAbiMismatch,
                    {TestPlugin("abi_mismatch").string(),
                     "built against plugin ABI 99, this Ambidex loads ABI 2; rebuild the plugin"});
}

TEST(PluginLoader, LaterAbiEntryPointIsAnAbiMismatch) {
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("future_abi")); },
                    PluginErrorKind::kAbiMismatch,
                    {"built against plugin ABI 3, this Ambidex loads ABI 2", "ambidex_plugin_v3"});
}

// A plugin built before ABI 2 exports only ambidex_plugin_v1: rejected from the symbol alone
// (its entry point aborts if called, so a call would end this test process).
TEST(PluginLoader, V1OnlyPluginIsBuiltAgainstAbi1) {
  static_assert(kAbiVersion == 2);
  EXPECT_STREQ(kEntrySymbol, "ambidex_plugin_v2");
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("v1_only")); },
                    PluginErrorKind::kAbiMismatch,
                    {TestPlugin("v1_only").string() +
                         ": ABI version mismatch: built against plugin ABI 1, this Ambidex loads "
                         "ABI 2; rebuild the plugin",
                     "ambidex_plugin_v1"});
}

// The stale plugin is refused from its file's dynamic symbol table, before dlopen: its static
// initializer (which writes AMBIDEX_TEST_LOAD_MARKER) must not have run. The control at the end
// shows that a dlopen of it does run the initializer, so the first half can fail.
TEST(PluginLoader, V1OnlyPluginIsRefusedBeforeItsStaticInitializersRun) {
  const fs::path marker = test_support::TestTempDir() / "v1_only_initializer_ran";
  fs::remove(marker);
  ASSERT_EQ(::setenv("AMBIDEX_TEST_LOAD_MARKER", marker.c_str(), 1), 0);
  ExpectPluginError([] { PluginLibrary::Open(TestPlugin("v1_only")); },
                    PluginErrorKind::kAbiMismatch,
                    {TestPlugin("v1_only").string() +
                     ": ABI version mismatch: built against plugin ABI 1, this Ambidex loads "
                     "ABI 2; rebuild the plugin (it exports ambidex_plugin_v1, not "
                     "ambidex_plugin_v2)"});
  ComponentRegistry registry;
  EXPECT_THROW(registry.LoadPlugin(TestPlugin("v1_only")), PluginError);
  EXPECT_EQ(registry.LoadAll({fs::path(AMBIDEX_TEST_PLUGIN_DIR)}).size(), 8u);
  EXPECT_FALSE(fs::exists(marker)) << "v1_only was loaded (its static initializer ran)";

  void* handle = dlopen(TestPlugin("v1_only").c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(handle, nullptr) << dlerror();
  EXPECT_TRUE(fs::exists(marker)) << "the initializer did not mark the load";
  dlclose(handle);
  ::unsetenv("AMBIDEX_TEST_LOAD_MARKER");
}

TEST(PluginLoader, WrongLayoutFingerprintIsAnAbiMismatchNamingBoth) {
  ExpectPluginError(
      [] { PluginLibrary::Open(TestPlugin("wrong_fingerprint")); }, PluginErrorKind::kAbiMismatch,
      {TestPlugin("wrong_fingerprint").string(), "layout fingerprint", "0x0123456789abcdef",
       fmt::format("{:#018x}", kLayoutFingerprint), "rebuild the plugin"});
  ComponentRegistry registry;
  EXPECT_THROW(registry.LoadPlugin(TestPlugin("wrong_fingerprint")), PluginError);
  EXPECT_TRUE(registry.plugins().empty());
}

TEST(PluginLoader, AnotherStringAbiIsAnAbiMismatchFromTheFileAlone) {
  const fs::path plugin = fs::path(AMBIDEX_ABI_PLUGIN_DIR) / "libstring_abi.so";
  const fs::path marker = fs::path(::testing::TempDir()) / "ambidex_string_abi_marker";
  fs::remove(marker);
  ::setenv("AMBIDEX_TEST_LOAD_MARKER", marker.c_str(), 1);
  const ElfExports exports = ReadElfExports(plugin);
  EXPECT_EQ(exports.Constant(kStringAbiSymbol), std::optional<std::uint64_t>(0));
  ExpectPluginError([&] { PluginLibrary::Open(plugin); }, PluginErrorKind::kAbiMismatch,
                    {plugin.string() + ": ABI version mismatch: built with "
                                       "_GLIBCXX_USE_CXX11_ABI=0, this Ambidex with 1: rebuild "
                                       "the plugin with the same standard library ABI"});
  EXPECT_FALSE(fs::exists(marker)) << "string_abi was loaded (its static initializer ran)";
  ::unsetenv("AMBIDEX_TEST_LOAD_MARKER");
}

TEST(PluginLoader, GoodPluginCarriesThisFrameworksVersionAndFingerprint) {
  // In the file, readable before dlopen: the constants AMBIDEX_REGISTER_PLUGIN exports.
  const ElfExports exports = ReadElfExports(TestPlugin("good"));
  EXPECT_EQ(exports.Constant(kLayoutSymbol), std::optional<std::uint64_t>(kLayoutFingerprint));
  EXPECT_EQ(exports.Constant(kStringAbiSymbol),
            std::optional<std::uint64_t>(static_cast<std::uint32_t>(kStringAbi)));
  EXPECT_EQ(exports.Constant("ambidex_plugin_v2"), std::nullopt);  // a function, no constant
  const auto library = PluginLibrary::Open(TestPlugin("good"));
  EXPECT_EQ(library->descriptor().abi_version, kAbiVersion);
  EXPECT_EQ(library->descriptor().layout_fingerprint, kLayoutFingerprint);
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
  // not_a_plugin, undefined_symbol, v1_only, wrong_fingerprint.
  EXPECT_EQ(errors.size(), 8u);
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

// ---- the layout fingerprint ----

constexpr std::array<LayoutItem, 3> kSample{{{24, 8}, {16, 8}, {4, 4}}};

TEST(LayoutFingerprint, IsAConstantOfTheItemsInOrder) {
  static_assert(FingerprintLayout(kSample) == FingerprintLayout(kSample));
  constexpr std::array<LayoutItem, 3> swapped{{{16, 8}, {24, 8}, {4, 4}}};
  constexpr std::array<LayoutItem, 2> shorter{{{24, 8}, {16, 8}}};
  constexpr std::array<LayoutItem, 3> other_align{{{24, 8}, {16, 16}, {4, 4}}};
  EXPECT_NE(FingerprintLayout(kSample), FingerprintLayout(swapped));
  EXPECT_NE(FingerprintLayout(kSample), FingerprintLayout(shorter));
  EXPECT_NE(FingerprintLayout(kSample), FingerprintLayout(other_align));
  // The toolchain items are part of what the descriptors carry.
  EXPECT_NE(FingerprintWithToolchain(kSample), FingerprintLayout(kSample));
}

// What happened between ABI 1 and 2: a reader base gained a buffer and a busy flag.
struct ReaderBeforeBuffer {
  std::string topic;
  std::uint32_t id;
  transport::Entity topic_entity, reader;
};
struct ReaderWithBuffer {
  std::string topic;
  std::uint32_t id;
  const void* descriptor;
  std::unique_ptr<unsigned char[]> buffer;
  std::atomic<bool> busy;
  transport::Entity topic_entity, reader;
};

TEST(LayoutFingerprint, ChangesWhenAListedTypesSizeChanges) {
  constexpr std::array<LayoutItem, 2> before{SizeAlign<std::string>(),
                                             SizeAlign<ReaderBeforeBuffer>()};
  constexpr std::array<LayoutItem, 2> after{SizeAlign<std::string>(),
                                            SizeAlign<ReaderWithBuffer>()};
  EXPECT_NE(FingerprintLayout(before), FingerprintLayout(after));
  // Every item of the component list counts: growing any one type by 8 bytes (or changing its
  // alignment) changes the fingerprint the descriptor must carry.
  const std::vector<LayoutItem> items(std::begin(kComponentLayout), std::end(kComponentLayout));
  ASSERT_EQ(FingerprintWithToolchain(items), kLayoutFingerprint);
  for (std::size_t i = 0; i < items.size(); ++i) {
    std::vector<LayoutItem> grown = items;
    grown[i].first += 8;
    EXPECT_NE(FingerprintWithToolchain(grown), kLayoutFingerprint) << "item " << i;
    std::vector<LayoutItem> realigned = items;
    realigned[i].second *= 2;
    EXPECT_NE(FingerprintWithToolchain(realigned), kLayoutFingerprint) << "item " << i;
  }
}

TEST(LayoutFingerprint, ListsTheBoundaryTypes) {
  const auto has = [](LayoutItem item) {
    return std::find(std::begin(kComponentLayout), std::end(kComponentLayout), item) !=
           std::end(kComponentLayout);
  };
  EXPECT_TRUE(has(SizeAlign<ambidex_plugin_descriptor>()));
  EXPECT_TRUE(has(SizeAlign<component::Component>()));
  EXPECT_TRUE(has(SizeAlign<component::ComponentOptions>()));
  EXPECT_TRUE(has(SizeAlign<component::ParamSpec>()));
  EXPECT_TRUE(has(SizeAlign<component::ParamValue>()));
  EXPECT_TRUE(has(SizeAlign<transport::ReaderBase>()));
  EXPECT_TRUE(has(SizeAlign<transport::WriterBase>()));
  EXPECT_TRUE(has(SizeAlign<std::string>()));
  EXPECT_TRUE(has(SizeAlign<std::vector<double>>()));
  EXPECT_TRUE(has(AMBIDEX_LAYOUT_MEMBER(ambidex_plugin_descriptor, layout_fingerprint)));
  EXPECT_EQ(offsetof(ambidex_plugin_descriptor, layout_fingerprint), 8u);
#if defined(__GLIBCXX__)
  EXPECT_NE(std::find(std::begin(kToolchainLayout), std::end(kToolchainLayout),
                      LayoutItem{1, __GLIBCXX__}),
            std::end(kToolchainLayout));
  EXPECT_NE(std::find(std::begin(kToolchainLayout), std::end(kToolchainLayout),
                      LayoutItem{2, _GLIBCXX_USE_CXX11_ABI}),
            std::end(kToolchainLayout));
#endif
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
