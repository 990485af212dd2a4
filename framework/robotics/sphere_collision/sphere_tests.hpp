#pragma once
/// @file
/// Closed-form overlap tests of a sphere against the four obstacle primitives (sphere, oriented
/// box, capsule, solid cylinder). Why closed form: a robot made of spheres needs only the
/// distance from a point to each primitive, which is a clamp or two, so no GJK/EPA (libccd) is
/// needed and one test costs a few nanoseconds. Touching (distance == sum of radii) counts as an
/// overlap, so the tests are conservative at the boundary. All inline, no allocation.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace ambidex::sphere_collision {

/// True when the spheres (c1, r1) and (c2, r2) overlap or touch.
inline bool SphereSphere(const Eigen::Vector3d& c1, double r1, const Eigen::Vector3d& c2,
                         double r2) {
  const double r = r1 + r2;
  return (c1 - c2).squaredNorm() <= r * r;
}

/// True when the sphere (c, r) overlaps the box centred at `center` with axes `rotation` (box
/// frame -> world) and half extents `half`.
inline bool SphereBox(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& center,
                      const Eigen::Matrix3d& rotation, const Eigen::Vector3d& half) {
  const Eigen::Vector3d p = rotation.transpose() * (c - center);
  const Eigen::Vector3d d = (p.cwiseAbs() - half).cwiseMax(0.0);
  return d.squaredNorm() <= r * r;
}

/// Squared distance from point c to the segment a-b.
inline double PointSegmentDistanceSquared(const Eigen::Vector3d& c, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - c).squaredNorm();
}

/// True when the sphere (c, r) overlaps the capsule of segment a-b and radius `radius`.
inline bool SphereCapsule(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, double radius) {
  const double s = r + radius;
  return PointSegmentDistanceSquared(c, a, b) <= s * s;
}

/// True when the sphere (c, r) overlaps the solid cylinder centred at `center` with unit axis
/// `axis`, radius `radius` and half length `half_length`. In the (radial, axial) half-plane
/// the cylinder is a rectangle, so the nearest point is a clamp in both coordinates.
inline bool SphereCylinder(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& center,
                           const Eigen::Vector3d& axis, double radius, double half_length) {
  const Eigen::Vector3d v = c - center;
  const double h = v.dot(axis);
  const double rho = std::sqrt(std::max(0.0, v.squaredNorm() - h * h));
  const double dh = std::max(0.0, std::abs(h) - half_length);
  const double drho = std::max(0.0, rho - radius);
  return dh * dh + drho * drho <= r * r;
}

}  // namespace ambidex::sphere_collision
