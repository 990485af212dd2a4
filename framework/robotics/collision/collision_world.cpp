#include "framework/robotics/collision/collision_world.hpp"

#include "framework/common/check.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::collision {

std::size_t CollisionWorld::AddObstacle(std::string name, const geometry::PlacedShape& shape) {
  return Add(std::move(name), shape, false);
}

std::size_t CollisionWorld::AddObject(std::string name, const geometry::PlacedShape& shape) {
  return Add(std::move(name), shape, true);
}

std::size_t CollisionWorld::Add(std::string name, const geometry::PlacedShape& shape,
                                bool is_object) {
  AMBIDEX_THROW_UNLESS(!Find(name), InputError, "collision world: duplicate body name '{}'", name);
  bodies_.push_back({std::move(name), shape, is_object});
  return bodies_.size() - 1;
}

std::optional<std::size_t> CollisionWorld::Find(std::string_view name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return i;
  }
  return std::nullopt;
}

CollisionWorld CollisionWorld::FromScene(const scene::Scene& scene) {
  const Eigen::Isometry3d base_T_world = scene.robot_pose.inverse(Eigen::Isometry);
  CollisionWorld world;
  for (const scene::Obstacle& o : scene.obstacles) {
    world.AddObstacle(o.name, {o.shape.shape, base_T_world * o.shape.pose});
  }
  for (const scene::Object& o : scene.objects) {
    world.AddObject(o.name, {o.shape.shape, base_T_world * o.shape.pose});
  }
  return world;
}

}  // namespace ambidex::collision
