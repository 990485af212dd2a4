// Soak: the demo graph in one process for 30 minutes of simulated time, a loop of grasps (one
// fresh runtime and graph per seed, `ambidex demo --seeds`, lock-step as fast as the machine
// goes). After the first runs have warmed the process up, its resident memory grows by less than
// 5 MB and its file descriptors and threads stay flat.
#include <gtest/gtest.h>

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
constexpr std::size_t kWarmRuns = 3;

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
  std::int64_t max_rss = 0;
  for (std::size_t i = kWarmRuns; i < process.size(); ++i) {
    EXPECT_EQ(process[i]["fds"], warm["fds"]) << "after run " << i + 1;
    EXPECT_EQ(process[i]["threads"], warm["threads"]) << "after run " << i + 1;
    max_rss = std::max(max_rss, process[i]["rss_kb"].get<std::int64_t>());
  }
  const std::int64_t growth_kb =
      process.back()["rss_kb"].get<std::int64_t>() - warm["rss_kb"].get<std::int64_t>();
  EXPECT_LT(growth_kb, 5 * 1024) << "resident memory grew from " << warm["rss_kb"] << " kB";
  std::cout << "soak: " << process.size() << " grasps, " << sim_s << " s simulated, "
            << (*j)["lifted"] << " lifted; RSS " << warm["rss_kb"] << " kB after run " << kWarmRuns
            << ", " << process.back()["rss_kb"] << " kB at the end (growth " << growth_kb
            << " kB, peak " << max_rss << " kB); fds " << warm["fds"] << ", threads "
            << warm["threads"] << " throughout\n";
}

}  // namespace
}  // namespace ambidex
