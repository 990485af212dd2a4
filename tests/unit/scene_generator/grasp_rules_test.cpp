#include "tools/scene_generator/grasp_rules.hpp"

#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace ambidex::scenegen {
namespace {

using Eigen::Vector3d;
using geometry::Shape;

/// Inside test by definition, for the exit distances.
bool Inside(const Shape& s, const Vector3d& p) {
  switch (s.type) {
    case geometry::ShapeType::kBox:
      return ((p.cwiseAbs() - 0.5 * s.size).array() <= 1e-12).all();
    case geometry::ShapeType::kCylinder:
      return std::hypot(p.x(), p.y()) <= s.size.x() + 1e-12 &&
             std::abs(p.z()) <= 0.5 * s.size.y() + 1e-12;
    case geometry::ShapeType::kSphere:
      return p.norm() <= s.size.x() + 1e-12;
    case geometry::ShapeType::kCapsule: {
      const double z = std::clamp(p.z(), -0.5 * s.size.y(), 0.5 * s.size.y());
      return (p - Vector3d(0, 0, z)).norm() <= s.size.x() + 1e-12;
    }
  }
  return false;
}

TEST(GraspRules, ExitDistanceIsWhereTheRayLeavesEveryShape) {
  const Shape shapes[] = {Shape::Box(0.06, 0.11, 0.18), Shape::Cylinder(0.04, 0.15),
                          Shape::Sphere(0.05), Shape::Capsule(0.03, 0.1)};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Shape& s : shapes) {
    for (int i = 0; i < 500; ++i) {
      const Vector3d p = 0.02 * Vector3d(n(rng), n(rng), n(rng)).cwiseMax(-1.0).cwiseMin(1.0);
      const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
      if (!Inside(s, p)) {
        EXPECT_EQ(ExitDistance(s, p, d), 0.0);
        continue;
      }
      const double t = ExitDistance(s, p, d);
      EXPECT_TRUE(Inside(s, p + (t - 1e-7) * d)) << static_cast<int>(s.type);
      EXPECT_FALSE(Inside(s, p + (t + 1e-6) * d)) << static_cast<int>(s.type);
    }
  }
}

/// Every grasp: a proper rotation whose z points into the object through the centre line, the
/// TCP the offset outside the surface, x pointing down (no roll) or rolled about z only.
void ExpectConvention(const Shape& shape, const std::vector<scene::Grasp>& grasps) {
  std::set<std::string> names;
  for (const scene::Grasp& g : grasps) {
    EXPECT_TRUE(names.insert(g.name).second) << g.name;
    const Eigen::Matrix3d r = g.tcp_in_object.linear();
    EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    const Vector3d a = r.col(2), tcp = g.tcp_in_object.translation();
    EXPECT_LE(a.z(), 1e-12) << g.name << " approaches from below";
    // On a line through the object's vertical axis: tcp = (0, 0, dz) - along * a.
    const double h2 = a.x() * a.x() + a.y() * a.y();
    ASSERT_GT(h2, 0.1) << g.name;
    const double along = -(tcp.x() * a.x() + tcp.y() * a.y()) / h2;
    const Vector3d centre(0, 0, tcp.z() + along * a.z());
    EXPECT_NEAR((centre - along * a - tcp).norm(), 0.0, 1e-9) << g.name;
    EXPECT_FALSE(Inside(shape, tcp)) << g.name;
    const double t = ExitDistance(shape, centre, -a);
    EXPECT_NEAR(along, t + 0.01, 1e-9) << g.name;
    if (g.name.find("roll") == std::string::npos) {
      EXPECT_LT(r.col(0).z(), -0.3) << g.name << ": x should point down";
      EXPECT_NEAR(r.col(0).dot(Vector3d::UnitZ().cross(a)), 0.0, 1e-9) << g.name;
    }
  }
}

TEST(GraspRules, BoxAndCylinderGraspsFollowTheConvention) {
  for (double yaw : {0.0, 0.4, -1.2, 1.57}) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Vector3d(0.55, 0.1, 1.0);
    pose.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
    for (const Shape& s : {Shape::Box(0.06, 0.11, 0.18), Shape::Cylinder(0.04, 0.15)}) {
      const auto left = GraspsForShape(s, pose, HandSide::kLeft);
      const auto right = GraspsForShape(s, pose, HandSide::kRight);
      ASSERT_GE(left.size(), 10u);
      ASSERT_GE(right.size(), 10u);
      ExpectConvention(s, left);
      ExpectConvention(s, right);
    }
  }
}

TEST(GraspRules, EachHandApproachesFromItsOwnSide) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.3, Vector3d::UnitZ()).toRotationMatrix();
  const Shape box = Shape::Box(0.06, 0.11, 0.18);
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    for (const scene::Grasp& g : GraspsForShape(box, pose, side)) {
      const Vector3d a = (pose * g.tcp_in_object).linear().col(2);
      const double az = std::atan2(a.y(), a.x()) * 180.0 / M_PI;
      if (side == HandSide::kLeft) {
        EXPECT_GE(az, -80.0 - 1e-6) << g.name;
        EXPECT_LE(az, 10.0 + 1e-6) << g.name;
        EXPECT_EQ(g.name[0], 'l');
      } else {
        EXPECT_GE(az, -10.0 - 1e-6) << g.name;
        EXPECT_LE(az, 80.0 + 1e-6) << g.name;
        EXPECT_EQ(g.name[0], 'r');
      }
    }
  }
}

TEST(GraspRules, TheRightHandMirrorsTheLeftOnAMirroredObject) {
  // A box at yaw 0 is symmetric in the xz plane: the right hand's grasps are the left's mirrored.
  const Shape box = Shape::Box(0.06, 0.11, 0.18);
  const auto left = GraspsForShape(box, Eigen::Isometry3d::Identity(), HandSide::kLeft);
  const auto right = GraspsForShape(box, Eigen::Isometry3d::Identity(), HandSide::kRight);
  ASSERT_EQ(left.size(), right.size());
  const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, 1).asDiagonal();
  for (const scene::Grasp& l : left) {
    const Vector3d a = m * l.tcp_in_object.linear().col(2);
    const Vector3d p = m * l.tcp_in_object.translation();
    bool found = false;
    for (const scene::Grasp& r : right)
      found |= (r.tcp_in_object.linear().col(2) - a).norm() < 1e-9 &&
               (r.tcp_in_object.translation() - p).norm() < 1e-9;
    EXPECT_TRUE(found) << l.name;
  }
}

}  // namespace
}  // namespace ambidex::scenegen
