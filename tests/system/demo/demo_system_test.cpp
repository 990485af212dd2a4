// The end-to-end grasp (issue 5): `ambidex demo` on both kitchen scenes (the object is lifted, the
// blocked scene with the left hand, the summary JSON of docs/json-outputs.md, the report folder),
// and `ambidex launch scenes/grasp_demo.yaml` split over four OS processes completing the grasp,
// watched on task/status from this test process on a private domain.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/graph/graph_model.hpp"
#include "framework/runtime/testing/system_test.hpp"
#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::testing {
namespace {

using namespace std::chrono_literals;
using component::Qos;
using test_support::LastJson;
using test_support::RunAmbidex;
using test_support::Stderr;

const std::string kSource = AMBIDEX_SOURCE_DIR;
const std::string kKitchen = kSource + "/scenes/kitchen.yaml";

std::string ReportDir(const std::string& name) {
  const auto dir = test_support::TestTempDir() / ("demo_" + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

TEST(DemoSystem, KitchenGraspsAndLiftsTheObject) {
  const std::string report = ReportDir("kitchen");
  const auto r = RunAmbidex("demo " + kKitchen + " --json --report " + report, Stderr::kMerge);
  const auto j = LastJson(r.out);
  ASSERT_TRUE(j.has_value()) << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE((*j)["success"].get<bool>()) << r.out;
  EXPECT_TRUE((*j)["object_lifted"].get<bool>()) << r.out;
  const std::string eef = (*j)["eef"];
  EXPECT_TRUE(eef == "left" || eef == "right") << eef;
  EXPECT_FALSE((*j)["grasp"].get<std::string>().empty());
  EXPECT_GT((*j)["planning_ms"].get<double>(), 0.0);
  EXPECT_GT((*j)["execution_s"].get<double>(), 0.0);
  // The approach is the hand's path, not the head's look before it: it takes longer than the
  // 5 cm lift.
  EXPECT_GT((*j)["execution_s"].get<double>(), (*j)["lift_s"].get<double>()) << r.out;
  ASSERT_TRUE((*j)["final_tcp_error_mm"].is_number()) << r.out;
  // The hand closed where the simulation could attach the object (grasp_max_distance 5 cm).
  EXPECT_LT((*j)["final_tcp_error_mm"].get<double>(), 50.0);
  EXPECT_EQ((*j)["seed"], 1);
  for (const char* f : {"workspace.svg", "joint_velocities.svg", "errors.svg", "summary.json"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(report) / f)) << f;
  std::filesystem::remove_all(report);
}

TEST(DemoSystem, RightBlockedKitchenIsGraspedWithTheLeftHand) {
  const std::string report = ReportDir("blocked");
  const auto r = RunAmbidex(
      "demo " + kSource + "/scenes/kitchen_right_blocked.yaml --json --seed 2 --report " + report,
      Stderr::kMerge);
  const auto j = LastJson(r.out);
  ASSERT_TRUE(j.has_value()) << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ((*j)["eef"], "left") << r.out;
  EXPECT_TRUE((*j)["object_lifted"].get<bool>()) << r.out;
  EXPECT_EQ((*j)["seed"], 2);
  std::filesystem::remove_all(report);
}

TEST(DemoSystem, BelievedStartNextToThePerceivedSideboardIsPlanned) {
  // Seed 6: the encoder offsets put the believed hand inside the planner's margin of the
  // perceived sideboard; the MotionPlanning component repairs the start (before: invalid_start).
  const std::string report = ReportDir("seed6");
  const auto r =
      RunAmbidex("demo " + kKitchen + " --json --seed 6 --report " + report, Stderr::kMerge);
  const auto j = LastJson(r.out);
  ASSERT_TRUE(j.has_value()) << r.out;
  EXPECT_FALSE(j->contains("plan_reason")) << r.out;
  EXPECT_FALSE((*j)["eef"].get<std::string>().empty()) << r.out;
  EXPECT_GT((*j)["execution_s"].get<double>(), 0.0) << "the repaired plan was executed\n" << r.out;
  std::filesystem::remove_all(report);
}

TEST(DemoSystem, SeedSweepReportsEverySeedAndTheSuccessRate) {
  const std::string report = ReportDir("sweep");
  const auto r =
      RunAmbidex("demo " + kKitchen + " --json --seeds 1,2 --report " + report, Stderr::kMerge);
  const auto j = LastJson(r.out);
  ASSERT_TRUE(j.has_value()) << r.out;
  EXPECT_EQ((*j)["seeds"], nlohmann::json({1, 2})) << r.out;
  ASSERT_EQ((*j)["runs"].size(), 2u) << r.out;
  int lifted = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json& run = (*j)["runs"][i];
    EXPECT_EQ(run["seed"], i + 1);
    lifted += run["object_lifted"].get<bool>() ? 1 : 0;
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(report) /
                                        ("seed_" + std::to_string(i + 1)) / "summary.json"));
  }
  EXPECT_EQ((*j)["lifted"], lifted);
  EXPECT_EQ((*j)["runs_total"], 2);
  EXPECT_DOUBLE_EQ((*j)["success_rate"].get<double>(), lifted / 2.0);
  EXPECT_EQ(r.exit_code, lifted == 2 ? 0 : 1) << r.out;
  EXPECT_EQ(lifted, 2) << "kitchen seeds 1 and 2 lift the object\n" << r.out;
  std::filesystem::remove_all(report);
}

/// The demo graph with the `gaze` argument's default set to `mode` (fixed | hand), in the test's
/// scratch folder (the graph has no relative paths: `ambidex demo` passes the scene absolute).
std::string DemoGraphWithGaze(const std::string& mode) {
  const std::string graph = std::regex_replace(
      test_support::ReadFile(kSource + "/scenes/grasp_demo.yaml"),
      std::regex(R"(gaze: \{default: [a-z]+,)"), "gaze: {default: " + mode + ",");
  EXPECT_NE(graph.find("gaze: {default: " + mode + ","), std::string::npos);
  return test_support::WriteTempFile("grasp_demo_gaze_" + mode + ".yaml", graph);
}

TEST(DemoSystem, GazeKeepsTheHandMarkerInViewAtTheEnd) {
  // Kitchen seed kGazeSeed, head fixed and gaze: hand (the neck follows the point between the
  // hand and the target). With the head fixed this seed's right-hand marker was out of view at
  // the close until the planner changes of a369015 / 0dfc0a6 gave it another path (no kitchen
  // seed in 1-60 loses it now), so the fixed run is the reference, not the failure: with gaze
  // the marker is in view to the end, at least as often as with the head fixed, the grasp lifts
  // the object and the error stays within the target (see below). Lock-step: the same seed gives
  // the same run.
  constexpr int kGazeSeed = 8;
  nlohmann::json runs[2];
  const char* modes[2] = {"fixed", "hand"};
  for (int m = 0; m < 2; ++m) {
    const std::string report = ReportDir(std::string("gaze_") + modes[m]);
    const auto r = RunAmbidex("demo " + kKitchen + " --json --seed " + std::to_string(kGazeSeed) +
                                  " --graph " + DemoGraphWithGaze(modes[m]) + " --report " + report,
                              Stderr::kMerge);
    const auto j = LastJson(r.out);
    ASSERT_TRUE(j.has_value()) << r.out;
    EXPECT_EQ(r.exit_code, 0) << modes[m] << "\n" << r.out;
    EXPECT_TRUE((*j)["object_lifted"].get<bool>()) << modes[m] << "\n" << r.out;
    ASSERT_TRUE((*j)["marker_visible_at_close"].is_boolean()) << r.out;
    runs[m] = *j;
    std::filesystem::remove_all(report);
  }
  EXPECT_TRUE(runs[1]["marker_visible_at_close"].get<bool>()) << runs[1].dump();
  EXPECT_GE(runs[1]["marker_visible_end_fraction"].get<double>(), 0.9) << runs[1].dump();
  EXPECT_GE(runs[1]["marker_visible_end_fraction"].get<double>(),
            runs[0]["marker_visible_end_fraction"].get<double>())
      << runs[0].dump() << "\n"
      << runs[1].dump();
  // The marker in view, the final alignment averages real frames: within the 5 mm target, and
  // no worse than without beyond the alignment's noise (its standard error is about 1 mm per run,
  // so the difference of two runs has about 1.4 mm).
  EXPECT_LT(runs[1]["final_tcp_error_mm"].get<double>(), 5.0) << runs[1].dump();
  EXPECT_LE(runs[1]["final_tcp_error_mm"].get<double>(),
            runs[0]["final_tcp_error_mm"].get<double>() + 3.0)
      << runs[0].dump() << "\n"
      << runs[1].dump();
}

// `ambidex launch` of the demo graph, optionally secured: the task's last status.
void ExpectTheLaunchedGraspCompletes(const std::vector<std::string>& extra,
                                     const SystemTestOptions& options = {}) {
  SystemTest st(options);
  std::vector<std::string> args{"--arg", "scene=" + kKitchen, "--arg", "realtime_factor=1.0"};
  args.insert(args.end(), extra.begin(), extra.end());
  Process& launch = st.Launch("scenes/grasp_demo.yaml", args);
  auto status = st.Subscribe<ambidex_msgs_ComponentStatus>("task/status", Qos::Latched(10));
  std::string last_state, last_message;
  const bool done = status.WaitFor(90s, [&](const ambidex_msgs_ComponentStatus& m) {
    last_state = msgs::View(m.state);
    last_message = msgs::View(m.message);
    return last_state == "succeeded" || last_state == "failed";
  });
  ASSERT_TRUE(done) << "last task/status: " << last_state << " " << last_message << "\n"
                    << launch.Output();
  EXPECT_EQ(last_state, "succeeded") << last_message << "\n" << launch.Output();
  // Four graph processes, each its own `ambidex run --process` child of the launcher.
  for (const char* p : {"simulation", "perception", "planning", "control"})
    EXPECT_EQ(launch.ChildrenMatching(std::string("--process ") + p).size(), 1u) << p;
  EXPECT_TRUE(st.StopAll()) << launch.Output();
}

TEST(DemoSystem, LaunchedOverFourProcessesTheGraspCompletes) {
  ExpectTheLaunchedGraspCompletes({});
}

// The same with DDS Security: each process authenticated, granted only its topics, everything
// encrypted; the test watches with the whole graph's identity.
TEST(DemoSystem, LaunchedSecuredOverFourProcessesTheGraspCompletes) {
  const std::string dir = (test_support::TestTempDir() / "security").string();
  const test_support::ToolResult init =
      test_support::RunAmbidex("security init " + dir + " --graph " + kSource +
                                   "/scenes/grasp_demo.yaml --arg scene=" + kKitchen,
                               test_support::Stderr::kMerge);
  ASSERT_EQ(init.exit_code, 0) << init.out;
  ExpectTheLaunchedGraspCompletes(
      {"--arg", "security=" + dir},
      {.security = transport::SecurityFilesIn(dir, transport::kWholeGraphIdentity)});
}

TEST(DemoSystem, GraphYamlAndXmlTwinsGiveTheSameModel) {
  std::vector<graph::Diagnostic> yaml_errors, xml_errors;
  const graph::GraphModel yaml =
      graph::LoadGraph(kSource + "/scenes/grasp_demo.yaml", {}, yaml_errors);
  const graph::GraphModel xml =
      graph::LoadGraph(kSource + "/scenes/grasp_demo.xml", {}, xml_errors);
  for (const auto& e : yaml_errors)
    ADD_FAILURE() << e.ToString();
  for (const auto& e : xml_errors)
    ADD_FAILURE() << e.ToString();
  ASSERT_TRUE(yaml_errors.empty() && xml_errors.empty());
  EXPECT_EQ(graph::Describe(yaml), graph::Describe(xml));
  ASSERT_EQ(yaml.processes.size(), 4u);
  for (const char* p : {"simulation", "perception", "planning", "control"})
    EXPECT_NE(yaml.FindProcess(p), nullptr) << p;
  EXPECT_EQ(yaml.FindProcess("control")->components.size(), 3u);
}

TEST(DemoSystem, GraphValidatesAgainstThePlugins) {
  for (const char* g : {"grasp_demo.yaml", "grasp_demo.xml"}) {
    const auto r = RunAmbidex("graph validate " + kSource + "/scenes/" + g, Stderr::kMerge);
    EXPECT_EQ(r.exit_code, 0) << g << "\n" << r.out;
  }
}

}  // namespace
}  // namespace ambidex::testing
