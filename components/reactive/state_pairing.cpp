#include "components/reactive/state_pairing.hpp"

#include <algorithm>

#include "framework/common/check.hpp"

namespace ambidex::reactive {
namespace {
constexpr double kStampTolerance = 1e-6;  // [s]
}  // namespace

StatePairing::StatePairing(std::size_t num_dofs, std::size_t state_capacity,
                           std::size_t wrench_capacity, double max_wait_s)
    : states_(std::max<std::size_t>(state_capacity, 1)),
      wrenches_(std::max<std::size_t>(wrench_capacity, 1)),
      max_wait_s_(max_wait_s) {
  const auto n = static_cast<Eigen::Index>(num_dofs);
  for (JointSample& s : states_) {
    s.q = Eigen::VectorXd::Zero(n);
    s.qd = Eigen::VectorXd::Zero(n);
    s.qdd = Eigen::VectorXd::Zero(n);
  }
}

bool StatePairing::AddState(double stamp, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd,
                            const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  AMBIDEX_ASSERT(q.size() == states_[0].q.size());
  if (state_count_ > 0 && !(stamp > Newest().stamp + kStampTolerance)) return false;
  JointSample& s = states_[state_next_];
  s.stamp = stamp;
  s.q = q;
  s.has_velocity = qd.size() == q.size();
  s.has_acceleration = qdd.size() == q.size();
  if (s.has_velocity) s.qd = qd;
  if (s.has_acceleration) s.qdd = qdd;
  state_next_ = (state_next_ + 1) % states_.size();
  state_count_ = std::min(state_count_ + 1, states_.size());
  return true;
}

void StatePairing::Push(const WrenchSample& wrench) {
  AMBIDEX_ASSERT(wrench_count_ < wrenches_.size());
  wrenches_[(wrench_head_ + wrench_count_) % wrenches_.size()] = wrench;
  ++wrench_count_;
  newest_wrench_stamp_ = std::max(newest_wrench_stamp_, wrench.stamp);
}

void StatePairing::PopOldest() {
  popped_ = wrenches_[wrench_head_];
  wrench_head_ = (wrench_head_ + 1) % wrenches_.size();
  --wrench_count_;
}

const JointSample* StatePairing::PopStale() {
  PopOldest();
  if (state_count_ == 0) return nullptr;
  ++stale_pairings_;
  return &Newest();
}

const JointSample* StatePairing::NextPair(bool& stale) {
  if (wrench_count_ == 0 || state_count_ == 0) return nullptr;
  const double oldest = wrenches_[wrench_head_].stamp;
  stale = false;
  if (Newest().stamp >= oldest - kStampTolerance) {
    PopOldest();
    return &At(oldest);
  }
  if (newest_wrench_stamp_ - oldest >= max_wait_s_ - kStampTolerance) {
    stale = true;
    return PopStale();
  }
  return nullptr;
}

const JointSample& StatePairing::Newest() const {
  return states_[(state_next_ + states_.size() - 1) % states_.size()];
}

const JointSample& StatePairing::At(double stamp) const {
  // Newest first: the states are in stamp order around the ring.
  for (std::size_t k = 1; k <= state_count_; ++k) {
    const JointSample& s = states_[(state_next_ + states_.size() - k) % states_.size()];
    if (s.stamp <= stamp + kStampTolerance) return s;
  }
  return states_[(state_next_ + states_.size() - state_count_) % states_.size()];
}

void StatePairing::Clear() {
  state_next_ = state_count_ = 0;
  wrench_head_ = wrench_count_ = 0;
  newest_wrench_stamp_ = 0.0;
}

}  // namespace ambidex::reactive
