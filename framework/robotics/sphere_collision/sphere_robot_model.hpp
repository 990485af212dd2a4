#pragma once
/// @file
/// A robot as spheres: every link's collision spheres (taken from the URDF's sphere collision
/// shapes), one bounding sphere per link for the broad phase, and the link pairs checked for
/// self-collision. Robot-agnostic: any URDF whose collision geometry is spheres works (the
/// Panda of MotionBenchMaker, a spherized ARMAR-III); nothing here names a robot.
///
/// Self-collision pairs: every pair of links with spheres, except pairs disabled by the
/// end-effector file and pairs whose tree path crosses at most one movable joint (adjacent
/// links, also through links without geometry or fixed joints; such links cannot move apart).
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::sphere_collision {

/// The spheres of one link: a contiguous range of SphereRobotModel's arrays.
struct LinkSpheres {
  int link = -1;                                           ///< tree link index
  std::size_t begin = 0;                                   ///< first sphere
  std::size_t end = 0;                                     ///< one past the last sphere
  Eigen::Vector3d bound_center = Eigen::Vector3d::Zero();  ///< in the link frame
  double bound_radius = 0.0;                               ///< contains every sphere of the link
};

/// Immutable sphere model of a robot; thread-safe to share.
class SphereRobotModel final {
 public:
  /// Builds the model from the tree's collision shapes.
  /// @param eefs optional; its disabled pairs are not checked for self-collision.
  /// @throws ambidex::InputError naming the link when a link has a non-sphere collision shape.
  static SphereRobotModel FromTree(const model::KinematicTree& tree,
                                   const model::EndEffectorSet* eefs);

  std::size_t num_spheres() const { return radii_.size(); }
  /// Sphere centres in their link frames, radii, and the group (index into links()) of each.
  const std::vector<Eigen::Vector3d>& local_centers() const { return local_centers_; }
  const std::vector<double>& radii() const { return radii_; }
  /// Links that have spheres, parents first.
  const std::vector<LinkSpheres>& links() const { return links_; }
  /// Self-collision pairs, as indices into links().
  const std::vector<std::pair<int, int>>& self_pairs() const { return self_pairs_; }

 private:
  std::vector<Eigen::Vector3d> local_centers_;
  std::vector<double> radii_;
  std::vector<LinkSpheres> links_;
  std::vector<std::pair<int, int>> self_pairs_;
};

}  // namespace ambidex::sphere_collision
