#pragma once
/// @file
/// The IK goal set of one end effector's grasping task, computed up front: one valid IK solution
/// per grasp pose (at most), from the task's start, by Ambidex's own IkSolver with the task's own
/// state checker as its validity callback. IK-RRT computes the same kind of solutions lazily
/// during planning (same solver, same parameters, same start); planners that only take goal
/// configurations (OMPL's RRTConnect with ompl::base::GoalStates, the planners of the planner
/// registry behind `ambidex plan --planner`) get this set instead, so both see the same goals.
#include <cstdint>
#include <vector>

#include "components/motion_planning/ik_solver.hpp"
#include "components/motion_planning/multi_eef_rrt.hpp"
#include "components/motion_planning/termination_condition.hpp"

namespace ambidex::bench {

/// The goal configurations of one task.
struct IkGoalSet {
  std::vector<std::vector<double>> states;  ///< chain-local, each valid and within limits
  std::vector<int> grasps;                  ///< index into task.goals of each state
  int ik_calls = 0;                         ///< IK queries made (one per grasp tried)
  double ms = 0.0;                          ///< wall time spent (steady clock)
};

/// Solves IK for every goal pose of `task` in order, from task.start, with an IkSolver on
/// task.chain using `params` and task.state_checker; stops early when `ptc` fires.
/// @throws ambidex::InputError if the task has no chain or checker, or params are invalid.
IkGoalSet MakeIkGoalSet(const planning::EefTask& task, const planning::IkParams& params,
                        const planning::TerminationCondition& ptc = {});

}  // namespace ambidex::bench
