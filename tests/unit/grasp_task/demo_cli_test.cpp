// `ambidex demo` input handling (exit 2 with the offending file or option named), without
// running the scenario: a missing or invalid scene, bad options, a graph that does not validate.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::test_support {
namespace {

const std::string kSource = AMBIDEX_SOURCE_DIR;

TEST(DemoCli, MissingSceneIsBadInput) {
  const auto r = RunAmbidex("demo /nonexistent/scene.yaml --json", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/scene.yaml"), std::string::npos) << r.out;
}

TEST(DemoCli, InvalidSceneIsBadInputWithItsPosition) {
  const auto path = test_support::TestTempDir() / "bad_scene.yaml";
  std::ofstream(path) << "robot: ../robots/armar3/armar3.urdf\ncolour: red\n";
  const auto r = RunAmbidex("demo " + path.string(), Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(path.string() + ":"), std::string::npos) << r.out;
  std::filesystem::remove(path);
}

TEST(DemoCli, BadOptionsAreBadInput) {
  const std::string scene = kSource + "/scenes/kitchen.yaml";
  auto r = RunAmbidex("demo " + scene + " --timeout -1", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--timeout"), std::string::npos) << r.out;
  r = RunAmbidex("demo " + scene + " --realtime-factor -2", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  r = RunAmbidex("demo " + scene + " --seed notanumber", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  r = RunAmbidex("demo " + scene + " --no-such-option", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

TEST(DemoCli, BadSeedListsAreBadInput) {
  const std::string scene = kSource + "/scenes/kitchen.yaml";
  for (const char* seeds : {"8-1", "1,x", "1,,2", "1-3,2"}) {
    const auto r = RunAmbidex("demo " + scene + " --json --seeds " + seeds, Stderr::kMerge);
    EXPECT_EQ(r.exit_code, 2) << seeds << "\n" << r.out;
    EXPECT_NE(r.out.find("--seeds"), std::string::npos) << seeds << "\n" << r.out;
  }
  auto r = RunAmbidex("demo " + scene + " --seeds 1-2 --seed 3", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  r = RunAmbidex("demo " + scene + " --seeds 1-2 --domain 7", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--domain"), std::string::npos) << r.out;
  r = RunAmbidex("demo /nonexistent/scene.yaml --seeds 1-2", Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

TEST(DemoCli, GraphThatDoesNotValidateIsBadInput) {
  const auto path = test_support::TestTempDir() / "graph.yaml";
  std::ofstream(path) << "args: {scene: {}, seed: {}, visual_correction: {}}\n"
                         "processes:\n"
                         "  - name: p\n"
                         "    components:\n"
                         "      - {type: no::SuchType, name: x}\n";
  const auto r = RunAmbidex("demo " + kSource + "/scenes/kitchen.yaml --graph " + path.string(),
                            Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("no::SuchType"), std::string::npos) << r.out;
  std::filesystem::remove(path);
}

TEST(DemoCli, HelpNamesTheOptions) {
  const auto r = RunAmbidex("demo --help");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  for (const char* o : {"--seed", "--seeds", "--report", "--no-visual-correction", "--json"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
}

}  // namespace
}  // namespace ambidex::test_support
