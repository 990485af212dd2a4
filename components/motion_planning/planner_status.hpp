#pragma once
/// @file
/// The expected outcomes of a planning call (after OMPL's PlannerStatus). Failures a caller must
/// handle (no path in time, a blocked start) are values, not exceptions; exceptions are kept for
/// bad input (wrong dimension, inverted bounds).
#include <string_view>

namespace ambidex::planning {

/// How a planner, IK solver or smoother call ended.
enum class PlannerStatus {
  kExactSolution,  ///< A path that ends exactly at a goal configuration.
  kTimeout,        ///< The deadline of the termination condition passed first.
  kCancelled,      ///< The cancel token of the termination condition was set.
  kInvalidStart,   ///< The start configuration is out of bounds or in collision.
  kInvalidGoal,    ///< The goal configuration is out of bounds or in collision.
  kNoIkSolution,   ///< No valid IK solution was found for any goal pose within the budget.
  kNodeLimit,      ///< A search tree reached its preallocated capacity (max_nodes).
};

/// The snake_case name used in JSON output and logs: "exact_solution", "timeout", "cancelled",
/// "invalid_start", "invalid_goal", "no_ik_solution", "node_limit".
std::string_view ToString(PlannerStatus status);

/// True for kExactSolution.
inline bool IsSuccess(PlannerStatus status) {
  return status == PlannerStatus::kExactSolution;
}

}  // namespace ambidex::planning
