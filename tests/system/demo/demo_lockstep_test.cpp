// Same seed, same result: `ambidex demo` runs its graph lock-step (RuntimeOptions::lock_step), so
// two runs of one seed simulate the same world bit for bit. The second run is paced twice as
// fast (--realtime-factor 8): in lock-step the pacing changes only the wall time, never what
// each control loop sees. Compared: every field of the --json summary except the wall-clock
// ones (planning_ms, smoothing_ms, plan_total_ms, wall_s, and the planning time quoted in
// task_message), among them the chosen hand and grasp,
// the final true TCP-to-grasp error, the simulated execution and lift times, the object's rise
// and the checksum of the whole recorded true trajectory.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::testing {
namespace {

using test_support::LastJson;
using test_support::RunAmbidex;
using test_support::Stderr;

const std::string kSource = AMBIDEX_SOURCE_DIR;

nlohmann::json RunDemo(const std::string& scene, int seed, const std::string& extra,
                       const std::string& name) {
  const auto report = test_support::TestTempDir() / ("lockstep_" + name);
  std::filesystem::remove_all(report);
  const auto r = RunAmbidex("demo " + kSource + "/scenes/" + scene + " --json --seed " +
                                std::to_string(seed) + " --report " + report.string() + " " + extra,
                            Stderr::kMerge);
  std::filesystem::remove_all(report);
  const auto j = LastJson(r.out);
  EXPECT_TRUE(j.has_value()) << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out;
  return j.value_or(nlohmann::json::object());
}

/// The summary without its wall-clock fields; the task's message quotes the planning time too.
nlohmann::json WithoutWallClock(nlohmann::json j) {
  for (const char* key : {"planning_ms", "smoothing_ms", "plan_total_ms", "wall_s"})
    j.erase(key);
  if (j.contains("task_message")) {
    j["task_message"] = std::regex_replace(j["task_message"].get<std::string>(),
                                           std::regex("planning [0-9.]+ ms"), "planning - ms");
  }
  return j;
}

TEST(DemoLockStep, TwoRunsOfASeedSimulateTheSameWorld) {
  const nlohmann::json a = RunDemo("kitchen.yaml", 3, "", "a");
  const nlohmann::json b = RunDemo("kitchen.yaml", 3, "--realtime-factor 8", "b");
  ASSERT_TRUE(a.contains("trajectory_checksum")) << a.dump();
  EXPECT_TRUE(a["lock_step"].get<bool>());
  EXPECT_TRUE(a["object_lifted"].get<bool>()) << a.dump();
  ASSERT_TRUE(a["final_tcp_error_mm"].is_number()) << a.dump();
  EXPECT_GT(a["execution_s"].get<double>(), 0.0);
  // Bit-identical: the doubles print with full precision in the JSON.
  EXPECT_EQ(a["eef"], b["eef"]);
  EXPECT_EQ(a["grasp"], b["grasp"]);
  EXPECT_EQ(a["final_tcp_error_mm"], b["final_tcp_error_mm"]);
  EXPECT_EQ(a["execution_s"], b["execution_s"]);
  EXPECT_EQ(a["lift_s"], b["lift_s"]);
  EXPECT_EQ(a["trajectory_checksum"], b["trajectory_checksum"]);
  EXPECT_EQ(WithoutWallClock(a), WithoutWallClock(b)) << a.dump() << "\n" << b.dump();
}

}  // namespace
}  // namespace ambidex::testing
