#pragma once
/// @file
/// Makes a believed start that lies in or next to a collision plannable, the way MoveIt's
/// FixStartStateCollision adapter does. At the kitchen start ARMAR-III's arms reach forward
/// with the hands a few centimetres above the sideboard; with the encoder offsets the believed
/// arm, and with the head's offsets the perceived sideboard, move by millimetres, so the believed
/// hand ends up inside the planner's 1 cm margin or even touching the perceived sideboard although
/// nothing touches in the truth, and every plan failed with invalid_start (`ambidex demo --seed
/// 6`).
///
/// What it does for one EefTask (GraspPlanningProblem::MakeSetup's chain, checkers and start)
/// whose start fails the planner's checker:
///   - the task gets the checkers MakeSetup builds for a valid start (planner margins, only the
///     pairs the chain can change): a contact between links the chain does not move lasts the
///     whole path and says nothing about it;
///   - if the believed start still fails them (the chain's own links are in the margin or in
///     contact), a nearby start: seeded random samples within a radius that grows to max_offset
///     per joint, the first one valid for the planner's checker whose straight segment from the
///     believed start touches nothing with zero margins except the contacts the believed start
///     already has (the first segment may leave contact and margin, never make a new contact).
/// The planner's validity for the rest of the path is not weakened: every state it adds is
/// checked with the planner's margins. How deep a believed contact may be is bounded by
/// max_offset: a start whose contacts cannot be left within it stays invalid. The caller plans
/// from task.start and puts the believed start in front of the path.
#include <cstdint>
#include <string>
#include <vector>

#include "components/motion_planning/multi_eef_rrt.hpp"

namespace ambidex::planning {

class GraspPlanningProblem;

/// Settings of RepairStart.
struct StartRepairParams {
  static constexpr double kMaxOffset = 0.5;  ///< [rad]
  /// Largest change of a joint between the believed and the repaired start [rad].
  double max_offset = 0.05;
  /// Random candidates; the radius grows linearly from max_offset / samples to max_offset.
  int samples = 400;
  std::uint64_t seed = 1;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

enum class StartRepairStatus {
  kValid,        ///< the believed start is valid for the planner's checker: task unchanged
  kRepaired,     ///< task.start and/or the task's checkers were replaced
  kOutOfLimits,  ///< a chain joint is outside its limits: task unchanged
  kNotFound      ///< no valid start within max_offset: task unchanged
};
/// "valid", "repaired", "out_of_limits", "not_found".
const char* ToString(StartRepairStatus status);

struct StartRepairResult {
  StartRepairStatus status = StartRepairStatus::kValid;
  std::vector<double> believed;  ///< task.start before the call (chain-local)
  double offset = 0.0;           ///< max |task.start - believed| after the call [rad]
  /// What is wrong with the believed start, e.g. "touching: link 'hand_left' vs body
  /// 'sideboard'; inside the margin: ..." (every pair, moving or not); "" when kValid.
  std::string detail;
};

/// Repairs `task` (built by problem.MakeSetup / MakeTasks for the same problem) as described in
/// the file comment. Deterministic for a given seed.
/// @throws ambidex::InputError if params are invalid or the task does not belong to `problem`.
StartRepairResult RepairStart(const GraspPlanningProblem& problem, EefTask& task,
                              const StartRepairParams& params);

}  // namespace ambidex::planning
