#include "components/simulation/scene_setup.hpp"

#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::simulation {

std::unique_ptr<Simulator> MakeSimulator(const scene::Scene& scene, SimulatorParams params,
                                         double object_mass) {
  params.robot_pose = scene.robot_pose;
  auto sim = std::make_unique<Simulator>(scene.robot.string(), std::move(params));
  scene::ValidateJoints(scene, sim->joint_names());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim->num_joints()));
  for (const scene::JointValue& v : scene.start)
    q[static_cast<Eigen::Index>(sim->JointIndex(v.joint))] = v.value;
  sim->SetJointPositions(q);
  for (const scene::Obstacle& o : scene.obstacles) {
    sim->AddSceneBody(SceneBody{o.name, o.shape.shape, o.shape.pose, false, 0.0});
  }
  for (const scene::Object& o : scene.objects) {
    sim->AddSceneBody(SceneBody{o.name, o.shape.shape, o.shape.pose, true, object_mass});
  }
  return sim;
}

}  // namespace ambidex::simulation
