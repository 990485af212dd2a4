#pragma once
/// @file
/// Watches the simulator's command watchdog for the one case that matters to safety: velocity
/// commands stop arriving while the joints move (a crashed controller, a cut link), and the
/// watchdog has to bring the arm to rest on its own. It reports when that starts and how long
/// after the last command the joints stood still: the stop time of the fault tests.
#include <cstdint>

namespace ambidex::simulation {

/// What one tick changed.
enum class WatchdogEvent {
  kNone,
  kEngagedInMotion,  ///< the watchdog engaged while a joint moved faster than the still speed
  kStill,            ///< after kEngagedInMotion: every joint is below the still speed
};

class WatchdogStopMonitor {
 public:
  /// `still_speed`: the speed [rad/s] under which a joint counts as standing still.
  explicit WatchdogStopMonitor(double still_speed = 1e-3) : still_speed_(still_speed) {}

  /// One simulator tick at time `now`: whether the watchdog holds the servos, the fastest true
  /// joint speed (read only while the watchdog is active), and when the last command reached the
  /// servos. Allocation-free.
  WatchdogEvent Update(double now, bool watchdog_active, double max_speed,
                       double last_command_time) {
    WatchdogEvent event = WatchdogEvent::kNone;
    if (watchdog_active && !was_active_ && max_speed > still_speed_) {
      stopping_ = true;
      last_command_ = last_command_time;
      speed_at_engage_ = max_speed;
      ++episodes_;
      event = WatchdogEvent::kEngagedInMotion;
    } else if (stopping_ && !watchdog_active) {
      stopping_ = false;  // commands came back before the arm stood still: no stop to report
    } else if (stopping_ && max_speed <= still_speed_) {
      stopping_ = false;
      stop_time_ = now - last_command_;
      event = WatchdogEvent::kStill;
    }
    was_active_ = watchdog_active;
    return event;
  }

  /// With kStill: seconds from the last command to the joints standing still.
  double stop_time() const { return stop_time_; }
  /// With kEngagedInMotion: the fastest joint speed when the watchdog engaged [rad/s].
  double speed_at_engage() const { return speed_at_engage_; }
  /// How many times the watchdog engaged in motion.
  std::uint64_t episodes() const { return episodes_; }

 private:
  double still_speed_;
  bool was_active_ = true;  // no command yet: the watchdog holds the servos from the start
  bool stopping_ = false;
  double last_command_ = 0.0;
  double speed_at_engage_ = 0.0;
  double stop_time_ = 0.0;
  std::uint64_t episodes_ = 0;
};

}  // namespace ambidex::simulation
