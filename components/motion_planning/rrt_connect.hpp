#pragma once
/// @file
/// Bi-RRT (RRT-Connect, Kuffner & LaValle 2000) for an exact goal configuration: the paper's
/// planner for the "exact goal configuration" request. Two trees grow from start and goal; each
/// iteration extends one tree towards a random sample and then greedily connects the other tree
/// to the new node; the trees swap roles every iteration.
///
/// Both trees are preallocated to `max_nodes` in the constructor (node pools inside k-d trees),
/// so Solve() does not allocate in its loop: its only allocation is the returned path. The
/// termination condition is checked every extend step, so a cancel stops it within one step.
#include <cstdint>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/random.hpp"
#include "components/motion_planning/search_tree.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"

namespace ambidex::planning {

/// Settings of RRTConnect.
struct RRTConnectParams {
  /// The longest extension step, in the space's metric (rad for unweighted joint spaces).
  double range = 0.3;
  /// Capacity of each of the two trees; Solve() reports kNodeLimit when one is full.
  std::size_t max_nodes = 50000;
  /// How the other tree connects to each new node (search_tree.hpp).
  ConnectMode connect = ConnectMode::kSteps;
  /// Seed of the planner's random generator (same seed, same path).
  std::uint64_t seed = 1;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// The outcome of one planning call.
struct PlanResult {
  PlannerStatus status = PlannerStatus::kTimeout;
  /// From start to goal; empty unless status is kExactSolution.
  Path path;
  std::uint64_t iterations = 0;
  std::size_t start_tree_size = 0;
  std::size_t goal_tree_size = 0;
};

/// Bidirectional RRT to one exact goal. Not thread-safe; one instance per thread.
class RRTConnect final {
 public:
  /// @param space the C-space; copied.
  /// @param state_checker checks the start and the goal; must outlive the planner.
  /// @param motion_checker checks every tree edge; must outlive the planner.
  /// @throws ambidex::InputError if params are invalid.
  RRTConnect(const StateSpace& space, StateChecker& state_checker, MotionChecker& motion_checker,
             RRTConnectParams params = {});

  RRTConnect(const RRTConnect&) = delete;
  RRTConnect& operator=(const RRTConnect&) = delete;

  /// Plans from `start` to `goal` until a path is found or `ptc` fires.
  /// @return kExactSolution with the path; kInvalidStart / kInvalidGoal when an end is out of
  ///         bounds or invalid; kTimeout / kCancelled from `ptc`; kNodeLimit when a tree is full.
  /// @throws ambidex::InputError if start or goal has the wrong dimension or is not finite.
  PlanResult Solve(ConstState start, ConstState goal, const TerminationCondition& ptc);

  /// Restarts the random sequence (Solve continues the sequence otherwise).
  void Seed(std::uint64_t seed) { rng_.Seed(seed); }

  const StateSpace& space() const { return space_; }
  const RRTConnectParams& params() const { return params_; }

 private:
  StateSpace space_;
  StateChecker& state_checker_;
  MotionChecker& motion_checker_;
  RRTConnectParams params_;
  Rng rng_;
  SearchTree start_tree_;
  SearchTree goal_tree_;
  std::vector<double> sample_;
  std::vector<double> target_;
};

}  // namespace ambidex::planning
