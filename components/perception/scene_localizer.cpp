#include "components/perception/scene_localizer.hpp"

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::perception {

Eigen::Matrix3d RandomSmallRotation(double angle_std, std::mt19937_64& rng) {
  if (angle_std <= 0.0) return Eigen::Matrix3d::Identity();
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d axis(normal(rng), normal(rng), normal(rng));
  const double norm = axis.norm();
  if (norm < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle_std * normal(rng), axis / norm).toRotationMatrix();
}

SceneLocalizer::SceneLocalizer(const scene::Scene& truth, const SceneLocalizerParams& params)
    : params_(params) {
  if (!std::isfinite(params.orientation_noise_std) || params.orientation_noise_std < 0.0) {
    throw InputError(fmt::format("scene localizer: orientation_noise_std must be >= 0 (got {})",
                                 params.orientation_noise_std));
  }
  if (!std::isfinite(params.partial_view_radius) || params.partial_view_radius < 0.0) {
    throw InputError(fmt::format("scene localizer: partial_view_radius must be >= 0 (got {})",
                                 params.partial_view_radius));
  }
  const auto PartialViewPoints = [&params](const geometry::Shape& shape) {
    return shape.BoundingRadius() >= params.partial_view_radius ? SurfacePoints(shape)
                                                                : std::vector<Eigen::Vector3d>{};
  };
  world_to_base_ = truth.robot_pose.inverse();
  const Eigen::Isometry3d& world_to_base = world_to_base_;
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    bodies_.push_back({BodyKind::kObject, static_cast<int>(i), truth.objects[i].name,
                       world_to_base * truth.objects[i].shape.pose,
                       PartialViewPoints(truth.objects[i].shape.shape)});
  }
  for (std::size_t i = 0; i < truth.obstacles.size(); ++i) {
    bodies_.push_back({BodyKind::kObstacle, static_cast<int>(i), truth.obstacles[i].name,
                       world_to_base * truth.obstacles[i].shape.pose,
                       PartialViewPoints(truth.obstacles[i].shape.shape)});
  }
}

void SceneLocalizer::Localize(StereoHead& head, std::vector<PerceivedBody>& out) const {
  out.clear();
  const Eigen::Matrix3d true_cam = head.true_left_camera().linear();
  const Eigen::Matrix3d believed_cam = head.believed_left_camera().linear();
  for (const Body& body : bodies_) {
    // The origin if it is in view, else the first surface point that is.
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::optional<Eigen::Vector3d> position = head.ObservePoint(body.pose_in_base.translation());
    for (std::size_t k = 0; !position && k < body.points.size(); ++k) {
      offset = body.points[k];
      position = head.ObservePoint(body.pose_in_base * offset);
    }
    if (!position) continue;
    const Eigen::Matrix3d relative = true_cam.transpose() * body.pose_in_base.linear();
    PerceivedBody seen{body.kind, body.index, body.name, Eigen::Isometry3d::Identity()};
    seen.pose_in_base.linear() =
        believed_cam * relative * RandomSmallRotation(params_.orientation_noise_std, head.rng());
    seen.pose_in_base.translation() = *position - seen.pose_in_base.linear() * offset;
    out.push_back(std::move(seen));
  }
}

std::vector<Eigen::Vector3d> SurfacePoints(const geometry::Shape& shape) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d s = shape.size;
  switch (shape.type) {
    case geometry::ShapeType::kBox:
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0}) {
          Eigen::Vector3d p = Eigen::Vector3d::Zero();
          p[axis] = 0.5 * sign * s[axis];
          points.push_back(p);
        }
      for (int i = 0; i < 8; ++i)
        points.emplace_back((i & 1 ? 0.5 : -0.5) * s.x(), (i & 2 ? 0.5 : -0.5) * s.y(),
                            (i & 4 ? 0.5 : -0.5) * s.z());
      break;
    case geometry::ShapeType::kCylinder:
      points.emplace_back(0.0, 0.0, 0.5 * s.y());
      points.emplace_back(0.0, 0.0, -0.5 * s.y());
      for (int i = 0; i < 8; ++i) {
        const double a = 0.5 * M_PI * (i % 4);
        points.emplace_back(s.x() * std::cos(a), s.x() * std::sin(a), (i < 4 ? 0.5 : -0.5) * s.y());
      }
      break;
    case geometry::ShapeType::kSphere:
    case geometry::ShapeType::kCapsule: {
      const double r = s.x(), h = shape.type == geometry::ShapeType::kCapsule ? 0.5 * s.y() : 0.0;
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0}) {
          Eigen::Vector3d p = Eigen::Vector3d::Zero();
          p[axis] = sign * (r + (axis == 2 ? h : 0.0));
          points.push_back(p);
        }
      break;
    }
  }
  return points;
}

int SceneLocalizer::FindBody(std::string_view name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void SceneLocalizer::SetTrueWorldPose(std::size_t body, const Eigen::Isometry3d& pose_in_world) {
  bodies_[body].pose_in_base = world_to_base_ * pose_in_world;
}

const Eigen::Isometry3d& SceneLocalizer::true_pose_in_base(BodyKind kind, int index) const {
  for (const Body& body : bodies_) {
    if (body.kind == kind && body.index == index) return body.pose_in_base;
  }
  throw InputError(fmt::format("scene localizer: no {} with index {}",
                               kind == BodyKind::kObject ? "object" : "obstacle", index));
}

}  // namespace ambidex::perception
