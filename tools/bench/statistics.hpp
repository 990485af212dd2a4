#pragma once
/// @file
/// Summary statistics of a benchmark series (median, mean, p95, max), as every `ambidex bench`
/// command prints them, and their JSON form {"median", "mean", "p95", "max"}
/// (docs/json-outputs.md).
#include <vector>

#include <nlohmann/json.hpp>

namespace ambidex::bench {

/// The four figures of a series; all 0 for an empty series.
struct Summary {
  double median = 0.0;
  double mean = 0.0;
  double p95 = 0.0;  ///< nearest-rank 95th percentile
  double max = 0.0;
  std::size_t count = 0;
};

/// Summarises `values` (copied and sorted). Median of an even count is the mean of the two middle
/// values; p95 is the nearest-rank percentile (the ceil(0.95 n)-th smallest value).
Summary Summarize(std::vector<double> values);

/// {"median": .., "mean": .., "p95": .., "max": ..}
nlohmann::json ToJson(const Summary& s);

}  // namespace ambidex::bench
