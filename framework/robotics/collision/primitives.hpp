#pragma once
/// @file
/// Exact intersection tests between two placed convex primitives (sphere, box, cylinder, capsule),
/// with a safety margin. Sphere and capsule pairs and sphere-vs-anything are closed-form (the fast
/// path of sphere robot models such as the spherized Panda); every other pair goes to libccd
/// (GJK, or MPR) through support functions, with a bounded iteration count. Nothing here allocates.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::collision {

/// Which libccd algorithm decides intersection for pairs without a closed form.
enum class ConvexAlgorithm { kGjk, kMpr };

/// Settings of the libccd tests.
struct ConvexTestParams {
  ConvexAlgorithm algorithm = ConvexAlgorithm::kGjk;
  /// Upper bound on GJK/MPR iterations (libccd's default is unbounded). When it is reached libccd
  /// reports "no intersection"; 100 is far above what primitives need (under 20 in practice).
  unsigned long max_iterations = 100;
  double mpr_tolerance = 1e-6;  ///< MPR boundary tolerance, metres
  double gjk_tolerance = 1e-9;  ///< GJK distance tolerance, metres
  /// Use the closed forms for sphere and capsule pairs (false sends every pair to libccd; for
  /// cross-checking the two in tests).
  bool closed_form = true;
};

/// t * p written out on the pose's 4 x 4 matrix (column-major): Eigen's expression for
/// linear() * p + translation() is not always inlined, and this is on every check's path.
inline Eigen::Vector3d TransformPoint(const Eigen::Isometry3d& t, const Eigen::Vector3d& p) {
  const double* m = t.data();
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
          m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

/// t.linear() * v, written out as TransformPoint.
inline Eigen::Vector3d RotateVector(const Eigen::Isometry3d& t, const Eigen::Vector3d& v) {
  const double* m = t.data();
  return {m[0] * v[0] + m[4] * v[1] + m[8] * v[2], m[1] * v[0] + m[5] * v[1] + m[9] * v[2],
          m[2] * v[0] + m[6] * v[1] + m[10] * v[2]};
}

/// Distance from a point given in the primitive's own frame to the primitive: positive outside,
/// <= 0 inside. Closed form, inline (the innermost call of the sphere mid phase). Real-time safe.
inline double PointShapeDistanceLocal(const Eigen::Vector3d& p, const geometry::Shape& shape) {
  switch (shape.type) {
    case geometry::ShapeType::kSphere:
      return p.norm() - shape.size.x();
    case geometry::ShapeType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * shape.size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case geometry::ShapeType::kCylinder: {
      const double dr = std::sqrt(p.x() * p.x() + p.y() * p.y()) - shape.size.x();
      const double dz = std::abs(p.z()) - 0.5 * shape.size.y();
      const double ox = std::max(dr, 0.0), oz = std::max(dz, 0.0);
      return std::sqrt(ox * ox + oz * oz) + std::min(std::max(dr, dz), 0.0);
    }
    case geometry::ShapeType::kCapsule: {
      const double half = 0.5 * shape.size.y();
      const double z = std::clamp(p.z(), -half, half);
      return Eigen::Vector3d(p.x(), p.y(), p.z() - z).norm() - shape.size.x();
    }
  }
  return 0.0;
}

/// Distance from a point to a placed primitive: positive outside, zero or negative inside (the
/// value inside is only guaranteed to be <= 0, not the true penetration). Closed form.
/// Real-time safe.
double PointShapeDistance(const Eigen::Vector3d& point, const geometry::Shape& shape,
                          const Eigen::Isometry3d& pose);

/// True when a sphere (centre, radius) comes closer than `margin` to the placed primitive
/// (touching counts). Closed form. Real-time safe.
bool SphereIntersects(const Eigen::Vector3d& centre, double radius, const geometry::Shape& shape,
                      const Eigen::Isometry3d& pose, double margin = 0.0);

/// True when the two placed primitives come closer than `margin` (>= 0) to each other, i.e. when
/// they intersect after one of them is inflated by `margin` (a Minkowski sum with a sphere).
/// Touching counts as intersecting in the closed forms; for libccd pairs touching is decided
/// within its tolerance. Real-time safe (no allocation).
bool ShapesIntersect(const geometry::Shape& a, const Eigen::Isometry3d& pose_a,
                     const geometry::Shape& b, const Eigen::Isometry3d& pose_b, double margin = 0.0,
                     const ConvexTestParams& params = {});

/// Penetration depth of two intersecting primitives (libccd MPR), or a negative value if they do
/// not intersect. For diagnostics and tests; not used on the checking path. Real-time safe.
double PenetrationDepth(const geometry::Shape& a, const Eigen::Isometry3d& pose_a,
                        const geometry::Shape& b, const Eigen::Isometry3d& pose_b,
                        const ConvexTestParams& params = {});

/// Support point of a placed primitive inflated by `margin` in world direction `dir` (not
/// necessarily unit): the point of the shape furthest along `dir`. Exposed for tests.
Eigen::Vector3d SupportPoint(const geometry::Shape& shape, const Eigen::Isometry3d& pose,
                             double margin, const Eigen::Vector3d& dir);

}  // namespace ambidex::collision
