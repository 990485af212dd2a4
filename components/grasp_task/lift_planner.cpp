#include "components/grasp_task/lift_planner.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "framework/common/error.hpp"
#include "framework/robotics/model/chain.hpp"

namespace ambidex::grasp_task {
namespace {

constexpr double kDamping = 0.01;         // lambda of (J J^T + lambda^2 I)
constexpr double kMaxSubstepJoint = 0.1;  // rad per iteration
constexpr double kCentering = 0.02;       // null-space gain towards the middle of the ranges
constexpr int kIterations = 40;           // per substep
constexpr double kConverged = 2e-4;       // m, position error that ends a substep

/// The rotation from `from` to `to` as angle * axis.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::AngleAxisd aa(to * from.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

void LiftParams::Validate() const {
  if (!std::isfinite(height) || height <= 0.0 || height > 0.5)
    throw InputError(fmt::format("lift: height must be in (0, 0.5] m (got {})", height));
  if (!std::isfinite(min_height) || min_height <= 0.0 || min_height > height)
    throw InputError(fmt::format("lift: min_height must be in (0, height] m (got {})", min_height));
  if (steps < 1 || steps > 100)
    throw InputError(fmt::format("lift: steps must be in [1, 100] (got {})", steps));
  if (!std::isfinite(max_joint_step) || max_joint_step <= 0.0)
    throw InputError(fmt::format("lift: max_joint_step must be > 0 (got {})", max_joint_step));
  if (!up.allFinite() || up.norm() < 1e-9) throw InputError("lift: up must be a non-zero vector");
  for (double t : tilts) {
    if (!std::isfinite(t) || t <= 0.0 || t >= 1.5)
      throw InputError(fmt::format("lift: tilts must be in (0, 1.5) rad (got {})", t));
  }
  if (!std::isfinite(limit_margin) || limit_margin < 0.0 || limit_margin > 0.3)
    throw InputError(
        fmt::format("lift: limit_margin must be in [0, 0.3] rad (got {})", limit_margin));
  if (!std::isfinite(position_tolerance) || position_tolerance <= 0.0)
    throw InputError(
        fmt::format("lift: position_tolerance must be > 0 (got {})", position_tolerance));
  if (!std::isfinite(orientation_tolerance) || orientation_tolerance <= 0.0)
    throw InputError(
        fmt::format("lift: orientation_tolerance must be > 0 (got {})", orientation_tolerance));
  if (!std::isfinite(orientation_weight) || orientation_weight < 0.0)
    throw InputError(
        fmt::format("lift: orientation_weight must be >= 0 (got {})", orientation_weight));
  if (!std::isfinite(resolution) || resolution <= 0.0 || resolution > height)
    throw InputError(fmt::format("lift: resolution must be in (0, height] m (got {})", resolution));
}

LiftPlanner::LiftPlanner(const std::string& urdf, const std::string& end_effectors,
                         LiftParams params)
    : params_(std::move(params)) {
  params_.Validate();
  params_.up.normalize();
  tree_ = std::make_unique<const model::KinematicTree>(model::KinematicTree::FromUrdfFile(urdf));
  eefs_ = std::make_unique<const model::EndEffectorSet>(
      model::EndEffectorSet::Load(end_effectors, *tree_));
}

LiftPlanner::~LiftPlanner() = default;

bool LiftPlanner::FollowLine(const model::Chain& chain, const Eigen::VectorXd& q_full,
                             const Eigen::Vector3d& direction, double height,
                             std::vector<double>& waypoints, std::string& reason) const {
  const int n = chain.size();
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_->num_links()));
  tree_->ForwardKinematics(q_full, poses);
  const Eigen::Isometry3d root = poses[static_cast<std::size_t>(chain.root_link())];
  Eigen::VectorXd q(n);
  chain.Gather(q_full, q);
  q = q.cwiseMax(chain.lower_limits()).cwiseMin(chain.upper_limits());
  // Bounds of the lift: limit_margin inside the limits, or where a joint already is.
  const Eigen::VectorXd lo =
      (chain.lower_limits().array() + params_.limit_margin).matrix().cwiseMin(q);
  const Eigen::VectorXd hi =
      (chain.upper_limits().array() - params_.limit_margin).matrix().cwiseMax(q);
  const Eigen::VectorXd mid = 0.5 * (chain.lower_limits() + chain.upper_limits());
  const Eigen::VectorXd range =
      (chain.upper_limits() - chain.lower_limits()).cwiseMax(Eigen::VectorXd::Constant(n, 1e-3));

  const Eigen::Isometry3d tcp0 = chain.TipPose(q);  // chain root frame
  const Eigen::Vector3d dir = root.linear().transpose() * direction;
  const double w = params_.orientation_weight;
  const int per_step =
      std::max(1, static_cast<int>(std::ceil(height / params_.steps / params_.resolution)));
  const int substeps = per_step * params_.steps;

  waypoints.assign(q.data(), q.data() + n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac(6, n);
  Eigen::VectorXd dq(n), z(n), previous = q;
  std::vector<bool> frozen(static_cast<std::size_t>(n));
  for (int s = 1; s <= substeps; ++s) {
    const Eigen::Vector3d target = tcp0.translation() + dir * (height * s / substeps);
    Eigen::Isometry3d tip;
    for (int it = 0; it < kIterations; ++it) {
      chain.Jacobian(q, jac, &tip);
      const Eigen::Vector3d ep = target - tip.translation();
      if (ep.norm() < kConverged) break;
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = ep;
      e.tail<3>() = w * RotationError(tcp0.linear(), tip.linear());
      jac.bottomRows<3>() *= w;
      std::fill(frozen.begin(), frozen.end(), false);
      // Clamping: a joint that would leave its bounds is frozen and the step solved again.
      for (int pass = 0; pass <= n; ++pass) {
        Eigen::Matrix<double, 6, Eigen::Dynamic> jf = jac;
        for (int j = 0; j < n; ++j) {
          if (frozen[static_cast<std::size_t>(j)]) jf.col(j).setZero();
        }
        Eigen::Matrix<double, 6, 6> a = jf * jf.transpose();
        a.diagonal().array() += kDamping * kDamping;
        const Eigen::Matrix<double, 6, 6> a_inv = a.inverse();
        dq = jf.transpose() * (a_inv * e);
        // Null-space pull towards the middle of the ranges (free joints only).
        for (int j = 0; j < n; ++j) {
          z[j] = frozen[static_cast<std::size_t>(j)]
                     ? 0.0
                     : -kCentering * (q[j] - mid[j]) / (range[j] * range[j]);
        }
        dq += z - jf.transpose() * (a_inv * (jf * z));
        const double largest = dq.cwiseAbs().maxCoeff();
        if (largest > kMaxSubstepJoint) dq *= kMaxSubstepJoint / largest;
        bool clamped = false;
        for (int j = 0; j < n; ++j) {
          if (frozen[static_cast<std::size_t>(j)]) continue;
          if (q[j] + dq[j] < lo[j] || q[j] + dq[j] > hi[j]) {
            frozen[static_cast<std::size_t>(j)] = true;
            clamped = true;
          }
        }
        if (!clamped) break;
      }
      q = (q + dq).cwiseMax(lo).cwiseMin(hi);
    }
    tip = chain.TipPose(q);
    const double ep = (target - tip.translation()).norm();
    const double eo = RotationError(tcp0.linear(), tip.linear()).norm();
    const double rise = 100.0 * height * s / substeps;
    if (ep > params_.position_tolerance) {
      reason = fmt::format(
          "no lift within the joint limits {:.1f} cm above the grasp ({:.1f} mm "
          "off the line)",
          rise, 1e3 * ep);
      return false;
    }
    if (eo > params_.orientation_tolerance) {
      reason = fmt::format("the hand would turn {:.2f} rad by {:.1f} cm above the grasp", eo, rise);
      return false;
    }
    if (s % per_step == 0) {
      const double step = (q - previous).cwiseAbs().maxCoeff();
      if (step > params_.max_joint_step) {
        reason = fmt::format("the lift moves a joint {:.2f} rad between waypoints {} and {}", step,
                             s / per_step - 1, s / per_step);
        return false;
      }
      previous = q;
      waypoints.insert(waypoints.end(), q.data(), q.data() + n);
    }
  }
  return true;
}

bool LiftPlanner::Plan(const std::string& eef, std::span<const std::string> joints,
                       std::span<const std::string> state_names,
                       std::span<const double> state_positions,
                       std::vector<std::string>& lift_joints, std::vector<double>& waypoints,
                       std::string& reason) const {
  waypoints.clear();
  lift_joints.clear();
  const model::EndEffector* e = eefs_->Find(eef);
  if (e == nullptr) {
    reason = fmt::format("unknown end effector '{}'", eef);
    return false;
  }
  if (state_names.size() != state_positions.size()) {
    reason = fmt::format("joint state has {} names but {} positions", state_names.size(),
                         state_positions.size());
    return false;
  }
  std::vector<model::Chain> chains;
  try {
    chains.push_back(joints.empty() ? eefs_->MakeChain(*tree_, eef, false)
                                    : model::Chain::FromJoints(*tree_, joints, e->tcp_link));
    if (params_.allow_hip) {
      model::Chain hip = eefs_->MakeChain(*tree_, eef, true);
      if (hip.size() > chains.front().size()) chains.push_back(std::move(hip));
    }
  } catch (const std::exception& ex) {
    reason = ex.what();
    return false;
  }
  // The believed full configuration; chain joints must be measured.
  Eigen::VectorXd q = tree_->NeutralConfiguration();
  std::vector<bool> seen(static_cast<std::size_t>(tree_->num_dofs()), false);
  for (std::size_t i = 0; i < state_names.size(); ++i) {
    const int joint = tree_->FindJoint(state_names[i]);
    if (joint < 0 || !tree_->joint(joint).movable()) continue;
    const int dof = tree_->DofIndex(state_names[i]);
    if (!std::isfinite(state_positions[i])) {
      reason = fmt::format("joint state of '{}' is not finite", state_names[i]);
      return false;
    }
    q[dof] = state_positions[i];
    seen[static_cast<std::size_t>(dof)] = true;
  }
  for (int dof : chains.front().dofs()) {
    if (!seen[static_cast<std::size_t>(dof)]) {
      reason = fmt::format("joint state has no '{}'", tree_->dof_joint(dof).name);
      return false;
    }
  }

  // Lift directions: straight up, then tilted towards the body and outwards.
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_->num_links()));
  tree_->ForwardKinematics(q, poses);
  const Eigen::Vector3d tcp =
      poses[static_cast<std::size_t>(chains.front().tip_link())].translation();
  const Eigen::Vector3d& up = params_.up;
  Eigen::Vector3d horizontal = tcp - up * up.dot(tcp);
  Eigen::Vector3d back =
      horizontal.norm() > 1e-6 ? Eigen::Vector3d(-horizontal.normalized()) : up.unitOrthogonal();
  Eigen::Vector3d out = up.cross(back);  // sideways; point it away from the body's midline
  if (out.dot(tcp) < 0.0) out = -out;
  std::vector<Eigen::Vector3d> directions = {up};
  for (double t : params_.tilts) {
    directions.push_back(std::cos(t) * up + std::sin(t) * back);
    directions.push_back(std::cos(t) * up + std::sin(t) * out);
  }
  std::vector<double> heights = {params_.height};
  if (params_.min_height < params_.height) heights.push_back(params_.min_height);

  std::string first;
  for (const model::Chain& chain : chains) {
    bool measured = true;
    for (int dof : chain.dofs())
      measured = measured && seen[static_cast<std::size_t>(dof)];
    if (!measured) continue;  // the hip is not in the joint state: arm only
    for (double h : heights) {
      for (const Eigen::Vector3d& d : directions) {
        std::string why;
        if (FollowLine(chain, q, d, h, waypoints, why)) {
          lift_joints = chain.joint_names();
          return true;
        }
        if (first.empty()) first = why;
      }
    }
  }
  waypoints.clear();
  reason = first;
  return false;
}

}  // namespace ambidex::grasp_task
