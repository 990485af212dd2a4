#pragma once
/// @file
/// `ambidex demo SCENE --seeds LIST`: the robustness sweep of the grasp demo over several seeds.
/// The seed list syntax and the sweep's summary (per-seed outcome, success rate) live here so
/// that they are testable without running the simulation.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/report/process_usage.hpp"

namespace ambidex::report {

/// Parses a seed list: comma-separated seeds or inclusive ranges, e.g. "1-8", "1,3,5",
/// "2-4,7". Seeds are kept in the given order; a repeated seed is an error.
/// @throws ambidex::InputError naming `option` and the offending item (empty list or item, not
///   a non-negative integer, a range whose end is below its start, a repeated seed, more than
///   kMaxSeeds seeds).
std::vector<std::uint64_t> ParseSeedList(std::string_view text,
                                         std::string_view option = "--seeds");
inline constexpr std::size_t kMaxSeeds = 1000;

/// The outcome of one run of the sweep.
struct SweepRun {
  std::uint64_t seed = 0;
  bool lifted = false;
  std::string eef;  ///< "" when no plan
  std::string grasp;
  std::string outcome;  ///< "lifted", or the task's failure (e.g. "plan failed: invalid_start")
  double final_tcp_error_mm = -1.0;  ///< < 0: the hand never closed
  double wall_s = 0.0;
  double sim_s = 0.0;      ///< simulated time the run lasted [s]
  nlohmann::json summary;  ///< the run's own summary object (docs/json-outputs.md)
  ProcessUsage process;    ///< the sweep process's usage after the run (a soak's measure)
};

/// Lifted runs / all runs (0 for none).
double SuccessRate(const std::vector<SweepRun>& runs);

/// {"scene", "seeds": [...], "lifted": k, "runs_total": n, "success_rate": k/n,
///  "marker_out_of_view_at_close": runs whose summary says marker_visible_at_close false,
///  "wall_s_total": the runs' wall_s summed, "sim_s_total": their simulated time summed,
///  "runs": [per-run summary objects], "process": [{"rss_kb", "fds", "threads"} after each run]}.
nlohmann::json SweepJson(const std::string& scene, const std::vector<SweepRun>& runs);

/// One line per seed ("seed 3  lifted     left / l_side_30  error 2.1 mm  4.2 s") and the
/// success rate line, for the terminal.
std::string SweepText(const std::string& scene, const std::vector<SweepRun>& runs);

}  // namespace ambidex::report
