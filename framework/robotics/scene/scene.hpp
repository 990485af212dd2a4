#pragma once
/// @file
/// The in-memory model of a scene file (docs/scene-format.md): robot and end-effector file
/// paths, the robot's base pose, the start configuration, obstacles and graspable objects as
/// placed primitives in the world frame, grasps as TCP poses in the object frame, and the target.
/// Every entry keeps the file position it came from, so later checks that need other files
/// (ValidateEndEffectors, ValidateJoints) still report `file:line:col`.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::scene {

/// A 1-based position in the scene file.
struct SourceLocation {
  int line = 0;
  int column = 0;
};

/// One grasp: the TCP pose in the object frame (TCP z = approach direction, into the object).
struct Grasp {
  std::string name;
  Eigen::Isometry3d tcp_in_object = Eigen::Isometry3d::Identity();
  SourceLocation where;
};

/// The grasps of one end effector on one object, in file order.
struct GraspSet {
  std::string end_effector;
  std::vector<Grasp> grasps;
  SourceLocation where;  ///< of the end-effector key
};

/// A static obstacle; its shape pose is in the world frame.
struct Obstacle {
  std::string name;
  geometry::PlacedShape shape;
  SourceLocation where;
};

/// A graspable object (also an obstacle for everything that does not grasp it).
struct Object {
  std::string name;
  geometry::PlacedShape shape;  ///< pose in the world frame; it is the object frame
  std::vector<GraspSet> grasps;
  SourceLocation where;

  /// The grasps for end effector `eef`, or nullptr if the object has none for it.
  const GraspSet* GraspsFor(std::string_view eef) const;
};

/// One named joint of the start configuration.
struct JointValue {
  std::string joint;
  double value = 0.0;
  SourceLocation where;
};

/// A loaded and validated scene.
struct Scene {
  std::filesystem::path file;           ///< the scene file as given to LoadScene
  std::filesystem::path robot;          ///< URDF, resolved against the scene file's folder
  std::filesystem::path end_effectors;  ///< eef file, resolved against the scene file's folder
  Eigen::Isometry3d robot_pose = Eigen::Isometry3d::Identity();  ///< robot base in the world
  /// `platform: free`: the base may drive (the end-effector file's `platform:` joints join the
  /// plan); `fixed` (the default): it stays where it is. Commands override it (--platform,
  /// --no-platform).
  bool platform_free = false;
  std::vector<JointValue> start;  ///< in file order; joints not named are 0
  std::vector<Obstacle> obstacles;
  std::vector<Object> objects;
  std::size_t target_index = 0;  ///< index into objects

  /// The target object.
  const Object& target() const { return objects[target_index]; }

  /// The start value of `joint` (0 when the scene does not name it).
  double StartValue(std::string_view joint) const;
};

/// Builds a pose from URDF-style xyz and rpy (R = Rz(yaw) Ry(pitch) Rx(roll), fixed axes).
Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

}  // namespace ambidex::scene
