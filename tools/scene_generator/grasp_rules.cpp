#include "tools/scene_generator/grasp_rules.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace ambidex::scenegen {
namespace {

using Eigen::Vector3d;
using geometry::Shape;
using geometry::ShapeType;

constexpr double kDeg = M_PI / 180.0;

/// Largest t >= 0 with p + t d inside the convex shape, by bisection on `inside` (for shapes
/// without a closed form here: capsules). `far` must lie outside.
template <typename Inside>
double BisectExit(const Vector3d& p, const Vector3d& d, double far, Inside inside) {
  if (!inside(p)) return 0.0;
  double lo = 0.0, hi = far;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(p + mid * d) ? lo : hi) = mid;
  }
  return lo;
}

/// Exit of the ray from the circle |x| <= r in the plane (p, d 2D); +inf if d has no planar part.
double CircleExit(double px, double py, double dx, double dy, double r) {
  const double a = dx * dx + dy * dy;
  if (a < 1e-18) return std::numeric_limits<double>::infinity();
  const double b = px * dx + py * dy;
  const double c = px * px + py * py - r * r;
  const double disc = std::max(0.0, b * b - a * c);
  return std::max(0.0, (-b + std::sqrt(disc)) / a);
}

/// Exit of the ray from the slab |x| <= h along one axis.
double SlabExit(double p, double d, double h) {
  if (std::abs(d) < 1e-15) return std::numeric_limits<double>::infinity();
  return std::max(0.0, ((d > 0 ? h : -h) - p) / d);
}

/// The TCP frame of an approach `a` (unit, object frame) with the TCP at `tcp`, rolled by `roll`
/// about the approach: z = a, x = the object's down direction made square to a.
Eigen::Isometry3d TcpFrame(const Vector3d& a, const Vector3d& tcp, double roll) {
  const Vector3d down(0, 0, -1);
  Vector3d x = down - down.dot(a) * a;
  if (x.norm() < 1e-9) x = Vector3d::UnitX() - Vector3d::UnitX().dot(a) * a;  // straight down
  x.normalize();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = a.cross(x);
  r.col(2) = a;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r * Eigen::AngleAxisd(roll, Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = tcp;
  return pose;
}

}  // namespace

double HalfHeight(const Shape& s) {
  switch (s.type) {
    case ShapeType::kBox:
      return 0.5 * s.size.z();
    case ShapeType::kCylinder:
      return 0.5 * s.size.y();
    case ShapeType::kSphere:
      return s.size.x();
    case ShapeType::kCapsule:
      return 0.5 * s.size.y() + s.size.x();
  }
  return 0.0;
}

double ExitDistance(const Shape& shape, const Vector3d& p, const Vector3d& d) {
  switch (shape.type) {
    case ShapeType::kBox: {
      const Vector3d h = 0.5 * shape.size;
      if ((p.cwiseAbs() - h).maxCoeff() > 0) return 0.0;
      return std::min({SlabExit(p.x(), d.x(), h.x()), SlabExit(p.y(), d.y(), h.y()),
                       SlabExit(p.z(), d.z(), h.z())});
    }
    case ShapeType::kCylinder: {
      const double r = shape.size.x(), h = 0.5 * shape.size.y();
      if (std::hypot(p.x(), p.y()) > r || std::abs(p.z()) > h) return 0.0;
      return std::min(CircleExit(p.x(), p.y(), d.x(), d.y(), r), SlabExit(p.z(), d.z(), h));
    }
    case ShapeType::kSphere: {
      const double r = shape.size.x();
      if (p.norm() > r) return 0.0;
      const double b = p.dot(d), c = p.squaredNorm() - r * r;
      return std::max(0.0, -b + std::sqrt(std::max(0.0, b * b - c)));
    }
    case ShapeType::kCapsule: {
      const double r = shape.size.x(), h = 0.5 * shape.size.y();
      const auto inside = [r, h](const Vector3d& q) {
        const double z = std::clamp(q.z(), -h, h);
        return (q - Vector3d(0, 0, z)).norm() <= r;
      };
      return BisectExit(p, d, 2.0 * (r + h) + p.norm(), inside);
    }
  }
  return 0.0;
}

std::vector<scene::Grasp> GraspsForShape(const Shape& shape,
                                         const Eigen::Isometry3d& object_in_robot, HandSide hand,
                                         const GraspRuleParams& params) {
  const bool left = hand == HandSide::kLeft;
  const double sign = left ? 1.0 : -1.0;
  const double az_min = left ? params.min_azimuth_deg : -params.max_azimuth_deg;
  const double az_max = left ? params.max_azimuth_deg : -params.min_azimuth_deg;
  const bool has_top = shape.type == ShapeType::kBox || shape.type == ShapeType::kCylinder;
  const double half_h = HalfHeight(shape);
  std::vector<scene::Grasp> grasps;
  for (double el_deg : params.elevations_deg) {
    if (el_deg > 0.0 && !has_top) continue;
    const double el = el_deg * kDeg;
    for (int k = 0; k < 12; ++k) {
      const double az = k * 30.0 * kDeg;
      const Vector3d a(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
      const Vector3d a_robot = object_in_robot.linear() * a;
      const double az_robot = std::atan2(a_robot.y(), a_robot.x()) / kDeg;
      if (az_robot < az_min - 1e-9 || az_robot > az_max + 1e-9) continue;
      const std::string base = fmt::format("{}_{}_az{}", left ? 'l' : 'r',
                                           el_deg > 0.0 ? "top" : "side", std::lround(az_robot));
      const auto add = [&](const std::string& name, double dz, double roll) {
        const Vector3d centre(0, 0, dz);
        const double t = ExitDistance(shape, centre, -a);
        const Vector3d tcp = centre - (t + params.surface_offset) * a;
        grasps.push_back({name, TcpFrame(a, tcp, roll), {}});
      };
      add(base, 0.0, 0.0);
      if (el_deg > 0.0) continue;
      if (params.high_fraction > 0.0) add(base + "_high", params.high_fraction * half_h, 0.0);
      for (double roll_deg : params.rolls_deg) {
        if (roll_deg == 0.0) continue;
        add(fmt::format("{}_roll{}", base, std::lround(roll_deg)), 0.0, sign * roll_deg * kDeg);
      }
    }
  }
  return grasps;
}

}  // namespace ambidex::scenegen
