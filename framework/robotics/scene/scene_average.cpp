#include "framework/robotics/scene/scene_average.hpp"

#include <cassert>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace ambidex::scene {

namespace {

/// The mean pose of the body `name` over every frame that has it (`Bodies` gives a frame's list).
template <typename Bodies>
Eigen::Isometry3d MeanPose(std::span<const Scene* const> frames, const std::string& name,
                           const Eigen::Isometry3d& newest, Bodies bodies) {
  const Eigen::Quaterniond reference(newest.linear());
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d rotation = Eigen::Vector4d::Zero();
  int count = 0;
  for (const Scene* frame : frames) {
    for (const auto& body : bodies(*frame)) {
      if (body.name != name) continue;
      Eigen::Quaterniond q(body.shape.pose.linear());
      if (q.dot(reference) < 0.0) q.coeffs() = -q.coeffs();
      position += body.shape.pose.translation();
      rotation += q.coeffs();
      ++count;
      break;
    }
  }
  Eigen::Isometry3d mean = Eigen::Isometry3d::Identity();
  mean.translation() = position / count;
  mean.linear() = Eigen::Quaterniond(rotation.normalized()).toRotationMatrix();
  return mean;
}

}  // namespace

Scene AverageBodyPoses(std::span<const Scene* const> frames) {
  assert(!frames.empty());
  Scene out = *frames.back();
  for (Obstacle& o : out.obstacles) {
    o.shape.pose =
        MeanPose(frames, o.name, o.shape.pose,
                 [](const Scene& s) -> const std::vector<Obstacle>& { return s.obstacles; });
  }
  for (Object& o : out.objects) {
    o.shape.pose = MeanPose(frames, o.name, o.shape.pose,
                            [](const Scene& s) -> const std::vector<Object>& { return s.objects; });
  }
  return out;
}

}  // namespace ambidex::scene
