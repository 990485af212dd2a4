#include "framework/robotics/collision/motion_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/common/check.hpp"
#include "framework/robotics/collision/primitives.hpp"

namespace ambidex::collision {

LinkMotionBounds::LinkMotionBounds(MotionBound bound, const RobotCollisionModel& model,
                                   std::size_t dof)
    : LinkMotionBounds(std::move(bound), model, dof, {}) {
  std::fill(needed_.begin(), needed_.end(), ~std::uint64_t{0});
  std::fill(linear_.begin(), linear_.end(), 0.0);
}

LinkMotionBounds::LinkMotionBounds(
    MotionBound bound, const RobotCollisionModel& model, std::size_t dof,
    std::span<const std::pair<std::uint32_t, std::uint32_t>> self_pairs)
    : bound_(std::move(bound)), dof_(dof), num_links_(model.num_links) {
  const std::size_t nl = num_links_;
  AMBIDEX_THROW_UNLESS(bound_.per_unit.size() == dof_ * nl, InputError,
                       "motion bound: {} per-unit entries, expected {} ({} joints x {} links)",
                       bound_.per_unit.size(), dof_ * nl, dof_, nl);
  for (double r : bound_.per_unit) {
    AMBIDEX_THROW_UNLESS(r >= 0.0 && !std::isnan(r), InputError,
                         "motion bound: per-unit entries must be >= 0, got {}", r);
  }
  const bool axes = bound_.has_axes();
  AMBIDEX_THROW_UNLESS(!axes || (bound_.axes.size() == dof_ && bound_.depth.size() == nl),
                       InputError,
                       "motion bound: {} axes and {} link depths, expected {} and {} (or no axes)",
                       bound_.axes.size(), bound_.depth.size(), dof_, nl);
  for (const MotionBound::Axis& a : bound_.axes) {
    AMBIDEX_THROW_UNLESS(
        a.link < nl && std::abs(a.direction.norm() - 1.0) < 1e-9 && a.point.allFinite(), InputError,
        "motion bound: an axis on link {} (of {}) with direction norm {}", a.link, nl,
        a.direction.norm());
  }
  for (std::size_t l = 0; axes && l < nl; ++l) {
    AMBIDEX_THROW_UNLESS(bound_.depth[l] <= dof_, InputError,
                         "motion bound: link {} has depth {}, above the {} joints", l,
                         bound_.depth[l], dof_);
    for (std::size_t j = bound_.depth[l]; j < dof_; ++j) {
      AMBIDEX_THROW_UNLESS(bound_.per_unit[j * nl + l] == 0.0, InputError,
                           "motion bound: joint {} moves link {} beyond its depth {}", j, l,
                           bound_.depth[l]);
    }
  }
  stride_ = axes ? dof_ + 1 : 1;
  delta_.assign(dof_, 0.0);
  abs_delta_.assign(dof_, 0.0);
  linear_.assign(nl * stride_, 0.0);
  if (axes) quadratic_.assign(nl * stride_, 0.0);
  axis_point_.assign(dof_, Eigen::Vector3d::Zero());
  axis_direction_.assign(dof_, Eigen::Vector3d::Zero());
  // The spheres (centre, bounding radius) of the shapes of every moved link.
  sphere_first_.push_back(0);
  for (std::size_t l = 0; axes && l < nl; ++l) {
    if (bound_.depth[l] == 0) continue;
    const std::size_t before = sphere_centre_.size();
    for (const LinkShape& s : model.shapes) {
      if (s.link != l) continue;
      sphere_centre_.push_back(s.shape.pose.translation());
      sphere_radius_.push_back(s.shape.shape.BoundingRadius());
    }
    if (sphere_centre_.size() == before) continue;
    moved_links_.push_back(static_cast<std::uint32_t>(l));
    sphere_first_.push_back(sphere_centre_.size());
  }
  sphere_world_.assign(sphere_centre_.size(), Eigen::Vector3d::Zero());
  // Depth 0 always (robot-world pairs), and the common depth of each self pair (more than 63
  // joints: every depth).
  needed_.assign(moved_links_.size(), dof_ < 64 ? std::uint64_t{1} : ~std::uint64_t{0});
  for (const auto& [a, b] : self_pairs) {
    AMBIDEX_THROW_UNLESS(a < nl && b < nl, InputError,
                         "motion bound: a self pair names link {} or {}, of {}", a, b, nl);
    if (!axes) break;
    const std::uint32_t m = std::min(bound_.depth[a], bound_.depth[b]);
    for (std::size_t i = 0; i < moved_links_.size() && m < 64; ++i) {
      if (moved_links_[i] == a || moved_links_[i] == b) needed_[i] |= std::uint64_t{1} << m;
    }
  }
  // The depths not maintained give no proof; those at or below a link's depth stay 0.
  for (std::size_t i = 0; axes && i < moved_links_.size(); ++i) {
    const std::uint32_t l = moved_links_[i];
    for (std::size_t m = 0; m < bound_.depth[l]; ++m) {
      if (!(needed_[i] >> std::min<std::size_t>(m, 63) & 1))
        linear_[l * stride_ + m] = std::numeric_limits<double>::infinity();
    }
  }
  sphere_velocity_.assign(sphere_centre_.size(), Eigen::Vector3d::Zero());
}

void LinkMotionBounds::SetDirection(std::span<const double> delta) {
  AMBIDEX_ASSERT(delta.size() == dof_);
  const std::size_t nl = num_links_;
  for (std::size_t j = 0; j < dof_; ++j) {
    delta_[j] = delta[j];
    abs_delta_[j] = std::abs(delta[j]);
  }
  if (!bound_.has_axes()) {
    std::fill(linear_.begin(), linear_.end(), 0.0);
    for (std::size_t j = 0; j < dof_; ++j) {
      const double dj = abs_delta_[j];
      if (dj == 0.0) continue;
      const double* row = bound_.per_unit.data() + j * nl;
      for (std::size_t l = 0; l < nl; ++l)
        linear_[l] += dj * row[l];
    }
    return;
  }
  // B_l(m) = 1/2 sum_{m <= j, k < depth} |delta_j| |delta_k| per_unit[max(j, k), l]
  //        = 1/2 sum_{m <= i < depth} per_unit[i, l] |delta_i| (|delta_i| + 2 sum_{m <= k < i}
  //        |delta_k|).
  for (std::uint32_t l : moved_links_) {
    const std::size_t depth = bound_.depth[l];
    double* quad = quadratic_.data() + l * stride_;
    for (std::size_t m = 0; m < depth; ++m) {
      double sum = 0.0, before = 0.0;  // before = sum_{m <= k < i} |delta_k|
      for (std::size_t i = m; i < depth; ++i) {
        sum += bound_.per_unit[i * nl + l] * abs_delta_[i] * (abs_delta_[i] + 2.0 * before);
        before += abs_delta_[i];
      }
      quad[m] = 0.5 * sum;
    }
  }
}

void LinkMotionBounds::SetConfiguration(std::span<const Eigen::Isometry3d> link_poses) {
  if (!bound_.has_axes()) return;
  AMBIDEX_ASSERT(link_poses.size() == num_links_);
  // Each joint's axis in the checker's frame: a point and a unit direction, times delta_j.
  for (std::size_t j = 0; j < dof_; ++j) {
    const MotionBound::Axis& axis = bound_.axes[j];
    const Eigen::Isometry3d& frame = link_poses[axis.link];
    axis_point_[j] = TransformPoint(frame, axis.point);
    axis_direction_[j] = delta_[j] * RotateVector(frame, axis.direction);
  }
  for (std::size_t i = 0; i < moved_links_.size(); ++i) {
    const std::uint32_t l = moved_links_[i];
    const std::size_t depth = bound_.depth[l];
    const Eigen::Isometry3d& pose = link_poses[l];
    const std::size_t first = sphere_first_[i], last = sphere_first_[i + 1];
    for (std::size_t s = first; s < last; ++s) {
      sphere_world_[s] = TransformPoint(pose, sphere_centre_[s]);
      sphere_velocity_[s].setZero();
    }
    // From the tip down: the velocity (per unit of s) that joints m .. depth - 1 give each
    // sphere's centre, and the link's angular velocity; a point of the sphere moves at most
    // |v_centre| + radius |omega|.
    Eigen::Vector3d omega = Eigen::Vector3d::Zero();
    double* lin = linear_.data() + l * stride_;
    const std::uint64_t needed = needed_[i];
    for (std::size_t j = depth; j-- > 0;) {
      const Eigen::Vector3d& w = axis_direction_[j];  // delta_j u_j
      if (bound_.axes[j].prismatic) {
        for (std::size_t s = first; s < last; ++s)
          sphere_velocity_[s] += w;
      } else {
        omega += w;
        const Eigen::Vector3d& o = axis_point_[j];
        for (std::size_t s = first; s < last; ++s)
          sphere_velocity_[s] += w.cross(sphere_world_[s] - o);
      }
      if (!(needed >> std::min<std::size_t>(j, 63) & 1)) continue;
      const double spin = omega.norm();
      double v = 0.0;
      for (std::size_t s = first; s < last; ++s)
        v = std::max(v, sphere_velocity_[s].norm() + sphere_radius_[s] * spin);
      lin[j] = v;
    }
  }
}

LinkMotion LinkMotionBounds::motion() const {
  if (!bound_.has_axes()) return LinkMotion{linear_, {}, {}, 1};
  return LinkMotion{linear_, quadratic_, bound_.depth, stride_};
}

double LinkMotionBounds::Displacement(std::size_t link, std::size_t m, double tau) const {
  AMBIDEX_ASSERT(link < num_links_ && m < stride_);
  const std::size_t i = link * stride_ + m;
  return tau * linear_[i] + (quadratic_.empty() ? 0.0 : tau * tau * quadratic_[i]);
}

double LinkMotionBounds::IndependentDisplacement(std::size_t link, std::size_t m,
                                                 double tau) const {
  AMBIDEX_ASSERT(link < num_links_ && m <= dof_);
  double sum = 0.0;
  for (std::size_t j = m; j < dof_; ++j)
    sum += abs_delta_[j] * bound_.per_unit[j * num_links_ + link];
  return tau * sum;
}

}  // namespace ambidex::collision
