#include "components/grasp_task/head_aim.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Cholesky>

#include "framework/common/error.hpp"

namespace ambidex::grasp_task {
namespace {

/// The rig's centre and optical axis for the link poses of a configuration.
void Rig(const std::vector<Eigen::Isometry3d>& poses, int left, int right, Eigen::Vector3d& centre,
         Eigen::Vector3d& axis) {
  const Eigen::Isometry3d& l = poses[static_cast<std::size_t>(left)];
  const Eigen::Isometry3d& r = poses[static_cast<std::size_t>(right)];
  centre = 0.5 * (l.translation() + r.translation());
  axis = (l.linear().col(2) + r.linear().col(2)).normalized();
}

}  // namespace

HeadAim::HeadAim(const model::KinematicTree& tree, std::vector<std::string> joints,
                 const std::string& left_camera_link, const std::string& right_camera_link)
    : tree_(&tree) {
  left_ = tree.LinkIndex(left_camera_link);
  right_ = tree.LinkIndex(right_camera_link);
  for (const std::string& name : joints) {
    const int dof = tree.DofIndex(name);  // throws naming an unknown or fixed joint
    joints_.push_back(tree.JointIndex(name));
    dofs_.push_back(dof);
  }
}

double HeadAim::Error(const Eigen::VectorXd& q, const Eigen::Vector3d& point) const {
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_->num_links()));
  tree_->ForwardKinematics(q, poses);
  Eigen::Vector3d centre, axis;
  Rig(poses, left_, right_, centre, axis);
  const Eigen::Vector3d d = (point - centre).normalized();
  return std::atan2(axis.cross(d).norm(), axis.dot(d));
}

HeadAimResult HeadAim::Solve(const Eigen::VectorXd& q0, const Eigen::Vector3d& point,
                             double tolerance, double margin) const {
  HeadAimResult out;
  const int n = static_cast<int>(joints_.size());
  Eigen::VectorXd q = q0;
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_->num_links()));
  Eigen::Matrix3Xd jac(3, n);
  for (int it = 0; it < 100; ++it) {
    tree_->ForwardKinematics(q, poses);
    Eigen::Vector3d centre, axis;
    Rig(poses, left_, right_, centre, axis);
    const Eigen::Vector3d d = (point - centre).normalized();
    const Eigen::Vector3d cross = axis.cross(d);
    const double angle = std::atan2(cross.norm(), axis.dot(d));
    if (it == 0) out.initial_error = angle;
    out.error = angle;
    if (angle <= tolerance) break;
    const Eigen::Vector3d omega = angle * cross.normalized();
    const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - axis * axis.transpose();
    for (int i = 0; i < n; ++i) {
      const model::Joint& joint = tree_->joint(joints_[static_cast<std::size_t>(i)]);
      jac.col(i) =
          across * (poses[static_cast<std::size_t>(joint.child_link)].linear() * joint.axis);
    }
    const Eigen::Matrix3d a = jac * jac.transpose() + 1e-4 * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd dq = jac.transpose() * a.ldlt().solve(omega);
    for (int i = 0; i < n; ++i) {
      const int dof = dofs_[static_cast<std::size_t>(i)];
      q[dof] = std::clamp(q[dof] + std::clamp(dq[i], -0.3, 0.3),
                          tree_->lower_limits()[dof] + margin, tree_->upper_limits()[dof] - margin);
    }
  }
  out.ok = std::isfinite(out.error) && out.error <= tolerance;
  out.q = std::move(q);
  return out;
}

}  // namespace ambidex::grasp_task
