#include "components/execution/marker_calibration.hpp"

#include <algorithm>
#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::execution {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Eigen::Matrix3d Rotation(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (!(angle > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, theta / angle).toRotationMatrix();
}

void RequirePositive(double value, const char* field) {
  AMBIDEX_THROW_UNLESS(std::isfinite(value) && value > 0.0, InputError,
                       "MarkerCalibrationParams.{} = {}: must be finite and > 0", field, value);
}

}  // namespace

void MarkerCalibrationParams::Validate() const {
  RequirePositive(joint_offset_prior_std, "joint_offset_prior_std");
  RequirePositive(frame_rotation_prior_std, "frame_rotation_prior_std");
  RequirePositive(frame_translation_prior_std, "frame_translation_prior_std");
  RequirePositive(observation_std, "observation_std");
  RequirePositive(lateral_std, "lateral_std");
  RequirePositive(depth_std, "depth_std");
  RequirePositive(min_observation_std, "min_observation_std");
  RequirePositive(max_joint_offset, "max_joint_offset");
  RequirePositive(max_frame_rotation, "max_frame_rotation");
  RequirePositive(max_frame_translation, "max_frame_translation");
  RequirePositive(outlier_gate, "outlier_gate");
  AMBIDEX_THROW_UNLESS(max_outlier_fraction >= 0.0 && max_outlier_fraction <= 1.0, InputError,
                       "MarkerCalibrationParams.max_outlier_fraction = {}: must be in [0, 1]",
                       max_outlier_fraction);
  AMBIDEX_THROW_UNLESS(min_observations >= 1, InputError,
                       "MarkerCalibrationParams.min_observations = {}: must be >= 1",
                       min_observations);
  AMBIDEX_THROW_UNLESS(max_std_ratio > 0.0 && max_std_ratio <= 1.0, InputError,
                       "MarkerCalibrationParams.max_std_ratio = {}: must be in (0, 1]",
                       max_std_ratio);
  AMBIDEX_THROW_UNLESS(std::isfinite(max_tcp_std) && max_tcp_std >= 0.0, InputError,
                       "MarkerCalibrationParams.max_tcp_std = {}: must be finite and >= 0",
                       max_tcp_std);
  AMBIDEX_THROW_UNLESS(capacity >= 2, InputError,
                       "MarkerCalibrationParams.capacity = {}: must be >= 2", capacity);
  AMBIDEX_THROW_UNLESS(std::isfinite(merge_tolerance) && merge_tolerance >= 0.0, InputError,
                       "MarkerCalibrationParams.merge_tolerance = {}: must be finite and >= 0",
                       merge_tolerance);
}

MarkerCalibration::MarkerCalibration(const model::Chain& chain,
                                     const Eigen::Vector3d& marker_in_tcp,
                                     MarkerCalibrationParams params)
    : chain_(&chain), marker_in_tcp_(marker_in_tcp), params_(params) {
  params_.Validate();
  AMBIDEX_THROW_UNLESS(chain.size() <= kMaxJoints, InputError,
                       "MarkerCalibration: the chain has {} joints, at most {} are supported",
                       chain.size(), kMaxJoints);
  AMBIDEX_THROW_UNLESS(marker_in_tcp.allFinite(), InputError,
                       "MarkerCalibration: the marker offset is not finite");
  n_ = chain.size();
  m_ = 6 + n_;
  x_ = ParamVector::Zero(m_);
  prior_info_.resize(m_);
  prior_info_.head<3>().setConstant(1.0 / std::pow(params_.frame_rotation_prior_std, 2));
  prior_info_.segment<3>(3).setConstant(1.0 / std::pow(params_.frame_translation_prior_std, 2));
  prior_info_.tail(n_).setConstant(1.0 / std::pow(params_.joint_offset_prior_std, 2));
  covariance_ = ParamMatrix::Zero(m_, m_);
  info_ = ParamMatrix::Zero(m_, m_);
  gradient_ = ParamVector::Zero(m_);
  ldlt_.compute(ParamMatrix::Identity(m_, m_));
  entry_q_ = Eigen::MatrixXd::Zero(n_, params_.capacity);
  entry_root_.assign(static_cast<size_t>(params_.capacity), Eigen::Isometry3d::Identity());
  entry_observed_ = Eigen::Matrix3Xd::Zero(3, params_.capacity);
  entry_count_ = Eigen::VectorXi::Zero(params_.capacity);
  entry_information_.assign(static_cast<size_t>(params_.capacity), Eigen::Matrix3d::Zero());
  q_ = Eigen::VectorXd::Zero(n_);
  jacobian_ = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, n_);
  Reset();
}

void MarkerCalibration::Reset() {
  x_.setZero();
  covariance_.setZero();
  covariance_.diagonal() = prior_info_.cwiseInverse();
  count_ = 0;
  next_ = 0;
  last_ = -1;
  accepted_ = 0;
  rejected_ = 0;
  clamped_ = false;
  std_ratio_ = 1.0;
  tcp_std_ = std::numeric_limits<double>::infinity();
  mode_ = Mode::kUnset;
  anchor_.setZero();
}

void MarkerCalibration::Predict(const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Isometry3d& root, Eigen::Vector3d& h, Rows3& jac) {
  q_ = q - x_.tail(n_);
  Eigen::Isometry3d tip;
  chain_->Jacobian(q_, jacobian_, &tip);
  const Eigen::Vector3d rm = tip.linear() * marker_in_tcp_;
  // The marker's Jacobian in the root frame: J_v - [R m]x J_w (fixed-size buffers: no heap).
  Rows3 jv = jacobian_.topRows<3>();
  const Rows3 jw = jacobian_.bottomRows<3>();
  jv.noalias() -= Skew(rm) * jw;
  const Eigen::Vector3d kinematic = root * (tip.translation() + rm);
  const Eigen::Matrix3d rotation = Rotation(x_.head<3>());
  const Eigen::Vector3d d = rotation * (kinematic - reference_);
  h = d + reference_ + x_.segment<3>(3);
  jac.resize(3, m_);
  jac.leftCols<3>() = -Skew(d);
  jac.middleCols<3>(3).setIdentity();
  const Eigen::Matrix3d to_base = rotation * root.linear();
  jac.rightCols(n_).noalias() = -to_base * jv;
}

Eigen::Matrix3d MarkerCalibration::FrameCovariance(
    const Eigen::Vector3d& observed, const std::optional<Eigen::Vector3d>& viewpoint) const {
  const double floor2 = params_.min_observation_std * params_.min_observation_std;
  if (!viewpoint || !viewpoint->allFinite() || !((observed - *viewpoint).norm() > 1e-3)) {
    return Eigen::Matrix3d::Identity() *
           std::max(floor2, params_.observation_std * params_.observation_std);
  }
  const Eigen::Vector3d ray = observed - *viewpoint;
  const double z = ray.norm();
  const Eigen::Vector3d u = ray / z;
  const double lateral2 = std::max(floor2, std::pow(params_.lateral_std * z, 2));
  const double depth2 = std::max(floor2, std::pow(params_.depth_std * z * z, 2));
  return lateral2 * Eigen::Matrix3d::Identity() + (depth2 - lateral2) * (u * u.transpose());
}

void MarkerCalibration::Iterate() {
  info_.setZero();
  info_.diagonal() = prior_info_;
  gradient_ = -prior_info_.cwiseProduct(x_);
  Eigen::Vector3d h;
  Rows3 jac(3, m_);
  Rows3 weighted(3, m_);
  for (int k = 0; k < count_; ++k) {
    Predict(entry_q_.col(k), entry_root_[static_cast<size_t>(k)], h, jac);
    const Eigen::Vector3d r = entry_observed_.col(k) - h;
    const Eigen::Matrix3d& w = entry_information_[static_cast<size_t>(k)];
    weighted.noalias() = w * jac;
    info_.noalias() += jac.transpose() * weighted;
    gradient_.noalias() += weighted.transpose() * r;
  }
  ldlt_.compute(info_);
  if (ldlt_.info() != Eigen::Success) return;
  const ParamVector step = ldlt_.solve(gradient_);
  if (!step.allFinite()) return;
  x_ += step;
  // Bounds: an estimate that leaves them is clamped and marked (not used).
  clamped_ = false;
  auto clamp_norm = [&](int at, double bound) {
    const double norm = x_.segment<3>(at).norm();
    if (norm > bound) {
      x_.segment<3>(at) *= bound / norm;
      clamped_ = true;
    }
  };
  clamp_norm(0, params_.max_frame_rotation);
  clamp_norm(3, params_.max_frame_translation);
  for (int i = 6; i < m_; ++i) {
    if (std::abs(x_[i]) > params_.max_joint_offset) {
      x_[i] = std::clamp(x_[i], -params_.max_joint_offset, params_.max_joint_offset);
      clamped_ = true;
    }
  }
  covariance_ = ldlt_.solve(ParamMatrix::Identity(m_, m_));
}

MarkerFrameResult MarkerCalibration::Add(const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Isometry3d& root,
                                         const Eigen::Vector3d& observed,
                                         const std::optional<Eigen::Vector3d>& viewpoint,
                                         const std::optional<Eigen::Vector3d>& reference) {
  if (!params_.enabled) return MarkerFrameResult::kDisabled;
  if (q.size() != n_ || !q.allFinite() || !observed.allFinite() || !root.matrix().allFinite() ||
      (reference && !reference->allFinite())) {
    ++rejected_;
    return MarkerFrameResult::kRejected;
  }
  const Mode mode = reference ? Mode::kRelative : Mode::kAbsolute;
  if (mode_ != Mode::kUnset && mode != mode_) return MarkerFrameResult::kIgnored;
  if (count_ == 0 && accepted_ == 0) {
    // The reference point of the frame rotation: the first kinematic marker position.
    reference_ = root * (chain_->TipPose(q) * marker_in_tcp_);
    if (reference) anchor_ = *reference;
  }
  // A relative frame: the marker against the reference of the same image, moved to the anchor
  // (the rigid error's translation of this frame cancels in the difference).
  const Eigen::Vector3d y = reference ? Eigen::Vector3d(observed - *reference + anchor_) : observed;
  // The innovation gate: the frame against the prediction, with the estimate's covariance.
  Eigen::Vector3d h;
  Rows3 jac(3, m_);
  Predict(q, root, h, jac);
  const Eigen::Vector3d innovation = y - h;
  Eigen::Matrix3d noise = FrameCovariance(observed, viewpoint);
  if (reference) noise += FrameCovariance(*reference, viewpoint);
  const Eigen::Matrix3d s = jac * covariance_ * jac.transpose() + noise;
  const Eigen::LDLT<Eigen::Matrix3d> s_ldlt(s);
  const double mahalanobis2 = innovation.dot(s_ldlt.solve(innovation));
  if (!(mahalanobis2 <= params_.outlier_gate * params_.outlier_gate)) {
    ++rejected_;
    return MarkerFrameResult::kRejected;
  }
  ++accepted_;
  mode_ = mode;
  MarkerFrameResult result = MarkerFrameResult::kAdded;
  const bool same_root = last_ >= 0 && root.isApprox(entry_root_[static_cast<size_t>(last_)], 1e-9);
  if (same_root && (q - entry_q_.col(last_)).cwiseAbs().maxCoeff() <= params_.merge_tolerance) {
    // The hand stands still: one entry, the mean of its frames.
    const double c = entry_count_[last_];
    entry_q_.col(last_) = (c * entry_q_.col(last_) + q) / (c + 1.0);
    entry_observed_.col(last_) = (c * entry_observed_.col(last_) + y) / (c + 1.0);
    ++entry_count_[last_];
    entry_information_[static_cast<size_t>(last_)] += noise.inverse();
    result = MarkerFrameResult::kMerged;
  } else {
    last_ = next_;
    next_ = (next_ + 1) % params_.capacity;
    count_ = std::min(count_ + 1, params_.capacity);
    entry_q_.col(last_) = q;
    entry_root_[static_cast<size_t>(last_)] = root;
    entry_observed_.col(last_) = y;
    entry_count_[last_] = 1;
    entry_information_[static_cast<size_t>(last_)] = noise.inverse();
  }
  Iterate();
  return result;
}

bool MarkerCalibration::TcpOrientation(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Isometry3d& root, Eigen::Matrix3d& rotation) {
  if (!params_.enabled || accepted_ == 0 || q.size() != n_ || !q.allFinite()) return false;
  q_ = q - x_.tail(n_);
  Eigen::Isometry3d tip;
  chain_->Jacobian(q_, jacobian_, &tip);
  const Eigen::Matrix3d frame = Rotation(x_.head<3>());
  const Eigen::Matrix3d corrected = frame * root.linear() * tip.linear();
  // The TCP correction's sensitivity to x: the hybrid TCP moves by [R m]x omega, with the
  // orientation error omega = theta - R root J_w delta.
  const Rows3 jw = jacobian_.bottomRows<3>();
  Rows3 omega(3, m_);
  omega.leftCols<3>().setIdentity();
  omega.middleCols<3>(3).setZero();
  const Eigen::Matrix3d to_base = frame * root.linear();
  omega.rightCols(n_).noalias() = -to_base * jw;
  const Rows3 g = Skew(corrected * marker_in_tcp_) * omega;
  const double posterior = (g * covariance_ * g.transpose()).trace();
  const double prior = (g * prior_info_.cwiseInverse().asDiagonal() * g.transpose()).trace();
  std_ratio_ = prior > 0.0 ? std::sqrt(std::max(0.0, posterior) / prior) : 1.0;
  tcp_std_ = std::sqrt(std::max(0.0, posterior));
  const int frames = accepted_ + rejected_;
  const bool usable =
      accepted_ >= params_.min_observations && !clamped_ &&
      rejected_ <= params_.max_outlier_fraction * frames && std_ratio_ <= params_.max_std_ratio &&
      (params_.max_tcp_std <= 0.0 || tcp_std_ <= params_.max_tcp_std) && corrected.allFinite();
  if (usable) rotation = corrected;
  return usable;
}

}  // namespace ambidex::execution
