#pragma once
/// @file
/// IK-RRT (Vahrenkamp et al., IROS 2009; the paper's section IV-A): a bidirectional RRT whose
/// goal tree is a forest of IK solutions computed during planning. Each iteration, with
/// probability `ik_probability` (and always while the forest is empty), one grasp not yet solved
/// is drawn at random and the probabilistic IK solver looks for a valid configuration reaching
/// it; a solution becomes a new root of the goal forest and the start tree immediately tries to
/// connect to it. Otherwise the iteration is an RRT-Connect step between the start tree and the
/// forest. The redundancy of the arm is used instead of committing to one precomputed IK answer.
///
/// Robot-agnostic: the planner sees a StateSpace (chain joints), the validity interfaces, and an
/// IkSolver on a model::Chain; goals are TCP poses in the chain's root frame. No allocation in the
/// loop (trees, the forest's grasp labels and the IK scratch are preallocated).
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "components/motion_planning/approach_line.hpp"
#include "components/motion_planning/ik_solver.hpp"
#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/random.hpp"
#include "components/motion_planning/search_tree.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"

namespace ambidex::planning {

/// Settings of IkRrt.
struct IkRrtParams {
  double range = 0.3;             ///< longest extension step (metric of the space)
  std::size_t max_nodes = 50000;  ///< capacity of the start tree and of the goal forest
  double ik_probability = 0.1;    ///< chance per iteration to solve IK for another grasp
  /// IK attempts of a grasp's first IK call (attempt 0 is the descent from the start). A grasp
  /// without a solution then waits until every grasp has had its first call, and gets more
  /// attempts in later rounds (ik_attempts_growth) up to the IkSolver's max_attempts. 0: all
  /// attempts in one call. Why 1: the descent from the start solves most reachable grasps, and a
  /// full budget spent on a grasp drawn early was most of the planning time (see
  /// docs/decisions/002-ik-budget-split.md, also for the rounds).
  int first_ik_attempts = 1;
  /// Each later round gives a waiting grasp this many times its attempts so far (at least one
  /// more), up to max_attempts; 0: the whole rest in the second round. Why rounds: with one
  /// reachable grasp among many hopeless ones (a narrow kitchen), the rest at once spends a full
  /// budget on every hopeless grasp drawn before the good one.
  int ik_attempts_growth = 4;
  ConnectMode connect = ConnectMode::kSteps;  ///< how a tree connects to a new node
  std::uint64_t seed = 1;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// The outcome of one IK-RRT query.
struct IkPlanResult {
  /// kExactSolution, kInvalidStart, kNoIkSolution (every grasp tried, none solvable), kTimeout,
  /// kCancelled or kNodeLimit.
  PlannerStatus status = PlannerStatus::kTimeout;
  Path path;       ///< start -> IK solution of `grasp`
  int grasp = -1;  ///< index into the goal list of the reached grasp
  /// Waypoint index of the pre-grasp when the planner has an approach (set_approach): the
  /// waypoints after it are the approach line to the IK solution; -1 without an approach.
  int pre_grasp = -1;
  int ik_solutions = 0;  ///< valid IK solutions added to the goal forest
  int ik_calls = 0;      ///< IK queries made (one per grasp and round it took part in)
  std::uint64_t iterations = 0;
  std::size_t start_tree_size = 0;
  std::size_t goal_tree_size = 0;
};

/// Bidirectional RRT to a set of workspace goals. Not thread-safe; one instance per thread.
class IkRrt final {
 public:
  /// @param ik the IK solver for the planning chain; its validity callback should be the
  ///        state checker so that only valid solutions enter the forest. All references must
  ///        outlive the planner.
  /// @throws ambidex::InputError if params are invalid or ik's chain size differs from the space.
  IkRrt(const StateSpace& space, StateChecker& state_checker, MotionChecker& motion_checker,
        IkSolver& ik, IkRrtParams params = {});

  IkRrt(const IkRrt&) = delete;
  IkRrt& operator=(const IkRrt&) = delete;

  /// Plans from `start` to any of `goals` (TCP poses in the chain root frame).
  /// @throws ambidex::InputError if start has the wrong size or `goals` is empty.
  IkPlanResult Solve(ConstState start, std::span<const Eigen::Isometry3d> goals,
                     const TerminationCondition& ptc);

  /// Solve in slices: Begin, then Resume until it returns true, then TakeResult. Resume stops at
  /// the top of an iteration once the race-lane count of `ptc` (TerminationCondition::Lane) has
  /// reached `pause_at` (0: never) and returns false; the next Resume goes on exactly where it
  /// stopped, so a sliced query makes the same steps and gives the same result as Solve. Why: a
  /// work race run on fewer threads than tasks (MultiEefRrt) can then give every task a slice of
  /// work in turn, instead of letting a task that cannot win spend its whole budget first.
  /// `goals` must stay alive until the query ends.
  /// @throws ambidex::InputError as Solve.
  void Begin(ConstState start, std::span<const Eigen::Isometry3d> goals);
  bool Resume(const TerminationCondition& ptc, std::uint64_t pause_at = 0);
  /// The outcome of the query that Resume ended.
  IkPlanResult TakeResult() { return std::move(q_.result); }

  void Seed(std::uint64_t seed) { rng_.Seed(seed); }

  /// With an approach, the goal forest's roots are the pre-grasps of the IK solutions instead of
  /// the solutions, and a path ends with the approach line from its pre-grasp to the solution
  /// (IkPlanResult::pre_grasp). The IK solver's validity callback must be `approach`, so that the
  /// solver's last accepted solution is the one whose line `approach` holds. nullptr: none. Set
  /// before Begin; must outlive the query.
  void set_approach(ApproachLine* approach) { approach_ = approach; }

  /// True when Rebind can take `space` and `params`: the same dimension, metric weights and
  /// max_nodes (the preallocated trees fit).
  bool CanRebind(const StateSpace& space, const IkRrtParams& params) const;
  /// Points the planner at another problem (space bounds, checkers, IK solver, range, IK
  /// probability, seed), keeping its preallocated trees. Why: allocating and releasing two tree
  /// pools of max_nodes states per query cost about half of a kitchen query (page faults and
  /// heap trimming), so a caller that plans many queries reuses one planner per task.
  /// @throws ambidex::InputError if !CanRebind(space, params) or params are invalid.
  void Rebind(const StateSpace& space, StateChecker& state_checker, MotionChecker& motion_checker,
              IkSolver& ik, const IkRrtParams& params);

  /// Writes the preallocated trees once (SearchTree::Prefault), so that a later Solve touches no
  /// fresh page.
  void Prefault() {
    start_tree_.Prefault();
    goal_forest_.Prefault();
  }

  const IkRrtParams& params() const { return params_; }

 private:
  /// The loop state of one query (Begin .. Resume .. TakeResult).
  struct Query {
    std::span<const Eigen::Isometry3d> goals;
    IkPlanResult result;
    /// The two nodes joined by a solution: one in the start tree, one in the goal forest.
    std::int32_t start_node = -1;
    std::int32_t goal_node = -1;
    PlannerStatus status = PlannerStatus::kExactSolution;  ///< why the loop ended without one
    bool start_turn = true;
    int max_attempts = 0;
    int budget = 0;           ///< IK attempts a grasp may have had by the end of this round
    std::size_t pending = 0;  ///< grasps with fewer than `budget` attempts, not done
    std::size_t open = 0;     ///< grasps not done
    bool done = false;
  };

  /// Raises the IK budget for the next round (ik_attempts_growth).
  void NextIkRound();
  /// One IK call for a grasp pending in this round, and the start tree's connection to a new
  /// solution; false when the query ends.
  bool IkStep(const TerminationCondition& ptc);
  /// One RRT-Connect step between the start tree and the goal forest; false when the query ends.
  bool RrtStep(const TerminationCondition& ptc);
  /// Fills the result when the loop has ended.
  void Finish();

  /// Extends `tree` greedily towards `target` (RRT-Connect's Connect).
  ExtendStatus Connect(SearchTree& tree, ConstState target, const TerminationCondition& ptc,
                       std::int32_t* reached);

  StateSpace space_;  // the trees keep a pointer to this member
  StateChecker* state_checker_;
  MotionChecker* motion_checker_;
  IkSolver* ik_;
  ApproachLine* approach_ = nullptr;
  IkRrtParams params_;
  Rng rng_;
  SearchTree start_tree_;
  SearchTree goal_forest_;
  /// Per grasp: the IK attempts it has had, or -1 once it is done (solved or out of attempts).
  std::vector<int> attempts_made_;
  /// With an approach: per grasp, the IK solution whose pre-grasp is a root (grasp-major).
  std::vector<double> solutions_;
  Query q_;
  std::vector<double> sample_;
  std::vector<double> target_;
  std::vector<double> ik_solution_;
};

}  // namespace ambidex::planning
