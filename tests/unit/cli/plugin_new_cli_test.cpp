// `ambidex plugin new`: the project it writes names the plugin and the component type everywhere
// and leaves no placeholder; bad names and a folder in use are bad input (exit 2) and nothing is
// written. The install test builds the project against an installed prefix and runs its test.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::test {
namespace {

namespace fs = std::filesystem;
using test_support::ReadFile;
using test_support::RunAmbidex;
using test_support::Stderr;

TEST(PluginNew, WritesAProjectNamingThePluginAndTheTypeEverywhere) {
  const fs::path dir = test_support::TestTempDir() / "plugin_new" / "scaler";
  fs::remove_all(dir);
  const auto r = RunAmbidex("plugin new scaler --component acme::Scaler --dir " + dir.string(),
                            Stderr::kMerge);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* file : {"CMakeLists.txt", "scaler.idl", "scaler_msgs.hpp", "scaler.cpp",
                           "graph.yaml", "scaler_test.cpp", "README.md"}) {
    ASSERT_TRUE(fs::exists(dir / file)) << file << "\n" << r.out;
    const std::string text = ReadFile((dir / file).string());
    // No placeholder left (the IDL's annotations are its only '@').
    EXPECT_FALSE(std::regex_search(text, std::regex("@[A-Z]+@"))) << file;
  }
  const std::string cmake = ReadFile((dir / "CMakeLists.txt").string());
  EXPECT_NE(cmake.find("ambidex_add_messages(TARGET scaler_msgs IDL scaler.idl)"),
            std::string::npos);
  EXPECT_NE(cmake.find("ambidex_add_plugin(NAME scaler SOURCES scaler.cpp DEPS scaler_msgs)"),
            std::string::npos);
  EXPECT_NE(ReadFile((dir / "scaler.idl").string()).find("module acme {"), std::string::npos);
  EXPECT_NE(ReadFile((dir / "scaler_msgs.hpp").string())
                .find("AMBIDEX_MESSAGE_TYPE(acme_msgs_Scaled, \"acme::msgs::Scaled\""),
            std::string::npos);
  EXPECT_NE(cmake.find("PLUGINS scaler"), std::string::npos) << cmake;
  const std::string component = ReadFile((dir / "scaler.cpp").string());
  EXPECT_NE(component.find("namespace acme {"), std::string::npos);
  EXPECT_NE(component.find("class Scaler final"), std::string::npos);
  EXPECT_NE(component.find("AMBIDEX_REGISTER_PLUGIN(scaler, acme::Scaler);"), std::string::npos);
  EXPECT_NE(component.find("AMBIDEX_REGISTER_MESSAGES(acme_msgs_Scaled);"), std::string::npos);
  EXPECT_NE(ReadFile((dir / "graph.yaml").string()).find("type: acme::Scaler"), std::string::npos);
}

TEST(PluginNew, TheDefaultTypeIsTheNameCapitalizedInItsNamespace) {
  const fs::path dir = test_support::TestTempDir() / "plugin_new" / "gain";
  fs::remove_all(dir);
  const auto r = RunAmbidex("plugin new gain --dir " + dir.string(), Stderr::kMerge);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(ReadFile((dir / "gain.cpp").string()).find("kType[] = \"gain::Gain\""),
            std::string::npos);
}

TEST(PluginNew, BadNamesAndAFolderInUseAreBadInputAndWriteNothing) {
  const fs::path root = test_support::TestTempDir() / "plugin_new_bad";
  fs::remove_all(root);
  for (const std::string& args :
       {std::string("Gain-1"), std::string("gain --component gain"),
        std::string("gain --component 'acme::Sca ler'"), std::string("9lives")}) {
    const auto r =
        RunAmbidex("plugin new " + args + " --dir " + (root / "x").string(), Stderr::kMerge);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("plugin new:"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(root / "x")) << args;
  }
  fs::create_directories(root / "used");
  test_support::WriteTempFile("plugin_new_bad/used/mine.cpp", "// mine\n");
  const auto r = RunAmbidex("plugin new gain --dir " + (root / "used").string(), Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("not an empty folder"), std::string::npos) << r.out;
  EXPECT_EQ(ReadFile((root / "used" / "mine.cpp").string()), "// mine\n");
  EXPECT_FALSE(fs::exists(root / "used" / "CMakeLists.txt"));
}

}  // namespace
}  // namespace ambidex::test
