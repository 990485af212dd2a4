#pragma once
/// @file
/// MultiEEF-RRT (the paper's section IV-C): one IK-RRT per end effector, run in parallel as TBB
/// tasks; the task that finds a path first stops the others. "First" is measured in work by
/// default (WorkRace: the fewest extend steps, ties to the lower task index), so the winner is
/// the same on one thread or many; with race_by_work off it is wall time, as in the paper (a
/// shared cancel token plus task_group_context cancellation for tasks not started yet). The result
/// names the end effector, the grasp, the chain's joints and the trajectory, then the winner's
/// path is shortcut-smoothed with the winner's own checker, and its end may move to a nearer IK
/// solution of the same grasp (goal_shortcut.hpp).
///
/// Each task owns its clone of everything it touches (chain, state checker, motion checker, IK
/// solver, random generator), as the paper clones the robot and the scene per thread, so tasks
/// share nothing but the cancel token. The planner is robot-agnostic: an end effector is a chain
/// plus validity interfaces plus goal poses; who builds them (ARMAR-III's two hands, one Panda
/// hand) is the caller's business.
///
/// Determinism: each task is deterministic for its seed (seed + task index), and so is the
/// work race: same seed, same winner and path, on any number of threads. The race runs in slices
/// of doubling work, every task one slice per round, so that on fewer threads than tasks a task
/// that cannot win stops soon after the winner's work (docs/decisions/019-work-race-in-slices.md).
/// A beaten task runs on only until its own work passes the winner's, so racing costs at most the
/// winner's work again on another core. With race_by_work off, which of two solvable end effectors
/// wins depends on timing when threads > 1.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "components/motion_planning/ik_rrt.hpp"
#include "components/motion_planning/ik_solver.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "framework/robotics/model/chain.hpp"

namespace ambidex::planning {

/// One end effector's planning problem, owning its clones. Built by the caller, used by exactly
/// one task.
struct EefTask {
  std::string eef;  ///< end-effector name, e.g. "left"
  /// The chain that moves it (TCP at its tip). Shared and immutable, so checkers may keep a
  /// reference to it while the task is moved around.
  std::shared_ptr<const model::Chain> chain;
  std::vector<double> start;                      ///< chain-local start configuration
  std::vector<std::string> grasp_names;           ///< one per goal
  std::vector<Eigen::Isometry3d> goals;           ///< TCP goal poses in the chain root frame
  std::unique_ptr<StateChecker> state_checker;    ///< this task's own checker
  std::unique_ptr<MotionChecker> motion_checker;  ///< built on state_checker
  /// Optional: paths end with a straight approach line from a pre-grasp (approach_line.hpp),
  /// checked with a clone of state_checker. The IK accepts only solutions with a valid line, the
  /// smoothing keeps the line as it is, and goal_shortcut / goal_choice cannot be used with it.
  std::unique_ptr<ApproachLine> approach;
};

/// Settings of MultiEefRrt.
struct MultiEefParams {
  IkRrtParams rrt;
  IkParams ik;
  ShortcutParams shortcut;  ///< cycles = 0 disables smoothing
  /// After smoothing, move the path's end to a nearer IK solution of the reached grasp when that
  /// shortens the path (ShortcutToGoalPose), then smooth the shortened path again. Off by
  /// default: IK-RRT's goal is already the IK descent from the start, so it moves few ends; see
  /// docs/decisions/006-goal-choice-off.md.
  bool goal_shortcut = false;
  /// After smoothing, try every grasp of the winning end effector the request allows (the task's
  /// goals): for each, IK descends from each waypoint to the grasp's pose, and the path ends at
  /// that solution instead when the path up to the waypoint plus the straight, valid segment to
  /// it is shorter (ShortcutToGoalPose per grasp); then it is smoothed again. Why: IK-RRT reaches
  /// whichever grasp's IK solution its trees connect to first, often not the nearest one. The
  /// result names the grasp the path ends at; every end is a valid IK solution (the IK checks
  /// validity). Off by default: shorter paths for more IK time than the query itself; see
  /// docs/decisions/006-goal-choice-off.md.
  bool goal_choice = false;
  int threads = 0;  ///< TBB arena concurrency; 0: TBB's default
  /// Decide the race by work (deterministic, the default) instead of by wall time
  /// (docs/decisions/001-work-decided-race.md).
  bool race_by_work = true;
  std::uint64_t seed = 1;  ///< task i uses seed + i (for RRT, IK and smoothing)

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// The outcome of one MultiEEF-RRT query.
struct MultiEefResult {
  PlannerStatus status = PlannerStatus::kTimeout;
  int eef_index = -1;  ///< index of the winning task
  std::string eef;
  std::string grasp;
  std::vector<std::string> joints;  ///< the chain's joints, the order of the path's coordinates
  Path path;                        ///< smoothed (when enabled) path start -> IK solution
  /// Waypoint index of the pre-grasp when the winner's task has an approach: the waypoints after
  /// it are the straight approach line (not smoothed); -1 without an approach.
  int pre_grasp = -1;
  double raw_path_length = 0.0;
  double path_length = 0.0;
  /// Valid IK solutions computed by all tasks (a beaten task's share depends on when the stop
  /// reached it).
  int ik_solutions = 0;
  double planning_ms = 0.0;
  double smoothing_ms = 0.0;
  bool goal_moved = false;  ///< the goal shortcut or goal choice replaced the planned IK solution
  bool grasp_changed = false;       ///< goal choice ended the path at another grasp than planned
  std::vector<IkPlanResult> tasks;  ///< per task, in task order (paths of losers may be empty)
};

/// Races one IK-RRT per end effector. Keeps one IK-RRT (with its preallocated trees) per task
/// index between Solve calls and rebinds it to the next call's task, so a series of queries
/// allocates the tree pools once (see IkRrt::Rebind). Not thread-safe: one Solve at a time.
class MultiEefRrt final {
 public:
  /// @throws ambidex::InputError if params are invalid.
  explicit MultiEefRrt(MultiEefParams params = {});

  /// Plans for every task in parallel until one succeeds or `ptc` fires.
  /// @return kExactSolution with the winner; otherwise kTimeout / kCancelled when `ptc` fired,
  ///         else kNoIkSolution when no task found an IK solution, else the first task's failure.
  /// @throws ambidex::InputError if `tasks` is empty or a task is incomplete (no checker, no
  ///         chain or goals, goal and grasp-name counts differ, start of the wrong size), or a
  ///         task has an approach while goal_shortcut or goal_choice is on.
  MultiEefResult Solve(std::span<EefTask> tasks, const TerminationCondition& ptc);

  /// Builds the kept IK-RRT of every task index of `tasks` (as Solve would) and faults in its
  /// tree pools, so that a following Solve on tasks with the same chain dimensions allocates no
  /// tree pool and touches no fresh page of one. Why: on generated kitchens a planner's first query
  /// cost about 0.5 ms more than the following ones, twice the planning itself; a component
  /// prepares once when it is configured. The tasks need no goals; they may die after the call.
  /// @throws ambidex::InputError if a task has no chain or checkers.
  void Prepare(std::span<EefTask> tasks);

  const MultiEefParams& params() const { return params_; }
  /// Settings for the following Solve calls (the kept planners are reused when they fit).
  /// @throws ambidex::InputError if params are invalid.
  void SetParams(MultiEefParams params);

 private:
  /// MultiEefParams::goal_choice on the winner's smoothed path: replaces it by the straight path
  /// to a nearer valid IK solution of any of the task's grasps (and sets grasp, result.grasp,
  /// goal_moved, grasp_changed) and returns true, or leaves everything as it is.
  bool ChooseNearerGoal(const StateSpace& space, EefTask& t, int& grasp, MultiEefResult& result,
                        const TerminationCondition& ptc);

  /// Smooths the winner's path up to its pre-grasp and keeps the approach line after it;
  /// returns the whole path's length.
  static double SmoothBeforeApproach(const StateSpace& space, ShortcutSmoother& smoother,
                                     MultiEefResult& result, const TerminationCondition& ptc);

  /// The kept planner of task index i, built or rebound to `t` and `ik`.
  IkRrt& PlannerFor(std::size_t i, EefTask& t, IkSolver& ik, const IkRrtParams& rrt_params);

  MultiEefParams params_;
  std::vector<std::unique_ptr<IkRrt>> planners_;  ///< per task index, reused across calls
};

}  // namespace ambidex::planning
