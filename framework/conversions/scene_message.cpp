#include "framework/conversions/scene_message.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/msgs/pose_conversion.hpp"

namespace ambidex::conversions {
namespace {

void ToShape(const geometry::Shape& shape, ambidex_msgs_Shape& out) {
  const Eigen::Vector3d& d = shape.size;
  double dims[3] = {d.x(), d.y(), d.z()};
  std::size_t n = 0;
  switch (shape.type) {
    case geometry::ShapeType::kBox:
      out.kind = ambidex_msgs_SHAPE_BOX;
      n = 3;
      break;
    case geometry::ShapeType::kSphere:
      out.kind = ambidex_msgs_SHAPE_SPHERE;
      n = 1;
      break;
    case geometry::ShapeType::kCylinder:
      out.kind = ambidex_msgs_SHAPE_CYLINDER;
      n = 2;
      break;
    case geometry::ShapeType::kCapsule:
      out.kind = ambidex_msgs_SHAPE_CAPSULE;
      n = 2;
      break;
  }
  msgs::Assign(out.dimensions, std::span<const double>(dims, n));
}

void ToObject(const std::string& name, const geometry::PlacedShape& placed,
              ambidex_msgs_ObjectPose& out) {
  msgs::SetString(out.name, name);
  msgs::FromIsometry(placed.pose, out.pose);
  ToShape(placed.shape, out.shape);
}

void Require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError(fmt::format("scene message: {}: {}", field, what));
}

Eigen::Isometry3d FromPose(const ambidex_msgs_Pose& p, const std::string& field) {
  for (int k = 0; k < 3; ++k) {
    Require(std::isfinite(p.position[k]), field + ".position",
            fmt::format("component {} is {}", k, p.position[k]));
  }
  for (int k = 0; k < 4; ++k) {
    Require(std::isfinite(p.orientation[k]), field + ".orientation",
            fmt::format("component {} is {}", k, p.orientation[k]));
  }
  const double norm = msgs::QuaternionNorm(p);
  Require(std::abs(norm - 1.0) <= msgs::kUnitQuaternionTolerance, field + ".orientation",
          fmt::format("quaternion of norm {} is not a unit quaternion (x, y, z, w)", norm));
  return msgs::ToIsometry(p);
}

geometry::Shape FromShape(const ambidex_msgs_Shape& s, const std::string& field) {
  const auto d = msgs::View(s.dimensions);
  std::size_t expected = 0;
  geometry::ShapeType type = geometry::ShapeType::kSphere;
  // The int32 as it came: a value outside the enumerators is no ShapeKind to load.
  std::int32_t kind = 0;
  static_assert(sizeof(kind) == sizeof(s.kind));
  std::memcpy(&kind, &s.kind, sizeof(kind));
  switch (kind) {
    case ambidex_msgs_SHAPE_BOX:
      type = geometry::ShapeType::kBox;
      expected = 3;
      break;
    case ambidex_msgs_SHAPE_SPHERE:
      type = geometry::ShapeType::kSphere;
      expected = 1;
      break;
    case ambidex_msgs_SHAPE_CYLINDER:
      type = geometry::ShapeType::kCylinder;
      expected = 2;
      break;
    case ambidex_msgs_SHAPE_CAPSULE:
      type = geometry::ShapeType::kCapsule;
      expected = 2;
      break;
    default:
      Require(false, field + ".kind", fmt::format("unknown shape kind {}", kind));
  }
  Require(d.size() == expected, field + ".dimensions",
          fmt::format("{} values, expected {}", d.size(), expected));
  geometry::Shape shape;
  shape.type = type;
  for (std::size_t k = 0; k < d.size(); ++k) {
    Require(std::isfinite(d[k]) && d[k] > 0.0, field + ".dimensions",
            fmt::format("value {} is {}, must be > 0", k, d[k]));
    shape.size[static_cast<Eigen::Index>(k)] = d[k];
  }
  return shape;
}

std::string NameOf(const char* name, const std::string& field) {
  const std::string out(msgs::View(name));
  Require(!out.empty(), field + ".name", "empty name");
  return out;
}

}  // namespace

void ToSceneMessage(const scene::Scene& scene, std::string_view frame_id,
                    std::chrono::nanoseconds stamp, ambidex_msgs_Scene& out) {
  if (scene.objects.empty()) throw InputError("scene message: the scene has no target object");
  out.header.stamp = msgs::ToTime(stamp);
  if (msgs::View(out.header.frame_id) != frame_id) msgs::SetString(out.header.frame_id, frame_id);
  const scene::Object& target = scene.target();
  const auto obstacles = msgs::Resize(
      out.obstacles, static_cast<std::uint32_t>(scene.obstacles.size() + scene.objects.size() - 1));
  std::size_t k = 0;
  for (const scene::Obstacle& o : scene.obstacles)
    ToObject(o.name, o.shape, obstacles[k++]);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (i != scene.target_index)
      ToObject(scene.objects[i].name, scene.objects[i].shape, obstacles[k++]);
  }
  ToObject(target.name, target.shape, out.target);
  const auto sets = msgs::Resize(out.grasps, static_cast<std::uint32_t>(target.grasps.size()));
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const scene::GraspSet& set = target.grasps[i];
    msgs::SetString(sets[i].eef, set.end_effector);
    const auto grasps = msgs::Resize(sets[i].grasps, static_cast<std::uint32_t>(set.grasps.size()));
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      msgs::SetString(grasps[g].name, set.grasps[g].name);
      msgs::FromIsometry(set.grasps[g].tcp_in_object, grasps[g].pose);
    }
  }
}

scene::Scene FromSceneMessage(const ambidex_msgs_Scene& msg, const scene::Scene& base) {
  scene::Scene out;
  out.file = base.file;
  out.robot = base.robot;
  out.end_effectors = base.end_effectors;
  out.start = base.start;
  out.robot_pose =
      msgs::View(msg.header.frame_id) == "world" ? base.robot_pose : Eigen::Isometry3d::Identity();
  std::vector<std::string> names;
  const auto unique = [&names](const std::string& name, const std::string& field) {
    for (const std::string& n : names)
      Require(n != name, field + ".name", fmt::format("duplicate name '{}'", name));
    names.push_back(name);
  };
  const auto obstacles = msgs::View(msg.obstacles);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string field = fmt::format("obstacles[{}]", i);
    scene::Obstacle o;
    o.name = NameOf(obstacles[i].name, field);
    unique(o.name, field);
    o.shape.shape = FromShape(obstacles[i].shape, field + ".shape");
    o.shape.pose = FromPose(obstacles[i].pose, field + ".pose");
    out.obstacles.push_back(std::move(o));
  }
  scene::Object target;
  target.name = NameOf(msg.target.name, "target");
  unique(target.name, "target");
  target.shape.shape = FromShape(msg.target.shape, "target.shape");
  target.shape.pose = FromPose(msg.target.pose, "target.pose");
  const auto sets = msgs::View(msg.grasps);
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const std::string field = fmt::format("grasps[{}]", i);
    scene::GraspSet set;
    set.end_effector = std::string(msgs::View(sets[i].eef));
    Require(!set.end_effector.empty(), field + ".eef", "empty end-effector name");
    for (const scene::GraspSet& other : target.grasps) {
      Require(other.end_effector != set.end_effector, field + ".eef",
              fmt::format("a second grasp set for end effector '{}'", set.end_effector));
    }
    const auto grasps = msgs::View(sets[i].grasps);
    for (std::size_t g = 0; g < grasps.size(); ++g) {
      const std::string gfield = fmt::format("{}.grasps[{}]", field, g);
      scene::Grasp grasp;
      grasp.name = NameOf(grasps[g].name, gfield);
      for (const scene::Grasp& other : set.grasps) {
        Require(other.name != grasp.name, gfield + ".name",
                fmt::format("duplicate grasp '{}'", grasp.name));
      }
      grasp.tcp_in_object = FromPose(grasps[g].pose, gfield + ".pose");
      set.grasps.push_back(std::move(grasp));
    }
    target.grasps.push_back(std::move(set));
  }
  out.objects.push_back(std::move(target));
  out.target_index = 0;
  return out;
}

}  // namespace ambidex::conversions
