#pragma once
/// @file
/// example::Listener: counts the Talker's messages and reports gaps in their sequence numbers.
///
/// @component
///   type: example::Listener
///   inputs:
///     in: ambidex::msgs::Counter on "counter" (reliable, keep-last 1000, transient-local)
///   params:
///     expected_rate_hz (double, default 10, (0, 10000]): the rate it compares against
///     report_period_s (double, default 1, (0, 3600]): how often it logs count, rate and gaps
/// On deactivation it logs "final: received N, missing M, last seq S" (system tests read it).
/// A gap is a jump in seq (seq != last + 1, counting from 0; a restart at seq 1 is not a gap).
#include <atomic>
#include <chrono>
#include <cstdint>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"

namespace example {

class Listener final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "example::Listener";
  static constexpr const char kDescription[] =
      "counts ambidex::msgs::Counter messages and reports gaps in seq";

  explicit Listener(const ambidex::component::ComponentOptions& options);

  /// Counters since construction. Thread-safe.
  std::uint64_t received() const { return received_.load(); }
  /// Total number of missing sequence numbers seen.
  std::uint64_t missing() const { return missing_.load(); }
  std::uint64_t last_seq() const { return last_seq_.load(); }

 private:
  ambidex::component::CallbackReturn on_deactivate() override;
  void OnCounter(const ambidex_msgs_Counter& msg);
  void Report();

  double expected_rate_hz_ = 10.0;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> missing_{0};
  std::atomic<std::uint64_t> last_seq_{0};
  std::uint64_t received_at_last_report_ = 0;
  std::chrono::steady_clock::time_point last_report_{};
};

}  // namespace example
