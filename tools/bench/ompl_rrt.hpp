#pragma once
/// @file
/// The one piece of OMPL code behind every `--peer ompl` (`bench mbm` and `bench plan`): OMPL's
/// RRTConnect and PathSimplifier on an ompl::base::RealVectorStateSpace with the bounds of our
/// StateSpace, whose validity questions are answered by Ambidex's own validators (an
/// ompl::base::StateValidityChecker forwarding to a collision::StateValidator, an
/// ompl::base::MotionValidator forwarding to a collision::DiscreteMotionValidator), so OMPL and
/// Ambidex differ only in planning and simplification code: same collision checker, same edge
/// resolution and order, same bounds, same (unweighted L2) metric, same range.
///
/// Goals are configurations: one (an exact goal) or several, given to OMPL as
/// ompl::base::GoalStates (RRTConnect then grows its goal tree from them as it samples goals).
/// Simplification is reduceVertices() then shortcutPath() (OMPL's defaults; no B-spline
/// smoothing, which would change the path length the benchmarks report).
///
/// Edges (OmplEdges): by default OMPL's edge questions go to our batched DiscreteMotionValidator
/// (the planners then differ only in planning code). kOmplStates is what an OMPL user gets who
/// plugs a checker in as a StateValidityChecker: OMPL's own ompl::base::DiscreteMotionValidator,
/// asking our StateValidator state by state (end state first, then bisection order), at the
/// same spacing (the state validity checking resolution set to `edges`' max_step over the
/// space's maximum extent; both count ceil(L2 length / spacing) steps).
///
/// Compiled only when OMPL is found (AMBIDEX_HAVE_OMPL); OMPL's headers stay in the .cpp.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/planner_status.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/validator.hpp"

namespace ambidex::bench {

/// Who answers OMPL's edge questions (see the file comment).
enum class OmplEdges {
  kOurs,        ///< our DiscreteMotionValidator (segments batched by the state validator)
  kOmplStates,  ///< OMPL's DiscreteMotionValidator, one StateValidator::IsValid per state
};

/// The outcome of OmplRrtConnect::Plan.
struct OmplPlan {
  planning::PlannerStatus status = planning::PlannerStatus::kTimeout;
  planning::Path path;   ///< raw RRTConnect path, start -> goals[goal]; empty unless solved
  std::size_t goal = 0;  ///< index of the reached goal
  double planning_ms = 0.0;
};

/// OMPL's RRTConnect + PathSimplifier around our validators. Not thread-safe: one per thread.
///
/// Determinism: OMPL draws every generator's seed from one process-wide sequence. SeedProcess()
/// sets it once per process (the first call wins); a given command (same problems, same order,
/// same seed, one thread) therefore gives the same paths.
class OmplRrtConnect final {
 public:
  /// @param space bounds (copied); its metric must be unweighted (OMPL's L2).
  /// @param states, edges our validators; must outlive this object, same thread.
  /// @param range RRTConnect's longest extension step (rad of L2), > 0.
  /// @param mode who checks edges; with kOmplStates, `edges` only gives the spacing.
  /// @throws ambidex::InputError if range is not > 0 or space is weighted, or with kOmplStates
  ///         if `edges` does not step in L2 (OMPL's distance).
  OmplRrtConnect(const planning::StateSpace& space, collision::StateValidator& states,
                 collision::DiscreteMotionValidator& edges, double range,
                 OmplEdges mode = OmplEdges::kOurs);
  ~OmplRrtConnect();
  OmplRrtConnect(const OmplRrtConnect&) = delete;
  OmplRrtConnect& operator=(const OmplRrtConnect&) = delete;

  /// Plans from `start` to any of `goals` until a path is found or `ptc` fires (checked by
  /// OMPL's termination condition). Status: kExactSolution, kInvalidStart, kInvalidGoal (every
  /// goal invalid), kCancelled or kTimeout.
  /// @throws ambidex::InputError if `goals` is empty or a state has the wrong size.
  OmplPlan Plan(planning::ConstState start, std::span<const std::vector<double>> goals,
                const planning::TerminationCondition& ptc);

  /// OMPL's reduceVertices() then shortcutPath(), in place. @pre `path` is valid.
  void Simplify(planning::Path& path);

  /// Silences OMPL's console and seeds its process-wide generator (first call only; a zero seed
  /// becomes 1, OMPL ignores 0). Returns the seed in use.
  static std::uint64_t SeedProcess(std::uint64_t seed);
  /// The seed of the process-wide generator (0 before SeedProcess()).
  static std::uint64_t ProcessSeed();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::bench
