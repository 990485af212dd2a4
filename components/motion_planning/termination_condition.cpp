#include "components/motion_planning/termination_condition.hpp"

#include <algorithm>

#include "framework/common/check.hpp"

namespace ambidex::planning {

TerminationCondition TerminationCondition::Until(Clock::time_point deadline) {
  TerminationCondition condition;
  condition.deadline_ = deadline;
  return condition;
}

TerminationCondition TerminationCondition::Cancelled(const CancelToken& token) {
  TerminationCondition condition;
  condition.flags_[0] = token.flag_;
  condition.num_flags_ = 1;
  return condition;
}

TerminationCondition TerminationCondition::operator|(const TerminationCondition& other) const {
  TerminationCondition result = *this;
  result.deadline_ = std::min(deadline_, other.deadline_);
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
