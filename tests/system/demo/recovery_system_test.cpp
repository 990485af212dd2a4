// The grasp task's recovery in the closed loop (issue 12): the simulated kitchen has a post in
// front of the target's right side that the perception's scene file does not have, so the planner
// never knows it. The first approach of the right hand runs into it and the reactive layer stops
// the arm on the collision force; the task backs off, re-perceives and re-plans without that
// grasp, and the left hand lifts the object. The same run without recovery fails on the stop, and
// with the right hand only every grasp meets the post until the attempts are used up. A graph copy
// of scenes/grasp_demo.yaml gives the simulation its own scene (arg true_scene).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::testing {
namespace {

using test_support::LastJson;
using test_support::RunAmbidex;
using test_support::Stderr;

const std::string kSource = AMBIDEX_SOURCE_DIR;
const std::string kKitchen = kSource + "/scenes/kitchen.yaml";

/// Replaces the one occurrence of `from` in `text`; fails the test when there is none or more.
void ReplaceOnce(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << "'" << from << "' is not in the file";
  ASSERT_EQ(text.find(from, at + 1), std::string::npos) << "'" << from << "' twice";
  text.replace(at, from.size(), to);
}

class RecoverySystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test_support::TestTempDir() / "demo_recovery";
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    // The graph: the simulation on arg true_scene, the task's eef and recovery_attempts as args.
    std::string graph = test_support::ReadFile(kSource + "/scenes/grasp_demo.yaml");
    ReplaceOnce(graph, "          scene: $(arg scene)\n          realtime_factor:",
                "          scene: $(arg true_scene)\n          realtime_factor:");
    ReplaceOnce(graph, "          visual_correction: $(arg visual_correction)\n",
                "          visual_correction: $(arg visual_correction)\n"
                "          eef: $(arg eef)\n"
                "          recovery_attempts: $(arg recovery_attempts)\n");
    ReplaceOnce(
        graph, "\nargs:\n",
        "\nargs:\n"
        "  true_scene: {default: scenes/kitchen.yaml, description: \"the simulated world\"}\n"
        "  eef: {default: any, description: \"the task's eef\"}\n"
        "  recovery_attempts: {default: 2, description: \"the task's recovery_attempts\"}\n");
    graph_ = (dir_ / "graph.yaml").string();
    std::ofstream(graph_) << graph;
    // The true kitchen: the project's, with a post standing on the sideboard in front of the
    // target's right side, 8.5 cm back from the TCP of r_side_45 along its approach: where the
    // right hand is when it reaches a grasp of that side.
    std::string world = test_support::ReadFile(kKitchen);
    ReplaceOnce(world, "robot: ../robots/", "robot: " + kSource + "/robots/");
    ReplaceOnce(world, "end_effectors: ../robots/", "end_effectors: " + kSource + "/robots/");
    ReplaceOnce(world, "obstacles:\n",
                "obstacles:\n  - {name: hidden_post, box: [0.03, 0.03, 0.2], pose: {xyz: [0.45, "
                "-0.11, 1.05], rpy: [0, 0, 0]}}\n");
    world_ = (dir_ / "true_kitchen.yaml").string();
    std::ofstream(world_) << world;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  nlohmann::json Demo(const std::string& args) {
    const auto r = RunAmbidex("demo " + kKitchen + " --graph " + graph_ +
                                  " --arg true_scene=" + world_ + " --json " + args,
                              Stderr::kMerge);
    const auto j = LastJson(r.out);
    EXPECT_TRUE(j.has_value()) << r.out;
    out_ = r.out;
    return j.value_or(nlohmann::json::object());
  }

  std::filesystem::path dir_;
  std::string graph_, world_, out_;
};

// Seed 2: the race's first plan is the right hand's, into the post (seed 1 plans the left hand).
TEST_F(RecoverySystemTest, AnApproachStoppedByAnUnseenPostBacksOffAndTheOtherHandLifts) {
  const nlohmann::json j = Demo("--seed 2");
  EXPECT_TRUE(j.value("success", false)) << out_;
  EXPECT_TRUE(j.value("object_lifted", false)) << out_;
  EXPECT_EQ(j.value("eef", ""), "left") << out_;
  ASSERT_TRUE(j.contains("recoveries")) << out_;
  ASSERT_EQ(j["recoveries"].size(), 1u) << out_;
  const nlohmann::json& r = j["recoveries"][0];
  EXPECT_EQ(r["attempt"], 1);
  EXPECT_EQ(r["cause"], "collision_stop") << r;
  const std::string status = r["status"];
  // The cause with its force, the failed grasp, and what came of it.
  EXPECT_NE(status.find("of eef right grasp r_"), std::string::npos) << status;
  EXPECT_NE(status.find("collision force (filtered |F| "), std::string::npos) << status;
  EXPECT_NE(status.find("re-planned: eef left grasp " + j.value("grasp", "?")), std::string::npos)
      << status;
  // The approach of the summary is the re-planned one, and the post was not the target.
  EXPECT_GT(j.value("execution_s", 0.0), j.value("lift_s", 0.0)) << out_;
  ASSERT_TRUE(j["object_shift_mm"].is_number()) << out_;
  EXPECT_LT(j["object_shift_mm"].get<double>(), 5.0);
}

TEST_F(RecoverySystemTest, WithoutRecoveryTheSameRunFailsOnTheCollisionStop) {
  const nlohmann::json j = Demo("--seed 2 --arg recovery_attempts=0");
  EXPECT_FALSE(j.value("success", true)) << out_;
  EXPECT_EQ(j.value("eef", ""), "right") << out_;
  EXPECT_EQ(j.value("task_message", "").rfind("approach stopped: collision force", 0), 0u) << out_;
  EXPECT_TRUE(j["recoveries"].empty()) << out_;
}

TEST_F(RecoverySystemTest, WithTheRightHandOnlyTheAttemptsAreBoundedAndEachIsRecorded) {
  const nlohmann::json j = Demo("--seed 1 --arg eef=right");
  EXPECT_FALSE(j.value("success", true)) << out_;
  const std::string message = j.value("task_message", "");
  EXPECT_EQ(message.rfind("approach stopped: collision force", 0), 0u) << message;
  EXPECT_NE(message.find("(after 2 recovery attempts)"), std::string::npos) << message;
  ASSERT_EQ(j["recoveries"].size(), 2u) << out_;
  std::string grasps;
  for (const nlohmann::json& r : j["recoveries"]) {
    EXPECT_EQ(r["cause"], "collision_stop") << r;
    const std::string s = r["status"];
    const std::size_t at = s.find("grasp ");
    ASSERT_NE(at, std::string::npos) << s;
    const std::string grasp = s.substr(at + 6, s.find(' ', at + 6) - (at + 6));
    EXPECT_EQ(grasps.find(grasp + ";"), std::string::npos) << "grasp " << grasp << " twice";
    grasps += grasp + ";";
  }
}

}  // namespace
}  // namespace ambidex::testing
