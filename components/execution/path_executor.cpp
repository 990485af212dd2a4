#include "components/execution/path_executor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "framework/common/check.hpp"

namespace ambidex::execution {
namespace {

/// The link whose frame moves rigidly with `link`: walk up through fixed joints.
int RigidBodyOf(const model::KinematicTree& tree, int link) {
  while (tree.link(link).parent_joint >= 0 && !tree.joint(tree.link(link).parent_joint).movable())
    link = tree.link(link).parent_link;
  return link;
}

const PathExecutorParams& Validated(const PathExecutorParams& params, const model::Chain& chain) {
  params.Validate(chain.size());
  return params;
}

}  // namespace

void PathExecutorParams::Validate(int num_joints) const {
  follower.Validate(num_joints);
  cspace_delta.Validate();
  calibration.Validate();
  AMBIDEX_THROW_UNLESS(std::isfinite(marker_max_age_s) && marker_max_age_s > 0.0, InputError,
                       "PathExecutorParams.marker_max_age_s = {}: must be finite and > 0",
                       marker_max_age_s);
  AMBIDEX_THROW_UNLESS(
      std::isfinite(correction_time_constant_s) && correction_time_constant_s >= 0.0, InputError,
      "PathExecutorParams.correction_time_constant_s = {}: must be finite and >= 0",
      correction_time_constant_s);
  AMBIDEX_THROW_UNLESS(std::isfinite(max_visual_error) && max_visual_error > 0.0, InputError,
                       "PathExecutorParams.max_visual_error = {}: must be finite and > 0",
                       max_visual_error);
  AMBIDEX_THROW_UNLESS(settle_frames >= 0, InputError,
                       "PathExecutorParams.settle_frames = {}: must be >= 0", settle_frames);
  AMBIDEX_THROW_UNLESS(std::isfinite(settle_standard_error) && settle_standard_error >= 0.0,
                       InputError,
                       "PathExecutorParams.settle_standard_error = {}: must be finite and >= 0",
                       settle_standard_error);
  AMBIDEX_THROW_UNLESS(std::isfinite(settle_timeout_s) && settle_timeout_s > 0.0, InputError,
                       "PathExecutorParams.settle_timeout_s = {}: must be finite and > 0",
                       settle_timeout_s);
  AMBIDEX_THROW_UNLESS(
      std::isfinite(settle_tcp_tolerance) && settle_tcp_tolerance > 0.0, InputError,
      "PathExecutorParams.settle_tcp_tolerance = {}: must be finite and > 0", settle_tcp_tolerance);
  AMBIDEX_THROW_UNLESS(std::isfinite(sensor_timeout_s), InputError,
                       "PathExecutorParams.sensor_timeout_s = {}: must be finite (<= 0 disables)",
                       sensor_timeout_s);
}

const char* ToString(ExecutionState state) {
  switch (state) {
    case ExecutionState::kIdle:
      return "idle";
    case ExecutionState::kRunning:
      return "running";
    case ExecutionState::kPaused:
      return "paused";
    case ExecutionState::kSucceeded:
      return "succeeded";
    case ExecutionState::kFailed:
      return "failed";
    case ExecutionState::kStopped:
      return "stopped";
  }
  return "unknown";
}

PathExecutor::PathExecutor(const model::KinematicTree& tree, const model::Chain& chain,
                           std::optional<model::HandMarker> marker, PathExecutorParams params)
    : chain_(&chain),
      params_(Validated(params, chain)),
      follower_(chain, params_.follower),
      solver_(chain, params_.cspace_delta) {
  const int n = chain.size();
  if (marker) {
    const int link = tree.LinkIndex(marker->link);
    AMBIDEX_THROW_UNLESS(
        RigidBodyOf(tree, link) == RigidBodyOf(tree, chain.tip_link()), InputError,
        "PathExecutor: marker link '{}' does not move rigidly with the TCP link '{}' (a movable "
        "joint lies between them)",
        marker->link, tree.link(chain.tip_link()).name);
    AMBIDEX_THROW_UNLESS(marker->offset.allFinite(), InputError,
                         "PathExecutor: marker offset on '{}' is not finite", marker->link);
    std::vector<Eigen::Isometry3d> poses(static_cast<size_t>(tree.num_links()));
    tree.ForwardKinematics(tree.NeutralConfiguration(), poses);
    marker_in_tcp_ = poses[chain.tip_link()].inverse() * (poses[link] * marker->offset);
    has_marker_ = true;
    if (chain.size() <= MarkerCalibration::kMaxJoints)
      calibration_.emplace(chain, marker_in_tcp_, params_.calibration);
  }
  history_q_ = Eigen::MatrixXd::Zero(n, kHistory);
  history_t_ = Eigen::VectorXd::Zero(kHistory);
  capture_q_ = Eigen::VectorXd::Zero(n);
  marker_q_ = Eigen::VectorXd::Zero(n);
  offset_ = Eigen::VectorXd::Zero(n);
  shifted_ = Eigen::VectorXd::Zero(n);
  path_q_ = Eigen::VectorXd::Zero(n);
  lin_q_ = Eigen::VectorXd::Zero(n);
  delta_ = Eigen::VectorXd::Zero(n);
  status_.temporary_goal = Eigen::VectorXd::Zero(n);
  status_.cspace_delta = Eigen::VectorXd::Zero(n);
  status_.command = Eigen::VectorXd::Zero(n);
  status_.reason.reserve(256);  // Fail() assigns short literals without allocating
}

bool PathExecutor::StartPath(const std::vector<Eigen::VectorXd>& waypoints,
                             std::optional<Eigen::Isometry3d> planned_target,
                             bool visual_correction) {
  status_.cspace_delta.setZero();
  status_.command.setZero();
  status_.visual_error.setZero();
  status_.visual_correction_active = false;
  status_.corrections = 0;
  status_.correction_failures = 0;
  status_.blocked_joints = 0;
  status_.progress = 0.0;
  status_.segment = 0;
  status_.path_deviation = 0.0;
  compliance_ = ComplianceMode::kIdle;
  offset_.setZero();
  filter_empty_ = true;
  filtered_dx_.setZero();
  settling_ = false;
  settle_time_ = 0.0;
  settle_averaged_ = false;
  settle_count_ = 0;
  settle_sum_.setZero();
  frame_sum_.setZero();
  frame_sq_sum_.setZero();
  last_marker_age_ = 0.0;
  solver_.UnlockAll();
  if (calibration_) calibration_->Reset();
  clock_ = 0.0;
  last_capture_ = -std::numeric_limits<double>::infinity();
  history_count_ = 0;
  history_next_ = 0;
  status_.calibrated_orientation = false;
  status_.calibration_frames = 0;
  status_.calibration_rejected = 0;
  status_.calibration_std_ratio = 1.0;
  status_.calibration_tcp_std = std::numeric_limits<double>::infinity();
  status_.settling = false;
  status_.settle_frames = 0;
  status_.settle_standard_error = 0.0;
  correcting_ = false;
  if (planned_target && !planned_target->matrix().allFinite()) {
    follower_.Clear();
    status_.state = ExecutionState::kFailed;
    status_.reason = "the planned target pose is not finite";
    return false;
  }
  try {
    follower_.SetPath(waypoints);
  } catch (const InputError& e) {
    follower_.Clear();
    status_.state = ExecutionState::kFailed;
    status_.reason = fmt::format("rejected path: {}", e.what());
    return false;
  }
  correcting_ =
      params_.visual_correction && visual_correction && has_marker_ && planned_target.has_value();
  if (planned_target) planned_target_ = *planned_target;
  status_.state = ExecutionState::kRunning;
  status_.reason.clear();
  status_.temporary_goal = follower_.temporary_goal();
  return true;
}

void PathExecutor::Cancel(const std::string& reason) {
  if (status_.state != ExecutionState::kRunning && status_.state != ExecutionState::kPaused) return;
  status_.state = ExecutionState::kStopped;
  status_.reason = reason;
  status_.command.setZero();
}

void PathExecutor::SetCompliance(ComplianceMode mode,
                                 const Eigen::Ref<const Eigen::VectorXd>& velocity_offset) {
  if (compliance_ == ComplianceMode::kStop) return;  // latched until the next path
  compliance_ = mode;
  if (velocity_offset.size() == offset_.size() && velocity_offset.allFinite())
    offset_ = velocity_offset;
  else
    offset_.setZero();
}

void PathExecutor::SetStallReason() {
  // Formatted into a stack buffer: the reason string's reserved capacity takes it without
  // allocating (Update is real-time safe).
  const int j = follower_.stalled_joint();
  const std::string_view name =
      j >= 0 ? std::string_view(follower_.joint_names()[static_cast<size_t>(j)]) : "?";
  const bool blocked = j >= 0 && follower_.blocked_direction(j) != 0;
  char buffer[200];
  const auto end =
      blocked ? fmt::format_to_n(buffer, sizeof(buffer) - 1,
                                 "stalled: joint {} is blocked {:.1f} mrad from its goal (more "
                                 "than max_blocked_error)",
                                 name, 1e3 * follower_.stalled_error())
              : fmt::format_to_n(buffer, sizeof(buffer) - 1,
                                 "stalled: no progress for {:.1f} s; joint {} is {:.1f} mrad from "
                                 "its goal",
                                 follower_.params().progress_timeout_s, name,
                                 1e3 * follower_.stalled_error());
  Fail(ExecutionState::kFailed, "");
  status_.reason.assign(buffer, end.out);
}

void PathExecutor::SetBlockedNote() {
  // Which joints ended short of the path end (at a hard limit the belief puts elsewhere, ...).
  char buffer[200];
  char* out = fmt::format_to_n(buffer, 80, "completed with blocked joints:").out;
  for (int i = 0; i < num_joints(); ++i) {
    if (follower_.blocked_direction(i) == 0) continue;
    const std::string& name = follower_.joint_names()[static_cast<size_t>(i)];
    if (static_cast<size_t>(out - buffer) + name.size() + 2 >= sizeof(buffer)) break;
    out = fmt::format_to_n(out, buffer + sizeof(buffer) - 1 - out, " {}", name).out;
  }
  status_.reason.assign(buffer, out);
}

void PathExecutor::Fail(ExecutionState state, const char* reason) {
  status_.state = state;
  status_.reason = reason;
  status_.command.setZero();
}

bool PathExecutor::Correct(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const ExecutorInputs& inputs) {
  if (!correcting_ || !inputs.marker || !inputs.target_in_base) return false;
  const MarkerSample& marker = *inputs.marker;
  if (!marker.visible || !(marker.age_s <= params_.marker_max_age_s) ||
      !marker.position_in_base.allFinite() || !inputs.target_in_base->matrix().allFinite() ||
      !inputs.root_in_base.matrix().allFinite())
    return false;
  const Eigen::Isometry3d& target = *inputs.target_in_base;
  // The configuration on the unshifted path that the planned relation belongs to: where the
  // robot is (q - Delta q) while following, the path end while settling; in the limits.
  if (settling_)
    path_q_ = follower_.waypoints().back();
  else
    path_q_ = q - status_.cspace_delta;
  path_q_ = path_q_.cwiseMax(chain_->lower_limits()).cwiseMin(chain_->upper_limits());
  // Where Algorithm 1 starts: the path point, except that a joint blocked at its hard limit
  // stays where it is (it is locked in the solver), so the other joints take the whole
  // displacement. Only the final alignment locks: while following, the follower owns them.
  lin_q_ = path_q_;
  bool locked = false;
  for (int i = 0; i < num_joints(); ++i) {
    const bool lock = settling_ && follower_.blocked_direction(i) != 0;
    if (lock) lin_q_[i] = std::clamp(q[i], chain_->lower_limits()[i], chain_->upper_limits()[i]);
    if (lock != solver_.locked(i)) solver_.SetLocked(i, lock);
    locked = locked || lock;
  }
  // The marker frame was captured marker.age_s ago (the camera latency): the belief it is
  // compared with is the configuration at that moment (the history), not the current one, or a
  // moving hand reads its own latency as a vision error (v * latency, centimetres at speed).
  // Without a history entry that old (the first loops of a path) the oldest one is taken.
  if (!CaptureConfiguration(clock_ - marker.age_s, marker_q_)) {
    if (history_count_ > 0) {
      marker_q_ = history_q_.col((history_next_ - history_count_ + kHistory) % kHistory);
    } else {
      marker_q_ = q;
    }
  }
  const Eigen::Isometry3d tcp = inputs.root_in_base * chain_->TipPose(marker_q_);
  // Hybrid hand pose (eq. 3): the tracked marker with the kinematic orientation, corrected by
  // the online estimate of the orientation error when it is usable.
  hand_rotation_ = tcp.linear();
  status_.calibrated_orientation =
      calibration_ && calibration_->TcpOrientation(marker_q_, inputs.root_in_base, hand_rotation_);
  if (calibration_) {
    status_.calibration_std_ratio = calibration_->std_ratio();
    status_.calibration_tcp_std = calibration_->tcp_std();
  }
  const Eigen::Vector3d hybrid_tcp = marker.position_in_base - hand_rotation_ * marker_in_tcp_;
  const Eigen::Vector3d bias = hybrid_tcp - tcp.translation();  // vision minus belief
  Eigen::Vector3d dx;  // TCP displacement from FK(path_q_), base_link
  if (params_.relation_frame == RelationFrame::kBase) {
    // -e = vision t - virtual t = (p_vis - p_hybrid) - (p_plan - p_fk).
    dx = (target.translation() - planned_target_.translation()) - bias;
  } else {
    // The planned relation at the path point, carried into the perceived target's frame.
    const Eigen::Vector3d tcp_path = inputs.root_in_base * chain_->TipPose(path_q_).translation();
    const Eigen::Vector3d relation =
        planned_target_.linear().transpose() * (tcp_path - planned_target_.translation());
    dx = target.translation() + target.linear() * relation - bias - tcp_path;
  }
  if (!dx.allFinite() || dx.norm() > params_.max_visual_error) return false;  // an outlier
  // A repeated sample of the same frame has aged by dt since the last loop; a new frame has not.
  const bool fresh = marker.age_s < last_marker_age_ + 0.5 * dt;
  last_marker_age_ = marker.age_s;
  if (settling_) {
    // The hand stands at the path end: the running mean of the frames since the arrival (a new
    // frame only; a repeated sample would weigh one frame twice). The low-passed value before
    // the arrival is the first sample, so Delta q does not jump on arrival.
    if (!fresh || settle_averaged_) return false;
    if (settle_count_ == 0) settle_sum_ = filter_empty_ ? dx : filtered_dx_;
    settle_sum_ += dx;
    frame_sum_ += dx;
    frame_sq_sum_ += dx.cwiseProduct(dx);
    ++settle_count_;
    filtered_dx_ = settle_sum_ / static_cast<double>(settle_count_ + 1);
    filter_empty_ = false;
    status_.settle_frames = settle_count_;
    if (settle_count_ >= 2) {
      // Standard error of the mean of the frames: sqrt(sum of sample variances / n).
      const double n = settle_count_;
      const double variance =
          std::max(0.0, (frame_sq_sum_.sum() - frame_sum_.squaredNorm() / n) / (n - 1.0));
      status_.settle_standard_error = std::sqrt(variance / n);
    } else {
      status_.settle_standard_error = std::numeric_limits<double>::infinity();
    }
  } else if (filter_empty_ || params_.correction_time_constant_s <= 0.0) {
    filtered_dx_ = dx;
    filter_empty_ = false;
  } else {
    filtered_dx_ += (dt / (params_.correction_time_constant_s + dt)) * (dx - filtered_dx_);
  }
  status_.visual_error = -filtered_dx_;
  Eigen::Vector3d dx_root = inputs.root_in_base.linear().transpose() * filtered_dx_;
  // From a start off the path point (a locked joint), the displacement is still from FK(path).
  if (locked)
    dx_root += chain_->TipPose(path_q_).translation() - chain_->TipPose(lin_q_).translation();
  if (solver_.Compute(lin_q_, dx_root, delta_)) {
    status_.cspace_delta = (lin_q_ - path_q_) + delta_;  // a locked joint: where it is
    ++status_.corrections;
  } else {
    ++status_.correction_failures;  // Algorithm 1 failed: keep the last valid Delta q
  }
  return true;
}

bool PathExecutor::CaptureConfiguration(double capture, Eigen::Ref<Eigen::VectorXd> out) const {
  // The believed configuration at the capture time, interpolated in the history (newest first).
  for (int k = 0; k < history_count_; ++k) {
    const int i = (history_next_ - 1 - k + 2 * kHistory) % kHistory;
    const double t = history_t_[i];
    if (t > capture + 1e-9) continue;
    if (k == 0) {
      out = history_q_.col(i);
    } else {
      const int j = (i + 1) % kHistory;  // the next newer entry
      const double span = history_t_[j] - t;
      const double r = span > 0.0 ? std::clamp((capture - t) / span, 0.0, 1.0) : 1.0;
      out = (1.0 - r) * history_q_.col(i) + r * history_q_.col(j);
    }
    return true;
  }
  return false;
}

void PathExecutor::Calibrate(double dt, const ExecutorInputs& inputs) {
  if (!correcting_ || !calibration_ || !params_.calibration.enabled || !inputs.marker) return;
  const MarkerSample& marker = *inputs.marker;
  if (!marker.visible || !(marker.age_s >= 0.0 && marker.age_s <= params_.marker_max_age_s) ||
      !marker.position_in_base.allFinite() || !inputs.root_in_base.matrix().allFinite())
    return;
  // Relative frames need the target of the same image (a frame without it is not added).
  const bool relative = params_.calibration.relative_to_target;
  if (relative && !(marker.target_in_frame && marker.target_in_frame->allFinite())) return;
  // A new frame only (a repeated sample has the same capture time).
  const double capture = clock_ - marker.age_s;
  if (!(capture > last_capture_ + 0.5 * dt)) return;
  if (!CaptureConfiguration(capture, capture_q_)) return;  // older than the history
  last_capture_ = capture;
  calibration_->Add(capture_q_, inputs.root_in_base, marker.position_in_base,
                    marker.viewpoint_in_base,
                    relative ? marker.target_in_frame : std::optional<Eigen::Vector3d>());
  status_.calibration_frames = calibration_->accepted();
  status_.calibration_rejected = calibration_->rejected();
}

bool PathExecutor::Settle(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                          Eigen::Ref<Eigen::VectorXd> velocity) {
  settle_time_ += std::min(dt, follower_.params().max_dt);
  // Hold the end of the shifted path: v = k (end + Delta q - q) / dt, scaled into v_c. A blocked
  // joint is held where it is (no command, not into its stop nor off it) and left out of the
  // end test, as in the follower.
  const Eigen::VectorXd& end = follower_.waypoints().back();
  shifted_ = (end + status_.cspace_delta)
                 .cwiseMax(chain_->lower_limits())
                 .cwiseMin(chain_->upper_limits());
  for (int i = 0; i < num_joints(); ++i)
    if (follower_.blocked_direction(i) != 0) shifted_[i] = q[i];
  velocity = (follower_.params().position_gain / dt) * (shifted_ - q);
  const Eigen::VectorXd& vmax = follower_.cspace_velocity_limits();
  double scale = 1.0, worst = 0.0;
  for (int i = 0; i < num_joints(); ++i) {
    if (follower_.blocked_direction(i) != 0) velocity[i] = 0.0;
    const double a = std::abs(velocity[i]);
    if (a > vmax[i]) scale = std::min(scale, vmax[i] / a);
    worst = std::max(worst, std::abs(shifted_[i] - q[i]));
  }
  velocity *= scale;
  if (!settle_averaged_) {
    const bool precise = params_.settle_standard_error <= 0.0 ||
                         status_.settle_standard_error <= params_.settle_standard_error;
    settle_averaged_ = (settle_count_ >= params_.settle_frames && precise) ||
                       settle_time_ >= params_.settle_timeout_s;
  }
  if (!settle_averaged_) return false;
  const double tcp_distance =
      (chain_->TipPose(shifted_).translation() - chain_->TipPose(q).translation()).norm();
  if ((worst <= follower_.params().goal_tolerance &&
       tcp_distance <= params_.settle_tcp_tolerance) ||
      settle_time_ >= 2.0 * params_.settle_timeout_s)
    return true;
  return false;
}

const ExecutorStatus& PathExecutor::Update(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const ExecutorInputs& inputs,
                                           Eigen::Ref<Eigen::VectorXd> velocity) {
  AMBIDEX_ASSERT(velocity.size() == num_joints());
  velocity.setZero();
  status_.command.setZero();
  status_.visual_correction_active = false;
  AMBIDEX_THROW_UNLESS(std::isfinite(dt) && dt > 0.0, InputError,
                       "PathExecutor::Update: dt = {} must be finite and > 0", dt);
  if (status_.state != ExecutionState::kRunning && status_.state != ExecutionState::kPaused)
    return status_;
  if (params_.sensor_timeout_s > 0.0 && !(inputs.joint_state_age_s <= params_.sensor_timeout_s)) {
    Fail(ExecutionState::kFailed, "sensor stream lost");
    return status_;
  }
  if (compliance_ == ComplianceMode::kStop) {
    Fail(ExecutionState::kStopped, "collision force");
    return status_;
  }
  if (q.size() != num_joints() || !q.allFinite()) return status_;  // zero for this loop

  clock_ += dt;
  history_q_.col(history_next_) = q;
  history_t_[history_next_] = clock_;
  history_next_ = (history_next_ + 1) % kHistory;
  history_count_ = std::min(history_count_ + 1, kHistory);
  Calibrate(dt, inputs);
  status_.visual_correction_active = Correct(dt, q, inputs);
  shifted_ = q - status_.cspace_delta;

  if (compliance_ == ComplianceMode::kYield) {
    // Hold the path's progress; move with the push, uniformly scaled into v_c.
    status_.state = ExecutionState::kPaused;
    const Eigen::VectorXd& vmax = follower_.cspace_velocity_limits();
    double scale = 1.0;
    for (int i = 0; i < num_joints(); ++i) {
      const double a = std::abs(offset_[i]);
      if (a > vmax[i]) scale = std::min(scale, vmax[i] / a);
    }
    velocity = scale * offset_;
    status_.command = velocity;
    return status_;
  }

  status_.state = ExecutionState::kRunning;
  const FollowerStatus fs = follower_.Update(shifted_, dt, velocity);
  const double length = follower_.path_length();
  status_.segment = follower_.goal_segment();
  status_.temporary_goal = follower_.temporary_goal() + status_.cspace_delta;
  status_.path_deviation = follower_.path_deviation();
  status_.progress = length > 0.0 ? std::clamp(follower_.goal_arc_length() / length, 0.0, 1.0)
                                  : (fs == FollowerStatus::kDone ? 1.0 : 0.0);
  status_.blocked_joints = follower_.blocked_joints();
  if (fs == FollowerStatus::kDone) {
    status_.progress = 1.0;
    velocity.setZero();
    // The final visual alignment (settle_frames), with blocked joints locked.
    if (correcting_ && params_.settle_frames > 0) {
      settling_ = true;
      status_.settling = true;
      if (!Settle(dt, q, velocity)) {
        status_.command = velocity;
        return status_;
      }
      settling_ = false;
      status_.settling = false;
      velocity.setZero();
    }
    status_.state = ExecutionState::kSucceeded;
    if (status_.blocked_joints > 0) SetBlockedNote();
  } else if (fs == FollowerStatus::kStalled) {
    velocity.setZero();
    SetStallReason();
  } else if (fs != FollowerStatus::kFollowing) {
    velocity.setZero();
  }
  status_.command = velocity;
  return status_;
}

}  // namespace ambidex::execution
