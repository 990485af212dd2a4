#pragma once
/// @file
/// How far the links of a planning chain can move along an edge, for clearance-based edge checks
/// (RobotStateValidatorParams::motion_bound, CollisionChecker::FreeTime).
///
/// Why configuration-dependent: a bound on each point's distance from each joint axis that holds in
/// every configuration (MotionBound::per_unit) adds up the joints' contributions by the triangle
/// inequality, and an arm hanging down is much closer to its shoulder's axes than the arm's
/// length. At the checked configuration the motion is known exactly from the link poses: when
/// the joints move along q + s * delta, a point p of link l has velocity
///   v_p = sum_j delta_j u_j x (p - o_j)   (delta_j u_j for a prismatic joint),
/// and a point of a sphere (centre c, radius r) of the link moves at most |v_c| + r |omega| with
/// omega = sum_j delta_j u_j (revolute joints). Along the motion v_p changes: its derivative is
/// bounded by sum_{j, k} |delta_j| |delta_k| dist(p, axis_max(j, k)) (the rotation of axis j by
/// the joints before it, and the motion of p by the joints after it), and those distances by
/// per_unit in every configuration. So, for every |s| <= tau,
///   |p(s) - p(0)| <= tau * A_l + tau^2 * B_l,
///   A_l = max over l's spheres of |v_c| + r |omega|  (at the checked configuration),
///   B_l = 1/2 sum_{j, k} |delta_j| |delta_k| per_unit[max(j, k), l].
/// Relative to the frame that joints 0 .. m - 1 move rigidly (and m onward do not), the same sums
/// run over j, k >= m: two links of one chain move relative to each other only through the joints
/// between them (a self pair), and links the chain does not move have no motion at all.
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/collision/robot_collision_model.hpp"

namespace ambidex::collision {

/// The motion model of a planning chain with `dof` joints and `num_links` links.
struct MotionBound {
  /// per_unit[j * num_links + l] bounds how far any point of link l's shapes moves per unit of
  /// joint j (metres per radian, or per metre for a prismatic joint) in every configuration; 0
  /// for links joint j does not move. Required (empty: no clearance-based edge checks).
  std::vector<double> per_unit;
  /// A chain joint's axis, fixed in the frame of link `link` (which moves with the joint).
  struct Axis {
    std::size_t link = 0;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();       ///< on the axis, link frame
    Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit, link frame
    bool prismatic = false;
  };
  /// Optional (then per_unit alone bounds the motion): one axis per joint, in chain order (from
  /// the root), and depth[l] = the number of chain joints that move link l; they must be joints
  /// 0 .. depth[l] - 1 (a chain is a path from the root, so the joints that move a link are a
  /// prefix of it).
  std::vector<Axis> axes;
  std::vector<std::uint32_t> depth;

  bool empty() const { return per_unit.empty(); }
  /// Whether the configuration-dependent part is given.
  bool has_axes() const { return !axes.empty(); }
};

/// What CollisionChecker::FreeTime needs to know about the links' motion: link l moves at most
/// tau * linear[l * stride] + tau^2 * quadratic[l * stride] metres within tau of the checked
/// configuration. With `depth` (size num_links, values < stride), entry [l * stride + m] bounds
/// link l's motion relative to any link that joints m, m + 1, ... do not move, so a self pair
/// (a, b) closes by at most the sum of both entries at m = min(depth[a], depth[b]).
struct LinkMotion {
  std::span<const double> linear;
  std::span<const double> quadratic;     ///< empty: no quadratic term
  std::span<const std::uint32_t> depth;  ///< empty: self pairs add both links' motion (m = 0)
  std::size_t stride = 1;
};

/// Evaluates a MotionBound along an edge: SetDirection once per edge, SetConfiguration once per
/// checked state, then motion() is FreeTime's argument. Sized in the constructor: no allocation.
class LinkMotionBounds {
 public:
  /// @throws ambidex::InputError if the sizes do not fit (per_unit dof x num_links, axes dof or
  ///   none, depth num_links with axes, depth <= dof), an entry is negative or NaN, an axis link
  ///   is out of range or its direction is not of unit length, or a link's depth does not match
  ///   the per_unit entries.
  LinkMotionBounds(MotionBound bound, const RobotCollisionModel& model, std::size_t dof);
  /// The same, maintaining only what FreeTime reads for these self pairs: depth 0 of every link
  /// and depth min(depth[a], depth[b]) of both links of each pair (the others are infinite, no
  /// proof). Why: each maintained depth costs a norm per sphere and state.
  LinkMotionBounds(MotionBound bound, const RobotCollisionModel& model, std::size_t dof,
                   std::span<const std::pair<std::uint32_t, std::uint32_t>> self_pairs);

  /// The edge's direction delta = q_b - q_a (t in [0, 1] units): |delta_j| and the quadratic
  /// terms (and, without axes, the linear ones).
  void SetDirection(std::span<const double> delta);
  /// The checked configuration's link poses (the axis links and every moved link with shapes
  /// must be valid): the linear terms. Without axes, nothing to do.
  void SetConfiguration(std::span<const Eigen::Isometry3d> link_poses);

  LinkMotion motion() const;
  /// The bound on link l's displacement relative to depth m for |s| <= tau (what FreeTime uses;
  /// infinite at a depth the pairs given to the constructor do not need).
  double Displacement(std::size_t link, std::size_t m, double tau) const;
  /// The configuration-independent bound on the same: tau * sum_{j >= m} |delta_j| per_unit[j, l].
  double IndependentDisplacement(std::size_t link, std::size_t m, double tau) const;

  const MotionBound& bound() const { return bound_; }
  std::size_t stride() const { return stride_; }

 private:
  MotionBound bound_;
  std::size_t dof_;
  std::size_t num_links_;
  std::size_t stride_;  // dof + 1 with axes, else 1
  // Shapes of the links the chain moves, as spheres in the link frame (CSR by moved link).
  std::vector<std::uint32_t> moved_links_;
  std::vector<std::uint64_t> needed_;  // per moved link: bit m = depth m is maintained
  std::vector<std::size_t> sphere_first_;
  std::vector<Eigen::Vector3d> sphere_centre_;
  std::vector<double> sphere_radius_;
  std::vector<double> delta_;
  std::vector<double> abs_delta_;
  std::vector<double> linear_;     // [l * stride + m]
  std::vector<double> quadratic_;  // [l * stride + m]
  // SetConfiguration scratch: the joints' axes and the spheres' centres in the checker's frame.
  std::vector<Eigen::Vector3d> axis_point_;
  std::vector<Eigen::Vector3d> axis_direction_;
  std::vector<Eigen::Vector3d> sphere_world_;
  std::vector<Eigen::Vector3d> sphere_velocity_;
};

}  // namespace ambidex::collision
