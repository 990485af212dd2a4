// The OMPL peer: it solves box problems with our checker, and its paths pass an independent
// re-check (ends, joint limits, every segment at half the planner's edge spacing).
#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"
#include "tools/bench/ompl_peer.hpp"
#include "tools/bench/plan_peer.hpp"

namespace ambidex::bench {
namespace {

const std::string kSource = AMBIDEX_SOURCE_DIR;

// Four box problems with the given edge checking; every path passes the re-check.
void ExpectSolvesBoxProblems(OmplEdges edges_mode) {
  const std::vector<MbmProblem> problems =
      LoadMbmProblems(kSource + "/scenes/mbm/panda_problems.json");
  const MbmRobot robot = MbmRobot::Load(kSource + "/robots/panda/panda_spherized.urdf",
                                        kSource + "/robots/panda/panda.eef.yaml");
  MbmRunParams params;
  params.timeout_ms = 5000;  // generous on a shared machine
  OmplPeer peer(robot, params, edges_mode);
  EXPECT_EQ(OmplPeer::ProcessSeed(), 1u);
  int planned = 0;
  for (std::size_t k = 0; k < problems.size() && planned < 4; ++k) {
    const MbmProblem& p = problems[k];
    if (p.scene != "box" || !p.valid) continue;
    ++planned;
    const MbmRecord rec = peer.Run(p, k);
    ASSERT_TRUE(rec.solved) << "box #" << p.index;
    EXPECT_GT(rec.state_checks, 0u);
    EXPECT_LE(rec.length, rec.raw_length + 1e-9);
    EXPECT_NEAR(rec.length, planning::PathLength(robot.Space(), rec.path), 1e-9);
    ASSERT_GE(rec.path.size(), 2u);
    const std::size_t dim = p.start.size();
    for (std::size_t i = 0; i < dim; ++i) {
      EXPECT_DOUBLE_EQ(rec.path.front()[i], p.start[i]);
      EXPECT_DOUBLE_EQ(rec.path.back()[i], p.goal[i]);
    }
    auto states = robot.MakeValidator(WorldOf(p));
    auto edges =
        sphere_collision::MakeEdgeValidator(*states, sphere_collision::kDefaultEdgeSpacing / 2);
    EXPECT_TRUE(states->IsValid(rec.path.front()));
    for (std::size_t w = 0; w < rec.path.size(); ++w) {
      for (std::size_t i = 0; i < dim; ++i) {
        EXPECT_GE(rec.path[w][i], robot.chain->lower_limits()[i]);
        EXPECT_LE(rec.path[w][i], robot.chain->upper_limits()[i]);
      }
      if (w > 0) {
        EXPECT_TRUE(edges->IsValid(rec.path[w - 1], rec.path[w])) << "segment " << w;
      }
    }
  }
  EXPECT_EQ(planned, 4);
}

TEST(OmplPeer, SolvesBoxProblemsWithPathsThatPassTheRecheck) {
  ExpectSolvesBoxProblems(OmplEdges::kOurs);
}

// `--peer ompl-states`: OMPL's own DiscreteMotionValidator asks our checker state by state.
TEST(OmplPeer, WithOmplsMotionValidatorSolvesBoxProblemsWithPathsThatPassTheRecheck) {
  ExpectSolvesBoxProblems(OmplEdges::kOmplStates);
}

// OMPL's motion validator steps in L2: a max-joint-step spacing is refused by name.
TEST(OmplPeer, OmplsMotionValidatorRefusesANonL2Spacing) {
  const MbmRobot robot = MbmRobot::Load(kSource + "/robots/panda/panda_spherized.urdf",
                                        kSource + "/robots/panda/panda.eef.yaml");
  auto states = robot.MakeValidator(std::make_shared<sphere_collision::SphereWorld>());
  collision::DiscreteMotionValidator max_abs(*states, {0.01, collision::StepMetric::kMaxAbs});
  EXPECT_THROW(OmplRrtConnect(robot.Space(), *states, max_abs, 1.0, OmplEdges::kOmplStates),
               InputError);
  EXPECT_NO_THROW(OmplRrtConnect(robot.Space(), *states, max_abs, 1.0, OmplEdges::kOurs));
}

// The bench plan peer: OMPL solves the kitchen grasp on our IK goal set; its path starts at the
// scene start, ends at an IK solution of the reported grasp, and passes a fresh checker of the
// same end effector at half the edge resolution (an independent re-check, not OMPL's).
TEST(OmplPlanPeer, SolvesTheKitchenGraspWithPathsThatPassAFreshChecker) {
  const planning::GraspPlanningProblem problem(kSource + "/scenes/kitchen.yaml", {});
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    planning::GraspQuery q;
    q.seed = seed;
    q.threads = 1;
    const PlanPeerResult r = RunOmplPlanPeer(problem, q);
    ASSERT_EQ(r.status, planning::PlannerStatus::kExactSolution) << "seed " << seed;
    EXPECT_GE(r.ik_solutions, 1);
    EXPECT_GT(r.ik_ms, 0.0);
    EXPECT_GT(r.planning_ms, 0.0);
    EXPECT_LE(r.path_length, r.raw_path_length + 1e-9);
    planning::EefSetup s = problem.MakeSetup(r.eef);
    ASSERT_GE(r.grasp, 0);
    ASSERT_LT(static_cast<std::size_t>(r.grasp), s.task.goals.size());
    EXPECT_EQ(r.joints, s.task.chain->joint_names());
    ASSERT_GE(r.path.size(), 2u);
    for (std::size_t i = 0; i < s.task.start.size(); ++i)
      EXPECT_DOUBLE_EQ(r.path.front()[i], s.task.start[i]);
    // The end is an IK solution of the reported grasp (within the IK tolerances).
    Eigen::VectorXd end(s.task.chain->size());
    for (int i = 0; i < s.task.chain->size(); ++i)
      end[i] = r.path.back()[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d tcp = s.task.chain->TipPose(end);
    const Eigen::Isometry3d& goal = s.task.goals[static_cast<std::size_t>(r.grasp)];
    EXPECT_LT((tcp.translation() - goal.translation()).norm(), 1.5e-3);
    collision::DiscreteMotionValidator fine(
        *s.task.state_checker,
        collision::DiscreteMotionValidatorParams{problem.params().edge_resolution / 2});
    EXPECT_TRUE(s.task.state_checker->IsValid(r.path.front()));
    for (std::size_t w = 1; w < r.path.size(); ++w)
      EXPECT_TRUE(fine.IsValid(r.path[w - 1], r.path[w])) << "seed " << seed << " segment " << w;
  }
}

TEST(OmplPlanPeer, UnreachableTargetIsNoIkSolutionWithinTheTimeout) {
  const planning::GraspPlanningProblem problem(kSource + "/scenes/kitchen_unreachable.yaml", {});
  planning::GraspQuery q;
  q.timeout_ms = 300;
  q.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const PlanPeerResult r = RunOmplPlanPeer(problem, q);
  EXPECT_NE(r.status, planning::PlannerStatus::kExactSolution);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3));
}

}  // namespace
}  // namespace ambidex::bench

namespace ambidex::bench {
namespace {

// `ambidex bench mbm --peer ompl --json` carries the peer fields of docs/json-outputs.md.
TEST(OmplPeerCli, BenchMbmJsonHasPeerFields) {
  const std::string cmd = AMBIDEX_BINARY_DIR "/bin/ambidex bench mbm " + kSource +
                          "/scenes/mbm/panda_problems.json --scene box --limit 4 --peer ompl"
                          " --json --no-progress";
  FILE* f = popen(cmd.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, f)) > 0;)
    out.append(buf, n);
  const int rc = pclose(f);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("problems"), 4);
  EXPECT_EQ(j.at("solved"), 4);
  const nlohmann::json& peer = j.at("peer");
  EXPECT_EQ(peer.at("name"), "ompl-rrtconnect");
  EXPECT_EQ(peer.at("solved"), 4);
  for (const char* k :
       {"planning_ms", "simplify_ms", "total_ms", "raw_path_length", "path_length"}) {
    EXPECT_GT(peer.at("pooled").at(k).at("median").get<double>(), 0.0) << k;
  }
  const double ratio = peer.at("pooled").at("total_ms").at("median").get<double>() /
                       j.at("pooled").at("total_ms").at("median").get<double>();
  EXPECT_NEAR(j.at("speedup_total_median").get<double>(), ratio, 1e-9);
}

}  // namespace
}  // namespace ambidex::bench
