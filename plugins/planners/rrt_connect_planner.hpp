#pragma once
/// @file
/// The built-in "rrt_connect" of the planner registry: planning::RRTConnect (Bi-RRT, the paper's
/// planner for exact goals) behind the planners::Planner interface. RRTConnect answers one exact
/// goal; for a goal set this adapter tries the goals nearest-first, each with an equal share of
/// the time that is left (a goal found blocked early hands its time on to the next).
#include <memory>
#include <vector>

#include "components/motion_planning/rrt_connect.hpp"
#include "plugins/planners/planner.hpp"

namespace ambidex::planners {

class RrtConnectPlanner final : public Planner {
 public:
  static constexpr const char kName[] = "rrt_connect";
  static constexpr const char kDescription[] =
      "Bi-RRT (RRT-Connect) of ambidex_planning; goal sets are tried nearest goal first";

  /// @throws ambidex::InputError if the setup is incomplete.
  explicit RrtConnectPlanner(const PlannerSetup& setup);

  PlannerSolution Solve(planning::ConstState start, std::span<const std::vector<double>> goals,
                        const planning::TerminationCondition& ptc) override;

 private:
  PlannerSetup setup_;
  std::unique_ptr<planning::RRTConnect> rrt_;
  std::vector<std::size_t> order_;
};

}  // namespace ambidex::planners
