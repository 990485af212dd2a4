#include "framework/robotics/collision/discrete_motion_validator.hpp"

#include <algorithm>
#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::collision {

DiscreteMotionValidator::DiscreteMotionValidator(StateValidator& states,
                                                 DiscreteMotionValidatorParams params)
    : states_(states), params_(params), d_(states.dof(), 0.0), q_(states.dof(), 0.0) {
  AMBIDEX_THROW_UNLESS(params_.max_step > 0.0 && std::isfinite(params_.max_step), InputError,
                       "DiscreteMotionValidator: max_step must be > 0, got {}", params_.max_step);
  AMBIDEX_THROW_UNLESS(params_.refine_levels >= 0 && params_.refine_levels <= 8, InputError,
                       "DiscreteMotionValidator: refine_levels must be in [0, 8], got {}",
                       params_.refine_levels);
  if (params_.use_clearance) clearance_ = dynamic_cast<ClearanceValidator*>(&states_);
  if (params_.use_segments && clearance_ == nullptr)
    segments_ = dynamic_cast<SegmentValidator*>(&states_);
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
  if (clearance_ != nullptr) return IsValidWithClearance(q_a, q_b);
  const std::size_t n = Steps(q_a, q_b) << params_.refine_levels;
  if (segments_ != nullptr) return segments_->SegmentValid(q_a, q_b, n, last_states_checked_);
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

bool DiscreteMotionValidator::IsValidWithClearance(std::span<const double> q_a,
                                                   std::span<const double> q_b) {
  // Lattice t_k = k / n, k = 0..n; state k is proven free when |t_k - t_m| <= tau_m for a
  // checked state m. Gaps of unproven lattice indices [lo, hi] are filled depth first from a
  // fixed stack: each pop checks the midpoint and pushes at most two gaps of at most half the
  // size, so log2(n) + 2 entries suffice.
  const std::size_t n = Steps(q_a, q_b) << params_.refine_levels;
  const double nd = static_cast<double>(n);
  const double inv_n = 1.0 / nd;
  const std::size_t dim = q_.size();
  for (std::size_t i = 0; i < dim; ++i)
    d_[i] = q_b[i] - q_a[i];
  // Lattice steps proven free on each side of a state with free radius tau (tau in t units).
  auto reach = [&](double tau) -> std::size_t {
    const double k = std::floor(tau * nd);
    return k >= nd ? n : static_cast<std::size_t>(k);
  };
  ++last_states_checked_;
  const double tau_b = clearance_->FreeRadius(q_b, d_, 1.0);
  if (tau_b < 0.0) return false;
  if (n <= 1) return true;
  std::size_t hi = n - 1 - std::min(n - 1, reach(tau_b));
  if (hi == 0) return true;
  // q_a is valid by contract; its clearance proves the start of the edge.
  ++last_states_checked_;
  const double tau_a = clearance_->FreeRadius(q_a, d_, 1.0);
  const std::size_t lo = 1 + (tau_a > 0.0 ? reach(tau_a) : 0);
  if (lo > hi) return true;
  struct Gap {
    std::size_t lo, hi;
  };
  Gap stack[2 * 64 + 4];
  std::size_t top = 0;
  stack[top++] = {lo, hi};
  while (top > 0) {
    const Gap g = stack[--top];
    const std::size_t m = g.lo + (g.hi - g.lo) / 2;
    const double t = static_cast<double>(m) * inv_n;
    for (std::size_t i = 0; i < dim; ++i)
      q_[i] = q_a[i] + t * (q_b[i] - q_a[i]);
    const double cap = static_cast<double>(std::max(m - g.lo, g.hi - m) + 1) * inv_n;
    ++last_states_checked_;
    const double tau = clearance_->FreeRadius(q_, d_, cap);
    if (tau < 0.0) return false;
    const std::size_t w = reach(tau);
    if (m + w < g.hi) stack[top++] = {m + w + 1, g.hi};
    if (m > g.lo + w) stack[top++] = {g.lo, m - w - 1};
  }
  return true;
}

}  // namespace ambidex::collision
