#include "components/motion_planning/validity.hpp"

#include <cmath>

#include "framework/common/check.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"  // ForEachCoarseToFine (header only)

namespace ambidex::planning {

DiscreteMotionChecker::DiscreteMotionChecker(StateChecker& checker, double resolution,
                                             EdgeMetric metric)
    : checker_(checker), resolution_(resolution), metric_(metric), scratch_(checker.dof()) {
  AMBIDEX_THROW_UNLESS(std::isfinite(resolution) && resolution > 0.0, InputError,
                       "DiscreteMotionChecker: resolution must be > 0, got {}", resolution);
  AMBIDEX_THROW_UNLESS(!scratch_.empty(), InputError,
                       "DiscreteMotionChecker: the state checker has dof() == 0");
}

std::size_t DiscreteMotionChecker::NumSteps(ConstState from, ConstState to) const {
  double length = 0.0;
  if (metric_ == EdgeMetric::kMaxJointStep) {
    length = StateSpace::MaxJointDistance(from, to);
  } else {
    for (std::size_t i = 0; i < from.size(); ++i)
      length += (to[i] - from[i]) * (to[i] - from[i]);
    length = std::sqrt(length);
  }
  const double steps = std::ceil(length / resolution_);
  return steps < 1.0 ? 1 : static_cast<std::size_t>(steps);
}

bool DiscreteMotionChecker::IsValid(ConstState from, ConstState to) {
  AMBIDEX_ASSERT(from.size() == scratch_.size() && to.size() == scratch_.size());
  ++num_motion_checks_;
  ++num_state_checks_;
  if (!checker_.IsValid(to)) return false;
  const std::size_t n = NumSteps(from, to);
  if (n <= 1) return true;
  // Interior points k = 1 .. n-1 in bisection order (the same order as the collision layer's
  // DiscreteMotionValidator): midpoint, then quarter points, ...
  const std::size_t dim = scratch_.size();
  const double inv_n = 1.0 / static_cast<double>(n);
  return collision::ForEachCoarseToFine(n, [&](std::size_t k) {
    if (k == n) return true;  // the end, checked above
    const double t = static_cast<double>(k) * inv_n;
    for (std::size_t i = 0; i < dim; ++i)
      scratch_[i] = from[i] + t * (to[i] - from[i]);
    ++num_state_checks_;
    return checker_.IsValid(scratch_);
  });
}

}  // namespace ambidex::planning
