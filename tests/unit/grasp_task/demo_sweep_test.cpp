// The demo sweep's pieces (tools/report/demo_sweep.hpp): the --seeds list syntax with its bad
// input named, and the per-seed summary with the success rate.
#include "tools/report/demo_sweep.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/common/error.hpp"

namespace ambidex::report {
namespace {

using Seeds = std::vector<std::uint64_t>;

TEST(SeedListTest, RangesAndListsKeepTheirOrder) {
  EXPECT_EQ(ParseSeedList("1-8"), (Seeds{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(ParseSeedList("5"), (Seeds{5}));
  EXPECT_EQ(ParseSeedList("3,1,2"), (Seeds{3, 1, 2}));
  EXPECT_EQ(ParseSeedList(" 2-4, 7 ,0"), (Seeds{2, 3, 4, 7, 0}));
  EXPECT_EQ(ParseSeedList("6-6"), (Seeds{6}));
}

/// The message of the InputError that ParseSeedList throws for `text` ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseSeedList(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SeedListTest, BadListsAreInputErrorsNamingTheOptionAndItem) {
  for (const char* bad : {"", " ", "1,", ",1", "1,,2", "x", "1-x", "-3", "1-", "2.5", "8-1",
                          "1,2,1", "1-3,2", "0-5000", "99999999999999999999999"}) {
    const std::string e = ErrorOf(bad);
    EXPECT_FALSE(e.empty()) << "'" << bad << "' was accepted";
    EXPECT_EQ(e.rfind("--seeds: ", 0), 0u) << e;
  }
  EXPECT_NE(ErrorOf("8-1").find("'8-1' ends below its start"), std::string::npos);
  EXPECT_NE(ErrorOf("1,x").find("'x'"), std::string::npos);
  EXPECT_NE(ErrorOf("1-3,2").find("seed 2 appears twice"), std::string::npos);
}

SweepRun MakeRun(std::uint64_t seed, bool lifted, const std::string& outcome) {
  SweepRun r;
  r.seed = seed;
  r.lifted = lifted;
  r.outcome = outcome;
  r.eef = lifted ? "left" : "";
  r.grasp = lifted ? "l_side_30" : "";
  r.final_tcp_error_mm = lifted ? 2.5 : -1.0;
  r.summary = {{"seed", seed}, {"object_lifted", lifted}};
  return r;
}

TEST(SweepSummaryTest, JsonHasEveryRunAndTheSuccessRate) {
  const std::vector<SweepRun> runs = {MakeRun(1, true, "lifted"),
                                      MakeRun(2, false, "plan failed: invalid_start"),
                                      MakeRun(3, true, "lifted"), MakeRun(4, true, "lifted")};
  EXPECT_DOUBLE_EQ(SuccessRate(runs), 0.75);
  const nlohmann::json j = SweepJson("scenes/kitchen.yaml", runs);
  EXPECT_EQ(j["scene"], "scenes/kitchen.yaml");
  EXPECT_EQ(j["seeds"], nlohmann::json({1, 2, 3, 4}));
  EXPECT_EQ(j["lifted"], 3);
  EXPECT_EQ(j["runs_total"], 4);
  EXPECT_DOUBLE_EQ(j["success_rate"].get<double>(), 0.75);
  ASSERT_EQ(j["runs"].size(), 4u);
  EXPECT_EQ(j["runs"][1]["seed"], 2);
  EXPECT_FALSE(j["runs"][1]["object_lifted"].get<bool>());

  const std::string text = SweepText("scenes/kitchen.yaml", runs);
  EXPECT_NE(text.find("success rate 3/4 (75 %)"), std::string::npos) << text;
  EXPECT_NE(text.find("plan failed: invalid_start"), std::string::npos) << text;
  EXPECT_NE(text.find("left / l_side_30"), std::string::npos) << text;
}

TEST(SweepSummaryTest, NoRunsIsARateOfZero) {
  EXPECT_DOUBLE_EQ(SuccessRate({}), 0.0);
  EXPECT_EQ(SweepJson("s", {})["runs_total"], 0);
}

}  // namespace
}  // namespace ambidex::report
