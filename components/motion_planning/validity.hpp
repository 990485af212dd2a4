#pragma once
/// @file
/// What a planner asks about the world, and nothing more: "is this configuration valid?" and "is
/// the straight segment between two configurations valid?". These are the collision layer's
/// robot-agnostic interfaces (framework/robotics/collision/validator.hpp, header-only): the planner
/// never sees a robot, a scene or a collision library, and synthetic problems implement the same
/// interfaces directly. A checker is used by one thread at a time (it may keep scratch buffers,
/// e.g. an FK cache); parallel planners give every thread its own clone.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "components/motion_planning/state_space.hpp"
#include "framework/robotics/collision/validator.hpp"

namespace ambidex::planning {

/// Decides whether one configuration is valid (in bounds, collision-free, ...).
using StateChecker = collision::StateValidator;
/// Decides whether the straight C-space segment from `from` (assumed valid) to `to` is valid.
using MotionChecker = collision::MotionValidator;

/// How DiscreteMotionChecker measures the length of a segment.
enum class EdgeMetric {
  kMaxJointStep,  ///< Steps of at most `resolution` in every joint (rad for revolute joints).
  kL2,            ///< Steps of at most `resolution` in unweighted joint-space L2 length.
};

/// Checks a segment by sampling it at a fixed resolution with a StateChecker, coarse to fine:
/// the end state first, then the midpoint, then quarter points and so on (bisection order, the
/// same as collision::DiscreteMotionValidator), so a blocked edge usually fails after a few
/// checks. Allocation-free after construction. The collision layer's validator is the one for
/// robots; this one keeps the planning library free of collision code for synthetic problems.
class DiscreteMotionChecker final : public MotionChecker {
 public:
  /// @param checker the state checker to call; must outlive this object.
  /// @param resolution the largest step between two checked states, > 0.
  /// @throws ambidex::InputError if resolution is not > 0 or checker.dof() is 0.
  DiscreteMotionChecker(StateChecker& checker, double resolution,
                        EdgeMetric metric = EdgeMetric::kMaxJointStep);

  bool IsValid(ConstState from, ConstState to) override;

  /// The number of state checks made so far.
  std::uint64_t num_state_checks() const { return num_state_checks_; }
  /// The number of segments checked so far.
  std::uint64_t num_motion_checks() const { return num_motion_checks_; }
  double resolution() const { return resolution_; }

  /// The number of intervals a segment of this length is cut into (>= 1).
  std::size_t NumSteps(ConstState from, ConstState to) const;

 private:
  StateChecker& checker_;
  double resolution_;
  EdgeMetric metric_;
  std::vector<double> scratch_;
  std::uint64_t num_state_checks_ = 0;
  std::uint64_t num_motion_checks_ = 0;
};

}  // namespace ambidex::planning
