#pragma once
/// @file
/// Synthetic planning problems for tests and benchmarks: axis-aligned box obstacles in an
/// N-dimensional cube. They exercise the planners without a robot, which is also the proof that
/// the planners know nothing about robots. Box worlds give an exact segment test (slab method),
/// so returned paths can be verified independently of the planner's discrete edge checks.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/validity.hpp"

namespace ambidex::planning {

/// A closed axis-aligned box [lower, upper].
struct AlignedBox {
  std::vector<double> lower;
  std::vector<double> upper;
};

/// A state checker for a cube with box obstacles: valid = inside the bounds and outside every box
/// grown by `margin` in every coordinate. With margin >= r / 2, a segment whose samples at a max
/// joint step r are all valid is exactly free of the (ungrown) boxes: every point of the segment
/// is within r / 2 (per coordinate) of a sample.
class BoxWorld final : public StateChecker {
 public:
  /// @throws ambidex::InputError if a box has the wrong dimension or lower > upper.
  BoxWorld(StateSpace space, std::vector<AlignedBox> obstacles);

  /// Checks against the boxes grown by margin(); counts one state check.
  bool IsValid(ConstState q) override;
  std::size_t dof() const override { return space_.dimension(); }
  std::uint64_t state_checks() const override { return num_checks_; }
  void ResetCounters() override { num_checks_ = 0; }
  std::unique_ptr<StateChecker> Clone() const override;

  /// The exact test against the ungrown boxes, without counting (for independent verification).
  bool IsFree(ConstState q) const;

  /// Sets the safety margin IsValid() grows the boxes by. @throws InputError if margin < 0.
  void SetMargin(double margin);
  double margin() const { return margin_; }
  /// True when the closed segment a-b touches no box (exact, slab method).
  bool SegmentIsFree(ConstState a, ConstState b) const;

  const StateSpace& space() const { return space_; }
  const std::vector<AlignedBox>& obstacles() const { return obstacles_; }

 private:
  StateSpace space_;
  std::vector<AlignedBox> obstacles_;
  double margin_ = 0.0;
  std::uint64_t num_checks_ = 0;
};

/// A start, a goal and the world they live in.
struct SyntheticProblem {
  std::string name;
  BoxWorld world;
  std::vector<double> start;
  std::vector<double> goal;
};

/// [0, 1]^dimension cut by a wall 0.45 <= x0 <= 0.55 with one slot |x1 - 0.5| < gap / 2;
/// start and goal lie on either side of the wall, away from the slot (x1 = 0.9).
/// @pre dimension >= 2, 0 < gap < 1.
SyntheticProblem MakeNarrowPassage(std::size_t dimension, double gap);

/// [0, 1]^dimension with a central cube [0.4, 0.6]^dimension (so the straight line is blocked)
/// and `count` random cubes of half-width `half_size` that keep clear of the start (0.05, ...)
/// and the goal (0.95, ...). Same seed, same boxes.
SyntheticProblem MakeRandomBoxes(std::size_t dimension, int count, double half_size,
                                 std::uint64_t seed);

/// [0, 1]^dimension with the goal (0.9, 0.5, ...) enclosed by a closed box shell, so no path
/// exists: planners must stop on their termination condition.
SyntheticProblem MakeEnclosedGoal(std::size_t dimension);

}  // namespace ambidex::planning
