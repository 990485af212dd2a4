#pragma once
/// @file
/// Goal shortcut: shortens a path that ends at an IK solution by moving its end along the goal
/// pose's IK redundancy. A random-shortcut smoother keeps both ends fixed, so a path to a far
/// IK solution stays as long as the straight line to it (the bound a fixed-goal smoother cannot
/// pass; docs/decisions/006-goal-choice-off.md). Here, for every waypoint w_i, the IK solver
/// descends from w_i to the grasp pose (one attempt, no restart: the solution nearest w_i in the
/// damped-least-squares sense); when the path up to w_i plus the straight segment w_i -> solution
/// is shorter than the whole path and that segment is valid, the path is cut after w_i and ends at
/// the solution. The grasp (TCP pose) is the same, only the arm's redundant posture at the goal
/// changes.
#include <vector>

#include <Eigen/Geometry>

#include "components/motion_planning/ik_solver.hpp"
#include "components/motion_planning/path.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"

namespace ambidex::planning {

/// What ShortcutToGoalPose did.
struct GoalShortcutResult {
  bool moved = false;  ///< the path's end was replaced
  int ik_calls = 0;
  double length = 0.0;  ///< path length afterwards
};

/// Moves the end of `path` to a nearer IK solution of `goal` when that shortens it (see file).
/// `ik` should check validity (its callback) so that the new end is a valid state; its
/// max_attempts is used as given (1 keeps the solution near the seed). Allocation-free when
/// `scratch` has the space's dimension.
/// @pre path is valid under `motion`, path.size() >= 2, scratch.size() == space.dimension().
/// @throws ambidex::InputError if the sizes differ from the space's dimension.
GoalShortcutResult ShortcutToGoalPose(const StateSpace& space, MotionChecker& motion, IkSolver& ik,
                                      const Eigen::Isometry3d& goal, Path& path,
                                      std::vector<double>& scratch,
                                      const TerminationCondition& ptc = {});

}  // namespace ambidex::planning
