#pragma once
/// @file
/// The time a component sees: wall time, or simulation time received on the "clock" topic
/// (ambidex::msgs::Clock) when the component's parameter use_sim_time is true. Periodic callbacks
/// of a sim-time component advance with simulation time, so a paused simulation pauses them.
#include <atomic>
#include <chrono>

namespace ambidex::clock {

/// Nanoseconds since the clock's epoch (Unix epoch for wall time, simulation start otherwise).
using Duration = std::chrono::nanoseconds;

enum class ClockSource { kWall, kSimulation };

/// A clock; reading it is thread-safe and lock-free. Real-time safe.
class Clock final {
 public:
  explicit Clock(ClockSource source = ClockSource::kWall) : source_(source) {}

  /// Wall: std::chrono::system_clock now. Simulation: the last time set (0 before any).
  Duration Now() const;

  /// Sets the simulation time (the runtime calls it for every Clock message). Time never goes
  /// backwards: an older time is ignored. No effect on a wall clock.
  void SetSimTime(Duration t);

  /// Whether a simulation time was ever received (always true for a wall clock).
  bool ready() const;

  ClockSource source() const { return source_; }

 private:
  ClockSource source_;
  std::atomic<std::int64_t> sim_ns_{-1};
};

}  // namespace ambidex::clock
