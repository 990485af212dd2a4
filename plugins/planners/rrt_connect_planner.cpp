#include "plugins/planners/rrt_connect_planner.hpp"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

namespace ambidex::planners {

RrtConnectPlanner::RrtConnectPlanner(const PlannerSetup& setup) : setup_(setup) {
  setup_.Validate();
  planning::RRTConnectParams p;
  p.seed = setup.seed;
  p.range = setup.range;
  rrt_ = std::make_unique<planning::RRTConnect>(*setup.space, *setup.states, *setup.motions, p);
}

PlannerSolution RrtConnectPlanner::Solve(planning::ConstState start,
                                         std::span<const std::vector<double>> goals,
                                         const planning::TerminationCondition& ptc) {
  if (goals.empty()) throw InputError("rrt_connect: no goal configuration");
  const planning::StateSpace& space = *setup_.space;
  space.CheckDimension(start, "start");
  for (const auto& g : goals)
    space.CheckDimension(g, "goal");
  order_.resize(goals.size());
  for (std::size_t i = 0; i < goals.size(); ++i)
    order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    return space.Distance(start, goals[a]) < space.Distance(start, goals[b]);
  });
  PlannerSolution out;
  out.status = planning::PlannerStatus::kInvalidGoal;
  bool any_goal_valid = false;
  for (std::size_t k = 0; k < order_.size(); ++k) {
    if (const planning::StopReason r = ptc.Check(); r != planning::StopReason::kNone) {
      out.status = planning::StatusOf(r);
      return out;
    }
    // An equal share of the time left for each remaining goal.
    planning::TerminationCondition slice = ptc;
    if (ptc.has_deadline() && order_.size() - k > 1) {
      const auto left = ptc.deadline() - planning::TerminationCondition::Clock::now();
      slice = ptc | planning::TerminationCondition::After(
                        left / static_cast<std::int64_t>(order_.size() - k));
    }
    planning::PlanResult r = rrt_->Solve(start, goals[order_[k]], slice);
    out.iterations += r.iterations;
    if (r.status == planning::PlannerStatus::kExactSolution) {
      out.status = r.status;
      out.path = std::move(r.path);
      out.goal = order_[k];
      return out;
    }
    if (r.status == planning::PlannerStatus::kInvalidStart) {
      out.status = r.status;
      return out;
    }
    if (r.status != planning::PlannerStatus::kInvalidGoal) any_goal_valid = true;
    if (r.status == planning::PlannerStatus::kCancelled) {
      out.status = r.status;
      return out;
    }
  }
  if (any_goal_valid) out.status = planning::PlannerStatus::kTimeout;
  return out;
}

}  // namespace ambidex::planners
