// The OMPL peer: it solves box problems with our checker, and its paths pass an independent
// re-check (ends, joint limits, every segment at half the planner's edge spacing).
#include <cstdio>

#include <gtest/gtest.h>

#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"
#include "tools/bench/ompl_peer.hpp"

namespace ambidex::bench {
namespace {

const std::string kSource = AMBIDEX_SOURCE_DIR;

TEST(OmplPeer, SolvesBoxProblemsWithPathsThatPassTheRecheck) {
  const std::vector<MbmProblem> problems =
      LoadMbmProblems(kSource + "/scenes/mbm/panda_problems.json");
  const MbmRobot robot = MbmRobot::Load(kSource + "/robots/panda/panda_spherized.urdf",
                                        kSource + "/robots/panda/panda.eef.yaml");
  MbmRunParams params;
  params.timeout_ms = 5000;  // generous on a shared machine
  OmplPeer peer(robot, params);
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

}  // namespace
}  // namespace ambidex::bench

namespace ambidex::bench {
namespace {

// `ambidex bench mbm --peer ompl --json` carries the DESIGN.md peer fields.
TEST(OmplPeerCli, BenchMbmJsonHasPeerFields) {
  const std::string cmd = std::string(AMBIDEX_BINARY_DIR) + "/bin/ambidex bench mbm " + kSource +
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
