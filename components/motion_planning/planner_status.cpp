#include "components/motion_planning/planner_status.hpp"

namespace ambidex::planning {

std::string_view ToString(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kExactSolution:
      return "exact_solution";
    case PlannerStatus::kTimeout:
      return "timeout";
    case PlannerStatus::kCancelled:
      return "cancelled";
    case PlannerStatus::kInvalidStart:
      return "invalid_start";
    case PlannerStatus::kInvalidGoal:
      return "invalid_goal";
    case PlannerStatus::kNoIkSolution:
      return "no_ik_solution";
    case PlannerStatus::kNodeLimit:
      return "node_limit";
  }
  return "unknown";
}

}  // namespace ambidex::planning
