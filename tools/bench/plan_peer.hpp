#pragma once
/// @file
/// The OMPL peer of `ambidex bench plan --peer ompl`: the same grasping problem as
/// planning::GraspPlanningProblem::Solve() (the same fresh per-end-effector tasks: chain, collision
/// checker with the hand allowed to touch the target, edge resolution, start, grasp poses), solved
/// with OMPL's RRTConnect instead of IK-RRT.
///
/// Equal terms: the IK goal set of each end effector is computed first with our IkSolver
/// (MakeIkGoalSet: same parameters and seed as IK-RRT's solver, from the same start) and given to
/// OMPL as ompl::base::GoalStates; edges go through a collision::DiscreteMotionValidator at the
/// problem's edge resolution on the task's own checker; the RRTConnect range is IK-RRT's. As
/// MultiEEF-RRT does, the end effectors race (one task each in a TBB arena of `query.threads`);
/// the first solution cancels the others, and the winner's path is simplified with OMPL's
/// PathSimplifier (when query.shortcuts > 0). One budget (query.timeout_ms, steady clock) covers
/// IK and planning. The IK time is reported separately so that the comparison can be made both
/// with it (total) and without it (planning only, OMPL's favour: IK-RRT's planning time includes
/// its own IK).
#include <string>
#include <vector>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"

namespace ambidex::bench {

/// The outcome of one peer query.
struct PlanPeerResult {
  planning::PlannerStatus status = planning::PlannerStatus::kTimeout;
  std::string eef;           ///< the winning end effector
  int grasp = -1;            ///< index into the winner's grasp list
  int ik_solutions = 0;      ///< size of all goal sets together
  double ik_ms = 0.0;        ///< computing the goal sets
  double planning_ms = 0.0;  ///< the race, until the winner's path
  double smoothing_ms = 0.0;
  double raw_path_length = 0.0;
  double path_length = 0.0;
  std::vector<std::string> joints;  ///< the winner's chain joints
  planning::Path path;              ///< simplified, start -> an IK solution
};

/// Runs the peer once for `query` (seed, timeout, threads, shortcuts > 0: simplify).
/// @throws ambidex::InputError if `query` is invalid.
PlanPeerResult RunOmplPlanPeer(const planning::GraspPlanningProblem& problem,
                               const planning::GraspQuery& query);

}  // namespace ambidex::bench
