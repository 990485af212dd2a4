// The planner registry: planners come from the optional ambidex_planners_v2 entry point of
// plugins (a third-party test plugin and the shipped ambidex_planners), are created by name on a
// problem setup and solve it; malformed or clashing plugins give classified errors.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "components/motion_planning/synthetic_problems.hpp"
#include "components/motion_planning/validity.hpp"
#include "framework/common/error.hpp"
#include "framework/runtime/plugin/planner_registry.hpp"
#include "framework/runtime/plugin/plugin_library.hpp"
#include "plugins/planners/planner.hpp"

namespace ambidex::planners {
namespace {

namespace fs = std::filesystem;
using plugin::PlannerRegistry;
using plugin::PluginError;
using plugin::PluginErrorKind;

const fs::path kAcme = fs::path(AMBIDEX_PLANNER_TEST_PLUGIN_DIR) / "libacme_planners.so";
const fs::path kBuiltin = fs::path(AMBIDEX_BUILD_PLUGIN_DIR) / "libambidex_planners.so";

/// Checks a solution against the problem with the exact (ungrown) boxes.
void ExpectValidPath(const PlannerSolution& r, const planning::SyntheticProblem& p,
                     const std::vector<std::vector<double>>& goals) {
  ASSERT_EQ(r.status, planning::PlannerStatus::kExactSolution);
  ASSERT_GE(r.path.size(), 2u);
  ASSERT_LT(r.goal, goals.size());
  for (std::size_t i = 0; i < p.start.size(); ++i) {
    EXPECT_DOUBLE_EQ(r.path.front()[i], p.start[i]);
    EXPECT_DOUBLE_EQ(r.path.back()[i], goals[r.goal][i]);
  }
  for (std::size_t w = 1; w < r.path.size(); ++w)
    EXPECT_TRUE(p.world.SegmentIsFree(r.path[w - 1], r.path[w])) << "segment " << w;
}

TEST(PlannerRegistry, ThirdPartyPlannerIsLoadedByNameAndSolves) {
  PlannerRegistry registry;
  registry.LoadPlugin(kAcme);
  const plugin::PlannerInfo* info = registry.Find("acme::via_point");
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(info->plugin, "acme");
  EXPECT_EQ(info->file, kAcme);
  EXPECT_FALSE(info->description.empty());

  // The straight line is blocked by the central cube: the planner needs a via point.
  planning::SyntheticProblem p = planning::MakeRandomBoxes(2, 0, 0.05, 1);
  p.world.SetMargin(0.005);
  planning::DiscreteMotionChecker edges(p.world, 0.01);
  ASSERT_FALSE(edges.IsValid(p.start, p.goal));
  const planning::StateSpace& space = p.world.space();
  PlannerSetup setup{&space, &p.world, &edges, 3, 0.3};
  std::unique_ptr<Planner> planner = registry.Create("acme::via_point", setup);
  const std::vector<std::vector<double>> goals{p.goal};
  const PlannerSolution r = planner->Solve(
      p.start, goals, planning::TerminationCondition::After(std::chrono::seconds(5)));
  ExpectValidPath(r, p, goals);
  EXPECT_EQ(r.path.size(), 3u);  // start, via point, goal
}

TEST(PlannerRegistry, BuiltinRrtConnectComesFromTheShippedPluginAndTakesAGoalSet) {
  PlannerRegistry registry;
  registry.LoadPlugin(kBuiltin);
  ASSERT_NE(registry.Find("rrt_connect"), nullptr);
  EXPECT_EQ(registry.Find("rrt_connect")->plugin, "planners");

  planning::SyntheticProblem p = planning::MakeNarrowPassage(3, 0.2);
  p.world.SetMargin(0.005);
  planning::DiscreteMotionChecker edges(p.world, 0.01);
  const planning::StateSpace& space = p.world.space();
  // Two goals: one inside the wall (invalid), then the real one.
  std::vector<double> blocked = p.goal;
  blocked[0] = 0.5;
  const std::vector<std::vector<double>> goals{blocked, p.goal};
  PlannerSetup setup{&space, &p.world, &edges, 1, 0.3};
  auto planner = registry.Create("rrt_connect", setup);
  const PlannerSolution r = planner->Solve(
      p.start, goals, planning::TerminationCondition::After(std::chrono::seconds(5)));
  ExpectValidPath(r, p, goals);
  EXPECT_EQ(r.goal, 1u);

  // Same seed, same path.
  auto again = registry.Create("rrt_connect", setup);
  const PlannerSolution r2 =
      again->Solve(p.start, goals, planning::TerminationCondition::After(std::chrono::seconds(5)));
  EXPECT_EQ(r2.path.data(), r.path.data());
}

TEST(PlannerRegistry, BuiltinStopsOnItsTerminationCondition) {
  PlannerRegistry registry;
  registry.LoadPlugin(kBuiltin);
  planning::SyntheticProblem p = planning::MakeEnclosedGoal(2);
  planning::DiscreteMotionChecker edges(p.world, 0.01);
  const planning::StateSpace& space = p.world.space();
  auto planner = registry.Create("rrt_connect", PlannerSetup{&space, &p.world, &edges, 1, 0.3});
  const std::vector<std::vector<double>> goals{p.goal};
  const auto t0 = std::chrono::steady_clock::now();
  const PlannerSolution r = planner->Solve(
      p.start, goals, planning::TerminationCondition::After(std::chrono::milliseconds(100)));
  EXPECT_EQ(r.status, planning::PlannerStatus::kTimeout);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
}

TEST(PlannerRegistry, UnknownNameListsTheKnownPlanners) {
  PlannerRegistry registry;
  registry.LoadPlugin(kAcme);
  planning::SyntheticProblem p = planning::MakeRandomBoxes(2, 0, 0.05, 1);
  planning::DiscreteMotionChecker edges(p.world, 0.01);
  const planning::StateSpace& space = p.world.space();
  try {
    registry.Create("nope", PlannerSetup{&space, &p.world, &edges, 1, 0.3});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("acme::via_point"), std::string::npos) << e.what();
  }
}

TEST(PlannerRegistry, IncompleteSetupIsRejectedByThePlanner) {
  PlannerRegistry registry;
  registry.LoadPlugin(kAcme);
  EXPECT_THROW(registry.Create("acme::via_point", PlannerSetup{}), InputError);
}

TEST(PlannerRegistry, DuplicateNamesAreClassified) {
  PlannerRegistry registry;
  registry.LoadPlugin(kAcme);
  try {
    registry.LoadPlugin(kAcme);
    FAIL() << "expected PluginError";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.kind(), PluginErrorKind::kDuplicateType);
    EXPECT_NE(std::string(e.what()).find("acme::via_point"), std::string::npos) << e.what();
  }
  EXPECT_EQ(registry.List().size(), 1u);
}

// Loads `file` into `registry`, expects kAbiMismatch with every needle and no planner.
void ExpectAbiMismatch(PlannerRegistry& registry, const fs::path& file,
                       std::initializer_list<std::string> needles) {
  try {
    registry.LoadPlugin(file);
    ADD_FAILURE() << "expected PluginError for " << file;
  } catch (const PluginError& e) {
    EXPECT_EQ(e.kind(), PluginErrorKind::kAbiMismatch) << e.what();
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << "\n lacks: " << n;
  }
  EXPECT_TRUE(registry.List().empty());
}

const fs::path kBad = fs::path(AMBIDEX_PLANNER_BAD_PLUGIN_DIR);

TEST(PlannerRegistry, FuturePlannerAbiIsAnAbiMismatch) {
  PlannerRegistry registry;
  ExpectAbiMismatch(registry, kBad / "libfuture_planner_abi.so",
                    {"built against planner ABI 99, this Ambidex loads ABI 2"});
}

TEST(PlannerRegistry, V1PlannerTableIsBuiltAgainstPlannerAbi1) {
  static_assert(plugin::kPlannerAbiVersion == 2);
  EXPECT_STREQ(plugin::kPlannerEntrySymbol, "ambidex_planners_v2");
  PlannerRegistry registry;
  ExpectAbiMismatch(registry, kBad / "libv1_planners.so",
                    {(kBad / "libv1_planners.so").string(),
                     "built against planner ABI 1, this Ambidex loads ABI 2; rebuild the plugin",
                     "ambidex_planners_v1"});
}

TEST(PlannerRegistry, WrongPlannerLayoutFingerprintIsAnAbiMismatchNamingBoth) {
  PlannerRegistry registry;
  ExpectAbiMismatch(registry, kBad / "libwrong_planner_fingerprint.so",
                    {(kBad / "libwrong_planner_fingerprint.so").string(),
                     "planner layout fingerprint", "0xfedcba9876543210",
                     fmt::format("{:#018x}", kPlannerLayoutFingerprint), "rebuild the plugin"});
}

TEST(PlannerRegistry, DefaultRegistryExpectsThisHeadersFingerprint) {
  EXPECT_EQ(PlannerRegistry().planner_layout_fingerprint(), kPlannerLayoutFingerprint);
  // The shipped and the third-party plugin carry it.
  for (const fs::path& file : {kAcme, kBuiltin}) {
    const auto library = plugin::PluginLibrary::Open(file);
    ASSERT_NE(library->planner_descriptor(), nullptr) << file;
    EXPECT_EQ(library->planner_descriptor()->abi_version, plugin::kPlannerAbiVersion);
    EXPECT_EQ(library->planner_descriptor()->layout_fingerprint, kPlannerLayoutFingerprint);
  }
}

// A host compiled with another planner layout (simulated by the expected fingerprint) rejects
// the good plugins instead of handing them its TerminationCondition.
TEST(PlannerRegistry, AHostOfAnotherPlannerLayoutRejectsTheGoodPlugins) {
  PlannerRegistry registry(kPlannerLayoutFingerprint ^ 1u);
  ExpectAbiMismatch(registry, kAcme,
                    {kAcme.string(), fmt::format("{:#018x}", kPlannerLayoutFingerprint),
                     fmt::format("{:#018x}", kPlannerLayoutFingerprint ^ 1u)});
}

TEST(PlannerRegistry, PlannerFingerprintListsTheBoundaryTypes) {
  const auto has = [](plugin::LayoutItem item) {
    return std::find(std::begin(kPlannerLayout), std::end(kPlannerLayout), item) !=
           std::end(kPlannerLayout);
  };
  EXPECT_TRUE(has(plugin::SizeAlign<planning::TerminationCondition>()));
  EXPECT_TRUE(has(plugin::SizeAlign<PlannerSetup>()));
  EXPECT_TRUE(has(plugin::SizeAlign<PlannerSolution>()));
  EXPECT_TRUE(has(plugin::SizeAlign<ambidex_planner_descriptor>()));
  EXPECT_TRUE(has(AMBIDEX_LAYOUT_MEMBER(ambidex_planner_descriptor, layout_fingerprint)));
  EXPECT_EQ(plugin::FingerprintWithToolchain(kPlannerLayout), kPlannerLayoutFingerprint);
  // TerminationCondition gaining a member changes the fingerprint.
  std::vector<plugin::LayoutItem> grown(std::begin(kPlannerLayout), std::end(kPlannerLayout));
  const auto at =
      std::find(grown.begin(), grown.end(), plugin::SizeAlign<planning::TerminationCondition>());
  ASSERT_NE(at, grown.end());
  at->first += sizeof(void*);
  EXPECT_NE(plugin::FingerprintWithToolchain(grown), kPlannerLayoutFingerprint);
}

TEST(PlannerRegistry, AComponentOnlyPluginRegistersNoPlanner) {
  const fs::path example = fs::path(AMBIDEX_BUILD_PLUGIN_DIR) / "libambidex_example.so";
  ASSERT_TRUE(fs::exists(example)) << example << " is not built";
  PlannerRegistry registry;
  registry.LoadPlugin(example);
  EXPECT_TRUE(registry.List().empty());
}

TEST(PlannerRegistry, LoadAllFindsBothFoldersAndSortsByName) {
  PlannerRegistry registry;
  const auto errors =
      registry.LoadAll({fs::path(AMBIDEX_PLANNER_TEST_PLUGIN_DIR), kBuiltin.parent_path()});
  for (const auto& e : errors)
    EXPECT_NE(e.kind(), PluginErrorKind::kDuplicateType) << e.what();
  const auto list = registry.List();
  ASSERT_GE(list.size(), 2u);
  EXPECT_EQ(list[0].name, "acme::via_point");
  EXPECT_NE(registry.Find("rrt_connect"), nullptr);
}

}  // namespace
}  // namespace ambidex::planners
