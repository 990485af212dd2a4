#pragma once
/// @file
/// How long `ambidex launch` waits before it restarts a process that failed (`restart:
/// on-failure`): a delay that doubles with every failure in a row, from `first` up to `max`, so
/// a process that fails at once is not restarted in a tight loop (as systemd's RestartSec with
/// RestartSteps / RestartMaxDelaySec). A run that lasted at least `stable` before it failed is a
/// fresh start: its restart waits `first` again. The number of restarts is the graph's
/// `max_restarts`, whatever the delays.
#include <algorithm>
#include <chrono>

namespace ambidex::tools {

struct RestartBackoffParams {
  std::chrono::milliseconds first{200};
  std::chrono::milliseconds max{5000};
  std::chrono::milliseconds stable{10000};
};

/// The restart delays of one process.
class RestartBackoff final {
 public:
  explicit RestartBackoff(RestartBackoffParams params = {})
      : params_(params), next_(params.first) {}

  /// The delay before restarting the process whose run, which just failed, lasted `ran`.
  std::chrono::milliseconds Next(std::chrono::steady_clock::duration ran) {
    if (ran >= params_.stable) next_ = params_.first;
    const std::chrono::milliseconds delay = next_;
    next_ = std::min(next_ * 2, params_.max);
    return delay;
  }

 private:
  RestartBackoffParams params_;
  std::chrono::milliseconds next_;  ///< the delay of the next failure in a row
};

}  // namespace ambidex::tools
