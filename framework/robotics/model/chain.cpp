#include "framework/robotics/model/chain.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"

namespace ambidex::model {
namespace {

/// A rotation whose z axis is `axis` (unit).
Eigen::Matrix3d AlignZ(const Eigen::Vector3d& axis) {
  if (axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-12)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d helper =
      std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(axis).normalized();
  Eigen::Matrix3d a;
  a.col(0) = x;
  a.col(1) = axis.cross(x);
  a.col(2) = axis;
  return a;
}

}  // namespace

Chain::Chain(const KinematicTree& tree, int root, int tip) : root_(root), tip_(tip) {
  for (int l = tip; l != root; l = tree.link(l).parent_link) {
    if (l <= 0) {
      throw InputError(fmt::format("link '{}' is not an ancestor of link '{}' in {}",
                                   tree.link(root).name, tree.link(tip).name, tree.source()));
    }
    path_links_.push_back(l);
  }
  std::reverse(path_links_.begin(), path_links_.end());
  column_of_joint_.assign(tree.num_joints(), -1);

  // Pending transform from the last z-aligned frame to the current link frame.
  Eigen::Matrix3d pending_r = Eigen::Matrix3d::Identity();
  Eigen::Vector3d pending_t = Eigen::Vector3d::Zero();
  for (int l : path_links_) {
    const int ji = tree.link(l).parent_joint;
    const Joint& j = tree.joint(ji);
    const Eigen::Matrix3d o_r = j.origin.linear();
    const Eigen::Vector3d o_t = j.origin.translation();
    if (!j.movable()) {
      pending_t += pending_r * o_t;
      pending_r = pending_r * o_r;
      continue;
    }
    const Eigen::Matrix3d align = AlignZ(j.axis);
    Segment s;
    s.translation = pending_t + pending_r * o_t;
    s.rotation = pending_r * o_r * align;
    s.to_link = align.transpose();
    s.prismatic = j.type == JointType::kPrismatic;
    s.permutation = true;
    for (int c = 0; c < 3 && s.permutation; ++c) {
      int nonzero = 0;
      for (int r = 0; r < 3; ++r) {
        const double v = s.rotation(r, c);
        if (std::abs(std::abs(v) - 1.0) < 1e-9) {
          s.perm[c] = r;
          s.sign[c] = v > 0 ? 1.0 : -1.0;
          ++nonzero;
        } else if (std::abs(v) > 1e-9) {
          nonzero = 2;
        }
      }
      s.permutation = nonzero == 1;
    }
    if (s.permutation) {
      // Snap to the exact permutation so both code paths give the same numbers.
      s.rotation.setZero();
      for (int c = 0; c < 3; ++c)
        s.rotation(s.perm[c], c) = s.sign[c];
    }
    segments_.push_back(s);
    column_of_joint_[ji] = static_cast<int>(dofs_.size());
    dofs_.push_back(j.dof);
    joints_.push_back(ji);
    joint_names_.push_back(j.name);
    pending_r = align.transpose();
    pending_t.setZero();
  }
  tip_rotation_ = pending_r;
  tip_translation_ = pending_t;
  const int n = size();
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  for (int k = 0; k < n; ++k) {
    lower_[k] = tree.lower_limits()[dofs_[k]];
    upper_[k] = tree.upper_limits()[dofs_[k]];
    velocity_[k] = tree.velocity_limits()[dofs_[k]];
  }
}

Chain Chain::FromLinks(const KinematicTree& tree, std::string_view root_link,
                       std::string_view tip_link) {
  return Chain(tree, tree.LinkIndex(root_link), tree.LinkIndex(tip_link));
}

Chain Chain::FromJoints(const KinematicTree& tree, std::span<const std::string> joints,
                        std::string_view tip_link) {
  if (joints.empty()) throw InputError("a chain needs at least one joint");
  const int tip = tree.LinkIndex(tip_link);
  for (const std::string& name : joints) {
    const int j = tree.JointIndex(name);
    if (!tree.joint(j).movable()) {
      throw InputError(
          fmt::format("joint '{}' in {} is fixed: not a chain joint", name, tree.source()));
    }
  }
  const Joint& first = tree.joint(tree.JointIndex(joints.front()));
  if (!tree.IsAncestor(first.child_link, tip)) {
    throw InputError(fmt::format("joint '{}' does not move link '{}' in {}", joints.front(),
                                 tip_link, tree.source()));
  }
  Chain chain(tree, first.parent_link, tip);
  const std::vector<std::string>& path = chain.joint_names();
  for (size_t k = 0; k < std::max(path.size(), joints.size()); ++k) {
    if (k >= joints.size() || k >= path.size() || path[k] != joints[k]) {
      throw InputError(fmt::format(
          "joints [{}] are not the movable joints of the path to '{}' in {} (expected [{}])",
          fmt::join(joints, ", "), tip_link, tree.source(), fmt::join(path, ", ")));
    }
  }
  return chain;
}

void Chain::Gather(const Eigen::Ref<const Eigen::VectorXd>& q_full,
                   Eigen::Ref<Eigen::VectorXd> q_chain) const {
  AMBIDEX_ASSERT(q_chain.size() == size());
  for (int k = 0; k < size(); ++k)
    q_chain[k] = q_full[dofs_[k]];
}

void Chain::Scatter(const Eigen::Ref<const Eigen::VectorXd>& q_chain,
                    Eigen::Ref<Eigen::VectorXd> q_full) const {
  AMBIDEX_ASSERT(q_chain.size() == size());
  for (int k = 0; k < size(); ++k)
    q_full[dofs_[k]] = q_chain[k];
}

namespace {

/// Advances (w, p) over one z-aligned segment at joint value q.
template <typename Segment>
inline void Advance(const Segment& s, double q, Eigen::Matrix3d& w, Eigen::Vector3d& p) {
  p.noalias() += w * s.translation;
  Eigen::Matrix3d a;
  if (s.permutation) {
    for (int c = 0; c < 3; ++c)
      a.col(c) = s.sign[c] * w.col(s.perm[c]);
  } else {
    a.noalias() = w * s.rotation;
  }
  if (s.prismatic) {
    p.noalias() += a.col(2) * q;
    w = a;
    return;
  }
  const double c = std::cos(q), sn = std::sin(q);
  w.col(0) = c * a.col(0) + sn * a.col(1);
  w.col(1) = c * a.col(1) - sn * a.col(0);
  w.col(2) = a.col(2);
}

}  // namespace

Eigen::Isometry3d Chain::TipPose(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  AMBIDEX_ASSERT(q.size() == size());
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < size(); ++k)
    Advance(segments_[k], q[k], w, p);
  Eigen::Isometry3d tip;
  tip.translation() = p + w * tip_translation_;
  tip.linear().noalias() = w * tip_rotation_;
  tip.makeAffine();
  return tip;
}

void Chain::Jacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                     Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian,
                     Eigen::Isometry3d* tip_pose) const {
  AMBIDEX_ASSERT(q.size() == size());
  AMBIDEX_ASSERT(jacobian.cols() == size());
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  // First pass: joint origins (top) and axes (bottom) into the Jacobian's own storage.
  for (int k = 0; k < size(); ++k) {
    Advance(segments_[k], q[k], w, p);
    jacobian.col(k).head<3>() = p;
    jacobian.col(k).tail<3>() = w.col(2);
  }
  const Eigen::Vector3d tip = p + w * tip_translation_;
  for (int k = 0; k < size(); ++k) {
    const Eigen::Vector3d z = jacobian.col(k).tail<3>();
    if (segments_[k].prismatic) {
      jacobian.col(k).head<3>() = z;
      jacobian.col(k).tail<3>().setZero();
    } else {
      const Eigen::Vector3d r = tip - jacobian.col(k).head<3>();
      jacobian.col(k).head<3>() = z.cross(r);
    }
  }
  if (tip_pose != nullptr) {
    tip_pose->translation() = tip;
    tip_pose->linear().noalias() = w * tip_rotation_;
    tip_pose->makeAffine();
  }
}

void Chain::JointLinkPoses(const Eigen::Ref<const Eigen::VectorXd>& q,
                           std::span<Eigen::Isometry3d> poses) const {
  AMBIDEX_ASSERT(q.size() == size());
  AMBIDEX_ASSERT(static_cast<int>(poses.size()) >= size() + 1);
  Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < size(); ++k) {
    Advance(segments_[k], q[k], w, p);
    poses[k].translation() = p;
    poses[k].linear().noalias() = w * segments_[k].to_link;
    poses[k].makeAffine();
  }
  poses[size()].translation() = p + w * tip_translation_;
  poses[size()].linear().noalias() = w * tip_rotation_;
  poses[size()].makeAffine();
}

}  // namespace ambidex::model
