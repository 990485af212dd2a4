#include "framework/robotics/collision/sphere_cover.hpp"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "framework/robotics/collision/primitives.hpp"

namespace ambidex::collision {
namespace {

using geometry::Shape;

// Every point of the shape (sampled densely, surface points included) lies in some covering
// sphere, and no covering sphere is much larger than needed.
TEST(SphereCover, UnionContainsTheShape) {
  const Shape shapes[] = {Shape::Sphere(0.07),
                          Shape::Cylinder(0.045, 0.24),
                          Shape::Cylinder(0.35, 0.7),
                          Shape::Cylinder(0.06, 0.04),
                          Shape::Capsule(0.02, 0.3),
                          Shape::Capsule(0.05, 0.0),
                          Shape::Box(0.042, 0.096, 0.104),
                          Shape::Box(0.3, 0.22, 0.5),
                          Shape::Box(1.0, 0.02, 0.02)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Shape& shape : shapes) {
    for (std::size_t max_spheres : {1u, 3u, 8u}) {
      const auto cover = CoverWithSpheres(shape, 0.15, max_spheres);
      ASSERT_FALSE(cover.empty());
      EXPECT_LE(cover.size(), max_spheres);
      const double bound = shape.BoundingRadius();
      // The shape's box in its frame; samples in it, plus its corners and the mid-points of its
      // faces and edges projected onto the shape (extreme points: the worst case for a cover).
      Eigen::Vector3d half = Eigen::Vector3d::Zero();
      const double r = shape.size.x();
      switch (shape.type) {
        case geometry::ShapeType::kSphere:
          half = Eigen::Vector3d::Constant(r);
          break;
        case geometry::ShapeType::kBox:
          half = 0.5 * shape.size;
          break;
        case geometry::ShapeType::kCylinder:
          half = Eigen::Vector3d(r, r, 0.5 * shape.size.y());
          break;
        case geometry::ShapeType::kCapsule:
          half = Eigen::Vector3d(r, r, 0.5 * shape.size.y() + r);
          break;
      }
      std::vector<Eigen::Vector3d> samples;
      for (int i = 0; i < 20000; ++i)
        samples.push_back(half.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
      for (int i = 0; i < 27; ++i) {
        const Eigen::Vector3d g(i % 3 - 1.0, (i / 3) % 3 - 1.0, i / 9 - 1.0);
        samples.push_back(half.cwiseProduct(g));
        if (g.head<2>().norm() > 0) {  // rim points of round shapes
          Eigen::Vector3d rim = g;
          rim.head<2>() *= r / g.head<2>().norm();
          rim.z() *= half.z() - (shape.type == geometry::ShapeType::kCapsule ? r : 0.0);
          samples.push_back(rim);
        }
      }
      int inside = 0;
      for (const Eigen::Vector3d& p : samples) {
        const double d = PointShapeDistance(p, shape, Eigen::Isometry3d::Identity());
        if (d > 1e-12) continue;
        ++inside;
        bool covered = false;
        for (const CoverSphere& c : cover)
          covered = covered || (p - c.centre).norm() <= c.radius + 1e-12;
        ASSERT_TRUE(covered) << "type " << static_cast<int>(shape.type) << " max " << max_spheres
                             << " point " << p.transpose();
      }
      EXPECT_GT(inside, 100);
      for (const CoverSphere& c : cover)
        EXPECT_LE(c.radius, bound + 1e-12);
    }
  }
}

TEST(SphereCover, LongShapesGetTightCovers) {
  // The forearm: radius 4.5 cm; with 15 % tolerance the covering spheres are at most 5.2 cm.
  const auto forearm = CoverWithSpheres(Shape::Cylinder(0.045, 0.24), 0.15, 8);
  EXPECT_GT(forearm.size(), 2u);
  for (const CoverSphere& c : forearm)
    EXPECT_LE(c.radius, 0.045 * 1.15 + 1e-12);
  const auto capsule = CoverWithSpheres(Shape::Capsule(0.02, 0.1), 0.15, 8);
  for (const CoverSphere& c : capsule)
    EXPECT_LE(c.radius, 0.02 * 1.15 + 1e-12);
  // A box is split along its long axes: the torso's cells are far smaller than its bounding sphere.
  const auto torso = CoverWithSpheres(Shape::Box(0.3, 0.22, 0.5), 0.15, 8);
  EXPECT_EQ(torso.size(), 8u);
  EXPECT_LT(torso[0].radius, 0.6 * Shape::Box(0.3, 0.22, 0.5).BoundingRadius());
}

}  // namespace
}  // namespace ambidex::collision
