// The MotionBenchMaker benchmark: statistics, loader errors, and planned paths checked
// independently (start, goal, joint limits, collisions at twice the planner's edge resolution).
#include <map>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"
#include "tools/bench/statistics.hpp"

namespace ambidex::bench {
namespace {

const std::string kSource = AMBIDEX_SOURCE_DIR;
const std::string kUrdf = kSource + "/robots/panda/panda_spherized.urdf";
const std::string kEef = kSource + "/robots/panda/panda.eef.yaml";
const std::string kProblems = kSource + "/scenes/mbm/panda_problems.json";

TEST(Statistics, MedianMeanP95Max) {
  std::vector<double> v;
  for (int i = 20; i >= 1; --i)
    v.push_back(i);
  const Summary s = Summarize(v);
  EXPECT_DOUBLE_EQ(s.median, 10.5);
  EXPECT_DOUBLE_EQ(s.mean, 10.5);
  EXPECT_DOUBLE_EQ(s.p95, 19.0);  // ceil(0.95 * 20) = 19th smallest
  EXPECT_DOUBLE_EQ(s.max, 20.0);
  const Summary odd = Summarize({3.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(odd.median, 2.0);
  EXPECT_DOUBLE_EQ(odd.p95, 3.0);
  EXPECT_EQ(Summarize({}).count, 0u);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseMbmProblems(text, "p.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MbmLoader, ErrorsNameFileProblemAndField) {
  EXPECT_NE(ErrorOf("[").find("p.json:1:2: problem 0: not valid JSON"), std::string::npos);
  EXPECT_NE(ErrorOf("{}").find("p.json: expected a list"), std::string::npos);
  const std::string ok_head =
      R"([{"scene":"box","index":3,"valid":true,"start":[0,0],"goals":[[1,1]],"obstacles":[)";
  EXPECT_EQ(ErrorOf(ok_head + "]}]"), "no error");
  EXPECT_NE(ErrorOf(R"([{"scene":"box","index":3,"valid":true,"goals":[[1]],"obstacles":[]}])")
                .find("p.json: problem 0 (box #3): field 'start': missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"([{"scene":"box","index":3,"valid":true,"start":[0,0],"goals":[[1]],)"
                    R"("obstacles":[]}])")
                .find("field 'goals[0]': expected 2 numbers, got 1"),
            std::string::npos);
  const std::string ob =
      R"({"name":"a","center":[0,0,0],"quat_xyzw":[0,0,0,1],"vamp_model":{"type":"cone","size":[1]}})";
  EXPECT_NE(ErrorOf(ok_head + ob + "]}]").find("field 'obstacles[0].vamp_model.type': unknown"),
            std::string::npos);
  const std::string neg =
      R"({"name":"a","center":[0,0,0],"quat_xyzw":[0,0,0,1],"vamp_model":{"type":"box","size":[1,-1,1]}})";
  EXPECT_NE(ErrorOf(ok_head + neg + "]}]").find("field 'obstacles[0].vamp_model.size[1]'"),
            std::string::npos);
  EXPECT_THROW(LoadMbmProblems("/nonexistent.json"), InputError);
}

// A number beyond a double and an index beyond an int name the file, the line:column, the
// problem and the field (nlohmann threw a bare out_of_range for the first, and the second wrapped
// around silently).
TEST(MbmLoader, OverflowsNameTheFieldAndPosition) {
  const std::string head =
      "[{\"scene\":\"box\",\"index\":3,\"valid\":true,\"start\":[0,0],"
      "\"goals\":[[1,1]],\"obstacles\":[]},\n";
  const std::string overflow = ErrorOf(
      head +
      "{\"scene\":\"box\",\"index\":4,\"valid\":true,\"start\":[0,1e999],\"goals\":[[1,1]]}]");
  EXPECT_EQ(overflow.rfind("p.json:2:", 0), 0u) << overflow;
  EXPECT_NE(overflow.find("problem 1: field 'start[1]': the number 1e999 is out of range of a "
                          "double"),
            std::string::npos)
      << overflow;
  const std::string deep = ErrorOf("[{\"obstacles\":[{\"center\":[0,-1e400]}]}]");
  EXPECT_NE(deep.find("p.json:1:"), std::string::npos) << deep;
  EXPECT_NE(deep.find("problem 0: field 'obstacles[0].center[1]'"), std::string::npos) << deep;
  const std::string index = ErrorOf(
      "[{\"scene\":\"box\",\"index\":4294967299,\"valid\":true,\"start\":[0,0],"
      "\"goals\":[[1,1]],\"obstacles\":[]}]");
  EXPECT_NE(index.find("field 'index': 4294967299 is out of range of an int"), std::string::npos)
      << index;
  EXPECT_NE(ErrorOf("[1,\n  2,]").find("p.json:2:"), std::string::npos);
}

// A start with the wrong number of joints is named as the start, not as goals[0], when the
// robot's joint count is known (ambidex bench mbm passes its chain's).
TEST(MbmLoader, AStartOfTheWrongSizeNamesTheStart) {
  const std::string six = R"([{"scene":"box","index":3,"valid":true,"start":[0,0,0,0,0,0],)"
                          R"("goals":[[1,1,1,1,1,1,1]],"obstacles":[]}])";
  std::string error;
  try {
    ParseMbmProblems(six, "p.json", 7);
  } catch (const InputError& e) {
    error = e.what();
  }
  EXPECT_NE(error.find("p.json: problem 0 (box #3): field 'start': expected 7 numbers, got 6"),
            std::string::npos)
      << error;
}

TEST(MbmLoader, VampModelOfCylinders) {
  const std::vector<MbmProblem> problems = LoadMbmProblems(kProblems);
  std::map<std::string, std::map<int, int>> types;  // scene -> shape type -> count
  for (const auto& p : problems)
    for (const auto& o : p.obstacles)
      ++types[p.scene][static_cast<int>(o.shape.shape.type)];
  EXPECT_EQ(types["box"][static_cast<int>(geometry::ShapeType::kCapsule)], 0);
  EXPECT_GT(types["bookshelf_small"][static_cast<int>(geometry::ShapeType::kCapsule)], 0);
  EXPECT_EQ(types["bookshelf_small"][static_cast<int>(geometry::ShapeType::kCylinder)], 0);
}

/// Checks a path independently of the planner: ends, limits, and every segment at `spacing`.
void CheckPath(const MbmRobot& robot, const MbmProblem& p, const planning::Path& path,
               double spacing) {
  ASSERT_GE(path.size(), 2u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_DOUBLE_EQ(path.front()[i], p.start[i]);
    EXPECT_DOUBLE_EQ(path.back()[i], p.goal[i]);
  }
  const auto& lo = robot.chain->lower_limits();
  const auto& hi = robot.chain->upper_limits();
  auto states = robot.MakeValidator(WorldOf(p));
  // The plain check (every state at the spacing), independent of the clearance the planner uses.
  collision::DiscreteMotionValidatorParams plain{spacing, collision::StepMetric::kL2};
  plain.use_clearance = false;
  auto edges = std::make_unique<collision::DiscreteMotionValidator>(*states, plain);
  ASSERT_TRUE(states->IsValid(path.front()));
  for (std::size_t w = 0; w < path.size(); ++w) {
    for (int i = 0; i < 7; ++i) {
      EXPECT_GE(path[w][i], lo[i]);
      EXPECT_LE(path[w][i], hi[i]);
    }
    if (w > 0) {
      EXPECT_TRUE(edges->IsValid(path[w - 1], path[w])) << "segment " << w;
      EXPECT_EQ(edges->last_states_checked(), edges->Steps(path[w - 1], path[w]));
    }
  }
}

TEST(MbmRunner, SampleOfEveryScenePlansCollisionFreePaths) {
  const std::vector<MbmProblem> problems = LoadMbmProblems(kProblems);
  const MbmRobot robot = MbmRobot::Load(kUrdf, kEef);
  MbmRunParams params;
  params.timeout_ms = 5000;  // generous on a shared machine; the bench measures the real budget
  params.seed = 11;
  MbmRunner runner(robot, params);
  std::map<std::string, int> per_scene;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const MbmProblem& p = problems[k];
    if (!p.valid || per_scene[p.scene] >= 3 || p.index % 17 != 1 + per_scene[p.scene]) continue;
    ++per_scene[p.scene];
    const MbmRecord rec = runner.Run(p, k);
    ASSERT_TRUE(rec.solved) << p.scene << " #" << p.index;
    // A repaired segment is a detour: only an unrepaired path is never longer than the raw one.
    if (rec.repaired_segments == 0) {
      EXPECT_LE(rec.length, rec.raw_length + 1e-9);
    }
    EXPECT_NEAR(rec.length, planning::PathLength(robot.Space(), rec.path), 1e-9);
    CheckPath(robot, p, rec.path, sphere_collision::kDefaultEdgeSpacing / 2.0);
  }
  EXPECT_EQ(per_scene.size(), 7u);
  for (const auto& [scene, n] : per_scene)
    EXPECT_EQ(n, 3) << scene;
}

TEST(MbmRunner, SameSeedSamePath) {
  const std::vector<MbmProblem> problems = LoadMbmProblems(kProblems);
  const MbmRobot robot = MbmRobot::Load(kUrdf, kEef);
  MbmRunParams params;
  params.timeout_ms = 5000;
  MbmRunner a(robot, params), b(robot, params);
  const MbmRecord ra = a.Run(problems[420], 420);
  b.Run(problems[5], 5);  // a different history must not change the result
  const MbmRecord rb = b.Run(problems[420], 420);
  ASSERT_TRUE(ra.solved);
  EXPECT_EQ(ra.path.data(), rb.path.data());
}

TEST(MbmRunner, InvalidProblemIsNotPlanned) {
  const std::vector<MbmProblem> problems = LoadMbmProblems(kProblems);
  const MbmRobot robot = MbmRobot::Load(kUrdf, kEef);
  MbmRunner runner(robot, {});
  for (std::size_t k = 0; k < problems.size(); ++k) {
    if (problems[k].valid) continue;
    const MbmRecord rec = runner.Run(problems[k], k);
    EXPECT_FALSE(rec.valid);
    EXPECT_FALSE(rec.solved);
    EXPECT_EQ(rec.scene, "table_pick");
    EXPECT_EQ(rec.index, 41);
  }
}

}  // namespace
}  // namespace ambidex::bench
