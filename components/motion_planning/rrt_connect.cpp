#include "components/motion_planning/rrt_connect.hpp"

#include <cmath>
#include <utility>

#include "framework/common/check.hpp"

namespace ambidex::planning {

void RRTConnectParams::Validate() const {
  AMBIDEX_THROW_UNLESS(std::isfinite(range) && range > 0.0, InputError,
                       "RRTConnect: range must be > 0, got {}", range);
  AMBIDEX_THROW_UNLESS(max_nodes >= 2 && max_nodes <= (std::size_t{1} << 30), InputError,
                       "RRTConnect: max_nodes must be in [2, 2^30], got {}", max_nodes);
}

RRTConnect::RRTConnect(const StateSpace& space, StateChecker& state_checker,
                       MotionChecker& motion_checker, RRTConnectParams params)
    : space_(space),
      state_checker_(state_checker),
      motion_checker_(motion_checker),
      params_((params.Validate(), params)),
      rng_(params.seed),
      start_tree_(space_, params.max_nodes),
      goal_tree_(space_, params.max_nodes),
      sample_(space.dimension()),
      target_(space.dimension()) {}

PlanResult RRTConnect::Solve(ConstState start, ConstState goal, const TerminationCondition& ptc) {
  space_.CheckDimension(start, "RRTConnect: start");
  space_.CheckDimension(goal, "RRTConnect: goal");
  PlanResult result;
  start_tree_.Clear();
  goal_tree_.Clear();
  if (!space_.SatisfiesBounds(start) || !state_checker_.IsValid(start)) {
    result.status = PlannerStatus::kInvalidStart;
    return result;
  }
  if (!space_.SatisfiesBounds(goal) || !state_checker_.IsValid(goal)) {
    result.status = PlannerStatus::kInvalidGoal;
    return result;
  }
  start_tree_.AddRoot(start);
  goal_tree_.AddRoot(goal);

  SearchTree* a = &start_tree_;
  SearchTree* b = &goal_tree_;
  std::int32_t connect_a = -1;
  std::int32_t connect_b = -1;
  // A direct connection first: trivial queries cost one edge check.
  if (motion_checker_.IsValid(start, goal)) {
    connect_a = 0;
    connect_b = 0;
  }
  PlannerStatus status = PlannerStatus::kExactSolution;
  while (connect_a < 0) {
    if (const StopReason reason = ptc.Check(); reason != StopReason::kNone) {
      status = StatusOf(reason);
      break;
    }
    ++result.iterations;
    space_.SampleUniform(rng_, sample_);
    std::int32_t added = -1;
    const ExtendStatus extend = a->Extend(sample_, params_.range, motion_checker_, &added);
    if (extend == ExtendStatus::kFull) {
      status = PlannerStatus::kNodeLimit;
      break;
    }
    if (extend != ExtendStatus::kTrapped) {
      // Connect: extend b towards the new node until it is reached or blocked.
      const ConstState new_state = a->state(added);
      std::copy(new_state.begin(), new_state.end(), target_.begin());
      std::int32_t reached = -1;
      const ExtendStatus connect =
          b->Connect(target_, params_.range, motion_checker_, params_.connect, ptc, &reached);
      if (connect == ExtendStatus::kReached) {
        connect_a = added;
        connect_b = reached;
        break;
      }
      if (connect == ExtendStatus::kFull) {
        status = PlannerStatus::kNodeLimit;
        break;
      }
    }
    std::swap(a, b);
  }
  result.start_tree_size = start_tree_.size();
  result.goal_tree_size = goal_tree_.size();
  if (connect_a < 0) {
    result.status = status;
    return result;
  }
  // a holds connect_a, b holds connect_b, both at the same state; drop the duplicate.
  const std::int32_t start_node = (a == &start_tree_) ? connect_a : connect_b;
  const std::int32_t goal_node = (a == &start_tree_) ? connect_b : connect_a;
  result.path = JoinBranches(start_tree_, start_node, goal_tree_, goal_node);
  result.status = PlannerStatus::kExactSolution;
  return result;
}

}  // namespace ambidex::planning
