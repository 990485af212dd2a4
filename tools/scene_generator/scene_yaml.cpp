#include "tools/scene_generator/scene_yaml.hpp"

#include <cmath>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::scenegen {
namespace {

/// URDF rpy of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll)); at pitch = +-90 deg roll is 0.
Eigen::Vector3d Rpy(const Eigen::Matrix3d& r) {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::hypot(r(0, 0), r(1, 0)) > 1e-9)
    return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
  return {0.0, pitch, std::atan2(-r(0, 1), r(1, 1))};
}

std::string Num(double v) {
  const std::string s = fmt::format("{:.12g}", v);
  return s == "-0" ? "0" : s;
}

std::string Pose(const Eigen::Isometry3d& pose) {
  const Eigen::Vector3d t = pose.translation();
  const Eigen::Vector3d rpy = Rpy(pose.linear());
  return fmt::format("{{xyz: [{}, {}, {}], rpy: [{}, {}, {}]}}", Num(t.x()), Num(t.y()), Num(t.z()),
                     Num(rpy.x()), Num(rpy.y()), Num(rpy.z()));
}

std::string ShapeField(const geometry::Shape& s) {
  switch (s.type) {
    case geometry::ShapeType::kBox:
      return fmt::format("box: [{}, {}, {}]", Num(s.size.x()), Num(s.size.y()), Num(s.size.z()));
    case geometry::ShapeType::kCylinder:
      return fmt::format("cylinder: [{}, {}]", Num(s.size.x()), Num(s.size.y()));
    case geometry::ShapeType::kSphere:
      return fmt::format("sphere: {}", Num(s.size.x()));
    case geometry::ShapeType::kCapsule:
      return fmt::format("capsule: [{}, {}]", Num(s.size.x()), Num(s.size.y()));
  }
  return {};
}

std::string RelativeTo(const std::filesystem::path& p, const std::filesystem::path& folder) {
  std::error_code ec;
  const auto rel = std::filesystem::relative(std::filesystem::absolute(p),
                                             std::filesystem::absolute(folder), ec);
  return (ec || rel.empty() ? std::filesystem::absolute(p) : rel).generic_string();
}

std::string Header(const GeneratedScene& g) {
  std::string out = fmt::format(
      "# A generated kitchen: `ambidex scene generate --family {} --seed {}` (family {}).\n"
      "# Grasps come from the rule per shape (TCP z = approach, 1 cm outside the surface on the\n"
      "# approach line through the centre); none is tuned for this scene.\n"
      "# Target in view of the start head pose: {}.\n"
      "# Grasps with a collision-free IK solution of the arm chain:\n",
      ToString(g.family), g.seed, ToString(g.family), g.target_in_view ? "yes" : "no");
  for (const auto& [eef, grasps] : g.reachable) {
    std::string list;
    for (const std::string& n : grasps)
      list += (list.empty() ? "" : ", ") + n;
    out += fmt::format("#   {}: {}\n", eef, list.empty() ? "none" : list);
  }
  return out;
}

}  // namespace

std::string SceneYaml(const GeneratedScene& g, const std::filesystem::path& file) {
  const scene::Scene& s = g.scene;
  const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
  std::string out = Header(g);
  out += fmt::format("robot: {}\nend_effectors: {}\nrobot_pose: {}\n", RelativeTo(s.robot, folder),
                     RelativeTo(s.end_effectors, folder), Pose(s.robot_pose));
  if (s.platform_free) out += "platform: free\n";
  if (!s.start.empty()) {
    std::string start;
    for (const scene::JointValue& j : s.start)
      start += fmt::format("{}{}: {}", start.empty() ? "" : ", ", j.joint, Num(j.value));
    out += fmt::format("start: {{{}}}\n", start);
  }
  if (!s.obstacles.empty()) out += "obstacles:\n";
  for (const scene::Obstacle& o : s.obstacles)
    out += fmt::format("  - {{name: {}, {}, pose: {}}}\n", o.name, ShapeField(o.shape.shape),
                       Pose(o.shape.pose));
  out += "objects:\n";
  for (const scene::Object& o : s.objects) {
    out += fmt::format("  - name: {}\n    {}\n    pose: {}\n", o.name, ShapeField(o.shape.shape),
                       Pose(o.shape.pose));
    if (o.grasps.empty()) continue;
    out += "    grasps:\n";
    for (const scene::GraspSet& set : o.grasps) {
      out += fmt::format("      {}:\n", set.end_effector);
      for (const scene::Grasp& gr : set.grasps)
        out += fmt::format("        - {{name: {}, pose: {}}}\n", gr.name, Pose(gr.tcp_in_object));
    }
  }
  out += fmt::format("target: {}\n", s.target().name);
  return out;
}

void WriteScene(const GeneratedScene& g, const std::filesystem::path& file) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream f(file);
  f << SceneYaml(g, file);
  f.close();
  if (!f) throw Error(fmt::format("{}: cannot write the scene file", file.string()));
}

}  // namespace ambidex::scenegen
