#include "components/execution/trajectory_follower.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framework/common/check.hpp"

namespace ambidex::execution {

void TrajectoryFollowerParams::Validate(int num_joints) const {
  AMBIDEX_THROW_UNLESS(
      cspace_velocity_limits.size() == 0 || cspace_velocity_limits.size() == num_joints, InputError,
      "TrajectoryFollowerParams.cspace_velocity_limits: {} entries for {} joints "
      "(give one per joint or none to use the joint limits)",
      cspace_velocity_limits.size(), num_joints);
  for (Eigen::Index i = 0; i < cspace_velocity_limits.size(); ++i) {
    const double v = cspace_velocity_limits[i];
    AMBIDEX_THROW_UNLESS(std::isfinite(v) && v > 0.0, InputError,
                         "TrajectoryFollowerParams.cspace_velocity_limits[{}] = {}: must be finite "
                         "and > 0",
                         i, v);
  }
  AMBIDEX_THROW_UNLESS(std::isfinite(workspace_velocity_limit), InputError,
                       "TrajectoryFollowerParams.workspace_velocity_limit = {}: must be finite "
                       "(<= 0 disables it)",
                       workspace_velocity_limit);
  AMBIDEX_THROW_UNLESS(horizon_segments >= 1, InputError,
                       "TrajectoryFollowerParams.horizon_segments = {}: must be >= 1",
                       horizon_segments);
  AMBIDEX_THROW_UNLESS(std::isfinite(goal_tolerance) && goal_tolerance > 0.0, InputError,
                       "TrajectoryFollowerParams.goal_tolerance = {}: must be finite and > 0",
                       goal_tolerance);
  AMBIDEX_THROW_UNLESS(std::isfinite(position_gain) && position_gain > 0.0 && position_gain <= 1.0,
                       InputError, "TrajectoryFollowerParams.position_gain = {}: must be in (0, 1]",
                       position_gain);
  AMBIDEX_THROW_UNLESS(std::isfinite(max_dt) && max_dt > 0.0, InputError,
                       "TrajectoryFollowerParams.max_dt = {}: must be finite and > 0", max_dt);
  AMBIDEX_THROW_UNLESS(std::isfinite(stall_time_s), InputError,
                       "TrajectoryFollowerParams.stall_time_s = {}: must be finite (<= 0 "
                       "disables)",
                       stall_time_s);
  AMBIDEX_THROW_UNLESS(std::isfinite(stall_motion) && stall_motion > 0.0, InputError,
                       "TrajectoryFollowerParams.stall_motion = {}: must be finite and > 0",
                       stall_motion);
  AMBIDEX_THROW_UNLESS(std::isfinite(max_blocked_error) && max_blocked_error > 0.0, InputError,
                       "TrajectoryFollowerParams.max_blocked_error = {}: must be finite and > 0",
                       max_blocked_error);
  AMBIDEX_THROW_UNLESS(std::isfinite(progress_timeout_s), InputError,
                       "TrajectoryFollowerParams.progress_timeout_s = {}: must be finite (<= 0 "
                       "disables)",
                       progress_timeout_s);
}

const char* ToString(FollowerStatus status) {
  switch (status) {
    case FollowerStatus::kNoPath:
      return "no_path";
    case FollowerStatus::kFollowing:
      return "following";
    case FollowerStatus::kDone:
      return "done";
    case FollowerStatus::kStalled:
      return "stalled";
    case FollowerStatus::kInvalidState:
      return "invalid_state";
  }
  return "unknown";
}

TrajectoryFollower::TrajectoryFollower(const model::Chain& chain, TrajectoryFollowerParams params)
    : chain_(&chain),
      params_(std::move(params)),
      lower_(chain.lower_limits()),
      upper_(chain.upper_limits()),
      vmax_(chain.velocity_limits()),
      names_(chain.joint_names()) {
  Init();
}

TrajectoryFollower::TrajectoryFollower(Eigen::VectorXd lower, Eigen::VectorXd upper,
                                       Eigen::VectorXd velocity_limits,
                                       TrajectoryFollowerParams params)
    : params_(std::move(params)),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      vmax_(std::move(velocity_limits)) {
  AMBIDEX_THROW_UNLESS(
      upper_.size() == lower_.size() && vmax_.size() == lower_.size(), InputError,
      "TrajectoryFollower: {} lower, {} upper and {} velocity limits differ in size", lower_.size(),
      upper_.size(), vmax_.size());
  AMBIDEX_THROW_UNLESS(params_.workspace_velocity_limit <= 0.0, InputError,
                       "TrajectoryFollowerParams.workspace_velocity_limit = {}: needs a chain; "
                       "set it <= 0 for a follower without kinematics",
                       params_.workspace_velocity_limit);
  for (Eigen::Index i = 0; i < lower_.size(); ++i)
    names_.push_back(fmt::format("{}", i));
  Init();
}

void TrajectoryFollower::Init() {
  const int n = num_joints();
  AMBIDEX_THROW_UNLESS(n > 0, InputError, "TrajectoryFollower: no joints");
  params_.Validate(n);
  for (int i = 0; i < n; ++i) {
    AMBIDEX_THROW_UNLESS(!(lower_[i] > upper_[i]), InputError,
                         "TrajectoryFollower: joint {}: lower limit {} > upper limit {}", names_[i],
                         lower_[i], upper_[i]);
    AMBIDEX_THROW_UNLESS(std::isfinite(vmax_[i]) && vmax_[i] > 0.0, InputError,
                         "TrajectoryFollower: joint {}: velocity limit {} must be finite and > 0",
                         names_[i], vmax_[i]);
    if (params_.cspace_velocity_limits.size() == n)
      vmax_[i] = std::min(vmax_[i], params_.cspace_velocity_limits[i]);
  }
  goal_ = Eigen::VectorXd::Zero(n);
  projection_ = Eigen::VectorXd::Zero(n);
  start_ = Eigen::VectorXd::Zero(n);
  scratch_ = Eigen::VectorXd::Zero(n);
  tmp_ = Eigen::VectorXd::Zero(n);
  jacobian_ = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n);
  anchor_ = Eigen::VectorXd::Zero(n);
  stuck_time_ = Eigen::VectorXd::Zero(n);
  stuck_dir_.assign(static_cast<size_t>(n), 0);
  blocked_dir_.assign(static_cast<size_t>(n), 0);
}

void TrajectoryFollower::SetPath(const std::vector<Eigen::VectorXd>& waypoints) {
  const int n = num_joints();
  AMBIDEX_THROW_UNLESS(!waypoints.empty(), InputError, "TrajectoryFollower: the path is empty");
  constexpr double kLimitTolerance = 1e-9;
  for (size_t w = 0; w < waypoints.size(); ++w) {
    const Eigen::VectorXd& p = waypoints[w];
    AMBIDEX_THROW_UNLESS(p.size() == n, InputError,
                         "TrajectoryFollower: waypoint {} has {} entries, expected {}", w, p.size(),
                         n);
    for (int i = 0; i < n; ++i) {
      AMBIDEX_THROW_UNLESS(std::isfinite(p[i]), InputError,
                           "TrajectoryFollower: waypoint {}, joint {}: value {} is not finite", w,
                           names_[i], p[i]);
      AMBIDEX_THROW_UNLESS(
          p[i] >= lower_[i] - kLimitTolerance && p[i] <= upper_[i] + kLimitTolerance, InputError,
          "TrajectoryFollower: waypoint {}, joint {}: {} is outside the joint limits [{}, {}]", w,
          names_[i], p[i], lower_[i], upper_[i]);
    }
  }
  waypoints_ = waypoints;
  if (waypoints_.size() == 1) waypoints_.push_back(waypoints_.front());
  const size_t segments = waypoints_.size() - 1;
  directions_.assign(segments, Eigen::VectorXd::Zero(n));
  cumulative_.assign(waypoints_.size(), 0.0);
  for (size_t s = 0; s < segments; ++s) {
    const Eigen::VectorXd d = waypoints_[s + 1] - waypoints_[s];
    const double length = d.norm();
    if (length > 0.0) directions_[s] = d / length;
    cumulative_[s + 1] = cumulative_[s] + length;
  }
  goal_ = waypoints_.front();
  goal_segment_ = 0;
  goal_s_ = 0.0;
  projection_ = waypoints_.front();
  projection_segment_ = 0;
  projection_s_ = 0.0;
  max_projection_s_ = 0.0;
  deviation_ = 0.0;
  done_ = false;
  stuck_time_.setZero();
  std::fill(stuck_dir_.begin(), stuck_dir_.end(), 0);
  std::fill(blocked_dir_.begin(), blocked_dir_.end(), 0);
  blocked_count_ = 0;
  no_progress_time_ = 0.0;
  stalled_joint_ = -1;
  stalled_error_ = 0.0;
}

void TrajectoryFollower::Clear() {
  waypoints_.clear();
  directions_.clear();
  cumulative_.clear();
  done_ = false;
}

double TrajectoryFollower::progress() const {
  if (!has_path()) return 0.0;
  const double length = path_length();
  if (length <= 0.0) return done_ ? 1.0 : 0.0;
  return std::clamp(max_projection_s_ / length, 0.0, 1.0);
}

void TrajectoryFollower::PointAt(int seg, double s, Eigen::Ref<Eigen::VectorXd> out) const {
  out.noalias() = waypoints_[seg] + (s - cumulative_[seg]) * directions_[seg];
}

void TrajectoryFollower::Project(const Eigen::Ref<const Eigen::VectorXd>& c, int first_segment) {
  const int last = std::min(num_segments(), first_segment + params_.horizon_segments);
  double best = std::numeric_limits<double>::infinity();
  int best_seg = first_segment;
  double best_along = 0.0;
  for (int seg = first_segment; seg < last; ++seg) {
    // Equation 1 with r scaled by the segment length: along = r * |p1p2|.
    tmp_.noalias() = c - waypoints_[seg];
    const double length = cumulative_[seg + 1] - cumulative_[seg];
    const double dot = tmp_.dot(directions_[seg]);
    const double along = std::clamp(dot, 0.0, length);  // equation 2
    const double dist2 = tmp_.squaredNorm() - 2.0 * along * dot + along * along;
    if (dist2 < best) {
      best = dist2;
      best_seg = seg;
      best_along = along;
    }
  }
  projection_segment_ = best_seg;
  projection_s_ = cumulative_[best_seg] + best_along;
  PointAt(best_seg, projection_s_, projection_);
  deviation_ = std::sqrt(std::max(best, 0.0));
}

void TrajectoryFollower::Advance(int seg, double s, double dt, bool use_workspace) {
  const int n = num_joints();
  const double radius = params_.workspace_velocity_limit * dt;
  PointAt(seg, s, start_);
  const auto linear = jacobian_.topRows<3>();
  for (;;) {
    const double remaining = cumulative_[seg + 1] - s;
    const Eigen::VectorXd& d = directions_[seg];
    PointAt(seg, s, scratch_);
    tmp_.noalias() = scratch_ - start_;  // offset already used up
    double t = remaining;
    // C-space: |offset_i + t d_i| <= v_c,i dt for every joint.
    for (int i = 0; i < n; ++i) {
      const double limit = vmax_[i] * dt;
      if (d[i] > 0.0) t = std::min(t, (limit - tmp_[i]) / d[i]);
      if (d[i] < 0.0) t = std::min(t, (-limit - tmp_[i]) / d[i]);
    }
    // Workspace: |J (offset + t d)| <= v_w dt, J linearised at the measured configuration.
    if (use_workspace) {
      const Eigen::Vector3d w = linear * tmp_;
      const Eigen::Vector3d u = linear * d;
      const double uu = u.squaredNorm();
      if (uu > 1e-18) {
        const double wu = w.dot(u);
        const double disc = wu * wu - uu * (w.squaredNorm() - radius * radius);
        t = std::min(t, (-wu + std::sqrt(std::max(disc, 0.0))) / uu);
      }
    }
    t = std::max(t, 0.0);
    if (t < remaining - 1e-12 || seg == num_segments() - 1) {
      goal_segment_ = seg;
      goal_s_ = s + std::min(t, remaining);
      PointAt(seg, goal_s_, goal_);
      return;
    }
    ++seg;
    s = cumulative_[seg];
  }
}

bool TrajectoryFollower::UpdateBlocked(const Eigen::Ref<const Eigen::VectorXd>& q, double dt,
                                       bool goal_at_end, bool passed) {
  const int n = num_joints();
  blocked_count_ = 0;
  for (int i = 0; i < n; ++i) {
    const double r = tmp_[i];  // goal_ - q
    const int dir = r > 0.0 ? 1 : -1;
    if (blocked_dir_[i] != 0) {
      if (r * blocked_dir_[i] <= params_.goal_tolerance) {
        blocked_dir_[i] = 0;  // the goal came back within reach: follow it again
        stuck_dir_[i] = 0;
      } else {
        ++blocked_count_;
        if (std::abs(r) > params_.max_blocked_error) {
          stalled_joint_ = i;
          stalled_error_ = std::abs(r);
          return false;
        }
        continue;
      }
    }
    const double reach = goal_at_end ? params_.goal_tolerance : vmax_[i] * dt * (1.0 + 1e-9);
    if (params_.stall_time_s <= 0.0 || passed || std::abs(r) <= reach) {
      stuck_dir_[i] = 0;
      continue;
    }
    if (stuck_dir_[i] != dir || dir * (q[i] - anchor_[i]) > params_.stall_motion) {
      stuck_dir_[i] = dir;  // pushing toward the goal, and moving (or just started): re-anchor
      anchor_[i] = q[i];
      stuck_time_[i] = 0.0;
      continue;
    }
    stuck_time_[i] += dt;
    if (stuck_time_[i] >= params_.stall_time_s) {
      blocked_dir_[i] = dir;
      stuck_dir_[i] = 0;
      ++blocked_count_;
    }
  }
  return true;
}

void TrajectoryFollower::RecordWorstJoint(const Eigen::Ref<const Eigen::VectorXd>& q) {
  stalled_joint_ = 0;
  stalled_error_ = -1.0;
  for (int i = 0; i < num_joints(); ++i) {
    const double e = std::abs(goal_[i] - q[i]);
    if (e > stalled_error_) {
      stalled_error_ = e;
      stalled_joint_ = i;
    }
  }
}

FollowerStatus TrajectoryFollower::Update(const Eigen::Ref<const Eigen::VectorXd>& q_measured,
                                          double dt, Eigen::Ref<Eigen::VectorXd> velocity) {
  AMBIDEX_ASSERT(velocity.size() == num_joints());
  velocity.setZero();
  AMBIDEX_THROW_UNLESS(std::isfinite(dt) && dt > 0.0, InputError,
                       "TrajectoryFollower::Update: dt = {} must be finite and > 0", dt);
  if (!has_path()) return FollowerStatus::kNoPath;
  if (q_measured.size() != num_joints() || !q_measured.allFinite())
    return FollowerStatus::kInvalidState;
  if (done_) return FollowerStatus::kDone;
  dt = std::min(dt, params_.max_dt);
  const int n = num_joints();

  Project(q_measured, goal_segment_);
  max_projection_s_ = std::max(max_projection_s_, projection_s_);

  const double length = path_length();
  const bool goal_at_end = goal_s_ >= length - 1e-12;
  // Blocked joints (see TrajectoryFollowerParams::stall_time_s) from the residual to the goal.
  tmp_.noalias() = goal_ - q_measured;
  const bool passed = !goal_at_end && projection_s_ >= goal_s_;  // g_prev is behind c'_robot
  if (!UpdateBlocked(q_measured, dt, goal_at_end, passed)) return FollowerStatus::kStalled;
  bool arrived = goal_at_end;
  for (int i = 0; i < n && arrived; ++i)
    arrived = blocked_dir_[i] != 0 ||
              std::abs(q_measured[i] - waypoints_.back()[i]) <= params_.goal_tolerance;
  if (arrived) {
    done_ = true;
    max_projection_s_ = length;
    return FollowerStatus::kDone;
  }

  const bool use_workspace = chain_ != nullptr && params_.workspace_velocity_limit > 0.0;
  if (use_workspace) chain_->Jacobian(q_measured, jacobian_);
  const auto linear = jacobian_.topRows<3>();

  // Advance the goal only when the previous one is reachable within this loop (section V-A); a
  // previous goal behind c'_robot is passed already. Blocked joints do not hold it back.
  bool reachable = true;
  if (passed) tmp_.setZero();
  for (int i = 0; i < n; ++i)
    if (blocked_dir_[i] != 0) tmp_[i] = 0.0;
  for (int i = 0; i < n && reachable; ++i)
    reachable = std::abs(tmp_[i]) <= vmax_[i] * dt * (1.0 + 1e-9);
  if (reachable && use_workspace) {
    const Eigen::Vector3d x = linear * tmp_;
    reachable = x.norm() <= params_.workspace_velocity_limit * dt * (1.0 + 1e-9);
  }
  const double previous_goal_s = goal_s_;
  if (reachable && !goal_at_end) {
    // Start the prediction at c'_robot or at g_prev, whichever lies further along the path.
    if (projection_s_ > goal_s_)
      Advance(projection_segment_, projection_s_, dt, use_workspace);
    else
      Advance(goal_segment_, goal_s_, dt, use_workspace);
  }
  no_progress_time_ = goal_s_ > previous_goal_s + 1e-12 ? 0.0 : no_progress_time_ + dt;
  if (params_.progress_timeout_s > 0.0 && no_progress_time_ >= params_.progress_timeout_s) {
    RecordWorstJoint(q_measured);
    return FollowerStatus::kStalled;
  }

  // Section V-D: v = (g_next - c_robot) / dt, scaled uniformly into the limits; a blocked joint
  // is not pushed further into its block.
  velocity.noalias() = (params_.position_gain / dt) * (goal_ - q_measured);
  for (int i = 0; i < n; ++i)
    if (blocked_dir_[i] != 0 && velocity[i] * blocked_dir_[i] > 0.0) velocity[i] = 0.0;
  double scale = 1.0;
  for (int i = 0; i < n; ++i) {
    const double a = std::abs(velocity[i]);
    if (a > vmax_[i]) scale = std::min(scale, vmax_[i] / a);
  }
  if (use_workspace) {
    const Eigen::Vector3d x = linear * velocity;
    const double speed = x.norm() * scale;
    if (speed > params_.workspace_velocity_limit) scale *= params_.workspace_velocity_limit / speed;
  }
  velocity *= scale;
  return FollowerStatus::kFollowing;
}

}  // namespace ambidex::execution
