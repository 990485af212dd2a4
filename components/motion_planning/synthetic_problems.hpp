#pragma once
/// @file
/// Synthetic planning problems for tests and benchmarks: axis-aligned box obstacles in an
/// N-dimensional cube. They exercise the planners without a robot, which is also the proof that
/// the planners know nothing about robots. Box worlds give an exact segment test (slab method),
/// so returned paths can be verified independently of the planner's discrete edge checks.
#include <cstdint>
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

/// A state checker for a cube with box obstacles: valid = inside the bounds and outside every box.
class BoxWorld final : public StateChecker {
 public:
  /// @throws ambidex::InputError if a box has the wrong dimension or lower > upper.
  BoxWorld(StateSpace space, std::vector<AlignedBox> obstacles);

  bool IsValid(ConstState q) override;

  /// The same test without counting (const, for independent verification).
  bool IsFree(ConstState q) const;
  /// True when the closed segment a-b touches no box (exact, slab method).
  bool SegmentIsFree(ConstState a, ConstState b) const;

  const StateSpace& space() const { return space_; }
  const std::vector<AlignedBox>& obstacles() const { return obstacles_; }
  std::uint64_t num_checks() const { return num_checks_; }

 private:
  StateSpace space_;
  std::vector<AlignedBox> obstacles_;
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

/// [0, 1]^dimension with `count` random cubes of half-width `half_size` that keep clear of the
/// start (0.05, ...) and the goal (0.95, ...). Same seed, same boxes.
SyntheticProblem MakeRandomBoxes(std::size_t dimension, int count, double half_size,
                                 std::uint64_t seed);

/// [0, 1]^dimension with the goal (0.9, 0.5, ...) enclosed by a closed box shell, so no path
/// exists: planners must stop on their termination condition.
SyntheticProblem MakeEnclosedGoal(std::size_t dimension);

}  // namespace ambidex::planning
