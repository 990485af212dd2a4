// Far objects (paper, section III; planar_base.hpp): a scene whose base may drive plans with the
// platform only where the arm cannot reach, in the 13 joints of platform + hip + arm with the
// weighted metric, and its paths pass a fresh checker and end at the grasp; without the platform
// the far kitchen has no IK solution.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/chain_reach.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/planning/plan_checks.hpp"

namespace ambidex::planning {
namespace {

const std::string kFar = AMBIDEX_SOURCE_DIR "/scenes/kitchen_far.yaml";
const std::string kNear = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";

GraspProblemParams WithPlatform() {
  GraspProblemParams p;
  p.platform = true;
  return p;
}

TEST(PlatformPlanning, TheScenesSayWhetherTheBaseMayDrive) {
  EXPECT_TRUE(scene::LoadScene(kFar).platform_free);
  EXPECT_FALSE(scene::LoadScene(kNear).platform_free);
  EXPECT_FALSE(
      scene::LoadScene(AMBIDEX_SOURCE_DIR "/scenes/kitchen_unreachable.yaml").platform_free);
  // Another word is refused where it stands.
  const std::string bad = (test_support::TestTempDir() / "platform_sideways.yaml").string();
  std::ifstream in(kFar);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  text.replace(text.find("platform: free"), 14, "platform: sideways");
  std::ofstream(bad) << text;
  try {
    (void)scene::LoadScene(bad);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":11:11: platform must be free or fixed, not 'sideways'"),
              std::string::npos)
        << e.what();
  }
}

TEST(PlatformPlanning, ThePlatformJoinsOnlyWhereTheArmReachesNoGrasp) {
  EXPECT_TRUE(PlatformNeeded(kFar, GraspProblemParams{}));
  EXPECT_FALSE(PlatformNeeded(kNear, GraspProblemParams{}));
  GraspProblemParams hip;
  hip.hip = true;
  EXPECT_TRUE(PlatformNeeded(kFar, hip)) << "1.56 m is beyond the hip's reach too";
}

TEST(PlatformPlanning, TheChainIsPlatformHipAndArmWithAWeightedMetric) {
  const GraspPlanningProblem problem(kFar, WithPlatform());
  EXPECT_EQ(problem.tree().link(0).name, "odom");
  const EefSetup setup = problem.MakeSetup("left");
  const auto& names = setup.task.chain->joint_names();
  ASSERT_EQ(names.size(), 13u);
  EXPECT_EQ(names[0], "platform_x");
  EXPECT_EQ(names[2], "platform_yaw");
  EXPECT_EQ(names[3], "hip_pitch");
  ASSERT_TRUE(setup.space.weighted());
  const auto& w = setup.space.weights();
  const double arm =
      model::TipReach(problem.end_effectors().MakeChain(problem.tree(), "left", false)).radius;
  EXPECT_NEAR(w[0], 1.0 / arm, 1e-12) << "a metre of driving moves the hand 1 m";
  EXPECT_EQ(w[0], w[1]);
  EXPECT_GT(w[2], 1.0) << "a radian of the base swings the hand further than one of the arm";
  for (std::size_t i = 3; i < w.size(); ++i)
    EXPECT_EQ(w[i], 1.0) << names[i];
  EXPECT_EQ(ChainName(WithPlatform()), "platform + hip + arm");
}

TEST(PlatformPlanning, AFarGraspIsPlannedByDrivingAndIsValidToTheEnd) {
  const GraspPlanningProblem problem(kFar, WithPlatform());
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    GraspQuery query;
    query.seed = seed;
    query.threads = 1;
    query.timeout_ms = 20000;
    const MultiEefResult r = problem.Solve(query).plan;
    if (r.status != PlannerStatus::kExactSolution) continue;
    ++solved;
    EfSetupCheck(problem, r, seed);
    // The base drove towards the sideboard: the arm alone reaches 0.68 m of 1.56 m.
    EXPECT_GT(r.path.back()[0], 0.3) << "seed " << seed;
  }
  EXPECT_GE(solved, 4) << "of 5 seeds";
}

TEST(PlatformPlanning, WithoutThePlatformTheFarKitchenHasNoIkSolution) {
  const GraspPlanningProblem problem(kFar, GraspProblemParams{});
  GraspQuery query;
  query.threads = 1;
  query.timeout_ms = 2000;
  EXPECT_EQ(problem.Solve(query).plan.status, PlannerStatus::kNoIkSolution);
  EXPECT_NE(problem.FailureReason(PlannerStatus::kNoIkSolution).find("beyond reach"),
            std::string::npos)
      << problem.FailureReason(PlannerStatus::kNoIkSolution);
}

}  // namespace
}  // namespace ambidex::planning
