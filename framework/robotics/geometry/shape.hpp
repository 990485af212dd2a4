#pragma once
/// @file
/// Convex collision primitives shared by the robot model, the scene and the collision checker.
/// Only the standard URDF shapes plus the capsule of the scene format: every checker in Ambidex
/// (libccd exact tests, sphere broad phase) works on these.
#include <cmath>

#include <Eigen/Geometry>

namespace ambidex::geometry {

enum class ShapeType { kSphere, kBox, kCylinder, kCapsule };

/// A primitive centred on its frame. Sizes in metres:
///  - sphere:   radius
///  - box:      full extents x, y, z
///  - cylinder: radius, length along local z
///  - capsule:  radius, length of the segment along local z (total length = length + 2 radius)
struct Shape {
  ShapeType type = ShapeType::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();

  static Shape Sphere(double r) { return {ShapeType::kSphere, {r, 0, 0}}; }
  static Shape Box(double x, double y, double z) { return {ShapeType::kBox, {x, y, z}}; }
  static Shape Cylinder(double r, double l) { return {ShapeType::kCylinder, {r, l, 0}}; }
  static Shape Capsule(double r, double l) { return {ShapeType::kCapsule, {r, l, 0}}; }

  /// Radius of the smallest sphere about the frame origin that encloses the shape.
  double BoundingRadius() const {
    switch (type) {
      case ShapeType::kSphere:
        return size.x();
      case ShapeType::kBox:
        return 0.5 * size.norm();
      case ShapeType::kCylinder:
        return std::hypot(size.x(), 0.5 * size.y());
      case ShapeType::kCapsule:
        return size.x() + 0.5 * size.y();
    }
    return 0.0;
  }
};

/// A shape placed in some frame (a link frame, or the world).
struct PlacedShape {
  Shape shape;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

}  // namespace ambidex::geometry
