// Grasp checks (grasp_check.hpp) on ARMAR-III: the hand placed rigidly at each grasp, the TCP and
// the palm inside the object; the planner's refusal of a palm-inside grasp, named in its failure
// (GraspPlanningProblem::refused); `ambidex scene check` and `ambidex plan` end to end.
#include "components/motion_planning/grasp_check.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::planning {
namespace {

using ::testing::HasSubstr;

const std::string kRoot = AMBIDEX_SOURCE_DIR;
const std::string kAmbidex = AMBIDEX_BINARY_DIR "/bin/ambidex";

/// scenes/kitchen.yaml with the robot files as absolute paths and one more left grasp first:
/// l_center, the TCP at the box centre (6 x 11 x 18 cm), approaching along -y (the 11 cm side),
/// so the palm front (2.6 cm behind the TCP) is 5.5 - 2.6 = 2.9 cm inside the box.
std::string CentreScene() {
  std::string s = test_support::ReadFile(kRoot + "/scenes/kitchen.yaml");
  const auto abs = [&](const std::string& key) {
    const std::string from = key + ": ../robots", to = key + ": " + kRoot + "/robots";
    s.replace(s.find(from), from.size(), to);
  };
  abs("robot");
  abs("end_effectors");
  const std::string left = "      left:\n";
  s.insert(s.find(left) + left.size(),
           "        - {name: l_center, pose: {xyz: [0, 0, 0], rpy: [1.57079633, 0, 0]}}\n");
  return test_support::WriteTempFile("centre.yaml", s);
}

struct Robot {
  scene::Scene scene;
  model::KinematicTree tree;
  model::EndEffectorSet eefs;
  explicit Robot(const std::string& file)
      : scene(scene::LoadScene(file)),
        tree(model::KinematicTree::FromUrdfFile(scene.robot.string())),
        eefs(model::EndEffectorSet::Load(scene.end_effectors.string(), tree)) {}
};

const scene::Grasp& GraspNamed(const scene::Scene& s, const std::string& eef,
                               const std::string& name) {
  for (const scene::Grasp& g : s.target().GraspsFor(eef)->grasps) {
    if (g.name == name) return g;
  }
  throw std::runtime_error("no grasp " + name);
}

// The hand shapes are rigid with the TCP: the same in the TCP frame whatever the arm does, and
// only the eef file's contact shapes (fingers, thumb) count as contact.
TEST(GraspCheck, HandShapesAreRigidWithTheTcpAndKnowTheirContactShapes) {
  const Robot r(kRoot + "/scenes/kitchen.yaml");
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(r.tree.num_dofs());
  const std::vector<HandShape> a = HandShapes(r.tree, r.eefs, "left", zero);
  Eigen::VectorXd q = zero;
  for (int i = 0; i < q.size(); ++i)
    q[i] = 0.3 * std::sin(1.0 + i);  // any configuration
  const std::vector<HandShape> b = HandShapes(r.tree, r.eefs, "left", q);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].shape.pose.isApprox(b[i].shape.pose, 1e-9)) << a[i].Label();
    EXPECT_EQ(a[i].link, "hand_left");
  }
  EXPECT_EQ(a[0].Label(), "palm");
  EXPECT_FALSE(a[0].contact);
  EXPECT_EQ(a[1].Label(), "fingers");
  EXPECT_TRUE(a[1].contact);
  EXPECT_EQ(a[2].Label(), "thumb");
  EXPECT_TRUE(a[2].contact);
  // The palm box (hand z 0..0.104) ends 0.026 m behind the TCP (hand z 0.13).
  EXPECT_NEAR(a[0].shape.pose.translation().z() + 0.5 * a[0].shape.shape.size.z(), -0.026, 1e-9);
  EXPECT_THROW(HandShapes(r.tree, r.eefs, "middle", zero), InputError);
}

TEST(GraspCheck, CentreGraspWarnsAboutTheTcpAndThePalm) {
  const std::string file = CentreScene();
  const Robot r(file);
  const std::vector<GraspWarning> w = CheckGrasps(r.scene, r.tree, r.eefs);
  ASSERT_EQ(w.size(), 2u);
  const scene::Grasp& g = GraspNamed(r.scene, "left", "l_center");
  for (const GraspWarning& x : w) {
    EXPECT_EQ(x.grasp, "l_center");
    EXPECT_EQ(x.eef, "left");
    EXPECT_EQ(x.object, "mashed_potatoes");
    EXPECT_EQ(x.where.line, g.where.line);
    EXPECT_EQ(x.where.column, g.where.column);
    EXPECT_THAT(x.Message(), HasSubstr(fmt::format("{}:{}:{}: grasp 'l_center' of end effector "
                                                   "'left'",
                                                   file, g.where.line, g.where.column)));
  }
  EXPECT_EQ(w[0].issue, GraspIssue::kTcpInside);
  EXPECT_NEAR(w[0].depth, 0.03, 1e-9);  // the centre is 3 cm from the nearest (x) face
  EXPECT_THAT(w[0].Message(), HasSubstr("the TCP is 30.0 mm inside 'mashed_potatoes'"));
  EXPECT_EQ(w[1].issue, GraspIssue::kPalmInside);
  EXPECT_EQ(w[1].shape, "palm");
  EXPECT_NEAR(w[1].depth, 0.029, 0.001);
  EXPECT_THAT(w[1].Message(), HasSubstr("palm 29.0 mm inside 'mashed_potatoes'"));
  // The depth is configurable: beyond the palm's 29 mm only the TCP is reported.
  GraspCheckParams deep;
  deep.max_depth = 0.03;
  const std::vector<GraspWarning> only_tcp = CheckGrasps(r.scene, r.tree, r.eefs, deep);
  ASSERT_EQ(only_tcp.size(), 1u);
  EXPECT_EQ(only_tcp[0].issue, GraspIssue::kTcpInside);
  deep.max_depth = -0.001;
  EXPECT_THROW(CheckGrasps(r.scene, r.tree, r.eefs, deep), InputError);
}

TEST(GraspCheck, ProjectKitchensHaveNoWarningAndKeepThePalmClear) {
  for (const char* name : {"kitchen.yaml", "kitchen_right_blocked.yaml"}) {
    const Robot r(kRoot + "/scenes/" + name);
    EXPECT_TRUE(CheckGrasps(r.scene, r.tree, r.eefs).empty()) << name;
    // Stronger: no palm overlap at all, even within the planner's 1 cm margin (grasps of the
    // blocked side may still be refused for the wall, Refusal::kBlocked).
    const GraspPlanningProblem problem(kRoot + "/scenes/" + name, {});
    for (const RefusedGrasp& r : problem.refused())
      EXPECT_NE(r.why, Refusal::kInTarget) << name << ": " << r.Describe(0.01);
  }
}

// An end effector without contact shapes keeps the old rule (every hand shape may touch): only
// the TCP is reported, and nothing is refused.
TEST(GraspCheck, EndEffectorWithoutContactShapesTreatsTheWholeHandAsContact) {
  const Robot r(CentreScene());
  std::string eef = test_support::ReadFile(r.scene.end_effectors.string());
  for (std::size_t at; (at = eef.find("    contact_shapes:")) != std::string::npos;)
    eef.erase(at, eef.find('\n', at) + 1 - at);
  const model::EndEffectorSet plain = model::EndEffectorSet::Parse(eef, "plain.eef.yaml", r.tree);
  ASSERT_TRUE(plain.Get("left").contact_shapes.empty());
  const std::vector<GraspWarning> w = CheckGrasps(r.scene, r.tree, plain);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].issue, GraspIssue::kTcpInside);
  for (const HandShape& s :
       HandShapes(r.tree, plain, "left", Eigen::VectorXd::Zero(r.tree.num_dofs())))
    EXPECT_TRUE(s.contact) << s.Label();
}

TEST(GraspCheck, PlannerRefusesThePalmInsideGraspAndNamesIt) {
  GraspProblemParams only;
  only.eef = "left";
  only.grasp = "l_center";
  const GraspPlanningProblem problem(CentreScene(), only);
  ASSERT_EQ(problem.refused().size(), 1u);
  EXPECT_EQ(problem.refused()[0].grasp, "l_center");
  EXPECT_EQ(problem.refused()[0].shape, "palm");
  EXPECT_TRUE(problem.MakeSetup("left").task.goals.empty());
  GraspQuery query;
  const GraspQueryResult r = problem.Solve(query);
  EXPECT_EQ(r.plan.status, PlannerStatus::kNoIkSolution);
  EXPECT_THAT(problem.FailureReason(r.plan.status),
              HasSubstr("no_ik_solution (grasps refused: l_center: palm 29 mm inside "
                        "mashed_potatoes)"));
  // With every grasp the refused one is left out and the others plan.
  const GraspPlanningProblem all(CentreScene(), {});
  ASSERT_EQ(all.refused().size(), 1u);
  const std::vector<std::string> names = all.MakeSetup("left").task.grasp_names;
  EXPECT_EQ(std::count(names.begin(), names.end(), "l_center"), 0);
  EXPECT_EQ(names.size(), 10u);
  const GraspQueryResult planned = all.Solve(query);
  EXPECT_EQ(planned.plan.status, PlannerStatus::kExactSolution);
  EXPECT_NE(planned.plan.grasp, "l_center");
}

TEST(GraspCheck, PlannerStillPlansTheKitchen) {
  const GraspPlanningProblem problem(kRoot + "/scenes/kitchen.yaml", {});
  EXPECT_EQ(problem.FailureReason(PlannerStatus::kTimeout), "timeout");
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    GraspQuery query;
    query.seed = seed;
    EXPECT_EQ(problem.Solve(query).plan.status, PlannerStatus::kExactSolution) << seed;
  }
}

class GraspCheckCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(kAmbidex)) << kAmbidex << " is not built";
  }
};

using test_support::RunAmbidex;
using test_support::Stderr;

TEST_F(GraspCheckCommandTest, SceneCheckExitsOneOnWarningsZeroWithoutTwoOnBadInput) {
  const std::string centre = CentreScene();
  const auto bad = RunAmbidex("scene check " + centre);
  EXPECT_EQ(bad.exit_code, 1) << bad.out;
  EXPECT_THAT(bad.out, HasSubstr("grasp 'l_center' of end effector 'left': the TCP is"));
  EXPECT_THAT(bad.out, HasSubstr("grasp 'l_center' of end effector 'left': palm"));
  const auto json = RunAmbidex("scene check " + centre + " --json");
  EXPECT_EQ(json.exit_code, 1);
  const auto j = nlohmann::json::parse(json.out);
  ASSERT_EQ(j.at("warnings").size(), 2u);
  EXPECT_EQ(j.at("warnings")[1].at("issue"), "palm_inside");
  EXPECT_EQ(j.at("warnings")[1].at("shape"), "palm");
  EXPECT_EQ(j.at("grasps"), 21);
  EXPECT_EQ(RunAmbidex("scene check " + centre + " --depth 0.03").exit_code, 1);  // the TCP

  for (const char* name : {"kitchen.yaml", "kitchen_right_blocked.yaml"}) {
    const auto ok = RunAmbidex("scene check " + kRoot + "/scenes/" + name);
    EXPECT_EQ(ok.exit_code, 0) << name << ": " << ok.out;
    EXPECT_THAT(ok.out, HasSubstr("20 grasps checked, 0 warnings"));
  }

  const std::string broken = test_support::WriteTempFile(
      "broken.yaml", "robot: ../robots/armar3/armar3.urdf\nobstacles: [\n  {name: x,\n");
  const auto syntax = RunAmbidex("scene check " + broken, Stderr::kMerge);
  EXPECT_EQ(syntax.exit_code, 2);
  EXPECT_THAT(syntax.out, HasSubstr(broken + ":"));
  EXPECT_EQ(RunAmbidex("scene check " + kRoot + "/scenes/no_such.yaml").exit_code, 2);
  EXPECT_EQ(RunAmbidex("scene check " + centre + " --depth -1").exit_code, 2);
}

TEST_F(GraspCheckCommandTest, PlanNamesTheRefusedGraspAndLogsTheWarnings) {
  const auto o =
      RunAmbidex("plan " + CentreScene() + " --eef left --grasp l_center", Stderr::kMerge);
  EXPECT_EQ(o.exit_code, 1) << o.out;
  EXPECT_THAT(o.out,
              HasSubstr("no plan: no_ik_solution (grasps refused: l_center: palm 29 mm inside "
                        "mashed_potatoes)"));
  EXPECT_THAT(o.out, HasSubstr("warning: "));
  const auto j = nlohmann::json::parse(
      RunAmbidex("plan " + CentreScene() + " --eef left --grasp l_center --json").out);
  EXPECT_EQ(j.at("reason"), "no_ik_solution");
  EXPECT_EQ(j.at("grasps_refused").size(), 1u);
}

}  // namespace
}  // namespace ambidex::planning
