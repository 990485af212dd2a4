#pragma once
/// @file
/// A robot's kinematic tree, read from a URDF: links with their collision primitives and
/// inertials, joints with limits, forward kinematics of every link and geometric Jacobians.
///
/// Why a tree of our own instead of urdfdom's model: urdfdom keeps names, shared pointers and
/// quaternions; the planners and the collision checker need the poses of ~40 links many
/// thousand times per query. Here everything is resolved to indices once, the fixed transforms
/// are precomputed as a 3x3 rotation plus a translation, and the hot-path calls write into
/// caller-owned buffers (no allocation). For a single chain (one arm, optionally with the hip)
/// see chain.hpp, which is faster still.
///
/// Conventions: link 0 is the root (`base_link` for ARMAR-III); links are stored parents first
/// (a link's parent has a smaller index); every non-root link has exactly one parent joint.
/// The configuration vector q has one entry per movable joint ("dof"), in link order; fixed
/// joints have no dof. Poses are in the root link's frame. Jacobians are 6 x n, linear velocity
/// on top of angular velocity, both in the root frame (geometric Jacobian).
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::model {

class Chain;

/// Joint kinds of URDF that Ambidex models (floating and planar joints are rejected).
enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

/// Limits of one joint, as in the URDF `<limit>`; continuous joints have infinite bounds.
struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();  ///< rad or m
  double upper = std::numeric_limits<double>::infinity();   ///< rad or m
  double velocity = 0.0;                                    ///< rad/s or m/s
  double effort = 0.0;                                      ///< N m or N
};

/// One URDF joint, resolved to link indices.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  /// Parent link frame -> child link frame at q = 0 (URDF `<origin>`).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  /// Unit axis in the child link frame (URDF `<axis>`; unused for fixed joints).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  JointLimits limits;
  /// Index into the configuration vector; -1 for fixed joints.
  int dof = -1;

  bool movable() const { return type != JointType::kFixed; }
};

/// Mass properties of a link, in the link frame (URDF `<inertial>`; zero when absent).
struct Inertial {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  /// Inertia about the centre of mass, in the link frame's axes.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

/// One URDF link.
struct Link {
  std::string name;
  int parent_link = -1;   ///< -1 for the root
  int parent_joint = -1;  ///< -1 for the root
  std::vector<int> child_links;
  /// Collision primitives (URDF `<collision>` box / cylinder / sphere) in the link frame.
  std::vector<geometry::PlacedShape> collision;
  /// Their `<collision name>`s, one per entry of `collision` ("" when unnamed): how a robot's
  /// files name single shapes, e.g. the contact shapes of a hand (end_effector_set.hpp).
  std::vector<std::string> collision_names;
  Inertial inertial;
};

/// The kinematic tree of a robot. Immutable after loading; every const method is thread-safe.
class KinematicTree final {
 public:
  /// Reads a URDF file.
  /// @throws InputError naming the file, the line and the joint or link when the file is missing
  ///   or not XML, a joint names an unknown link, a revolute/prismatic joint has no `<limit>`,
  ///   the robot is not one tree (several roots, a loop), it uses a mesh or a floating/planar
  ///   joint, or a number is not finite or physically meaningless (a negative mass or size,
  ///   limits lower > upper, ...: urdf_checks.hpp).
  static KinematicTree FromUrdfFile(const std::string& path);
  /// Reads a URDF document from memory; `source` names it in error messages.
  /// @throws InputError as FromUrdfFile().
  static KinematicTree FromUrdfString(const std::string& xml, const std::string& source);

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_dofs() const { return static_cast<int>(dof_joints_.size()); }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(int i) const { return links_[i]; }
  const Joint& joint(int i) const { return joints_[i]; }
  /// The joint that owns configuration entry `dof`.
  const Joint& dof_joint(int dof) const { return joints_[dof_joints_[dof]]; }

  /// Index of a link or joint by name; -1 when absent.
  int FindLink(std::string_view name) const;
  int FindJoint(std::string_view name) const;
  /// Index of a link or joint by name.
  /// @throws InputError "unknown link 'x' in <source>" when absent.
  int LinkIndex(std::string_view name) const;
  int JointIndex(std::string_view name) const;
  /// Configuration index of a movable joint.
  /// @throws InputError when the joint is unknown or fixed.
  int DofIndex(std::string_view joint_name) const;

  /// Per-dof limits (vectors of size num_dofs()).
  const Eigen::VectorXd& lower_limits() const { return lower_; }
  const Eigen::VectorXd& upper_limits() const { return upper_; }
  const Eigen::VectorXd& velocity_limits() const { return velocity_; }
  const Eigen::VectorXd& effort_limits() const { return effort_; }
  /// True when every entry of q is within the position limits (inclusive, with `tolerance`).
  bool WithinLimits(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance = 0.0) const;

  /// True when link `ancestor` is `link` or lies on the path from `link` to the root.
  bool IsAncestor(int ancestor, int link) const;

  /// Poses of every link in the root frame.
  /// @param q configuration, size num_dofs().
  /// @param poses output, size num_links(); poses[0] is set to the identity.
  /// Real-time safe (no allocation).
  void ForwardKinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                         std::span<Eigen::Isometry3d> poses) const;

  /// Updates only the poses of the links on `chain`'s path (root excluded, tip included),
  /// from poses[chain.root_link()], which must already be valid.
  /// @param q full configuration, size num_dofs(). Real-time safe.
  void ForwardKinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                         std::span<Eigen::Isometry3d> poses) const;

  /// Geometric Jacobian (6 x chain.size(), linear on top, root frame) of a point fixed to
  /// `link`, with respect to the joints of `chain`; columns of joints that do not move `link`
  /// are zero.
  /// @param poses link poses from ForwardKinematics() for the configuration of interest.
  /// @param point_in_link the point, in the link frame (default: the link origin).
  /// Real-time safe.
  void Jacobian(const Chain& chain, int link, std::span<const Eigen::Isometry3d> poses,
                Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian,
                const Eigen::Vector3d& point_in_link = Eigen::Vector3d::Zero()) const;

  /// A configuration of zeros, clamped into the limits.
  Eigen::VectorXd NeutralConfiguration() const;

 private:
  friend class Chain;
  friend class TreeBuilder;

  /// One precomputed step of the FK loop: child link pose from parent link pose.
  struct Step {
    Eigen::Matrix3d rotation;     ///< origin rotation
    Eigen::Vector3d translation;  ///< origin translation
    Eigen::Vector3d axis;
    int parent = 0;
    int child = 0;
    int dof = -1;
    JointType type = JointType::kFixed;
    /// 0, 1, 2: the axis is +-x, +-y, +-z (sign in axis_sign); 3: a general axis.
    int axis_kind = 3;
    double axis_sign = 1.0;
    /// `rotation` is a signed permutation: column k = sign[k] * unit(perm[k]).
    bool permutation = false;
    int perm[3] = {0, 1, 2};
    double sign[3] = {1.0, 1.0, 1.0};
  };

  void Finalize();
  static void StepPose(const Step& s, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Isometry3d& parent, Eigen::Isometry3d& child);

  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> dof_joints_;
  std::vector<Step> steps_;  ///< one per joint, in child-link order
  Eigen::VectorXd lower_, upper_, velocity_, effort_;
};

}  // namespace ambidex::model
