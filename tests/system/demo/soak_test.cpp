// Soak: the demo graph in one process for 30 minutes of simulated time, a loop of grasps (one
// fresh runtime and graph per seed, `ambidex demo --seeds`, lock-step as fast as the machine
// goes). After the first runs have warmed the process up, its resident memory grows by less than
// 5 MB and its file descriptors and threads stay flat.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/last_json.hpp"
#include "tests/support/run_tool.hpp"

namespace ambidex {
namespace {

using test_support::LastJson;
using test_support::RunAmbidex;

// The runs before this one load plugins, warm allocators and caches (the second run's RSS is
// about 25 MB above the first's); growth is measured from here.
constexpr std::size_t kWarmRuns = 30;

TEST(DemoSoak, ThirtySimulatedMinutesOfGraspsLeakNoMemoryDescriptorsOrThreads) {
  const auto r = RunAmbidex(std::string("demo ") + AMBIDEX_SOURCE_DIR +
                            "/scenes/kitchen.yaml --seeds 1-300 --realtime-factor 1000 --json "
                            "--no-report");
  const auto j = LastJson(r.out);
  ASSERT_TRUE(j.has_value()) << r.out.substr(0, 2000);
  const auto& process = (*j)["process"];
  ASSERT_EQ(process.size(), 300u);
  const double sim_s = (*j)["sim_s_total"].get<double>();
  EXPECT_GE(sim_s, 1800.0) << "30 minutes of simulated time";
  const auto& warm = process[kWarmRuns - 1];
  // Flat: a thread or descriptor of a finished run may still be going away when the count is
  // taken (seen under load, once in a hundred runs), but none stays: at most one above the
  // warm count, and the warm count in nearly every run.
  int fds = INT_MAX, threads = INT_MAX;  // the counts between runs: the least seen
  for (std::size_t i = kWarmRuns - 1; i < process.size(); ++i) {
    fds = std::min(fds, process[i]["fds"].get<int>());
    threads = std::min(threads, process[i]["threads"].get<int>());
  }
  std::int64_t max_rss = 0;
  std::size_t fds_at_warm = 0, threads_at_warm = 0, measured = 0;
  for (std::size_t i = kWarmRuns; i < process.size(); ++i, ++measured) {
    EXPECT_LE(process[i]["fds"].get<int>(), fds + 1) << "after run " << i + 1;
    EXPECT_LE(process[i]["threads"].get<int>(), threads + 1) << "after run " << i + 1;
    fds_at_warm += process[i]["fds"] == fds;
    threads_at_warm += process[i]["threads"] == threads;
    max_rss = std::max(max_rss, process[i]["rss_kb"].get<std::int64_t>());
  }
  EXPECT_GE(fds_at_warm, measured * 9 / 10);
  EXPECT_GE(threads_at_warm, measured * 9 / 10);
  const std::int64_t growth_kb =
      process.back()["rss_kb"].get<std::int64_t>() - warm["rss_kb"].get<std::int64_t>();
  EXPECT_LT(growth_kb, 5 * 1024) << "resident memory grew from " << warm["rss_kb"] << " kB";
  std::cout << "soak: " << process.size() << " grasps, " << sim_s << " s simulated, "
            << (*j)["lifted"] << " lifted; RSS " << warm["rss_kb"] << " kB after run " << kWarmRuns
            << ", " << process.back()["rss_kb"] << " kB at the end (growth " << growth_kb
            << " kB, peak " << max_rss << " kB); fds " << fds << " and threads " << threads
            << " in " << fds_at_warm << " and " << threads_at_warm << " of " << measured
            << " runs, never more than one above\n";
}

}  // namespace
}  // namespace ambidex
