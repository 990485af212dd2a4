#include "tools/scene_generator/kitchen_generator.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/support/temp_dir.hpp"
#include "tools/scene_generator/kitchen_checker.hpp"
#include "tools/scene_generator/scene_yaml.hpp"

namespace ambidex::scenegen {
namespace {

const std::string kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";
const std::string kEef = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml";

KitchenParams Params() {
  KitchenParams p;
  p.robot = kUrdf;
  p.end_effectors = kEef;
  return p;
}

/// Seeds per family checked here (a CI test); the sweep generates many more.
constexpr std::uint64_t kSeeds = 6;

std::size_t Reachable(const GeneratedScene& g) {
  std::size_t n = 0;
  for (const auto& [eef, grasps] : g.reachable)
    n += grasps.size();
  return n;
}

/// Writes the scene, loads it back and checks it is the same scene (poses to 1e-9).
scene::Scene RoundTrip(const GeneratedScene& g) {
  const std::filesystem::path file =
      test_support::TestTempDir() / fmt::format("{}_{}.yaml", ToString(g.family), g.seed);
  WriteScene(g, file);
  scene::Scene loaded = scene::LoadScene(file.string());
  EXPECT_EQ(loaded.obstacles.size(), g.scene.obstacles.size());
  EXPECT_EQ(loaded.objects.size(), g.scene.objects.size());
  EXPECT_TRUE(loaded.target().shape.pose.isApprox(g.scene.target().shape.pose, 1e-9));
  for (std::size_t i = 0; i < std::min(loaded.obstacles.size(), g.scene.obstacles.size()); ++i)
    EXPECT_TRUE(loaded.obstacles[i].shape.pose.isApprox(g.scene.obstacles[i].shape.pose, 1e-9));
  const auto& grasps = g.scene.target().grasps;
  for (const scene::GraspSet& set : grasps) {
    const scene::GraspSet* back = loaded.target().GraspsFor(set.end_effector);
    EXPECT_NE(back, nullptr);
    if (back == nullptr) continue;
    EXPECT_EQ(back->grasps.size(), set.grasps.size());
    for (std::size_t k = 0; k < std::min(back->grasps.size(), set.grasps.size()); ++k) {
      EXPECT_EQ(back->grasps[k].name, set.grasps[k].name);
      EXPECT_TRUE(back->grasps[k].tcp_in_object.isApprox(set.grasps[k].tcp_in_object, 1e-9))
          << set.grasps[k].name;
    }
  }
  return loaded;
}

class FamilyTest : public ::testing::TestWithParam<Family> {};

/// Every family keeps its promise on the scene read back from its file, checked again with an
/// IK seed the generator did not use.
TEST_P(FamilyTest, EverySeedKeepsTheFamilysPromise) {
  const Family family = GetParam();
  const KitchenChecker checker(kUrdf, kEef);
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    SCOPED_TRACE(fmt::format("{} seed {}", ToString(family), seed));
    const GeneratedScene g = GenerateKitchen(family, seed, Params());
    const scene::Scene s = RoundTrip(g);
    EXPECT_TRUE(checker.StartIsFree(s, 0.01));
    EXPECT_EQ(checker.TargetInView(s), g.target_in_view);
    const double top = s.obstacles[0].shape.pose.translation().z() * 2.0;
    EXPECT_GE(top, 0.8 - 1e-9);
    EXPECT_LE(top, 1.0 + 1e-9);
    std::map<std::string, std::vector<std::string>> again;
    for (const char* eef : {"left", "right"})
      again[eef] = checker.ReachableGrasps(s, eef, 200, 1000 + seed);
    switch (family) {
      case Family::kOpen:
      case Family::kCluttered:
        EXPECT_GE(Reachable(g), 1u);
        EXPECT_GE(again["left"].size() + again["right"].size(), 1u);
        break;
      case Family::kOneSideBlocked: {
        const bool left_blocked = g.reachable.at("left").empty();
        EXPECT_NE(left_blocked, g.reachable.at("right").empty());
        EXPECT_TRUE(again[left_blocked ? "left" : "right"].empty());
        EXPECT_FALSE(again[left_blocked ? "right" : "left"].empty());
        break;
      }
      case Family::kNarrow:
        EXPECT_EQ(Reachable(g), 1u);
        // The kept grasp is found again; another seed may find one more that 200 restarts
        // missed, but not a handful.
        EXPECT_GE(again["left"].size() + again["right"].size(), 1u);
        EXPECT_LE(again["left"].size() + again["right"].size(), 2u);
        break;
      case Family::kUnreachable:
        EXPECT_TRUE(checker.OutOfReach(s, 0.05));
        EXPECT_TRUE(again["left"].empty());
        EXPECT_TRUE(again["right"].empty());
        break;
      case Family::kFar:
        EXPECT_TRUE(s.platform_free);
        EXPECT_TRUE(checker.OutOfReach(s, 0.05)) << "nothing in reach from the start";
        EXPECT_TRUE(again["left"].empty());
        EXPECT_TRUE(again["right"].empty());
        EXPECT_GE(Reachable(g), 1u) << "in reach from where the kitchen was drawn";
        break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Families, FamilyTest, ::testing::ValuesIn(kFamilies),
                         [](const auto& info) { return std::string(ToString(info.param)); });

/// The far family's promise as the planner sees it: the arm reaches no grasp, so the platform
/// joins, and MultiEEF-RRT plans a drive to a grasp.
TEST(KitchenGenerator, FarScenesArePlannedWithThePlatformAndOnlyWithIt) {
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const GeneratedScene g = GenerateKitchen(Family::kFar, seed, Params());
    const std::filesystem::path file =
        test_support::TestTempDir() / fmt::format("far_plan_{}.yaml", seed);
    WriteScene(g, file);
    EXPECT_TRUE(planning::PlatformNeeded(file.string(), planning::GraspProblemParams{}))
        << "seed " << seed;
    planning::GraspProblemParams params;
    params.platform = true;
    const planning::GraspPlanningProblem problem(file.string(), params);
    planning::GraspQuery query;
    query.seed = seed;
    query.threads = 1;
    query.timeout_ms = 20000;
    solved += problem.Solve(query).plan.status == planning::PlannerStatus::kExactSolution;
  }
  EXPECT_GE(solved, static_cast<int>(kSeeds) - 1) << "of " << kSeeds;
}

TEST(KitchenGenerator, TheSameSeedGivesTheSameFileAndAnotherSeedAnother) {
  const GeneratedScene a = GenerateKitchen(Family::kCluttered, 3, Params());
  const GeneratedScene b = GenerateKitchen(Family::kCluttered, 3, Params());
  const GeneratedScene c = GenerateKitchen(Family::kCluttered, 4, Params());
  EXPECT_EQ(SceneYaml(a, "x/scene.yaml"), SceneYaml(b, "x/scene.yaml"));
  EXPECT_NE(SceneYaml(a, "x/scene.yaml"), SceneYaml(c, "x/scene.yaml"));
}

TEST(KitchenGenerator, ClutteredScenesHaveFourToSixObjectsCloseToTheTarget) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const GeneratedScene g = GenerateKitchen(Family::kCluttered, seed, Params());
    const Eigen::Vector3d c = g.scene.target().shape.pose.translation();
    int near = 0;
    for (const scene::Obstacle& o : g.scene.obstacles) {
      if (o.name.rfind("clutter_", 0) != 0) continue;
      const Eigen::Vector3d p = o.shape.pose.translation();
      near += std::hypot(p.x() - c.x(), p.y() - c.y()) < 0.3 ? 1 : 0;
    }
    EXPECT_GE(near, 4) << "seed " << seed;
    EXPECT_LE(near, 6) << "seed " << seed;
  }
}

TEST(KitchenGenerator, SomeStartsDoNotSeeTheTarget) {
  // The generator also draws head poses that miss the table (a fifth of the draws), and a head
  // looking at the table misses a target far to a side, so the task's search is exercised; about
  // 60 % of the starts miss the target (94 of 160 in a sweep), but not all of them.
  int blind = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed)
    blind += GenerateKitchen(Family::kOpen, seed, Params()).target_in_view ? 0 : 1;
  EXPECT_GE(blind, 2);
  EXPECT_LE(blind, 16);
}

TEST(KitchenGenerator, UnknownFamilyIsBadInputNamingTheKnownOnes) {
  try {
    ParseFamily("kitchen");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("one_side_blocked"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ambidex::scenegen
