// `ambidex bench grasp` over ten generated kitchens (two per family, scene seeds 1 and 2, demo
// seed 1), as CI's check of the grasping system beyond the project's two kitchens. It asserts
// what the issue asks of the sweep (rates, failure classes, errors), never a time: the runs are
// lock-step, so the same build gives the same outcomes on a loaded or an idle machine.
#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex {
namespace {

TEST(GraspBench, TenGeneratedKitchensLiftOrFailAsTheirFamilyPromises) {
  const std::filesystem::path report = test_support::TestTempDir() / "grasp_bench";
  const test_support::ToolResult r = test_support::RunAmbidex(
      "bench grasp --scenes 2 --seeds 1 --no-progress --json --report " + report.string());
  const std::optional<nlohmann::json> parsed = test_support::LastJson(r.out);
  ASSERT_TRUE(parsed.has_value()) << r.out;
  const nlohmann::json& j = *parsed;
  ASSERT_EQ(j["runs"].size(), 10u);
  // Unreachable targets fail, and they fail for the right reason: no IK solution.
  const nlohmann::json& unreachable = j["families"]["unreachable"];
  EXPECT_EQ(unreachable["as_promised"], 2);
  EXPECT_EQ(unreachable["classes"]["no_ik"], 2);
  // The eight others: at most one failure, and never for a target the head could have found.
  const nlohmann::json& pooled = j["pooled"];
  EXPECT_EQ(pooled["runs"], 8);
  EXPECT_GE(pooled["as_promised"].get<int>(), 7) << j["failures"].dump(1);
  EXPECT_EQ(pooled["classes"].count("target_not_seen"), 0u) << j["failures"].dump(1);
  EXPECT_EQ(pooled["classes"].count("other"), 0u) << j["failures"].dump(1);
  // Every lift within 5 mm of its grasp; the target not pushed.
  EXPECT_LT(pooled["error_mm"]["max"].get<double>(), 5.0);
  EXPECT_LT(pooled["max_shift_without_stop_mm"].get<double>(), 20.0);
  // Every failure names its scene and how to rerun it; the exit code says whether all kept.
  for (const nlohmann::json& f : j["failures"]) {
    EXPECT_TRUE(std::filesystem::exists(f["scene"].get<std::string>())) << f.dump();
    EXPECT_NE(f["rerun"].get<std::string>().find("ambidex demo "), std::string::npos);
  }
  EXPECT_EQ(r.exit_code, j["failures"].empty() ? 0 : 1);
  EXPECT_TRUE(std::filesystem::exists(report / "grasp_sweep.svg"));
  EXPECT_TRUE(std::filesystem::exists(report / "grasp_sweep.json"));
}

// --record-failures keeps the MCAP file of each failed run and no other. The failing graph is the
// demo graph with a hand that grasps nothing (grasp_max_distance 0): every run misses its grasp,
// whatever the machine.
TEST(GraspBench, RecordFailuresKeepsTheRecordingOfEachFailedRunOnly) {
  const std::filesystem::path dir = test_support::TestTempDir() / "record_failures";
  std::filesystem::remove_all(dir);
  std::string graph = test_support::ReadFile(AMBIDEX_SOURCE_DIR "/scenes/grasp_demo.yaml");
  const std::string anchor = "          push_objects: true\n";
  ASSERT_NE(graph.find(anchor), std::string::npos);
  graph.replace(graph.find(anchor), anchor.size(), anchor + "          grasp_max_distance: 0.0\n");
  const std::string failing = test_support::WriteTempFile("no_grasp_demo.yaml", graph);
  const auto run = [&](const std::string& name, const std::string& extra) {
    return test_support::RunAmbidex(
        "bench grasp --family open --scenes 1 --no-progress --json "
        "--report " +
        (dir / name).string() + " --record-failures " + (dir / (name + "_mcap")).string() + extra);
  };
  const test_support::ToolResult bad = run("failing", " --graph " + failing);
  const std::optional<nlohmann::json> j = test_support::LastJson(bad.out);
  ASSERT_TRUE(j.has_value()) << bad.out;
  EXPECT_EQ(bad.exit_code, 1);
  ASSERT_EQ((*j)["failures"].size(), 1u) << bad.out;
  const std::string recording = (*j)["failures"][0]["recording"];
  EXPECT_TRUE(std::filesystem::exists(recording)) << recording;
  const test_support::ToolResult info = test_support::RunAmbidex("log info --json " + recording);
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const auto i = nlohmann::json::parse(info.out);
  EXPECT_TRUE(i["closed"].get<bool>());
  EXPECT_GT(i["messages"].get<int>(), 1000);
  bool has_hand_command = false;
  for (const auto& c : i["channels"])
    has_hand_command =
        has_hand_command || (c["topic"] == "robot/hand_command" && c["messages"] > 0);
  EXPECT_TRUE(has_hand_command) << info.out;  // the hand did close, on nothing

  const test_support::ToolResult good = run("passing", "");
  EXPECT_EQ(good.exit_code, 0) << good.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir / "passing_mcap"));
}

TEST(GraspBench, AnUnknownFamilyIsBadInput) {
  const test_support::ToolResult r = test_support::RunAmbidex(
      "bench grasp --family kitchen --no-progress", test_support::Stderr::kMerge);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("unknown family 'kitchen'"), std::string::npos) << r.out;
  // far is a family of the generator, but the demo does not drive the platform yet: said, not run.
  const test_support::ToolResult far = test_support::RunAmbidex(
      "bench grasp --family far --no-progress", test_support::Stderr::kMerge);
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_NE(far.out.find("--family far: the grasp demo does not drive the platform yet"),
            std::string::npos)
      << far.out;
}

}  // namespace
}  // namespace ambidex
