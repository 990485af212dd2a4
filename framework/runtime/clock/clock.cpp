#include "framework/runtime/clock/clock.hpp"

namespace ambidex::clock {

Duration Clock::Now() const {
  if (source_ == ClockSource::kWall) {
    return std::chrono::duration_cast<Duration>(
        std::chrono::system_clock::now().time_since_epoch());
  }
  const std::int64_t ns = sim_ns_.load(std::memory_order_acquire);
  return Duration(ns < 0 ? 0 : ns);
}

void Clock::SetSimTime(Duration t) {
  std::int64_t previous = sim_ns_.load(std::memory_order_relaxed);
  while (t.count() > previous &&
         !sim_ns_.compare_exchange_weak(previous, t.count(), std::memory_order_release)) {
  }
}

bool Clock::ready() const {
  return source_ == ClockSource::kWall || sim_ns_.load(std::memory_order_acquire) >= 0;
}

}  // namespace ambidex::clock
