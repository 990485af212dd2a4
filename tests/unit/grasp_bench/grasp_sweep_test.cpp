#include "tools/bench/grasp_sweep.hpp"

#include <gtest/gtest.h>

namespace ambidex::bench {
namespace {

GraspSweepRun Lifted(const std::string& family, double error_mm, double shift_mm, double plan_ms) {
  GraspSweepRun r;
  r.family = family;
  r.scene_file = family + ".yaml";
  r.run.seed = 1;
  r.run.lifted = true;
  r.run.outcome = "lifted";
  r.run.final_tcp_error_mm = error_mm;
  r.run.summary = {{"object_shift_mm", shift_mm},
                   {"planning_ms", plan_ms * 0.5},
                   {"smoothing_ms", plan_ms * 0.5},
                   {"marker_visible_at_close", true}};
  return r;
}

GraspSweepRun Failed(const std::string& family, const std::string& outcome,
                     nlohmann::json summary = nlohmann::json::object()) {
  GraspSweepRun r;
  r.family = family;
  r.scene_file = family + "_7.yaml";
  r.scene_seed = 7;
  r.run.seed = 3;
  r.run.outcome = outcome;
  r.run.summary = std::move(summary);
  return r;
}

TEST(GraspSweep, EveryFailureGetsItsClass) {
  const auto cls = [](const std::string& outcome, nlohmann::json s = nlohmann::json::object()) {
    return ClassifyRun(Failed("open", outcome, std::move(s)).run);
  };
  EXPECT_EQ(ClassifyRun(Lifted("open", 1, 0, 1).run), FailureClass::kNone);
  EXPECT_EQ(cls("plan failed: no_ik_solution"), FailureClass::kNoIk);
  EXPECT_EQ(cls("plan failed: timeout"), FailureClass::kTimeout);
  EXPECT_EQ(cls("timeout: approaching took longer than 60 s"), FailureClass::kTimeout);
  EXPECT_EQ(cls("approach failed: stalled: joint elbow_left is blocked 51.0 mrad from its goal"),
            FailureClass::kStall);
  EXPECT_EQ(cls("approach stopped: collision force"), FailureClass::kCollisionStop);
  // A recovery's later trouble does not change the class of the first failure.
  EXPECT_EQ(cls("approach stopped: collision force (filtered |F| 86.6 N) (recovery 1: back-off "
                "failed: stalled: joint elbow_right is blocked)"),
            FailureClass::kCollisionStop);
  EXPECT_EQ(cls("approach failed: stalled: joint wrist_2_right is 117.3 mrad from its goal "
                "(recovery 1: plan failed: no_ik_solution)"),
            FailureClass::kStall);
  EXPECT_EQ(cls("approach failed: stalled: joint x (after 2 recovery attempts)"),
            FailureClass::kStall);
  EXPECT_EQ(cls("timeout: waiting_for_scene took longer than 30 s"), FailureClass::kTargetNotSeen);
  EXPECT_EQ(cls("target not seen: 9 head poses searched"), FailureClass::kTargetNotSeen);
  EXPECT_EQ(cls("grasp not taken: hand left closed on nothing", {{"object_shift_mm", 45.0}}),
            FailureClass::kObjectPushed);
  EXPECT_EQ(cls("grasp not taken: hand left closed on nothing",
                {{"object_shift_mm", 1.0}, {"marker_visible_at_close", false}}),
            FailureClass::kMarkerLost);
  EXPECT_EQ(cls("grasp not taken: hand left closed on nothing",
                {{"object_shift_mm", 1.0}, {"marker_visible_at_close", true}}),
            FailureClass::kGraspMissed);
  EXPECT_EQ(cls("lift: no lift path"), FailureClass::kLiftFailed);
  EXPECT_EQ(cls("component 'x' failed: y"), FailureClass::kOther);
}

TEST(GraspSweep, AnUnreachableSceneIsAsPromisedOnlyWhenItFailsWithoutIk) {
  GraspSweepRun no_ik = Failed("unreachable", "plan failed: no_ik_solution");
  no_ik.expect_failure = true;
  GraspSweepRun timeout = Failed("unreachable", "plan failed: timeout");
  timeout.expect_failure = true;
  GraspSweepRun lifted = Lifted("unreachable", 1, 0, 1);
  lifted.expect_failure = true;
  EXPECT_TRUE(AsPromised(no_ik));
  EXPECT_FALSE(AsPromised(timeout));
  EXPECT_FALSE(AsPromised(lifted));
  EXPECT_FALSE(AsPromised(Failed("open", "plan failed: no_ik_solution")));
}

TEST(GraspSweep, FiguresPerFamilyAndPooledOverTheFamiliesThatLift) {
  std::vector<GraspSweepRun> runs = {
      Lifted("open", 1.0, 0.5, 0.2), Lifted("open", 3.0, 1.0, 0.4), Lifted("open", 7.0, 6.0, 0.6),
      Failed("cluttered", "approach stopped: collision force"), Lifted("cluttered", 2.0, 0.0, 1.0)};
  for (std::size_t i : {3u, 4u})
    runs[i].run.summary["recoveries"] = nlohmann::json::array({{{"attempt", 1}}});
  GraspSweepRun u = Failed("unreachable", "plan failed: no_ik_solution");
  u.expect_failure = true;
  runs.push_back(u);
  const nlohmann::json j = GraspSweepJson(runs);
  const nlohmann::json& open = j["families"]["open"];
  EXPECT_EQ(open["runs"], 3);
  EXPECT_EQ(open["as_promised"], 3);
  EXPECT_DOUBLE_EQ(open["error_mm"]["median"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(open["error_mm"]["max"].get<double>(), 7.0);
  EXPECT_NEAR(open["below_5mm"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(open["shift_below_5mm"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(open["max_shift_without_stop_mm"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(open["plan_ms"]["median"].get<double>(), 0.4);
  EXPECT_EQ(j["families"]["cluttered"]["classes"]["collision_stop"], 1);
  // Runs whose task recovered from a stop, and how many of them lifted.
  EXPECT_EQ(j["families"]["cluttered"]["recovering"], 2);
  EXPECT_EQ(j["families"]["cluttered"]["recovered"], 1);
  EXPECT_EQ(open["recovering"], 0);
  EXPECT_EQ(j["families"]["unreachable"]["as_promised"], 1);
  EXPECT_EQ(j["families"]["unreachable"]["classes"]["no_ik"], 1);
  // Pooled: the five runs of the families that must lift, four of them lifted.
  EXPECT_EQ(j["pooled"]["runs"], 5);
  EXPECT_EQ(j["pooled"]["as_promised"], 4);
  ASSERT_EQ(j["failures"].size(), 1u);
  EXPECT_EQ(j["failures"][0]["class"], "collision_stop");
  EXPECT_EQ(j["failures"][0]["rerun"], "ambidex demo cluttered_7.yaml --seed 3");
  EXPECT_EQ(j["runs"].size(), runs.size());
  EXPECT_EQ(j["runs"][3]["class"], "collision_stop");
}

TEST(GraspSweep, TextNamesEveryFailureWithItsRerunCommand) {
  const std::vector<GraspSweepRun> runs = {Lifted("narrow", 1.0, 0.5, 0.2),
                                           Failed("narrow", "plan failed: no_ik_solution")};
  const std::string text = GraspSweepText(runs);
  EXPECT_NE(text.find("narrow"), std::string::npos);
  EXPECT_NE(text.find("FAILED narrow [no_ik] narrow_7.yaml"), std::string::npos) << text;
  EXPECT_NE(text.find("rerun: ambidex demo narrow_7.yaml --seed 3"), std::string::npos) << text;
  const report::Figure fig = GraspSweepFigure(runs);
  ASSERT_EQ(fig.panels.size(), 4u);
  EXPECT_EQ(fig.panels[1].series[0].points.size(), 1u);  // one lift's error
}

}  // namespace
}  // namespace ambidex::bench
