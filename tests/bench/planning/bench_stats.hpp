#pragma once
// Per-query statistics for the planning benchmarks: Google Benchmark's own statistics are over
// repetitions; the planners' figures of interest are medians and p95 over seeded queries.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

namespace ambidex::planning::bench {

/// Adds `<name>_median`, `<name>_p95` and `<name>_max` counters (in the unit of `samples`).
inline void ReportQuantiles(benchmark::State& state, const std::string& name,
                            std::vector<double> samples) {
  if (samples.empty()) return;
  std::sort(samples.begin(), samples.end());
  auto at = [&](double q) {
    return samples[std::min(samples.size() - 1, static_cast<std::size_t>(q * samples.size()))];
  };
  state.counters[name + "_median"] = at(0.5);
  state.counters[name + "_p95"] = at(0.95);
  state.counters[name + "_max"] = samples.back();
}

}  // namespace ambidex::planning::bench
