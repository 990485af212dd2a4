#include "components/motion_planning/state_space.hpp"

#include <algorithm>
#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::planning {

StateSpace::StateSpace(std::vector<double> lower, std::vector<double> upper,
                       std::vector<double> weights, std::vector<std::string> names)
    : lower_(std::move(lower)),
      upper_(std::move(upper)),
      weights_(std::move(weights)),
      names_(std::move(names)) {
  AMBIDEX_THROW_UNLESS(!lower_.empty(), InputError, "StateSpace: dimension must be > 0");
  AMBIDEX_THROW_UNLESS(lower_.size() == upper_.size(), InputError,
                       "StateSpace: {} lower bounds but {} upper bounds", lower_.size(),
                       upper_.size());
  AMBIDEX_THROW_UNLESS(names_.empty() || names_.size() == lower_.size(), InputError,
                       "StateSpace: {} joint names for {} joints", names_.size(), lower_.size());
  for (std::size_t i = 0; i < lower_.size(); ++i) {
    const std::string joint = names_.empty() ? std::to_string(i) : names_[i];
    AMBIDEX_THROW_UNLESS(std::isfinite(lower_[i]) && std::isfinite(upper_[i]), InputError,
                         "StateSpace: joint {} has a non-finite bound [{}, {}]", joint, lower_[i],
                         upper_[i]);
    AMBIDEX_THROW_UNLESS(lower_[i] <= upper_[i], InputError,
                         "StateSpace: joint {} has lower bound {} > upper bound {}", joint,
                         lower_[i], upper_[i]);
  }
  if (weights_.empty()) {
    weights_.assign(lower_.size(), 1.0);
  } else {
    AMBIDEX_THROW_UNLESS(weights_.size() == lower_.size(), InputError,
                         "StateSpace: {} weights for {} joints", weights_.size(), lower_.size());
    for (std::size_t i = 0; i < weights_.size(); ++i) {
      AMBIDEX_THROW_UNLESS(std::isfinite(weights_[i]) && weights_[i] > 0.0, InputError,
                           "StateSpace: weight {} of joint {} must be finite and > 0", weights_[i],
                           i);
      weighted_ = weighted_ || weights_[i] != 1.0;
    }
  }
}

StateSpace StateSpace::Cube(std::size_t dimension, double lo, double hi) {
  return StateSpace(std::vector<double>(dimension, lo), std::vector<double>(dimension, hi));
}

double StateSpace::DistanceSquared(ConstState a, ConstState b) const {
  AMBIDEX_ASSERT(a.size() == dimension() && b.size() == dimension());
  double sum = 0.0;
  const std::size_t n = lower_.size();
  if (weighted_) {
    for (std::size_t i = 0; i < n; ++i) {
      const double d = a[i] - b[i];
      sum += weights_[i] * d * d;
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double d = a[i] - b[i];
      sum += d * d;
    }
  }
  return sum;
}

double StateSpace::Distance(ConstState a, ConstState b) const {
  return std::sqrt(DistanceSquared(a, b));
}

double StateSpace::MaxJointDistance(ConstState a, ConstState b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

void StateSpace::Interpolate(ConstState a, ConstState b, double t, MutableState out) const {
  AMBIDEX_ASSERT(out.size() == dimension());
  for (std::size_t i = 0; i < lower_.size(); ++i)
    out[i] = a[i] + t * (b[i] - a[i]);
}

void StateSpace::SampleUniform(Rng& rng, MutableState out) const {
  AMBIDEX_ASSERT(out.size() == dimension());
  for (std::size_t i = 0; i < lower_.size(); ++i)
    out[i] = rng.Uniform(lower_[i], upper_[i]);
}

bool StateSpace::SatisfiesBounds(ConstState q) const {
  if (q.size() != dimension()) return false;
  for (std::size_t i = 0; i < lower_.size(); ++i) {
    // Written so that NaN fails.
    if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) return false;
  }
  return true;
}

void StateSpace::EnforceBounds(MutableState q) const {
  for (std::size_t i = 0; i < lower_.size(); ++i)
    q[i] = std::clamp(q[i], lower_[i], upper_[i]);
}

void StateSpace::CheckDimension(ConstState q, const char* what) const {
  AMBIDEX_THROW_UNLESS(q.size() == dimension(), InputError,
                       "{} has {} coordinates but the space has dimension {}", what, q.size(),
                       dimension());
  for (std::size_t i = 0; i < q.size(); ++i) {
    AMBIDEX_THROW_UNLESS(std::isfinite(q[i]), InputError, "{} coordinate {} is not finite ({})",
                         what, i, q[i]);
  }
}

}  // namespace ambidex::planning
