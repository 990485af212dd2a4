#pragma once
/// @file
/// The static part of a collision query: obstacles and graspable objects as placed primitives in
/// one frame (the frame the robot's link poses are given in; for scenes, the robot base frame).
/// Bodies are indexed in insertion order; the checker refers to them by index.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::scene {
struct Scene;
}

namespace ambidex::collision {

/// One static body.
struct WorldBody {
  std::string name;
  geometry::PlacedShape shape;  ///< pose in the world (checking) frame
  bool is_object = false;       ///< graspable object (may be touched when allowed) or obstacle
};

/// A list of static bodies.
class CollisionWorld final {
 public:
  /// Adds an obstacle and returns its index. @throws ambidex::InputError on a duplicate name.
  std::size_t AddObstacle(std::string name, const geometry::PlacedShape& shape);

  /// Adds a graspable object and returns its index. @throws ambidex::InputError on a duplicate
  /// name.
  std::size_t AddObject(std::string name, const geometry::PlacedShape& shape);

  /// The index of the body called `name`, if any.
  std::optional<std::size_t> Find(std::string_view name) const;

  /// Moves body `index` (a re-localized object). @pre index < size().
  void SetPose(std::size_t index, const Eigen::Isometry3d& pose) {
    bodies_[index].shape.pose = pose;
  }

  const std::vector<WorldBody>& bodies() const { return bodies_; }
  std::size_t size() const { return bodies_.size(); }

  /// The bodies of a scene, expressed in the robot base frame (scene poses are in the world; the
  /// link poses that FK computes are in the base frame): base_T_body = inverse(robot_pose) *
  /// world_T_body.
  static CollisionWorld FromScene(const scene::Scene& scene);

 private:
  std::size_t Add(std::string name, const geometry::PlacedShape& shape, bool is_object);
  std::vector<WorldBody> bodies_;
};

}  // namespace ambidex::collision
