#include "framework/collision/discrete_motion_validator.hpp"

#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::collision {

DiscreteMotionValidator::DiscreteMotionValidator(StateValidator& states,
                                                 DiscreteMotionValidatorParams params)
    : states_(states), params_(params), q_(states.dof(), 0.0) {
  AMBIDEX_THROW_UNLESS(params_.max_step > 0.0 && std::isfinite(params_.max_step), InputError,
                       "DiscreteMotionValidator: max_step must be > 0, got {}", params_.max_step);
}

std::size_t DiscreteMotionValidator::Steps(std::span<const double> q_a,
                                           std::span<const double> q_b) const {
  double length = 0.0;
  for (std::size_t i = 0; i < q_a.size(); ++i) {
    const double d = std::abs(q_b[i] - q_a[i]);
    length = params_.metric == StepMetric::kMaxAbs ? std::max(length, d) : length + d * d;
  }
  if (params_.metric == StepMetric::kL2) length = std::sqrt(length);
  // The tiny slack keeps an exact multiple of max_step from getting one extra step.
  const double steps = std::ceil(length / params_.max_step - 1e-9);
  return steps < 1.0 ? 1 : static_cast<std::size_t>(steps);
}

bool DiscreteMotionValidator::IsValid(std::span<const double> q_a, std::span<const double> q_b) {
  AMBIDEX_ASSERT(q_a.size() == q_.size() && q_b.size() == q_.size());
  ++motions_checked_;
  last_states_checked_ = 0;
  const std::size_t n = Steps(q_a, q_b);
  const double inv_n = 1.0 / static_cast<double>(n);
  return ForEachCoarseToFine(n, [&](std::size_t k) {
    ++last_states_checked_;
    if (k == n) return states_.IsValid(q_b);
    const double t = static_cast<double>(k) * inv_n;
    for (std::size_t i = 0; i < q_.size(); ++i)
      q_[i] = q_a[i] + t * (q_b[i] - q_a[i]);
    return states_.IsValid(q_);
  });
}

}  // namespace ambidex::collision
