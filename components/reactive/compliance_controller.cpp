#include "components/reactive/compliance_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>

#include "framework/common/check.hpp"

namespace ambidex::reactive {

const Eigen::VectorXd ComplianceController::kNoVector;

const char* ToString(ComplianceMode mode) {
  switch (mode) {
    case ComplianceMode::kIdle:
      return "idle";
    case ComplianceMode::kYield:
      return "yield";
    case ComplianceMode::kStop:
      return "stop";
  }
  return "unknown";
}

const char* ToString(ComplianceError error) {
  switch (error) {
    case ComplianceError::kNone:
      return "none";
    case ComplianceError::kNonFinite:
      return "non_finite_input";
    case ComplianceError::kWrongSize:
      return "wrong_size";
    case ComplianceError::kTimeNotRising:
      return "time_not_rising";
  }
  return "unknown";
}

const char* ToString(StopCause cause) {
  switch (cause) {
    case StopCause::kNone:
      return "none";
    case StopCause::kForce:
      return "force";
    case StopCause::kTorque:
      return "torque";
    case StopCause::kForceRate:
      return "force_rate";
  }
  return "unknown";
}

namespace {
/// v scaled so that |v| <= limit.
Eigen::Vector3d Capped(const Eigen::Vector3d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector3d(v * (limit / n)) : v;
}
/// The part of v beyond the deadband d (same direction, magnitude |v| - d), or zero.
Eigen::Vector3d BeyondDeadband(const Eigen::Vector3d& v, double d) {
  const double n = v.norm();
  return n > d ? Eigen::Vector3d(v * ((n - d) / n)) : Eigen::Vector3d::Zero();
}
}  // namespace

ComplianceController::ComplianceController(const model::KinematicTree& tree,
                                           const model::Chain& chain, std::string_view sensor_link,
                                           ComplianceParams params)
    : tree_(&tree), chain_(&chain), params_(std::move(params)), load_(tree, sensor_link) {
  params_.Validate(chain.size());
  AMBIDEX_THROW_UNLESS(chain.size() > 0, InputError, "compliance: the chain has no joints");
  const int sensor = load_.sensor_link();
  const int last_moved = tree.joint(chain.joints().back()).child_link;
  AMBIDEX_THROW_UNLESS(
      tree.IsAncestor(last_moved, sensor) && tree.IsAncestor(sensor, chain.tip_link()), InputError,
      "{}: the F/T sensor link '{}' must lie between the chain's last joint '{}' and its tip '{}'",
      tree.source(), sensor_link, chain.joint_names().back(), tree.link(chain.tip_link()).name);
  reference_link_ = params_.reference == WrenchReference::kTcp ? chain.tip_link() : sensor;

  max_joint_velocity_ = params_.max_joint_velocity;
  if (max_joint_velocity_.size() == 0) {
    max_joint_velocity_.resize(chain.size());
    for (int i = 0; i < chain.size(); ++i) {
      const double own = chain.velocity_limits()[i];
      max_joint_velocity_[i] = own > 0.0 ? std::min(own, params_.default_max_joint_velocity)
                                         : params_.default_max_joint_velocity;
    }
  }

  poses_.resize(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(tree.NeutralConfiguration(), poses_);
  // No movable joint lies between the sensor and the tip, so this offset is constant.
  tcp_in_sensor_ = poses_[static_cast<std::size_t>(sensor)].inverse() *
                   poses_[static_cast<std::size_t>(chain.tip_link())].translation();
  jacobian_.resize(6, chain.size());
  com_jacobian_.resize(6, chain.size());
  previous_com_jacobian_.resize(6, chain.size());
  q_chain_ddot_.resize(chain.size());
  q_chain_dot_.resize(chain.size());
  out_.velocity_offset = Eigen::VectorXd::Zero(chain.size());
}

void ComplianceController::Reset() {
  has_previous_ = false;
  stop_latched_ = false;
  above_since_ = -1.0;
  has_com_velocity_ = false;
  out_.mode = ComplianceMode::kIdle;
  out_.error = ComplianceError::kNone;
  out_.stop_cause = StopCause::kNone;
  out_.velocity_offset.setZero();
  out_.raw = {};
  out_.filtered = {};
  out_.linear_velocity.setZero();
  out_.angular_velocity.setZero();
  out_.force_rate = 0.0;
}

void ComplianceController::Idle(ComplianceError error) {
  out_.error = error;
  out_.mode = stop_latched_ ? ComplianceMode::kStop : ComplianceMode::kIdle;
  out_.velocity_offset.setZero();
  out_.linear_velocity.setZero();
  out_.angular_velocity.setZero();
}

const ComplianceOutput& ComplianceController::Update(double time, const Eigen::Vector3d& force,
                                                     const Eigen::Vector3d& torque,
                                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                                     const Eigen::Ref<const Eigen::VectorXd>& qd,
                                                     const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  const Eigen::Index dofs = tree_->num_dofs();
  if (q.size() != dofs || (qd.size() != 0 && qd.size() != dofs) ||
      (qdd.size() != 0 && qdd.size() != dofs)) {
    Idle(ComplianceError::kWrongSize);
    return out_;
  }
  if (!std::isfinite(time) || !force.allFinite() || !torque.allFinite() || !q.allFinite() ||
      !qd.allFinite() || !qdd.allFinite()) {
    Idle(ComplianceError::kNonFinite);
    return out_;
  }
  const double dt = has_previous_ ? time - previous_time_ : 0.0;
  if (has_previous_ && !(dt > 0.0)) {
    Idle(ComplianceError::kTimeNotRising);
    return out_;
  }
  out_.error = ComplianceError::kNone;

  tree_->ForwardKinematics(q, poses_);
  const int sensor = load_.sensor_link();
  const Eigen::Isometry3d& sensor_pose = poses_[static_cast<std::size_t>(sensor)];

  // The hand's inertial load: a_com = J_com qdd + dJ_com/dt qd, or by differencing J_com qd.
  Eigen::Vector3d com_acceleration = Eigen::Vector3d::Zero();
  if (params_.compensate_inertia && qd.size() == dofs) {
    tree_->Jacobian(*chain_, sensor, poses_, com_jacobian_, load_.CenterOfMass(poses_));
    chain_->Gather(qd, q_chain_dot_);
    const Eigen::Vector3d com_velocity = com_jacobian_.topRows<3>() * q_chain_dot_;
    const bool history = has_com_velocity_ && has_previous_;
    if (qdd.size() == dofs) {
      chain_->Gather(qdd, q_chain_ddot_);
      com_acceleration = com_jacobian_.topRows<3>() * q_chain_ddot_;
      if (history) {
        com_acceleration +=
            (com_jacobian_.topRows<3>() - previous_com_jacobian_.topRows<3>()) * q_chain_dot_ / dt;
      }
    } else if (history) {
      com_acceleration = (com_velocity - previous_com_velocity_) / dt;
    }
    previous_com_velocity_ = com_velocity;
    previous_com_jacobian_ = com_jacobian_;
    has_com_velocity_ = true;
  } else {
    has_com_velocity_ = false;
  }
  const Wrench6 load = load_.SensorLoad(poses_, params_.gravity_base, com_acceleration);

  // External wrench in the base frame at the reference point.
  const Eigen::Matrix3d& r = sensor_pose.linear();
  out_.raw.force = r * (force - load.force);
  out_.raw.torque = r * (torque - load.torque);
  if (reference_link_ != sensor) {
    const Eigen::Vector3d lever =
        sensor_pose.translation() - poses_[static_cast<std::size_t>(reference_link_)].translation();
    out_.raw.torque += lever.cross(out_.raw.force);
  }

  // Collision: the raw wrench (no filter delay), its magnitude or its jump rate.
  out_.force_rate = has_previous_ ? (out_.raw.force - previous_raw_force_).norm() / dt : 0.0;
  if (!stop_latched_) {
    if (out_.raw.force.norm() > params_.collision_force) {
      out_.stop_cause = StopCause::kForce;
    } else if (out_.raw.torque.norm() > params_.collision_torque) {
      out_.stop_cause = StopCause::kTorque;
    } else if (params_.collision_force_rate > 0.0 &&
               out_.force_rate > params_.collision_force_rate) {
      out_.stop_cause = StopCause::kForceRate;
    }
    stop_latched_ = out_.stop_cause != StopCause::kNone;
  }

  if (!has_previous_ || params_.filter_cutoff_hz <= 0.0) {
    out_.filtered = out_.raw;
  } else {
    const double tau = 1.0 / (2.0 * std::numbers::pi * params_.filter_cutoff_hz);
    const double alpha = dt / (dt + tau);
    out_.filtered.force += alpha * (out_.raw.force - out_.filtered.force);
    out_.filtered.torque += alpha * (out_.raw.torque - out_.filtered.torque);
  }
  has_previous_ = true;
  previous_time_ = time;
  previous_raw_force_ = out_.raw.force;

  if (stop_latched_) {
    Idle(ComplianceError::kNone);
    return out_;
  }
  const bool above = out_.filtered.force.norm() > params_.force_deadband ||
                     out_.filtered.torque.norm() > params_.torque_deadband;
  if (!above) {
    above_since_ = -1.0;
  } else if (above_since_ < 0.0) {
    above_since_ = time;
  }
  if (!above || time - above_since_ < params_.sustain_s - 1e-9) {
    Idle(ComplianceError::kNone);
    return out_;
  }
  out_.linear_velocity =
      Capped(params_.force_gain * BeyondDeadband(out_.filtered.force, params_.force_deadband),
             params_.max_linear_speed);
  out_.angular_velocity =
      Capped(params_.torque_gain * BeyondDeadband(out_.filtered.torque, params_.torque_deadband),
             params_.max_angular_speed);
  MapToJoints();
  out_.mode = ComplianceMode::kYield;
  return out_;
}

void ComplianceController::MapToJoints() {
  tree_->Jacobian(*chain_, reference_link_, poses_, jacobian_);
  const bool linear_only = !params_.hold_orientation && out_.angular_velocity.isZero(0.0);
  const double lambda2 = params_.damping * params_.damping;
  if (linear_only) {
    const auto j = jacobian_.topRows<3>();
    if (params_.mapping == JointMapping::kDampedPseudoinverse) {
      Eigen::Matrix3d a = j * j.transpose();
      a.diagonal().array() += lambda2;
      const Eigen::Vector3d y = a.ldlt().solve(out_.linear_velocity);
      out_.velocity_offset.noalias() = j.transpose() * y;
    } else {
      out_.velocity_offset.noalias() =
          params_.transpose_gain * j.transpose() * out_.linear_velocity;
    }
  } else {
    Eigen::Matrix<double, 6, 1> twist;
    twist << out_.linear_velocity, out_.angular_velocity;
    if (params_.mapping == JointMapping::kDampedPseudoinverse) {
      Eigen::Matrix<double, 6, 6> a = jacobian_ * jacobian_.transpose();
      a.diagonal().array() += lambda2;
      const Eigen::Matrix<double, 6, 1> y = a.ldlt().solve(twist);
      out_.velocity_offset.noalias() = jacobian_.transpose() * y;
    } else {
      out_.velocity_offset.noalias() = params_.transpose_gain * jacobian_.transpose() * twist;
    }
  }
  // Uniform scaling into the per-joint limits keeps the direction of the motion.
  double scale = 1.0;
  for (Eigen::Index i = 0; i < out_.velocity_offset.size(); ++i) {
    const double v = std::abs(out_.velocity_offset[i]);
    const double limit = max_joint_velocity_[i];
    if (v > limit) scale = std::min(scale, v > 0.0 ? limit / v : 0.0);
  }
  out_.velocity_offset *= scale;
  if (!out_.velocity_offset.allFinite()) out_.velocity_offset.setZero();
}

}  // namespace ambidex::reactive
