#include "framework/robotics/collision/robot_state_validator.hpp"

#include <algorithm>
#include <cmath>

#include "framework/robotics/collision/discrete_motion_validator.hpp"

#include "framework/common/check.hpp"

namespace ambidex::collision {

RobotStateValidator::RobotStateValidator(std::size_t dof, ForwardKinematics fk,
                                         CollisionChecker checker, RobotStateValidatorParams params)
    : dof_(dof), fk_(std::move(fk)), checker_(std::move(checker)), params_(std::move(params)) {
  AMBIDEX_THROW_UNLESS(static_cast<bool>(fk_), InputError,
                       "RobotStateValidator: no forward kinematics given");
  const bool limits = !params_.lower.empty() || !params_.upper.empty();
  AMBIDEX_THROW_UNLESS(
      !limits || (params_.lower.size() == dof_ && params_.upper.size() == dof_), InputError,
      "RobotStateValidator: joint limits have sizes {} and {}, expected {} (or none)",
      params_.lower.size(), params_.upper.size(), dof_);
  for (std::size_t i = 0; i < params_.lower.size(); ++i) {
    AMBIDEX_THROW_UNLESS(params_.lower[i] <= params_.upper[i], InputError,
                         "RobotStateValidator: joint {} has lower limit {} above upper limit {}", i,
                         params_.lower[i], params_.upper[i]);
  }
  AMBIDEX_THROW_UNLESS(
      params_.segment_coarse <= 8 && params_.clearance_coarse <= 8 && params_.segment_block >= 1 &&
          params_.segment_block <= 64,
      InputError,
      "RobotStateValidator: segment_coarse and clearance_coarse must be in [0, 8] and "
      "segment_block in [1, 64], got {}, {} and {}",
      params_.segment_coarse, params_.clearance_coarse, params_.segment_block);
  link_poses_.assign(checker_.model().num_links, Eigen::Isometry3d::Identity());
  block_poses_.assign(params_.segment_block * link_poses_.size(), Eigen::Isometry3d::Identity());
  q_.assign(dof_, 0.0);
  if (!params_.motion_bound.empty()) {
    motion_.emplace(params_.motion_bound, checker_.model(), dof_, checker_.self_pairs());
    delta_.assign(dof_, 0.0);
  }
}

bool RobotStateValidator::IsValid(std::span<const double> q) {
  AMBIDEX_ASSERT(q.size() == dof_);
  ++state_checks_;
  for (std::size_t i = 0; i < params_.lower.size(); ++i) {
    if (!(q[i] >= params_.lower[i] && q[i] <= params_.upper[i])) return false;
  }
  fk_(q, link_poses_);
  return !checker_.InCollision(link_poses_);
}

bool RobotStateValidator::SegmentValid(std::span<const double> q_a, std::span<const double> q_b,
                                       std::size_t n, std::size_t& checked) {
  AMBIDEX_ASSERT(q_a.size() == dof_ && q_b.size() == dof_ && n >= 1);
  if (!params_.motion_bound.empty() && n >= 4)
    return SegmentValidWithClearance(q_a, q_b, n, checked);
  return SegmentValidBatched(q_a, q_b, n, checked, false);
}

bool RobotStateValidator::SegmentValidBatched(std::span<const double> q_a,
                                              std::span<const double> q_b, std::size_t n,
                                              std::size_t& checked, bool end_checked) {
  const double inv_n = 1.0 / static_cast<double>(n);
  const auto interpolate = [&](std::size_t k) {
    const double t = static_cast<double>(k) * inv_n;
    for (std::size_t i = 0; i < dof_; ++i)
      q_[i] = q_a[i] + t * (q_b[i] - q_a[i]);
  };
  // q_b and the coarsest bisection points, one by one (q_b always: it also makes link_poses_
  // valid for the block copies below).
  std::size_t coarse[8];
  const std::size_t num_coarse = std::min(n, std::max<std::size_t>(params_.segment_coarse, 1));
  std::size_t taken = 0;
  bool valid = true;
  ForEachCoarseToFine(n, [&](std::size_t k) {
    if (taken == num_coarse) return false;
    coarse[taken++] = k;
    if (k == n && end_checked) return true;  // the caller checked q_b (link_poses_ are valid)
    ++checked;
    if (k == n) {
      valid = IsValid(q_b);
    } else {
      interpolate(k);
      valid = IsValid(q_);
    }
    return valid;
  });
  if (!valid) return false;
  if (num_coarse == n) return true;
  for (std::size_t i = 1; i < num_coarse; ++i) {  // insertion sort (at most 8 entries)
    for (std::size_t j = i; j > 0 && coarse[j - 1] > coarse[j]; --j)
      std::swap(coarse[j - 1], coarse[j]);
  }
  // The other states in ascending runs of consecutive states.
  const std::size_t nl = link_poses_.size();
  if (block_version_ != checker_.moving_links_version()) {
    for (std::size_t s = 0; s < params_.segment_block; ++s)
      std::copy(link_poses_.begin(), link_poses_.end(), block_poses_.begin() + s * nl);
    block_version_ = checker_.moving_links_version();
  }
  const std::span<const std::uint32_t> links = checker_.checked_links();
  std::size_t next_coarse = 0;
  std::size_t count = 0;
  const auto flush = [&]() {
    const std::size_t hit = checker_.FirstCollidingState(block_poses_, count);
    const bool free = hit == count;
    const std::size_t examined = free ? count : hit + 1;
    state_checks_ += examined;
    checked += examined;
    count = 0;
    return free;
  };
  for (std::size_t k = 1; k < n; ++k) {
    if (next_coarse < num_coarse && coarse[next_coarse] == k) {
      ++next_coarse;
      continue;
    }
    interpolate(k);
    bool in_limits = true;
    for (std::size_t i = 0; i < params_.lower.size(); ++i)
      in_limits = in_limits && q_[i] >= params_.lower[i] && q_[i] <= params_.upper[i];
    if (!in_limits) {  // the states before it in the run are not needed: the edge is invalid
      ++state_checks_;
      ++checked;
      return false;
    }
    fk_(q_, link_poses_);
    Eigen::Isometry3d* slot = block_poses_.data() + count * nl;
    for (std::uint32_t l : links)
      slot[l] = link_poses_[l];
    if (++count == params_.segment_block && !flush()) return false;
  }
  return count == 0 || flush();
}

bool RobotStateValidator::SegmentValidWithClearance(std::span<const double> q_a,
                                                    std::span<const double> q_b, std::size_t n,
                                                    std::size_t& checked) {
  const double inv_n = 1.0 / static_cast<double>(n);
  const double nd = static_cast<double>(n);
  const auto interpolate = [&](std::size_t k) {
    if (k == n) {
      std::copy(q_b.begin(), q_b.end(), q_.begin());
      return;
    }
    const double t = static_cast<double>(k) * inv_n;
    for (std::size_t i = 0; i < dof_; ++i)
      q_[i] = q_a[i] + t * (q_b[i] - q_a[i]);
  };
  const auto in_limits = [&]() {
    for (std::size_t i = 0; i < params_.lower.size(); ++i) {
      if (!(q_[i] >= params_.lower[i] && q_[i] <= params_.upper[i])) return false;
    }
    return true;
  };
  // Joint limits of every state first: the interpolated values are monotone in k (rounding
  // keeps the order), so states 1, n - 1 and n (= q_b) hold each joint's extremes.
  if (!params_.lower.empty()) {
    for (std::size_t k : {n, std::size_t{1}, n - 1}) {
      interpolate(k);
      if (!in_limits()) {
        ++state_checks_;
        ++checked;
        return false;
      }
    }
  }
  // How far each link can move per unit of t (t from 0 to 1 over the whole segment).
  const std::size_t nl = link_poses_.size();
  for (std::size_t j = 0; j < dof_; ++j)
    delta_[j] = q_b[j] - q_a[j];
  motion_->SetDirection(delta_);
  // One state: negative if invalid, else its clearance tau (t units; 0 when none is proven).
  // With `lattice`, tau is a whole number of steps (FreeTime's step), which lets FreeTime skip
  // pairs that cannot lower it; without, 0 means that some pair had no distance bound at all.
  const auto check = [&](std::size_t k, double cap, bool lattice) -> double {
    ++state_checks_;
    ++checked;
    interpolate(k);
    fk_(q_, link_poses_);
    motion_->SetConfiguration(link_poses_);
    return checker_.FreeTime(link_poses_, motion_->motion(), cap, lattice ? inv_n : 0.0);
  };
  // Lattice steps proven free on each side of a state with clearance tau. A lattice tau is
  // k * inv_n (the caps are too), so rounding recovers k exactly; any other tau is rounded down.
  const auto reach = [&](double tau, bool lattice) -> std::size_t {
    if (!(tau > 0.0)) return 0;
    const double k = lattice ? std::round(tau * nd) : std::floor(tau * nd);
    return k >= nd ? n : static_cast<std::size_t>(k);
  };
  // q_b and the coarsest bisection points first, as the plain path does (a blocked edge fails
  // after a handful of checks), each with its clearance.
  struct Proven {
    std::size_t k, w;
  };
  Proven coarse[9];
  std::size_t num_coarse = 0;
  const std::size_t want = std::min(n, std::max<std::size_t>(params_.clearance_coarse, 1));
  bool valid = true;
  std::size_t visited = 0;
  ForEachCoarseToFine(n, [&](std::size_t k) {
    if (visited++ == want) return false;
    // Skip a point an earlier one already proves.
    for (std::size_t c = 0; c < num_coarse; ++c) {
      const Proven& p = coarse[c];
      if (k + p.w >= p.k && k <= p.k + p.w) return true;
    }
    // q_b without the lattice: its tau == 0 (no bound at all) picks the batched path below.
    const bool lattice = k != n;
    const double tau = check(k, 1.0, lattice);
    valid = tau >= 0.0;
    coarse[num_coarse++] = {k, reach(tau, lattice)};
    return valid && !(k == n && tau == 0.0);  // an end without clearance: see below
  });
  if (!valid) return false;
  // q_b next to an obstacle (a shortcut or connection toward the goal): most states near it
  // need their own check, and the batched runs are cheaper than clearance checks there.
  if (num_coarse == 1 && coarse[0].w == 0) return SegmentValidBatched(q_a, q_b, n, checked, true);
  // q_a's clearance (it need not be valid: its FreeTime is then negative and proves nothing).
  ++checked;
  ++state_checks_;
  std::copy(q_a.begin(), q_a.end(), q_.begin());
  fk_(q_, link_poses_);
  motion_->SetConfiguration(link_poses_);
  coarse[num_coarse++] = {
      0, reach(checker_.FreeTime(link_poses_, motion_->motion(), 1.0, inv_n), true)};
  for (std::size_t i = 1; i < num_coarse; ++i) {  // insertion sort by k (at most 9 entries)
    for (std::size_t j = i; j > 0 && coarse[j - 1].k > coarse[j].k; --j)
      std::swap(coarse[j - 1], coarse[j]);
  }

  if (block_version_ != checker_.moving_links_version()) {
    for (std::size_t s = 0; s < params_.segment_block; ++s)
      std::copy(link_poses_.begin(), link_poses_.end(), block_poses_.begin() + s * nl);
    block_version_ = checker_.moving_links_version();
  }
  const std::span<const std::uint32_t> links = checker_.checked_links();
  // A gap [lo, hi] of unproven states; `tight` when a state next to it had no clearance (an
  // obstacle is close: bisecting would prove little, so a short gap is checked as one run).
  struct Gap {
    std::size_t lo, hi;
    bool tight;
  };
  // The gaps between the proven intervals of the coarse points (at most 9), then each pop pushes
  // at most two gaps of at most half its size: 9 + 2 log2(n) + 2 entries suffice.
  Gap stack[9 + 2 * 64 + 4];
  std::size_t top = 0;
  for (std::size_t c = num_coarse; c-- > 1;) {  // highest gap first: the lowest is popped first
    const Proven& below = coarse[c - 1];
    const Proven& above = coarse[c];
    const std::size_t lo = below.k + below.w + 1;
    if (above.k < lo + above.w + 1) continue;  // above.k - above.w - 1 < lo: nothing unproven
    stack[top++] = {lo, above.k - above.w - 1, below.w == 0 || above.w == 0};
  }
  while (top > 0) {
    const Gap g = stack[--top];
    const std::size_t size = g.hi - g.lo + 1;
    if (g.tight && size <= params_.segment_block) {
      for (std::size_t k = g.lo; k <= g.hi; ++k) {
        interpolate(k);
        fk_(q_, link_poses_);
        Eigen::Isometry3d* slot = block_poses_.data() + (k - g.lo) * nl;
        for (std::uint32_t l : links)
          slot[l] = link_poses_[l];
      }
      const std::size_t hit = checker_.FirstCollidingState(block_poses_, size);
      const std::size_t examined = hit == size ? size : hit + 1;
      state_checks_ += examined;
      checked += examined;
      if (hit != size) return false;
      continue;
    }
    const std::size_t m = g.lo + (g.hi - g.lo) / 2;
    const double cap = static_cast<double>(std::max(m - g.lo, g.hi - m) + 1) * inv_n;
    const double tau = check(m, cap, true);
    if (tau < 0.0) return false;
    const std::size_t w = reach(tau, true);
    if (m + w < g.hi) stack[top++] = {m + w + 1, g.hi, w == 0};
    if (m > g.lo + w) stack[top++] = {g.lo, m - w - 1, w == 0};
  }
  return true;
}

void RobotStateValidator::ResetCounters() {
  state_checks_ = 0;
  checker_.ResetCounters();
}

std::unique_ptr<StateValidator> RobotStateValidator::Clone() const {
  return std::make_unique<RobotStateValidator>(*this);
}

std::unique_ptr<RobotStateValidator> RobotStateValidator::CloneWith(ForwardKinematics fk) const {
  auto copy = std::make_unique<RobotStateValidator>(*this);
  AMBIDEX_THROW_UNLESS(static_cast<bool>(fk), InputError,
                       "RobotStateValidator::CloneWith: no forward kinematics");
  copy->fk_ = std::move(fk);
  return copy;
}

}  // namespace ambidex::collision
