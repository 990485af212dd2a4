// `ambidex bench plan` end to end on the kitchen scene: the JSON contract of docs/json-outputs.md
// ("ambidex bench plan", without peer fields), consistent statistics, and exit 2 on bad input.
#include <gtest/gtest.h>

#include "tests/support/run_tool.hpp"

#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace {

const std::string kRoot = AMBIDEX_SOURCE_DIR;
const std::string kAmbidex = AMBIDEX_BINARY_DIR "/bin/ambidex";

using ::ambidex::test_support::RunAmbidex;
using Output = ::ambidex::test_support::ToolResult;

void ExpectSummary(const nlohmann::json& j, const std::string& key) {
  SCOPED_TRACE(key);
  ASSERT_TRUE(j.contains(key));
  const nlohmann::json& s = j.at(key);
  for (const char* f : {"median", "mean", "p95", "max"}) {
    ASSERT_TRUE(s.contains(f)) << f;
    ASSERT_TRUE(s.at(f).is_number()) << f;
    EXPECT_GE(s.at(f).get<double>(), 0.0) << f;
  }
  EXPECT_LE(s.at("median").get<double>(), s.at("max").get<double>());
  EXPECT_LE(s.at("p95").get<double>(), s.at("max").get<double>());
  EXPECT_LE(s.at("mean").get<double>(), s.at("max").get<double>());
}

class BenchPlanCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kAmbidex)) << kAmbidex << " is not built";
  }
};

TEST_F(BenchPlanCommandTest, KitchenJsonHasTheContractFields) {
  const Output o = RunAmbidex("bench plan " + kRoot +
                              "/scenes/kitchen.yaml --runs 5 --threads 1 --timeout-ms 2000 --json");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("runs").get<int>(), 5);
  EXPECT_NE(j.at("scene").get<std::string>().find("kitchen.yaml"), std::string::npos);
  const double rate = j.at("success_rate").get<double>();
  EXPECT_GT(rate, 0.0);
  EXPECT_LE(rate, 1.0);
  EXPECT_GE(j.at("ik_solutions_mean").get<double>(), 1.0);  // a success needs an IK solution
  for (const char* key :
       {"planning_ms", "smoothing_ms", "total_ms", "raw_path_length", "path_length"}) {
    ExpectSummary(j, key);
  }
  EXPECT_GT(j.at("raw_path_length").at("median").get<double>(), 0.0);
  EXPECT_LE(j.at("path_length").at("median").get<double>(),
            j.at("raw_path_length").at("median").get<double>() + 1e-9);
  // total = planning + smoothing per run, so its max is at least either part's median.
  EXPECT_GE(j.at("total_ms").at("max").get<double>(),
            j.at("planning_ms").at("median").get<double>());
  EXPECT_FALSE(j.contains("peer"));
  EXPECT_FALSE(j.contains("speedup_total_median"));
}

TEST_F(BenchPlanCommandTest, SameSeedsSamePathLengths) {
  const std::string args =
      "bench plan " + kRoot + "/scenes/kitchen.yaml --runs 3 --threads 1 --seed 11 --json";
  const Output a = RunAmbidex(args);
  const Output b = RunAmbidex(args);
  ASSERT_EQ(a.exit_code, 0) << a.out;
  ASSERT_EQ(b.exit_code, 0) << b.out;
  const nlohmann::json ja = nlohmann::json::parse(a.out);
  const nlohmann::json jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja.at("success_rate"), jb.at("success_rate"));
  EXPECT_EQ(ja.at("path_length"), jb.at("path_length"));
  EXPECT_EQ(ja.at("raw_path_length"), jb.at("raw_path_length"));
}

TEST_F(BenchPlanCommandTest, TextOutputIsTableOne) {
  const Output o = RunAmbidex("bench plan " + kRoot + "/scenes/kitchen.yaml --runs 2 --threads 1");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  for (const char* row : {"IK solutions", "planning", "smoothing", "total", "raw path length",
                          "smoothed / raw", "straight / raw", "median", "p95", "success"}) {
    EXPECT_NE(o.out.find(row), std::string::npos) << row << "\n" << o.out;
  }
}

TEST_F(BenchPlanCommandTest, UnreachableSceneExitsOne) {
  const Output o = RunAmbidex("bench plan " + kRoot +
                              "/scenes/kitchen_unreachable.yaml --runs 2 --timeout-ms 200 --json");
  ASSERT_EQ(o.exit_code, 1) << o.out;
  EXPECT_EQ(nlohmann::json::parse(o.out).at("success_rate").get<double>(), 0.0);
}

#ifdef AMBIDEX_HAVE_OMPL
// --peer ompl: both planners solve in the same run; the peer block has the fields of
// docs/json-outputs.md plus the IK goal-set time, and the speedups are the ratios of the printed
// medians and p95s.
TEST_F(BenchPlanCommandTest, PeerOmplJsonHasThePeerFieldsAndBothSolve) {
  const Output o = RunAmbidex("bench plan " + kRoot +
                              "/scenes/kitchen.yaml --runs 4 --threads 1 --peer ompl --json");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_GT(j.at("success_rate").get<double>(), 0.0);
  ASSERT_TRUE(j.contains("peer"));
  const nlohmann::json& p = j.at("peer");
  EXPECT_EQ(p.at("name"), "ompl-rrtconnect");
  EXPECT_GT(p.at("success_rate").get<double>(), 0.0);
  EXPECT_LE(p.at("success_rate").get<double>(), 1.0);
  EXPECT_GE(p.at("ik_solutions_mean").get<double>(), 1.0);  // OMPL got a non-empty goal set
  for (const char* key : {"planning_ms", "smoothing_ms", "total_ms", "raw_path_length",
                          "path_length", "ik_ms", "total_without_ik_ms"}) {
    ExpectSummary(p, key);
  }
  EXPECT_GT(p.at("planning_ms").at("median").get<double>(), 0.0);
  EXPECT_GT(p.at("ik_ms").at("median").get<double>(), 0.0);
  EXPECT_LE(p.at("path_length").at("median").get<double>(),
            p.at("raw_path_length").at("median").get<double>() + 1e-9);
  const auto med = [](const nlohmann::json& x, const char* k) {
    return x.at(k).at("median").get<double>();
  };
  const auto p95 = [](const nlohmann::json& x, const char* k) {
    return x.at(k).at("p95").get<double>();
  };
  EXPECT_NEAR(j.at("speedup_total_median").get<double>(), med(p, "total_ms") / med(j, "total_ms"),
              1e-9);
  EXPECT_NEAR(j.at("speedup_total_p95").get<double>(), p95(p, "total_ms") / p95(j, "total_ms"),
              1e-9);
  EXPECT_NEAR(j.at("speedup_without_ik_median").get<double>(),
              med(p, "total_without_ik_ms") / med(j, "total_ms"), 1e-9);
  EXPECT_NEAR(j.at("speedup_planning_median").get<double>(),
              med(p, "planning_ms") / med(j, "planning_ms"), 1e-9);
  // The peer's total includes its IK time: at least the goal-set median.
  EXPECT_GE(p.at("total_ms").at("max").get<double>(), med(p, "ik_ms"));
}

TEST_F(BenchPlanCommandTest, PeerOmplTextIsSideBySide) {
  const Output o =
      RunAmbidex("bench plan " + kRoot + "/scenes/kitchen.yaml --runs 2 --threads 1 --peer ompl");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  for (const char* row : {"ompl-rrtconnect", "ratio", "total ms (peer + IK)", "peer IK goal set ms",
                          "success: ambidex"}) {
    EXPECT_NE(o.out.find(row), std::string::npos) << row << "\n" << o.out;
  }
}
#endif

TEST_F(BenchPlanCommandTest, BadInputExitsTwo) {
  const std::string kitchen = kRoot + "/scenes/kitchen.yaml";
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --runs 0").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --runs abc").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --timeout-ms -1").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --threads -2").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kRoot + "/scenes/no_such_scene.yaml").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --peer moveit").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --partial 1.5").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --shortcut-idle -1").exit_code, 2);
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --goal-bound -1").exit_code, 2);
  // Goal choice would cut off the approach line: it needs --approach 0, and says so.
  const Output choice = RunAmbidex("bench plan " + kitchen + " --goal-choice --runs 1",
                                   ::ambidex::test_support::Stderr::kMerge);
  EXPECT_EQ(choice.exit_code, 2);
  EXPECT_NE(choice.out.find("--approach 0"), std::string::npos) << choice.out;
  EXPECT_EQ(RunAmbidex("bench plan " + kitchen + " --approach 0.5").exit_code, 2);
}

TEST_F(BenchPlanCommandTest, GoalBoundAndGoalChoiceRunAndPrintTheNearestGoalRow) {
  // --goal-bound adds the (sampled) nearest-goal row; --goal-choice keeps every run successful.
  const Output o = RunAmbidex("bench plan " + kRoot +
                              "/scenes/kitchen.yaml --runs 3 --threads 1 --goal-bound 2 "
                              "--goal-choice --approach 0 --no-progress");
  ASSERT_EQ(o.exit_code, 0) << o.out;
  EXPECT_NE(o.out.find("(3/3)"), std::string::npos) << o.out;
  const std::string row = "nearest goal / raw";
  const std::size_t at = o.out.find(row);
  ASSERT_NE(at, std::string::npos) << o.out;
  const double nearest = std::stod(o.out.substr(at + row.size()));
  EXPECT_GT(nearest, 0.0);
  EXPECT_LT(nearest, 2.0);
}

}  // namespace
