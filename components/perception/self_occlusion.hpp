#pragma once
/// @file
/// Occlusion of the cameras' view by the robot's own links (an arm in front of the target, the
/// other hand in front of a marker), with a conservative sphere model: every collision primitive
/// of the URDF covered by a few spheres (collision::CoverWithSpheres, up to 27 per primitive, each
/// within 15 % of the primitive's radius; one bounding sphere per primitive would make the
/// torso's box a 0.5 m ball that hides the whole table), moved by the TRUE link poses. A point is
/// hidden from a camera when the segment camera -> point passes through a sphere.
///
/// Exemptions keep the model usable: a sphere that contains the camera (the head's own links) or
/// the point itself (an object inside the grasping hand) is ignored for that ray, and so is the
/// link a tracked marker is mounted on. Spheres over-approximate the links, so occlusion is
/// reported slightly early near a silhouette; nothing is ever seen through a link.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::perception {

/// Bounding spheres of a robot's links, for ray tests. Immutable; const methods are thread-safe.
class SelfOcclusion final {
 public:
  /// @param padding added to every radius [m], >= 0.
  /// @throws InputError when padding is negative or not finite.
  explicit SelfOcclusion(const model::KinematicTree& tree, double padding = 0.0);

  /// True when the segment `from` -> `to` (both in the frame of `link_poses`, e.g. the true
  /// base_link) passes through a link sphere that contains neither endpoint.
  /// @param link_poses every link's pose (KinematicTree::ForwardKinematics order).
  /// @param ignore_link a link whose spheres never block (the link a marker is mounted on: the
  ///   marker ball stands out of the hand's surface), or -1.
  /// Does not allocate.
  bool Blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
               std::span<const Eigen::Isometry3d> link_poses, int ignore_link = -1) const;

  /// The link whose sphere blocks the segment first from `from`, or -1 (for tests and logs).
  int BlockingLink(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                   std::span<const Eigen::Isometry3d> link_poses, int ignore_link = -1) const;

  std::size_t num_spheres() const { return spheres_.size(); }

 private:
  struct Sphere {
    int link;
    Eigen::Vector3d center;  ///< in the link frame
    double radius;
  };
  std::vector<Sphere> spheres_;
};

}  // namespace ambidex::perception
