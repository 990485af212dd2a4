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
/// layout here changes; kPlannerLayoutFingerprint (at the end) catches a change that was not
/// bumped: AMBIDEX_REGISTER_PLANNERS stores the plugin's value in its table and PlannerRegistry
/// compares it with the value its user was compiled with.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"
#include "framework/common/error.hpp"
#include "framework/runtime/plugin/layout_fingerprint.hpp"
#include "framework/runtime/plugin/planner_abi.hpp"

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

// ---- ABI: the layouts a planner plugin compiles in (see planner_abi.hpp) ----

static_assert(std::is_standard_layout_v<ambidex_planner_descriptor> &&
              std::is_standard_layout_v<ambidex_planner_type> &&
              std::is_standard_layout_v<PlannerSetup>);
static_assert(offsetof(ambidex_planner_descriptor, abi_version) == 0 &&
                  offsetof(ambidex_planner_descriptor, layout_fingerprint) == 8,
              "the loader reads abi_version and layout_fingerprint before anything else");

/// Every layout the planner side of a plugin depends on, in a fixed order: the table, the
/// problem setup and the solution, the Planner base, and the ambidex_planning types a planner
/// calls inline or receives (TerminationCondition::Check is inline, so its members count).
inline constexpr plugin::LayoutItem kPlannerLayout[] = {
    plugin::SizeAlign<ambidex_planner_descriptor>(),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_descriptor, abi_version),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_descriptor, layout_fingerprint),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_descriptor, num_planners),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_descriptor, planners),
    plugin::SizeAlign<ambidex_planner_type>(),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_type, name),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_type, description),
    AMBIDEX_LAYOUT_MEMBER(ambidex_planner_type, factory),
    plugin::SizeAlign<plugin::PlannerFactory>(),
    plugin::SizeAlign<PlannerSetup>(),
    AMBIDEX_LAYOUT_MEMBER(PlannerSetup, space),
    AMBIDEX_LAYOUT_MEMBER(PlannerSetup, states),
    AMBIDEX_LAYOUT_MEMBER(PlannerSetup, motions),
    AMBIDEX_LAYOUT_MEMBER(PlannerSetup, seed),
    AMBIDEX_LAYOUT_MEMBER(PlannerSetup, range),
    plugin::SizeAlign<PlannerSolution>(),
    plugin::SizeAlign<Planner>(),
    plugin::SizeAlign<planning::TerminationCondition>(),
    plugin::SizeAlign<planning::CancelToken>(),
    plugin::SizeAlign<planning::WorkRace>(),
    plugin::SizeAlign<planning::StopReason>(),
    plugin::SizeAlign<planning::PlannerStatus>(),
    plugin::SizeAlign<planning::StateSpace>(),
    plugin::SizeAlign<planning::StateChecker>(),
    plugin::SizeAlign<planning::MotionChecker>(),
    plugin::SizeAlign<planning::DiscreteMotionChecker>(),
    plugin::SizeAlign<planning::Path>(),
    plugin::SizeAlign<planning::ConstState>(),
    plugin::SizeAlign<std::span<const std::vector<double>>>(),
    plugin::SizeAlign<Error>(),
    plugin::SizeAlign<InputError>(),
    plugin::SizeAlign<std::string>(),
    plugin::SizeAlign<std::vector<double>>(),
    plugin::SizeAlign<std::shared_ptr<int>>(),
    plugin::SizeAlign<std::unique_ptr<Planner>>(),
};

/// The fingerprint of kPlannerLayout and the toolchain: what
/// ambidex_planner_descriptor::layout_fingerprint must equal.
inline constexpr std::uint64_t kPlannerLayoutFingerprint =
    plugin::FingerprintWithToolchain(kPlannerLayout);

/// kPlannerLayoutFingerprint, found by argument-dependent lookup from PlannerRegistry's default
/// constructor (a template, so the framework never includes this header).
constexpr std::uint64_t PlannerLayoutFingerprint(std::type_identity<Planner>) {
  return kPlannerLayoutFingerprint;
}

}  // namespace ambidex::planners
