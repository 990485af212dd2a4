#include "components/motion_planning/clearance.hpp"

namespace ambidex::planning {

geometry::Shape Grown(const geometry::Shape& shape, double distance) {
  geometry::Shape s = shape;
  switch (s.type) {
    case geometry::ShapeType::kBox:
      s.size += Eigen::Vector3d::Constant(2.0 * distance);
      break;
    case geometry::ShapeType::kCylinder:
      s.size.x() += distance;
      s.size.y() += 2.0 * distance;
      break;
    case geometry::ShapeType::kSphere:
    case geometry::ShapeType::kCapsule:
      s.size.x() += distance;
      break;
  }
  return s;
}

void GrowNonTargets(scene::Scene& scene, double distance) {
  if (!(distance > 0.0)) return;
  for (scene::Obstacle& o : scene.obstacles)
    o.shape.shape = Grown(o.shape.shape, distance);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    if (i != scene.target_index)
      scene.objects[i].shape.shape = Grown(scene.objects[i].shape.shape, distance);
}

}  // namespace ambidex::planning
