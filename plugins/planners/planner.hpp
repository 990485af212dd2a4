#pragma once
/// @file
/// The minimal planner interface of the planner registry (OMPL-style): a planner is built on a
/// problem setup, like ompl::base::Planner on a SpaceInformation (a C-space and the two validity
/// interfaces, nothing about robots), and answers Solve(start, goal states, ptc), like a
/// ProblemDefinition with ompl::base::GoalStates and a PlannerTerminationCondition. Anything that
/// implements it and is registered with AMBIDEX_REGISTER_PLANNERS (register_planners.hpp) in a
/// plugin can be chosen by name: `ambidex plan --planner NAME`.
///
/// Header-only on purpose: a plugin compiles it against the same ambidex_planning it links (the
/// StateSpace, TerminationCondition and Path of components/motion_planning); the host and the
/// plugin only share vtables through the virtual calls. Bump plugin::kPlannerAbiVersion when a
/// layout here changes.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"
#include "framework/common/error.hpp"

namespace ambidex::planners {

/// What a planner is built on. Everything is owned by the caller and outlives the planner;
/// the validators are used by the planner's thread only.
struct PlannerSetup {
  const planning::StateSpace* space = nullptr;
  planning::StateChecker* states = nullptr;    ///< checks single configurations
  planning::MotionChecker* motions = nullptr;  ///< checks straight segments (edge resolution)
  std::uint64_t seed = 1;                      ///< same seed, same result
  double range = 0.3;  ///< longest extension step (the space's metric), for tree planners

  /// @throws ambidex::InputError naming the field if one is missing or out of range.
  void Validate() const {
    if (space == nullptr || states == nullptr || motions == nullptr)
      throw InputError("planner setup: space, states and motions are required");
    if (states->dof() != space->dimension())
      throw InputError("planner setup: the state checker's dof differs from the space");
    if (!(range > 0.0)) throw InputError("planner setup: range must be > 0");
  }
};

/// What Solve() returns.
struct PlannerSolution {
  /// kExactSolution (path valid, from start to goals[goal]); kInvalidStart; kInvalidGoal (every
  /// goal invalid or out of bounds); kTimeout / kCancelled from the termination condition;
  /// kNodeLimit; a planner may also give up with kTimeout before the deadline.
  planning::PlannerStatus status = planning::PlannerStatus::kTimeout;
  planning::Path path;
  std::size_t goal = 0;  ///< index of the reached goal state
  std::uint64_t iterations = 0;
};

/// A motion planner to a set of goal configurations. Not thread-safe: one per thread.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Plans from `start` to any of `goals` until a path is found or `ptc` fires.
  /// @throws ambidex::InputError if `goals` is empty or a state has the wrong dimension.
  virtual PlannerSolution Solve(planning::ConstState start,
                                std::span<const std::vector<double>> goals,
                                const planning::TerminationCondition& ptc) = 0;
};

}  // namespace ambidex::planners
