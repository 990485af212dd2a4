#include "components/execution/gaze_controller.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::execution {
namespace {

void RequireFinite(double value, bool ok, const char* field, const char* rule) {
  AMBIDEX_THROW_UNLESS(std::isfinite(value) && ok, InputError, "GazeParams.{} = {}: must be {}",
                       field, value, rule);
}

}  // namespace

GazeMode ParseGazeMode(std::string_view text, std::string_view field) {
  if (text == "hand") return GazeMode::kHand;
  if (text == "fixed") return GazeMode::kFixed;
  throw InputError(fmt::format("parameter '{}': '{}' is not one of hand, fixed", field, text));
}

void GazeParams::Validate() const {
  AMBIDEX_THROW_UNLESS(!joints.empty() && joints.size() <= GazeController::kMaxJoints, InputError,
                       "GazeParams.joints: {} joints, expected 1 to {}", joints.size(),
                       GazeController::kMaxJoints);
  RequireFinite(gain, gain > 0.0, "gain", "finite and > 0");
  RequireFinite(deadband, deadband >= 0.0, "deadband", "finite and >= 0");
  RequireFinite(damping, damping > 0.0, "damping", "finite and > 0");
  RequireFinite(velocity_scale, velocity_scale > 0.0 && velocity_scale <= 1.0, "velocity_scale",
                "in (0, 1]");
  RequireFinite(max_acceleration, max_acceleration > 0.0, "max_acceleration", "finite and > 0");
  RequireFinite(limit_margin, limit_margin >= 0.0, "limit_margin", "finite and >= 0");
  RequireFinite(min_distance, min_distance > 0.0, "min_distance", "finite and > 0");
  RequireFinite(max_distance, max_distance > min_distance, "max_distance",
                "finite and > min_distance");
}

GazeController::GazeController(const model::KinematicTree& tree, GazeParams params)
    : tree_(&tree), params_(std::move(params)) {
  params_.Validate();
  left_ = tree.FindLink(params_.left_camera_link);
  right_ = tree.FindLink(params_.right_camera_link);
  AMBIDEX_THROW_UNLESS(left_ >= 0, InputError, "gaze: left camera link '{}' is not in {}",
                       params_.left_camera_link, tree.source());
  AMBIDEX_THROW_UNLESS(right_ >= 0, InputError, "gaze: right camera link '{}' is not in {}",
                       params_.right_camera_link, tree.source());
  n_ = static_cast<int>(params_.joints.size());
  lower_.setZero();
  upper_.setZero();
  vmax_.setZero();
  previous_.setZero();
  for (int i = 0; i < n_; ++i) {
    const std::string& name = params_.joints[static_cast<std::size_t>(i)];
    const int j = tree.FindJoint(name);
    AMBIDEX_THROW_UNLESS(j >= 0 && tree.joint(j).movable(), InputError,
                         "gaze: joint '{}' is not a movable joint of {}", name, tree.source());
    const model::Joint& joint = tree.joint(j);
    AMBIDEX_THROW_UNLESS(joint.type != model::JointType::kPrismatic, InputError,
                         "gaze: joint '{}' is prismatic; gaze joints turn the head", name);
    AMBIDEX_THROW_UNLESS(
        tree.IsAncestor(joint.child_link, left_) && tree.IsAncestor(joint.child_link, right_),
        InputError, "gaze: joint '{}' does not move both cameras ({}, {})", name,
        params_.left_camera_link, params_.right_camera_link);
    for (int k = 0; k < i; ++k)
      AMBIDEX_THROW_UNLESS(joints_[static_cast<std::size_t>(k)] != j, InputError,
                           "gaze: joint '{}' is listed twice", name);
    joints_[static_cast<std::size_t>(i)] = j;
    dofs_[static_cast<std::size_t>(i)] = joint.dof;
    lower_[i] = joint.limits.lower + params_.limit_margin;
    upper_[i] = joint.limits.upper - params_.limit_margin;
    AMBIDEX_THROW_UNLESS(lower_[i] < upper_[i], InputError,
                         "gaze: joint '{}' has no range inside limit_margin {}", name,
                         params_.limit_margin);
    vmax_[i] = params_.velocity_scale * tree.velocity_limits()[joint.dof];
    AMBIDEX_THROW_UNLESS(vmax_[i] > 0.0, InputError, "gaze: joint '{}' has no velocity limit",
                         name);
  }
  poses_.assign(static_cast<std::size_t>(tree.num_links()), Eigen::Isometry3d::Identity());
}

void GazeController::Reset() {
  previous_.setZero();
  tracking_ = false;
  pointing_error_ = 0.0;
  reason_ = "";
}

void GazeController::Hold(double dt, Eigen::Ref<Eigen::VectorXd> velocity) {
  AMBIDEX_ASSERT(velocity.size() == n_);
  const double step = std::isfinite(dt) && dt > 0.0 ? params_.max_acceleration * dt : 0.0;
  for (int i = 0; i < n_; ++i) {
    previous_[i] =
        std::isfinite(dt) && dt > 0.0 ? previous_[i] - std::clamp(previous_[i], -step, step) : 0.0;
    velocity[i] = previous_[i];
  }
  tracking_ = false;
}

GazeResult GazeController::Reject(const char* why, Eigen::Ref<Eigen::VectorXd> velocity) {
  velocity.setZero();
  previous_.setZero();
  tracking_ = false;
  reason_ = why;
  return GazeResult::kRejected;
}

void GazeController::Rig(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Vector3d& centre,
                         Eigen::Vector3d& axis) {
  tree_->ForwardKinematics(q, poses_);
  const Eigen::Isometry3d& l = poses_[static_cast<std::size_t>(left_)];
  const Eigen::Isometry3d& r = poses_[static_cast<std::size_t>(right_)];
  centre = 0.5 * (l.translation() + r.translation());
  axis = (l.linear().col(2) + r.linear().col(2)).normalized();
}

double GazeController::StoppingVelocity(double distance, double dt) const {
  // The largest v that stops within `distance` decelerating by a dt per step of dt:
  // v^2 / (2 a) + v dt / 2 = distance (so the envelope itself drops by exactly a dt per step).
  const double a = params_.max_acceleration;
  return -0.5 * a * dt + std::sqrt(0.25 * a * a * dt * dt + 2.0 * a * distance);
}

GazeResult GazeController::Update(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Vector3d& point,
                                  Eigen::Ref<Eigen::VectorXd> velocity) {
  AMBIDEX_ASSERT(velocity.size() == n_);
  if (!(std::isfinite(dt) && dt > 0.0)) return Reject("dt is not finite and > 0", velocity);
  if (q.size() != tree_->num_dofs() || !q.allFinite())
    return Reject("the believed configuration is not finite", velocity);
  if (!point.allFinite()) return Reject("the gaze point is not finite", velocity);
  Eigen::Vector3d centre, axis;
  Rig(q, centre, axis);
  const Eigen::Vector3d ray = point - centre;
  const double distance = ray.norm();
  if (!(distance >= params_.min_distance && distance <= params_.max_distance))
    return Reject("the gaze point is out of range (min_distance, max_distance)", velocity);
  reason_ = "";
  const Eigen::Vector3d d = ray / distance;
  const Eigen::Vector3d cross = axis.cross(d);
  const double s = cross.norm();
  const double angle = std::atan2(s, axis.dot(d));
  pointing_error_ = angle;

  // The wanted angular velocity across the optical axis, with hysteresis: tracking starts beyond
  // the deadband and ends inside half of it, so the head comes to rest instead of creeping.
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  tracking_ = tracking_ ? angle > 0.5 * params_.deadband : angle > params_.deadband;
  const bool tracking = tracking_;
  if (tracking) {
    Eigen::Vector3d u;
    if (s > 1e-12) {
      u = cross / s;
    } else {  // straight behind: any direction across the axis
      u = axis.unitOrthogonal();
    }
    omega = (params_.gain * angle) * u;
  }
  // Angular Jacobian of the rig, projected across the optical axis.
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - axis * axis.transpose();
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints> jac(3, n_);
  for (int i = 0; i < n_; ++i) {
    const model::Joint& joint = tree_->joint(joints_[static_cast<std::size_t>(i)]);
    jac.col(i) =
        across * (poses_[static_cast<std::size_t>(joint.child_link)].linear() * joint.axis);
  }
  // Damped least squares; a joint at its margin that would move further into it is taken out
  // and the rest re-solved.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1> x(n_);
  x.setZero();
  std::array<bool, kMaxJoints> held{};
  const double lambda2 = params_.damping * params_.damping;
  for (int pass = 0; pass <= n_ && tracking; ++pass) {
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJoints> free = jac;
    for (int i = 0; i < n_; ++i)
      if (held[static_cast<std::size_t>(i)]) free.col(i).setZero();
    const Eigen::Matrix3d a = free * free.transpose() + lambda2 * Eigen::Matrix3d::Identity();
    x.noalias() = free.transpose() * a.ldlt().solve(omega);
    bool changed = false;
    for (int i = 0; i < n_; ++i) {
      const int dof = dofs_[static_cast<std::size_t>(i)];
      if (held[static_cast<std::size_t>(i)]) continue;
      if ((x[i] > 0.0 && q[dof] >= upper_[i]) || (x[i] < 0.0 && q[dof] <= lower_[i])) {
        held[static_cast<std::size_t>(i)] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (int i = 0; i < n_; ++i)
    if (held[static_cast<std::size_t>(i)]) x[i] = 0.0;
  // Velocity limits (uniform scaling keeps the direction), the rate limit, then the position
  // limits: never faster toward a margin than stops there at max_acceleration, nor past it in
  // one step.
  double scale = 1.0;
  for (int i = 0; i < n_; ++i)
    if (std::abs(x[i]) > vmax_[i]) scale = std::min(scale, vmax_[i] / std::abs(x[i]));
  x *= scale;
  const double step = params_.max_acceleration * dt;
  for (int i = 0; i < n_; ++i) {
    const int dof = dofs_[static_cast<std::size_t>(i)];
    double v = previous_[i] + std::clamp(x[i] - previous_[i], -step, step);
    const double up = std::max(0.0, upper_[i] - q[dof]);
    const double down = std::max(0.0, q[dof] - lower_[i]);
    const double v_up = std::min({vmax_[i], StoppingVelocity(up, dt), up / dt});
    const double v_down = std::min({vmax_[i], StoppingVelocity(down, dt), down / dt});
    v = std::clamp(v, -v_down, v_up);
    previous_[i] = v;
    velocity[i] = v;
  }
  return tracking ? GazeResult::kTracking : GazeResult::kCentred;
}

}  // namespace ambidex::execution
