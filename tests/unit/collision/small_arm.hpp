#pragma once
/// @file
/// The synthetic robot of the collision tests: a planar 3-link arm among a few obstacles, small
/// enough to reason about by hand and varied enough that every exact test (closed forms and
/// libccd) runs. Shared so the checker, batching and allocation tests exercise the same scene.
#include <span>

#include <Eigen/Geometry>

#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/motion_bound.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"

namespace ambidex::collision::testing {

/// A pose at (x, y, z) without rotation.
inline Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

/// The small arm's FK: joint i turns about z at the origin of link i, links are 0.3 m along x.
inline void SmallArmForwardKinematics(std::span<const double> q,
                                      std::span<Eigen::Isometry3d> poses) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < 3; ++i) {
    t = t * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ());
    poses[i] = t;
    t = t * Eigen::Translation3d(0.3, 0, 0);
  }
}

/// The small arm's motion bounds: joint j turns links j..2 about z at the origin of link j, so a
/// point of link l is at most 0.3 (l - j) m plus the link's extent (0.3, 0.305, 0.24) away. With
/// `axes`, also the configuration-dependent part (axis j through link j's origin, link l moved by
/// joints 0..l).
inline MotionBound SmallArmMotionBound(bool axes) {
  using geometry::Shape;
  const double extent[] = {0.15 + Shape::Box(0.3, 0.05, 0.05).BoundingRadius(),
                           0.15 + Shape::Capsule(0.03, 0.25).BoundingRadius(), 0.24};
  MotionBound b;
  b.per_unit.assign(9, 0.0);
  for (int j = 0; j < 3; ++j) {
    for (int l = j; l < 3; ++l)
      b.per_unit[static_cast<std::size_t>(j * 3 + l)] = 0.3 * (l - j) + extent[l];
  }
  if (axes) {
    for (std::size_t j = 0; j < 3; ++j)
      b.axes.push_back({j, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), false});
    b.depth = {1, 2, 3};
  }
  return b;
}

/// The small arm's links and shapes: a box, a capsule, a cylinder + sphere hand.
inline RobotCollisionModel SmallArmModel() {
  using geometry::Shape;
  RobotCollisionModel model;
  model.num_links = 3;
  model.shapes.push_back({0, {Shape::Box(0.3, 0.05, 0.05), At(0.15, 0, 0)}});
  model.shapes.push_back({1, {Shape::Capsule(0.03, 0.25), At(0.15, 0, 0)}});
  model.shapes.push_back({2, {Shape::Cylinder(0.03, 0.2), At(0.1, 0, 0)}});
  model.shapes.push_back({2, {Shape::Sphere(0.04), At(0.2, 0, 0)}});
  model.ignored_pairs = {{0, 1}, {1, 2}};
  return model;
}

/// Links of 0.3 m about z (box, capsule, cylinder + sphere hand) among a box, a thin post, a thin
/// plate and a ball (world body 3) that the hand (link 2) may touch. Joint limits +-3, +-2.5,
/// +-2.5 rad; PARAMS supplies every other validator setting.
inline RobotStateValidator MakeSmallArm(RobotStateValidatorParams params = {}) {
  using geometry::Shape;
  const RobotCollisionModel model = SmallArmModel();
  CollisionWorld world;
  world.AddObstacle("box", {Shape::Box(0.2, 0.2, 0.2), At(0.5, 0.3, 0)});
  world.AddObstacle("post", {Shape::Cylinder(0.02, 1.0), At(-0.3, 0.4, 0)});
  world.AddObstacle("thin", {Shape::Box(0.01, 0.3, 0.3), At(0.0, -0.6, 0)});
  world.AddObject("ball", {Shape::Sphere(0.05), At(0.2, -0.5, 0)});
  ForwardKinematics fk = SmallArmForwardKinematics;
  params.lower = {-3.0, -2.5, -2.5};
  params.upper = {3.0, 2.5, 2.5};
  RobotStateValidator v(3, fk, CollisionChecker(model, world), params);
  const std::size_t hand[] = {2};
  v.checker().AllowTouch(hand, 3);
  return v;
}

}  // namespace ambidex::collision::testing
