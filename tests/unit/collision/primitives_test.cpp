#include "framework/robotics/collision/primitives.hpp"
#include "tests/unit/collision/small_arm.hpp"

#include <random>

#include <gtest/gtest.h>

namespace ambidex::collision {
namespace {

using geometry::Shape;

using testing::At;

Eigen::Isometry3d AtRot(double x, double y, double z, const Eigen::Vector3d& axis, double angle) {
  Eigen::Isometry3d p = At(x, y, z);
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return p;
}

ConvexTestParams CcdOnly(ConvexAlgorithm algorithm = ConvexAlgorithm::kGjk) {
  ConvexTestParams p;
  p.closed_form = false;
  p.algorithm = algorithm;
  return p;
}

TEST(Primitives, SphereSphereSeparatedTouchingPenetrating) {
  const Shape s = Shape::Sphere(0.1);
  EXPECT_FALSE(ShapesIntersect(s, At(0, 0, 0), s, At(0.2001, 0, 0)));
  EXPECT_TRUE(ShapesIntersect(s, At(0, 0, 0), s, At(0.2, 0, 0)));  // touching counts
  EXPECT_TRUE(ShapesIntersect(s, At(0, 0, 0), s, At(0.15, 0, 0)));
  // A margin of 1 cm turns a 5 mm gap into a collision, and leaves a 2 cm gap free.
  EXPECT_TRUE(ShapesIntersect(s, At(0, 0, 0), s, At(0.205, 0, 0), 0.01));
  EXPECT_FALSE(ShapesIntersect(s, At(0, 0, 0), s, At(0.22, 0, 0), 0.01));
}

TEST(Primitives, BoxBoxWithGjkAndMpr) {
  const Shape b = Shape::Box(0.2, 0.2, 0.2);
  for (ConvexAlgorithm alg : {ConvexAlgorithm::kGjk, ConvexAlgorithm::kMpr}) {
    ConvexTestParams p;
    p.algorithm = alg;
    EXPECT_FALSE(ShapesIntersect(b, At(0, 0, 0), b, At(0.21, 0, 0), 0.0, p));
    EXPECT_TRUE(ShapesIntersect(b, At(0, 0, 0), b, At(0.19, 0.05, 0), 0.0, p));
    // Rotated by 45 deg about z the corner reaches 0.1 * sqrt(2) = 0.1414 along x.
    const Eigen::Isometry3d rot = AtRot(0.24, 0, 0, Eigen::Vector3d::UnitZ(), M_PI / 4);
    EXPECT_TRUE(ShapesIntersect(b, At(0, 0, 0), b, rot, 0.0, p));
    const Eigen::Isometry3d rot_far = AtRot(0.25, 0, 0, Eigen::Vector3d::UnitZ(), M_PI / 4);
    EXPECT_FALSE(ShapesIntersect(b, At(0, 0, 0), b, rot_far, 0.0, p));
    // Margin: gap of 1 cm, margin of 2 cm.
    EXPECT_TRUE(ShapesIntersect(b, At(0, 0, 0), b, At(0.21, 0, 0), 0.02, p));
    EXPECT_FALSE(ShapesIntersect(b, At(0, 0, 0), b, At(0.21, 0, 0), 0.005, p));
  }
}

TEST(Primitives, CylinderAndCapsuleAxesAreLocalZ) {
  const Shape cyl = Shape::Cylinder(0.05, 0.4);
  const Shape cap = Shape::Capsule(0.05, 0.4);
  const Shape ball = Shape::Sphere(0.01);
  // Along z the cylinder ends at 0.2, the capsule at 0.25.
  EXPECT_TRUE(ShapesIntersect(cyl, At(0, 0, 0), ball, At(0, 0, 0.205)));
  EXPECT_FALSE(ShapesIntersect(cyl, At(0, 0, 0), ball, At(0, 0, 0.215)));
  EXPECT_TRUE(ShapesIntersect(cap, At(0, 0, 0), ball, At(0, 0, 0.255)));
  EXPECT_FALSE(ShapesIntersect(cap, At(0, 0, 0), ball, At(0, 0, 0.265)));
  // Sideways both have radius 0.05.
  EXPECT_TRUE(ShapesIntersect(cyl, At(0, 0, 0), ball, At(0.055, 0, 0.1)));
  EXPECT_FALSE(ShapesIntersect(cyl, At(0, 0, 0), ball, At(0.065, 0, 0.1)));
  // Cylinder corner: the capsule reaches there, the cylinder does not.
  EXPECT_FALSE(ShapesIntersect(cyl, At(0, 0, 0), ball, At(0.05, 0, 0.22)));
  EXPECT_TRUE(ShapesIntersect(cap, At(0, 0, 0), ball, At(0.03, 0, 0.22)));
}

TEST(Primitives, CapsuleCapsuleCrossingAndParallel) {
  const Shape c = Shape::Capsule(0.02, 0.3);
  const Eigen::Isometry3d along_x = AtRot(0, 0, 0, Eigen::Vector3d::UnitY(), M_PI / 2);
  EXPECT_TRUE(
      ShapesIntersect(c, At(0, 0, 0), c, AtRot(0, 0.039, 0, Eigen::Vector3d::UnitY(), M_PI / 2)));
  EXPECT_FALSE(
      ShapesIntersect(c, At(0, 0, 0), c, AtRot(0, 0.041, 0, Eigen::Vector3d::UnitY(), M_PI / 2)));
  EXPECT_TRUE(ShapesIntersect(c, along_x, c, At(0.1, 0.039, 0)));    // crossing
  EXPECT_TRUE(ShapesIntersect(c, At(0, 0, 0), c, At(0, 0, 0.339)));  // end to end
  EXPECT_FALSE(ShapesIntersect(c, At(0, 0, 0), c, At(0, 0, 0.341)));
}

TEST(Primitives, PointShapeDistanceIsExactOutside) {
  EXPECT_NEAR(PointShapeDistance({0.3, 0, 0}, Shape::Box(0.2, 0.4, 0.6), At(0, 0, 0)), 0.2, 1e-12);
  EXPECT_NEAR(PointShapeDistance({0.4, 0.5, 0}, Shape::Box(0.2, 0.2, 0.2), At(0, 0, 0)), 0.5,
              1e-12);
  EXPECT_LE(PointShapeDistance({0.01, 0, 0}, Shape::Box(0.2, 0.2, 0.2), At(0, 0, 0)), 0.0);
  EXPECT_NEAR(PointShapeDistance({0.2, 0, 0.5}, Shape::Cylinder(0.1, 0.6), At(0, 0, 0)),
              std::hypot(0.1, 0.2), 1e-12);
  EXPECT_NEAR(PointShapeDistance({0, 0, 0.5}, Shape::Capsule(0.1, 0.6), At(0, 0, 0)), 0.1, 1e-12);
  EXPECT_NEAR(PointShapeDistance({1, 1, 1}, Shape::Sphere(0.5), At(1, 1, 0)), 0.5, 1e-12);
}

TEST(Primitives, SupportPointsAreExtreme) {
  const Eigen::Isometry3d pose = AtRot(1, 2, 3, Eigen::Vector3d(1, 2, 3), 0.7);
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const Shape box = Shape::Box(0.1, 0.2, 0.3);
  const Eigen::Vector3d s = SupportPoint(box, pose, 0.0, dir);
  // The support along dir of a box is at least as far as every corner.
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner(i & 1 ? 0.05 : -0.05, i & 2 ? 0.1 : -0.1, i & 4 ? 0.15 : -0.15);
    EXPECT_GE(s.dot(dir) + 1e-12, (pose * corner).dot(dir));
  }
  EXPECT_NEAR(SupportPoint(box, pose, 0.02, dir).dot(dir), s.dot(dir) + 0.02, 1e-12);
}

// The closed forms and libccd (GJK and MPR) agree away from the boundary, on random pairs of
// every type combination.
TEST(Primitives, ClosedFormsAgreeWithLibccdOnRandomPairs) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pos(-0.3, 0.3), size(0.02, 0.2), angle(-M_PI, M_PI);
  auto random_shape = [&](int type) {
    switch (type) {
      case 0:
        return Shape::Sphere(size(rng));
      case 1:
        return Shape::Box(size(rng), size(rng), size(rng));
      case 2:
        return Shape::Cylinder(size(rng), size(rng));
      default:
        return Shape::Capsule(size(rng), size(rng));
    }
  };
  auto random_pose = [&] {
    return AtRot(pos(rng), pos(rng), pos(rng),
                 Eigen::Vector3d(pos(rng), pos(rng), pos(rng)) + Eigen::Vector3d(0, 0, 1e-3),
                 angle(rng));
  };
  int hits = 0, misses = 0, compared = 0;
  for (int i = 0; i < 4000; ++i) {
    const Shape a = random_shape(i % 4), b = random_shape((i / 4) % 4);
    const Eigen::Isometry3d pa = random_pose(), pb = random_pose();
    const double margin = (i % 3 == 0) ? 0.01 : 0.0;
    const bool closed = ShapesIntersect(a, pa, b, pb, margin);
    // Only compare pairs clearly away from touching: shrink/grow by 1 mm and require agreement.
    const bool inner = ShapesIntersect(a, pa, b, pb, std::max(0.0, margin - 1e-3));
    const bool outer = ShapesIntersect(a, pa, b, pb, margin + 1e-3);
    if (inner != outer) continue;
    ++compared;
    EXPECT_EQ(closed, ShapesIntersect(a, pa, b, pb, margin, CcdOnly(ConvexAlgorithm::kGjk)))
        << "pair " << i;
    EXPECT_EQ(closed, ShapesIntersect(a, pa, b, pb, margin, CcdOnly(ConvexAlgorithm::kMpr)))
        << "pair " << i;
    (closed ? hits : misses)++;
  }
  EXPECT_GT(compared, 3000);
  EXPECT_GT(hits, 300);
  EXPECT_GT(misses, 300);
}

TEST(Primitives, PenetrationDepthOfOverlappingBoxes) {
  const Shape b = Shape::Box(0.2, 0.2, 0.2);
  EXPECT_NEAR(PenetrationDepth(b, At(0, 0, 0), b, At(0.17, 0, 0)), 0.03, 1e-4);
  EXPECT_LT(PenetrationDepth(b, At(0, 0, 0), b, At(0.3, 0, 0)), 0.0);
}

}  // namespace
}  // namespace ambidex::collision
