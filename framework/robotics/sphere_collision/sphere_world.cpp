#include "framework/robotics/sphere_collision/sphere_world.hpp"

#include <cmath>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/robotics/sphere_collision/sphere_tests.hpp"

namespace ambidex::sphere_collision {
namespace {

void CheckSize(double v, const char* what) {
  if (!std::isfinite(v) || v < 0.0) {
    throw InputError(fmt::format("sphere world: {} must be finite and >= 0, got {}", what, v));
  }
}

void CheckPose(const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) throw InputError("sphere world: obstacle pose is not finite");
}

}  // namespace

void SphereWorld::AddSphere(const Eigen::Vector3d& center, double radius) {
  CheckSize(radius, "sphere radius");
  if (!center.allFinite()) throw InputError("sphere world: sphere centre is not finite");
  spheres_.push_back({center, radius});
}

void SphereWorld::AddBox(const Eigen::Isometry3d& pose, const Eigen::Vector3d& size) {
  CheckPose(pose);
  for (int i = 0; i < 3; ++i)
    CheckSize(size[i], "box size");
  const Eigen::Vector3d half = 0.5 * size;
  boxes_.push_back({pose.translation(), pose.linear(), half, half.norm()});
}

void SphereWorld::AddCapsule(const Eigen::Isometry3d& pose, double radius, double length) {
  CheckPose(pose);
  CheckSize(radius, "capsule radius");
  CheckSize(length, "capsule length");
  const Eigen::Vector3d axis = pose.linear().col(2).normalized();
  const Eigen::Vector3d c = pose.translation();
  capsules_.push_back(
      {c - 0.5 * length * axis, c + 0.5 * length * axis, radius, c, radius + 0.5 * length});
}

void SphereWorld::AddCylinder(const Eigen::Isometry3d& pose, double radius, double length) {
  CheckPose(pose);
  CheckSize(radius, "cylinder radius");
  CheckSize(length, "cylinder length");
  cylinders_.push_back({pose.translation(), pose.linear().col(2).normalized(), radius, 0.5 * length,
                        std::hypot(radius, 0.5 * length)});
}

void SphereWorld::Add(const geometry::PlacedShape& s) {
  switch (s.shape.type) {
    case geometry::ShapeType::kSphere:
      CheckPose(s.pose);
      AddSphere(s.pose.translation(), s.shape.size.x());
      return;
    case geometry::ShapeType::kBox:
      AddBox(s.pose, s.shape.size);
      return;
    case geometry::ShapeType::kCapsule:
      AddCapsule(s.pose, s.shape.size.x(), s.shape.size.y());
      return;
    case geometry::ShapeType::kCylinder:
      AddCylinder(s.pose, s.shape.size.x(), s.shape.size.y());
      return;
  }
}

bool SphereWorld::Collides(const Eigen::Vector3d& c, double r) const {
  return CollidesAny(c, r, &c, &r, 1);
}

bool SphereWorld::CollidesAny(const Eigen::Vector3d& bc, double br, const Eigen::Vector3d* centers,
                              const double* radii, std::size_t n) const {
  for (const Sphere& o : spheres_) {
    if (!SphereSphere(bc, br, o.center, o.radius)) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (SphereSphere(centers[i], radii[i], o.center, o.radius)) return true;
    }
  }
  for (const Box& o : boxes_) {
    if (!SphereBox(bc, br, o.center, o.rotation, o.half)) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (SphereBox(centers[i], radii[i], o.center, o.rotation, o.half)) return true;
    }
  }
  for (const Capsule& o : capsules_) {
    if (!SphereCapsule(bc, br, o.a, o.b, o.radius)) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (SphereCapsule(centers[i], radii[i], o.a, o.b, o.radius)) return true;
    }
  }
  for (const Cylinder& o : cylinders_) {
    if (!SphereCylinder(bc, br, o.center, o.axis, o.radius, o.half_length)) continue;
    for (std::size_t i = 0; i < n; ++i) {
      if (SphereCylinder(centers[i], radii[i], o.center, o.axis, o.radius, o.half_length)) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace ambidex::sphere_collision
