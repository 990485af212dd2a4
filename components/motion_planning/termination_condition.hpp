#pragma once
/// @file
/// When a long call (planning, IK, smoothing) must stop: a steady-clock deadline OR any of a few
/// cancel flags (after OMPL's PlannerTerminationCondition, nav2's cancel_checker). It is a small
/// value that is copied into every sub-planner; checking it is a couple of relaxed atomic loads
/// plus one steady_clock::now() when a deadline is set, so loops check it every iteration.
/// Timeouts always use the steady wall clock, never process CPU time: a planner sharing a core
/// must still stop on time.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "components/motion_planning/planner_status.hpp"

namespace ambidex::planning {

/// A shareable cancel flag: copies refer to the same flag, so another thread (or a cancel topic
/// handler) can stop a running planner. Thread-safe.
class CancelToken final {
 public:
  /// A new, not cancelled flag.
  CancelToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}

  /// Sets the flag; every condition built from this token reports stop from now on.
  void Cancel() const { flag_->store(true, std::memory_order_relaxed); }
  /// Clears the flag so the token can be reused for the next call.
  void Reset() const { flag_->store(false, std::memory_order_relaxed); }
  bool is_cancelled() const { return flag_->load(std::memory_order_relaxed); }

 private:
  friend class TerminationCondition;
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// Why a termination condition fired.
enum class StopReason { kNone, kCancelled, kTimeout };

/// A race between `lanes` planners that is decided by work, not by wall time, so that its outcome
/// is the same for the same seeds on any number of threads. Each lane's condition
/// (TerminationCondition::Lane) counts its own checks: the planner checks once per extend step,
/// so the count is a deterministic measure of the work the lane has done. A lane that finds a
/// solution calls Finish(lane, checks); from then on every lane whose count has passed that key
/// stops (kCancelled). The winner is the lane with the smallest (checks, lane) key, and it is
/// never stopped before it gets there, whichever lane happens to finish first in wall time.
/// Thread-safe; each lane's condition is used by one thread.
class WorkRace final {
 public:
  /// @throws ambidex::InputError if lanes < 1.
  explicit WorkRace(int lanes);

  /// Lane `lane` found its solution after `checks` checks of its condition. Thread-safe.
  void Finish(int lane, std::uint64_t checks) const;
  /// The lane with the smallest (checks, lane) key that finished, or -1.
  int winner() const;
  int lanes() const { return static_cast<int>(lanes_); }

 private:
  friend class TerminationCondition;
  std::uint64_t lanes_;
  /// checks * lanes + lane of the best finished lane; max() while none has.
  std::shared_ptr<std::atomic<std::uint64_t>> best_;
};

/// A composable stop condition: a deadline (or none) OR up to kMaxFlags cancel tokens.
class TerminationCondition final {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr int kMaxFlags = 4;

  /// A condition that never fires.
  TerminationCondition() = default;

  /// Fires once `deadline` has passed on the steady clock.
  static TerminationCondition Until(Clock::time_point deadline);
  /// Fires `timeout` after now.
  static TerminationCondition After(Clock::duration timeout) {
    return Until(Clock::now() + timeout);
  }
  /// The longest timeout AfterMs takes [ms] (11.6 days): far inside the clock's tick range.
  static constexpr double kMaxTimeoutMs = 1e9;
  /// Fires `ms` milliseconds after now: the one conversion of a floating-point timeout (a double
  /// beyond the clock's integer ticks would overflow them, and NaN has no deadline).
  /// @throws ambidex::InputError unless 0 <= ms <= kMaxTimeoutMs.
  static TerminationCondition AfterMs(double ms);
  /// Fires when `token` is cancelled.
  static TerminationCondition Cancelled(const CancelToken& token);
  /// Lane `lane` of `race`: counts every Check() (copies share the count) and fires (kCancelled)
  /// once the count has passed the key of the best lane that finished.
  /// @throws ambidex::InputError if lane is not in [0, race.lanes()).
  static TerminationCondition Lane(const WorkRace& race, int lane);

  /// The OR of two conditions: the earlier deadline, all cancel flags and the race lane of both.
  /// @throws ambidex::InputError if the two together hold more than kMaxFlags tokens or two
  ///         different race lanes.
  TerminationCondition operator|(const TerminationCondition& other) const;

  /// Why the call must stop now, or kNone. Cancellation wins over a timeout. Thread-safe.
  StopReason Check() const {
    for (int i = 0; i < num_flags_; ++i) {
      if (flags_[i]->load(std::memory_order_relaxed)) return StopReason::kCancelled;
    }
    if (lane_ && lane_->Passed()) return StopReason::kCancelled;
    if (deadline_ != Clock::time_point::max() && Clock::now() >= deadline_) {
      return StopReason::kTimeout;
    }
    return StopReason::kNone;
  }

  /// True when the call must stop (the loop is `while (!ptc())`).
  bool operator()() const { return Check() != StopReason::kNone; }

  Clock::time_point deadline() const { return deadline_; }
  bool has_deadline() const { return deadline_ != Clock::time_point::max(); }
  int num_flags() const { return num_flags_; }
  /// How often the race lane was checked (0 without a lane). Read it on the lane's thread.
  std::uint64_t lane_checks() const {
    return lane_ ? lane_->checks.load(std::memory_order_relaxed) : 0;
  }

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  std::array<std::shared_ptr<const std::atomic<bool>>, kMaxFlags> flags_{};
  int num_flags_ = 0;
  struct RaceLane {
    std::shared_ptr<const std::atomic<std::uint64_t>> best;
    std::uint64_t lanes = 1;
    std::uint64_t index = 0;
    /// Written by the lane's one thread only (load + store, no read-modify-write).
    std::atomic<std::uint64_t> checks{0};
    bool Passed() {
      const std::uint64_t c = checks.load(std::memory_order_relaxed);
      checks.store(c + 1, std::memory_order_relaxed);
      return c * lanes + index > best->load(std::memory_order_relaxed);
    }
  };
  std::shared_ptr<RaceLane> lane_;
};

/// Maps the reason of a fired termination condition to kCancelled or kTimeout.
inline PlannerStatus StatusOf(StopReason reason) {
  return reason == StopReason::kCancelled ? PlannerStatus::kCancelled : PlannerStatus::kTimeout;
}

}  // namespace ambidex::planning
