#pragma once
/// @file
/// A serial chain of a kinematic tree (root link -> tip link): the joint set a planner or an IK
/// solver works in, with fast forward kinematics and the tip Jacobian in chain coordinates.
///
/// Why a separate object: the planner's hot loop evaluates one arm (7 or 10 joints) millions of
/// times. The chain folds every fixed joint into the next movable joint's transform and turns
/// every joint frame so that it rotates about (or slides along) its local z. One joint then
/// costs one 3x3 by 3x3 product, a few multiply-adds and a sincos, whatever the URDF's axes.
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::model {

/// The movable joints on the path from `root_link` to `tip_link`, in order. "Chain-local"
/// configurations have size() entries in that order; "full" configurations are the tree's.
class Chain final {
 public:
  /// The chain of the tree path root -> tip.
  /// @throws InputError when a link is unknown or `root` is not an ancestor of `tip`.
  static Chain FromLinks(const KinematicTree& tree, std::string_view root_link,
                         std::string_view tip_link);
  /// The chain whose movable joints are exactly `joints` (in that order), ending at `tip_link`;
  /// its root is the parent link of the first joint.
  /// @throws InputError naming the joint when a joint is unknown or fixed, or when `joints` are
  ///   not the movable joints of the path from the first one's parent link to `tip_link`.
  static Chain FromJoints(const KinematicTree& tree, std::span<const std::string> joints,
                          std::string_view tip_link);

  int size() const { return static_cast<int>(dofs_.size()); }
  int root_link() const { return root_; }
  int tip_link() const { return tip_; }
  /// Tree configuration index of each chain joint.
  const std::vector<int>& dofs() const { return dofs_; }
  /// Tree joint index of each chain joint.
  const std::vector<int>& joints() const { return joints_; }
  /// Links of the path, root excluded, tip included, parents first.
  const std::vector<int>& path_links() const { return path_links_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// Column of tree joint `joint` in this chain, or -1.
  int ColumnOfJoint(int joint) const { return column_of_joint_[joint]; }
  /// Chain-local position limits.
  const Eigen::VectorXd& lower_limits() const { return lower_; }
  const Eigen::VectorXd& upper_limits() const { return upper_; }
  const Eigen::VectorXd& velocity_limits() const { return velocity_; }

  /// Copies the chain's entries of a full configuration into `q_chain` (size()). Real-time safe.
  void Gather(const Eigen::Ref<const Eigen::VectorXd>& q_full,
              Eigen::Ref<Eigen::VectorXd> q_chain) const;
  /// Writes `q_chain` into the chain's entries of a full configuration. Real-time safe.
  void Scatter(const Eigen::Ref<const Eigen::VectorXd>& q_chain,
               Eigen::Ref<Eigen::VectorXd> q_full) const;

  /// Pose of the tip link in the root link's frame. @param q chain-local. Real-time safe.
  Eigen::Isometry3d TipPose(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Geometric Jacobian of the tip origin (6 x size(), linear on top) in the root link's frame,
  /// and optionally the tip pose. @param q chain-local. Real-time safe.
  void Jacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian,
                Eigen::Isometry3d* tip_pose = nullptr) const;

  /// Poses of the child link of every chain joint, then the tip (size() + 1 poses), in the root
  /// link's frame. @param q chain-local. Real-time safe.
  void JointLinkPoses(const Eigen::Ref<const Eigen::VectorXd>& q,
                      std::span<Eigen::Isometry3d> poses) const;

 private:
  /// One movable joint in the z-aligned frames: T = [rotation | translation] * Rz(q) (or Tz(q)).
  struct Segment {
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    /// z-aligned frame -> true child link frame (rotation only).
    Eigen::Matrix3d to_link;
    bool prismatic = false;
    /// When `rotation` is a signed permutation (the common case of DH-style models: multiples
    /// of 90 degrees), column k of rotation is sign[k] * unit(perm[k]) and W * rotation is a
    /// column shuffle instead of a 3x3 product.
    bool permutation = false;
    int perm[3] = {0, 1, 2};
    double sign[3] = {1.0, 1.0, 1.0};
  };

  Chain(const KinematicTree& tree, int root, int tip);

  int root_ = 0;
  int tip_ = 0;
  std::vector<int> dofs_;
  std::vector<int> joints_;
  std::vector<int> path_links_;
  std::vector<int> column_of_joint_;
  std::vector<std::string> joint_names_;
  std::vector<Segment> segments_;
  Eigen::Matrix3d tip_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d tip_translation_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd lower_, upper_, velocity_;
};

}  // namespace ambidex::model
