#include "tools/bench/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ambidex::bench {

Summary Summarize(std::vector<double> v) {
  Summary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95 = v[std::clamp<std::size_t>(rank, 1, n) - 1];
  s.max = v.back();
  return s;
}

nlohmann::json ToJson(const Summary& s) {
  return {{"median", s.median}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}};
}

}  // namespace ambidex::bench
