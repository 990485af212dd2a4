#include "framework/robotics/scene/scene.hpp"

namespace ambidex::scene {

const GraspSet* Object::GraspsFor(std::string_view eef) const {
  for (const GraspSet& set : grasps) {
    if (set.end_effector == eef) return &set;
  }
  return nullptr;
}

double Scene::StartValue(std::string_view joint) const {
  for (const JointValue& jv : start) {
    if (jv.joint == joint) return jv.value;
  }
  return 0.0;
}

Eigen::Isometry3d PoseFromXyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

}  // namespace ambidex::scene
