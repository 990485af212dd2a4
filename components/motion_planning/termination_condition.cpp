#include "components/motion_planning/termination_condition.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::planning {

TerminationCondition TerminationCondition::Until(Clock::time_point deadline) {
  TerminationCondition condition;
  condition.deadline_ = deadline;
  return condition;
}

TerminationCondition TerminationCondition::AfterMs(double ms) {
  if (!(ms >= 0.0 && ms <= kMaxTimeoutMs))
    throw InputError(fmt::format("timeout {} ms is outside [0, {}]", ms, kMaxTimeoutMs));
  return After(
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms)));
}

TerminationCondition TerminationCondition::Cancelled(const CancelToken& token) {
  TerminationCondition condition;
  condition.flags_[0] = token.flag_;
  condition.num_flags_ = 1;
  return condition;
}

WorkRace::WorkRace(int lanes)
    : lanes_(static_cast<std::uint64_t>(lanes)),
      best_(
          std::make_shared<std::atomic<std::uint64_t>>(std::numeric_limits<std::uint64_t>::max())) {
  AMBIDEX_THROW_UNLESS(lanes >= 1, InputError, "WorkRace: lanes must be >= 1, got {}", lanes);
}

void WorkRace::Finish(int lane, std::uint64_t checks) const {
  const std::uint64_t key = checks * lanes_ + static_cast<std::uint64_t>(lane);
  std::uint64_t best = best_->load(std::memory_order_relaxed);
  while (key < best && !best_->compare_exchange_weak(best, key, std::memory_order_relaxed)) {
  }
}

int WorkRace::winner() const {
  const std::uint64_t best = best_->load(std::memory_order_relaxed);
  if (best == std::numeric_limits<std::uint64_t>::max()) return -1;
  return static_cast<int>(best % lanes_);
}

TerminationCondition TerminationCondition::Lane(const WorkRace& race, int lane) {
  AMBIDEX_THROW_UNLESS(lane >= 0 && lane < race.lanes(), InputError,
                       "TerminationCondition: race lane {} is not in [0, {})", lane, race.lanes());
  TerminationCondition condition;
  condition.lane_ = std::make_shared<RaceLane>();
  condition.lane_->best = race.best_;
  condition.lane_->lanes = race.lanes_;
  condition.lane_->index = static_cast<std::uint64_t>(lane);
  return condition;
}

TerminationCondition TerminationCondition::operator|(const TerminationCondition& other) const {
  TerminationCondition result = *this;
  result.deadline_ = std::min(deadline_, other.deadline_);
  if (other.lane_) {
    AMBIDEX_THROW_UNLESS(!lane_ || lane_ == other.lane_, InputError,
                         "TerminationCondition: two different race lanes combined");
    result.lane_ = other.lane_;
  }
  for (int i = 0; i < other.num_flags_; ++i) {
    const bool duplicate =
        std::find(result.flags_.begin(), result.flags_.begin() + result.num_flags_,
                  other.flags_[i]) != result.flags_.begin() + result.num_flags_;
    if (duplicate) continue;
    AMBIDEX_THROW_UNLESS(result.num_flags_ < kMaxFlags, InputError,
                         "TerminationCondition: more than {} cancel tokens combined; combine "
                         "fewer tokens or share one CancelToken",
                         kMaxFlags);
    result.flags_[result.num_flags_++] = other.flags_[i];
  }
  return result;
}

}  // namespace ambidex::planning
