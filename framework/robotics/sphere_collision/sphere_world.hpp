#pragma once
/// @file
/// The obstacles of a sphere-model collision check: spheres, oriented boxes, capsules and solid
/// cylinders in the world frame, each kept in its own flat array in the form its closed-form
/// test wants (box rotation and half extents, capsule end points, cylinder axis), so a query is
/// a tight loop over plain structs. Broad phase: a robot link's bounding sphere is tested
/// against each obstacle first (the same exact test), and only on overlap the link's spheres.
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::sphere_collision {

/// A fixed set of convex obstacles. Build it once, then query it from any number of threads
/// (const methods are thread-safe and allocation-free).
class SphereWorld final {
 public:
  struct Sphere {
    Eigen::Vector3d center;
    double radius;
  };
  struct Box {
    Eigen::Vector3d center;
    Eigen::Matrix3d rotation;  ///< box frame -> world
    Eigen::Vector3d half;      ///< half extents
    double bounding_radius;
  };
  struct Capsule {
    Eigen::Vector3d a, b;  ///< segment end points
    double radius;
    Eigen::Vector3d center;
    double bounding_radius;
  };
  struct Cylinder {
    Eigen::Vector3d center;
    Eigen::Vector3d axis;  ///< unit
    double radius;
    double half_length;
    double bounding_radius;
  };

  /// Adds a sphere. @throws ambidex::InputError if radius is not finite and >= 0.
  void AddSphere(const Eigen::Vector3d& center, double radius);
  /// Adds a box of full extents `size` whose frame is `pose`.
  /// @throws ambidex::InputError if a size is not finite and >= 0.
  void AddBox(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size);
  /// Adds a capsule whose segment of length `length` runs along the local z of `pose`.
  void AddCapsule(const Eigen::Isometry3d& pose, double radius, double length);
  /// Adds a solid cylinder of length `length` along the local z of `pose`.
  void AddCylinder(const Eigen::Isometry3d& pose, double radius, double length);
  /// Adds any primitive of geometry/shape.hpp placed in the world.
  void Add(const geometry::PlacedShape& shape);

  /// True when the sphere (c, r) overlaps or touches any obstacle. Real-time safe.
  bool Collides(const Eigen::Vector3d& c, double r) const;

  /// True when any of the `n` spheres (centers[i], radii[i]) overlaps an obstacle. (bc, br) is a
  /// sphere containing all of them: only obstacles whose bounding sphere overlaps it are tested
  /// sphere by sphere (broad phase). Real-time safe.
  bool CollidesAny(const Eigen::Vector3d& bc, double br, const Eigen::Vector3d* centers,
                   const double* radii, std::size_t n) const;

  std::size_t size() const {
    return spheres_.size() + boxes_.size() + capsules_.size() + cylinders_.size();
  }
  const std::vector<Sphere>& spheres() const { return spheres_; }
  const std::vector<Box>& boxes() const { return boxes_; }
  const std::vector<Capsule>& capsules() const { return capsules_; }
  const std::vector<Cylinder>& cylinders() const { return cylinders_; }

 private:
  std::vector<Sphere> spheres_;
  std::vector<Box> boxes_;
  std::vector<Capsule> capsules_;
  std::vector<Cylinder> cylinders_;
};

}  // namespace ambidex::sphere_collision
