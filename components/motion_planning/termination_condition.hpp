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
  /// Fires when `token` is cancelled.
  static TerminationCondition Cancelled(const CancelToken& token);

  /// The OR of two conditions: the earlier deadline and all cancel flags of both.
  /// @throws ambidex::InputError if the two together hold more than kMaxFlags tokens.
  TerminationCondition operator|(const TerminationCondition& other) const;

  /// Why the call must stop now, or kNone. Cancellation wins over a timeout. Thread-safe.
  StopReason Check() const {
    for (int i = 0; i < num_flags_; ++i) {
      if (flags_[i]->load(std::memory_order_relaxed)) return StopReason::kCancelled;
    }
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

 private:
  Clock::time_point deadline_ = Clock::time_point::max();
  std::array<std::shared_ptr<const std::atomic<bool>>, kMaxFlags> flags_{};
  int num_flags_ = 0;
};

/// Maps the reason of a fired termination condition to kCancelled or kTimeout.
inline PlannerStatus StatusOf(StopReason reason) {
  return reason == StopReason::kCancelled ? PlannerStatus::kCancelled : PlannerStatus::kTimeout;
}

}  // namespace ambidex::planning
