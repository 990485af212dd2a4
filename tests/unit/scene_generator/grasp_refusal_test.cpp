/// The planner's refusal of grasps before IK (GraspPlanningProblem, Refusal::kBlocked and
/// kOutOfReach) on generated kitchens: it never refuses a grasp that has a collision-free IK
/// solution (the generator's own search, which does not refuse), every grasp it refuses has none
/// in many more restarts, and an unreachable kitchen is refused whole, with a reason that says so.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/ik_solver.hpp"
#include "tools/scene_generator/kitchen_generator.hpp"

namespace ambidex::scenegen {
namespace {

using planning::Refusal;
using ::testing::HasSubstr;

const std::string kRobot = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3";

KitchenParams Params() {
  KitchenParams p;
  p.robot = kRobot + ".urdf";
  p.end_effectors = kRobot + ".eef.yaml";
  return p;
}

/// Grasps of `eef` with a valid IK solution in `attempts` restarts, with every grasp offered.
std::vector<std::string> Solvable(const scene::Scene& scene, const std::string& eef,
                                  const std::vector<std::string>& among, int attempts) {
  planning::GraspProblemParams all;
  all.eef = eef;
  all.refuse_unreachable = false;
  const planning::GraspPlanningProblem problem(scene, all, /*require_grasps=*/false);
  planning::EefSetup setup = problem.MakeSetup(eef);
  planning::IkParams ik;
  ik.max_attempts = attempts;
  ik.seed = 7;
  planning::IkSolver solver(*setup.task.chain, ik, setup.task.state_checker.get());
  std::vector<std::string> out;
  for (std::size_t g = 0; g < setup.task.goals.size(); ++g) {
    const std::string& name = setup.task.grasp_names[g];
    if (std::find(among.begin(), among.end(), name) == among.end()) continue;
    if (planning::IsSuccess(solver.Solve(setup.task.goals[g], setup.task.start).status))
      out.push_back(name);
  }
  return out;
}

TEST(GraspRefusal, RefusesOnlyGraspsWithoutAnIkSolution) {
  std::map<Refusal, int> refused;
  for (const Family family :
       {Family::kOpen, Family::kCluttered, Family::kOneSideBlocked, Family::kNarrow}) {
    for (std::uint64_t seed = 201; seed <= 203; ++seed) {
      SCOPED_TRACE(fmt::format("{} seed {}", ToString(family), seed));
      const GeneratedScene g = GenerateKitchen(family, seed, Params());
      const planning::GraspPlanningProblem problem(g.scene, {}, /*require_grasps=*/false);
      std::map<std::string, std::vector<std::string>> by_eef;
      for (const planning::RefusedGrasp& r : problem.refused()) {
        ++refused[r.why];
        if (r.why == Refusal::kInTarget) continue;  // grasp_check_test covers those
        by_eef[r.eef].push_back(r.grasp);
        const auto reachable = g.reachable.find(r.eef);
        if (reachable == g.reachable.end()) continue;
        EXPECT_EQ(std::count(reachable->second.begin(), reachable->second.end(), r.grasp), 0)
            << r.Describe(0.01) << " has a valid IK solution";
      }
      for (const auto& [eef, grasps] : by_eef)
        EXPECT_THAT(Solvable(g.scene, eef, grasps, 300), ::testing::IsEmpty()) << eef;
    }
  }
  EXPECT_GT(refused[Refusal::kBlocked], 0);  // clutter and panels block some hands
}

TEST(GraspRefusal, UnreachableKitchensAreRefusedWholeAndSaySo) {
  for (std::uint64_t seed = 201; seed <= 203; ++seed) {
    const GeneratedScene g = GenerateKitchen(Family::kUnreachable, seed, Params());
    const planning::GraspPlanningProblem problem(g.scene, {});
    std::size_t grasps = 0;
    for (const scene::GraspSet& set : g.scene.target().grasps)
      grasps += set.grasps.size();
    // Every grasp is refused: beyond reach, or (checked first) with the palm at the target.
    ASSERT_EQ(problem.refused().size(), grasps) << seed;
    std::size_t far = 0;
    for (const planning::RefusedGrasp& r : problem.refused()) {
      EXPECT_NE(r.why, Refusal::kBlocked) << r.Describe(0.01);
      if (r.why != Refusal::kOutOfReach) continue;
      ++far;
      EXPECT_GT(r.beyond, 0.0) << r.Describe(0.01);
    }
    EXPECT_GT(far, grasps / 2) << seed;
    EXPECT_TRUE(problem.MakeTasks().empty());
    EXPECT_THAT(problem.FailureReason(planning::PlannerStatus::kNoIkSolution),
                HasSubstr(fmt::format("{} beyond reach)", far)));
    EXPECT_EQ(problem.Solve({}).plan.status, planning::PlannerStatus::kNoIkSolution);
  }
}

}  // namespace
}  // namespace ambidex::scenegen
