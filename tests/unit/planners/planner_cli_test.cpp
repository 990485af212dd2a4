// `ambidex plan --planner NAME` and `ambidex plugins` with planner plugins, end to end: the
// third-party "acme::via_point" (tests/unit/planners/test_plugins) found on AMBIDEX_PLUGIN_PATH
// plans an exact goal; the shipped "rrt_connect" plans a grasp on the IK goal set; an unknown
// name is bad input that names the known planners.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/run_tool.hpp"

namespace {

const std::string kRoot = AMBIDEX_SOURCE_DIR;
const std::string kAmbidex = AMBIDEX_BINARY_DIR "/bin/ambidex";
using ::ambidex::test_support::RunAmbidex;
using ::ambidex::test_support::Stderr;

class PlannerCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kAmbidex)) << kAmbidex << " is not built";
    // The test plugin first, then what ctest set (the build tree's plugin folder).
    const char* old = std::getenv("AMBIDEX_PLUGIN_PATH");
    const std::string path =
        std::string(AMBIDEX_PLANNER_TEST_PLUGIN_DIR) + (old ? std::string(":") + old : "");
    ::setenv("AMBIDEX_PLUGIN_PATH", path.c_str(), 1);
  }
};

TEST_F(PlannerCliTest, PluginsListsTheShippedAndTheThirdPartyPlanner) {
  const auto o = RunAmbidex("plugins --json");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  std::vector<std::string> names;
  for (const auto& p : j.at("planners"))
    names.push_back(p.at("name").get<std::string>());
  EXPECT_NE(std::find(names.begin(), names.end(), "rrt_connect"), names.end()) << o.out;
  EXPECT_NE(std::find(names.begin(), names.end(), "acme::via_point"), names.end()) << o.out;
  for (const auto& p : j.at("planners")) {
    if (p.at("name") == "acme::via_point") {
      EXPECT_EQ(p.at("plugin"), "acme");
    }
  }
  const auto text = RunAmbidex("plugins");
  EXPECT_NE(text.out.find("planner acme::via_point  (plugin acme)"), std::string::npos) << text.out;
}

TEST_F(PlannerCliTest, ThirdPartyPlannerPlansAnExactGoal) {
  const auto o = RunAmbidex("plan " + kRoot +
                            "/scenes/kitchen.yaml --json --eef left --planner acme::via_point "
                            "--goal shoulder_1_left=-0.5 upperarm_left=-0.3 --seed 2");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("planner"), "acme::via_point");
  EXPECT_TRUE(j.at("success").get<bool>());
  const std::vector<std::vector<double>> path = j.at("path");
  const std::vector<std::string> joints = j.at("joints");
  ASSERT_GE(path.size(), 2u);
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] == "shoulder_1_left") {
      EXPECT_DOUBLE_EQ(path.back()[i], -0.5);
    }
    if (joints[i] == "upperarm_left") {
      EXPECT_DOUBLE_EQ(path.back()[i], -0.3);
    }
  }
  EXPECT_LE(j.at("path_length").get<double>(), j.at("raw_path_length").get<double>() + 1e-9);
}

TEST_F(PlannerCliTest, ShippedRrtConnectPlansAGraspOnTheIkGoalSet) {
  const auto o =
      RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --json --planner rrt_connect --seed 3");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("planner"), "rrt_connect");
  EXPECT_GE(j.at("ik_solutions").get<int>(), 1);
  EXPECT_TRUE(j.at("grasp").is_string());
  EXPECT_FALSE(j.at("path").empty());
  // Same seed, same path.
  const auto again =
      RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --json --planner rrt_connect --seed 3");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_EQ(nlohmann::json::parse(again.out).at("path"), j.at("path"));
}

TEST_F(PlannerCliTest, UnknownPlannerIsBadInputNamingTheKnownOnes) {
  const auto o =
      RunAmbidex("plan " + kRoot + "/scenes/kitchen.yaml --planner nope", Stderr::kMerge);
  EXPECT_EQ(o.exit_code, 2) << o.out;
  EXPECT_NE(o.out.find("unknown planner 'nope'"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("rrt_connect"), std::string::npos) << o.out;
}

}  // namespace
