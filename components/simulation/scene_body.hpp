#pragma once
/// @file
/// A rigid body of the simulated scene (an obstacle or a graspable object), as plain data so the
/// scene loader and the simulator need not know each other.
#include <string>

#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::simulation {

/// An obstacle (fixed in the world) or an object (graspable: it can be attached to a hand).
struct SceneBody {
  std::string name;
  geometry::Shape shape;                                   ///< centred on `pose`
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< in the world
  bool graspable = false;                                  ///< objects: true; obstacles: false
  double mass = 0.5;                                       ///< [kg], loads the hand once grasped
};

}  // namespace ambidex::simulation
