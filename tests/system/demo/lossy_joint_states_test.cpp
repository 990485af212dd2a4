// The demo with lossy joint states between the robot and the control process
// (tests/system/demo/lossy_joint_states.yaml: 10 % dropped, the samples of a 0.3 s burst every
// 2 s held back 100 ms): every run keeps the velocity limits, and either lifts the object or
// stops with a named cause; the late states cause no phantom collision (three of four lift at
// least); the summary records what the proxy did.
#include <gtest/gtest.h>

#include <iostream>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"

namespace ambidex {
namespace {

using test_support::LastJson;
using test_support::RunAmbidex;
using test_support::Stderr;

TEST(LossyJointStates, EveryRunKeepsItsLimitsAndEndsNamedAndTheSummarySaysWhatWasLost) {
  const auto r = RunAmbidex(std::string("demo ") + AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml" +
                                " --graph " AMBIDEX_SOURCE_DIR
                                "/tests/system/demo/lossy_joint_states.yaml --seeds 1-4 --json",
                            Stderr::kMerge);
  const auto j = LastJson(r.out);
  ASSERT_TRUE(j.has_value()) << r.out;
  ASSERT_EQ((*j)["runs"].size(), 4u) << r.out;
  int lifted = 0;
  for (const auto& run : (*j)["runs"]) {
    const std::string seed = run["seed"].dump();
    // The follower and the simulator keep the velocity limits whatever arrives late.
    EXPECT_LE(run["max_velocity_ratio"].get<double>(), 1.0 + 1e-6) << seed;
    if (run["object_lifted"].get<bool>()) {
      ++lifted;
    } else {
      EXPECT_FALSE(run["task_message"].get<std::string>().empty()) << seed << ": " << run.dump();
    }
    ASSERT_TRUE(run.contains("faults")) << run.dump();
    const std::string report = run["faults"]["lossy_joint_states"];
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        report, m, std::regex("([0-9]+) seen, ([0-9]+) dropped, ([0-9]+) delayed by 0.1 s")))
        << report;
    const double seen = std::stod(m[1]), dropped = std::stod(m[2]), delayed = std::stod(m[3]);
    EXPECT_GT(seen, 100.0) << report;
    // 10 % dropped, within the binomial spread of a few hundred samples.
    EXPECT_NEAR(dropped / seen, 0.1, 0.05) << report;
    EXPECT_GT(delayed, 0.0) << report;
    std::cout << "seed " << seed << ": "
              << (run["object_lifted"].get<bool>() ? "lifted" : "not lifted") << " ("
              << run["task_message"].get<std::string>() << "); " << report << "\n";
  }
  std::cout << lifted << " of 4 lifted\n";
  // Each wrench is paired with the joint state of its stamp, so late states fool no collision
  // check: the runs lift as they do without the proxy (all four do), one may end otherwise.
  EXPECT_GE(lifted, 3) << r.out;
}

}  // namespace
}  // namespace ambidex
