#include "framework/robotics/collision/primitives.hpp"

#include <algorithm>
#include <cmath>

#include <ccd/ccd.h>

namespace ambidex::collision {
namespace {

using geometry::Shape;
using geometry::ShapeType;

/// What libccd's callbacks see: a shape, its world pose and an inflation radius.
struct CcdObject {
  const Shape* shape;
  const Eigen::Isometry3d* pose;
  double margin;
};

Eigen::Vector3d LocalSupport(const Shape& s, const Eigen::Vector3d& d) {
  switch (s.type) {
    case ShapeType::kSphere: {
      const double n = d.norm();
      return n > 0.0 ? Eigen::Vector3d(d * (s.size.x() / n)) : Eigen::Vector3d(s.size.x(), 0, 0);
    }
    case ShapeType::kBox:
      return {std::copysign(0.5 * s.size.x(), d.x()), std::copysign(0.5 * s.size.y(), d.y()),
              std::copysign(0.5 * s.size.z(), d.z())};
    case ShapeType::kCylinder: {
      const double rho = std::hypot(d.x(), d.y());
      const double z = std::copysign(0.5 * s.size.y(), d.z());
      if (rho > 0.0) return {d.x() * s.size.x() / rho, d.y() * s.size.x() / rho, z};
      return {0.0, 0.0, z};
    }
    case ShapeType::kCapsule: {
      const double n = d.norm();
      Eigen::Vector3d p = n > 0.0 ? Eigen::Vector3d(d * (s.size.x() / n)) : Eigen::Vector3d::Zero();
      p.z() += std::copysign(0.5 * s.size.y(), d.z());
      return p;
    }
  }
  return Eigen::Vector3d::Zero();
}

void CcdSupport(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* o = static_cast<const CcdObject*>(obj);
  const Eigen::Vector3d d(dir->v[0], dir->v[1], dir->v[2]);
  const Eigen::Vector3d p = SupportPoint(*o->shape, *o->pose, o->margin, d);
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
}

void CcdCenter(const void* obj, ccd_vec3_t* out) {
  const auto* o = static_cast<const CcdObject*>(obj);
  const Eigen::Vector3d& t = o->pose->translation();
  out->v[0] = t.x();
  out->v[1] = t.y();
  out->v[2] = t.z();
}

void CcdFirstDir(const void* a, const void* b, ccd_vec3_t* dir) {
  const Eigen::Vector3d d = static_cast<const CcdObject*>(b)->pose->translation() -
                            static_cast<const CcdObject*>(a)->pose->translation();
  if (d.squaredNorm() > 1e-24) {
    dir->v[0] = d.x();
    dir->v[1] = d.y();
    dir->v[2] = d.z();
  } else {
    dir->v[0] = 1.0;
    dir->v[1] = 0.0;
    dir->v[2] = 0.0;
  }
}

ccd_t MakeCcd(const ConvexTestParams& params) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = CcdSupport;
  ccd.support2 = CcdSupport;
  ccd.center1 = CcdCenter;
  ccd.center2 = CcdCenter;
  ccd.first_dir = CcdFirstDir;
  ccd.max_iterations = params.max_iterations;
  ccd.mpr_tolerance = params.mpr_tolerance;
  ccd.dist_tolerance = params.gjk_tolerance;
  return ccd;
}

/// End points of a capsule's (or cylinder's) axis segment in world coordinates.
void AxisSegment(const Shape& s, const Eigen::Isometry3d& pose, Eigen::Vector3d* p0,
                 Eigen::Vector3d* p1) {
  const Eigen::Vector3d half = pose.linear().col(2) * (0.5 * s.size.y());
  *p0 = pose.translation() - half;
  *p1 = pose.translation() + half;
}

/// Distance between segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection, 5.1.9).
double SegmentSegmentDistance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                              const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

bool IsRound(ShapeType t) {
  return t == ShapeType::kSphere || t == ShapeType::kCapsule;
}

}  // namespace

Eigen::Vector3d SupportPoint(const Shape& shape, const Eigen::Isometry3d& pose, double margin,
                             const Eigen::Vector3d& dir) {
  const Eigen::Vector3d local_dir = pose.linear().transpose() * dir;
  Eigen::Vector3d p = pose * LocalSupport(shape, local_dir);
  if (margin > 0.0) {
    const double n = dir.norm();
    if (n > 0.0) p += dir * (margin / n);
  }
  return p;
}

double PointShapeDistance(const Eigen::Vector3d& point, const Shape& shape,
                          const Eigen::Isometry3d& pose) {
  return PointShapeDistanceLocal(pose.linear().transpose() * (point - pose.translation()), shape);
}

bool SphereIntersects(const Eigen::Vector3d& centre, double radius, const Shape& shape,
                      const Eigen::Isometry3d& pose, double margin) {
  return PointShapeDistance(centre, shape, pose) <= radius + margin;
}

bool ShapesIntersect(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                     const Eigen::Isometry3d& pose_b, double margin,
                     const ConvexTestParams& params) {
  if (params.closed_form) {
    if (a.type == ShapeType::kSphere) {
      return SphereIntersects(pose_a.translation(), a.size.x(), b, pose_b, margin);
    }
    if (b.type == ShapeType::kSphere) {
      return SphereIntersects(pose_b.translation(), b.size.x(), a, pose_a, margin);
    }
    if (IsRound(a.type) && IsRound(b.type)) {  // capsule-capsule
      Eigen::Vector3d a0, a1, b0, b1;
      AxisSegment(a, pose_a, &a0, &a1);
      AxisSegment(b, pose_b, &b0, &b1);
      return SegmentSegmentDistance(a0, a1, b0, b1) <= a.size.x() + b.size.x() + margin;
    }
  }
  const CcdObject oa{&a, &pose_a, margin};
  const CcdObject ob{&b, &pose_b, 0.0};
  const ccd_t ccd = MakeCcd(params);
  if (params.algorithm == ConvexAlgorithm::kMpr) return ccdMPRIntersect(&oa, &ob, &ccd) != 0;
  return ccdGJKIntersect(&oa, &ob, &ccd) != 0;
}

double PenetrationDepth(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                        const Eigen::Isometry3d& pose_b, const ConvexTestParams& params) {
  const CcdObject oa{&a, &pose_a, 0.0};
  const CcdObject ob{&b, &pose_b, 0.0};
  const ccd_t ccd = MakeCcd(params);
  ccd_real_t depth = 0.0;
  ccd_vec3_t dir, pos;
  if (ccdMPRPenetration(&oa, &ob, &ccd, &depth, &dir, &pos) != 0) return -1.0;
  return depth;
}

}  // namespace ambidex::collision
