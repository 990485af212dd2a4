#include "framework/robotics/scene/scene_loader.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "framework/common/error.hpp"

namespace ambidex::scene {
namespace {

constexpr const char* kShapeKeys[] = {"box", "cylinder", "sphere", "capsule"};

SourceLocation Where(const YAML::Mark& mark) {
  return {mark.line + 1, mark.column + 1};
}

/// Parsing context: the file name for messages.
class Parser {
 public:
  explicit Parser(std::filesystem::path file) : file_(std::move(file)) {}

  template <typename... Args>
  [[noreturn]] void Fail(const YAML::Mark& mark, fmt::format_string<Args...> f,
                         Args&&... args) const {
    throw InputError(fmt::format("{}:{}:{}: {}", file_.string(), mark.line + 1, mark.column + 1,
                                 fmt::format(f, std::forward<Args>(args)...)));
  }

  /// Checks that `node` is a map whose keys are all in `allowed` (no duplicates) and that every
  /// key of `required` is present.
  void ExpectMap(const YAML::Node& node, std::string_view what,
                 std::initializer_list<const char*> allowed,
                 std::initializer_list<const char*> required) const {
    if (!node.IsMap()) Fail(node.Mark(), "{} must be a map", what);
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) Fail(it->first.Mark(), "{}: keys must be plain names", what);
      const std::string key = it->first.Scalar();
      bool known = false;
      for (const char* a : allowed)
        known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed)
          list += (list.empty() ? "" : ", ") + std::string(a);
        Fail(it->first.Mark(), "unknown key '{}' in {} (allowed: {})", key, what, list);
      }
      if (!seen.insert(key).second) Fail(it->first.Mark(), "duplicate key '{}' in {}", key, what);
    }
    for (const char* r : required) {
      if (!seen.count(r)) Fail(node.Mark(), "missing key '{}' in {}", r, what);
    }
  }

  std::string String(const YAML::Node& node, std::string_view what) const {
    if (!node.IsScalar() || node.Scalar().empty())
      Fail(node.Mark(), "{} must be a non-empty string", what);
    return node.Scalar();
  }

  double Number(const YAML::Node& node, std::string_view what) const {
    if (!node.IsScalar()) Fail(node.Mark(), "{} must be a number", what);
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node.Mark(), "{} must be a number, got '{}'", what, node.Scalar());
    }
    if (!std::isfinite(value))
      Fail(node.Mark(), "{} must be finite, got '{}'", what, node.Scalar());
    return value;
  }

  double Positive(const YAML::Node& node, std::string_view what) const {
    const double v = Number(node, what);
    if (v < 0.0) Fail(node.Mark(), "{} must not be negative, got {}", what, v);
    if (v == 0.0) Fail(node.Mark(), "{} must be positive, got 0", what);
    return v;
  }

  Eigen::Vector3d Vector3(const YAML::Node& node, std::string_view what) const {
    if (!node.IsSequence() || node.size() != 3)
      Fail(node.Mark(), "{} must be a list of 3 numbers", what);
    return {Number(node[0], what), Number(node[1], what), Number(node[2], what)};
  }

  Eigen::Isometry3d Pose(const YAML::Node& node, std::string_view what) const {
    if (!node.IsMap())
      Fail(node.Mark(), "{} must be a map {{xyz: [x, y, z], rpy: [r, p, y]}}", what);
    ExpectMap(node, what, {"xyz", "rpy"}, {"xyz", "rpy"});
    return PoseFromXyzRpy(Vector3(node["xyz"], fmt::format("{}.xyz", what)),
                          Vector3(node["rpy"], fmt::format("{}.rpy", what)));
  }

  /// Reads the one shape key of an obstacle or object entry.
  geometry::Shape Shape(const YAML::Node& entry, std::string_view what) const {
    std::string found;
    for (auto it = entry.begin(); it != entry.end(); ++it) {
      const std::string key = it->first.Scalar();
      bool is_shape = false;
      for (const char* k : kShapeKeys)
        is_shape = is_shape || key == k;
      if (!is_shape) continue;
      if (!found.empty()) {
        Fail(it->first.Mark(), "{} has two shape keys '{}' and '{}' (exactly one allowed)", what,
             found, key);
      }
      found = key;
    }
    if (found.empty())
      Fail(entry.Mark(), "{} has no shape key (one of box, cylinder, sphere, capsule)", what);
    const YAML::Node n = entry[found];
    const std::string& name = found;
    if (name == "sphere")
      return geometry::Shape::Sphere(Positive(n, fmt::format("{} sphere radius", what)));
    if (name == "box") {
      if (!n.IsSequence() || n.size() != 3) Fail(n.Mark(), "{} box must be [x, y, z]", what);
      return geometry::Shape::Box(Positive(n[0], fmt::format("{} box x", what)),
                                  Positive(n[1], fmt::format("{} box y", what)),
                                  Positive(n[2], fmt::format("{} box z", what)));
    }
    if (!n.IsSequence() || n.size() != 2)
      Fail(n.Mark(), "{} {} must be [radius, length]", what, name);
    const double r = Positive(n[0], fmt::format("{} {} radius", what, name));
    if (name == "cylinder")
      return geometry::Shape::Cylinder(r, Positive(n[1], fmt::format("{} cylinder length", what)));
    const double l = Number(n[1], fmt::format("{} capsule length", what));
    if (l < 0.0) Fail(n[1].Mark(), "{} capsule length must not be negative, got {}", what, l);
    return geometry::Shape::Capsule(r, l);
  }

  std::filesystem::path RelativePath(const YAML::Node& node, std::string_view what) const {
    std::filesystem::path p = String(node, what);
    if (p.is_relative()) p = file_.parent_path() / p;
    return p.lexically_normal();
  }

  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

std::vector<GraspSet> ParseGrasps(const Parser& p, const YAML::Node& node,
                                  const std::string& object) {
  const std::string what = fmt::format("grasps of '{}'", object);
  if (!node.IsMap())
    p.Fail(node.Mark(), "{} must be a map from end-effector name to a list of grasps", what);
  std::vector<GraspSet> sets;
  std::set<std::string> eefs;
  for (auto it = node.begin(); it != node.end(); ++it) {
    GraspSet set;
    set.end_effector = p.String(it->first, "end-effector name");
    set.where = Where(it->first.Mark());
    if (!eefs.insert(set.end_effector).second)
      p.Fail(it->first.Mark(), "duplicate end effector '{}' in {}", set.end_effector, what);
    const YAML::Node list = it->second;
    if (!list.IsSequence())
      p.Fail(list.Mark(), "grasps of '{}' for '{}' must be a list", object, set.end_effector);
    std::set<std::string> names;
    for (const YAML::Node& g : list) {
      p.ExpectMap(g, "grasp", {"name", "pose"}, {"name", "pose"});
      Grasp grasp;
      grasp.name = p.String(g["name"], "grasp name");
      if (!names.insert(grasp.name).second)
        p.Fail(g["name"].Mark(), "duplicate grasp name '{}' for '{}'", grasp.name,
               set.end_effector);
      grasp.tcp_in_object = p.Pose(g["pose"], fmt::format("pose of grasp '{}'", grasp.name));
      grasp.where = Where(g.Mark());
      set.grasps.push_back(std::move(grasp));
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

Scene ParseRoot(const Parser& p, const YAML::Node& root) {
  if (!root.IsDefined() || root.IsNull()) p.Fail(root.Mark(), "empty scene file");
  p.ExpectMap(root, "scene",
              {"robot", "end_effectors", "robot_pose", "platform", "start", "obstacles", "objects",
               "target"},
              {"robot", "end_effectors", "objects", "target"});
  Scene scene;
  scene.file = p.file();
  scene.robot = p.RelativePath(root["robot"], "robot");
  scene.end_effectors = p.RelativePath(root["end_effectors"], "end_effectors");
  if (root["robot_pose"]) scene.robot_pose = p.Pose(root["robot_pose"], "robot_pose");
  if (const YAML::Node platform = root["platform"]) {
    const std::string value = p.String(platform, "platform");
    if (value != "free" && value != "fixed")
      p.Fail(platform.Mark(), "platform must be free or fixed, not '{}'", value);
    scene.platform_free = value == "free";
  }
  if (const YAML::Node start = root["start"]) {
    if (!start.IsMap()) p.Fail(start.Mark(), "start must be a map from joint name to value");
    std::set<std::string> seen;
    for (auto it = start.begin(); it != start.end(); ++it) {
      JointValue jv{p.String(it->first, "joint name"), 0.0, Where(it->first.Mark())};
      if (!seen.insert(jv.joint).second)
        p.Fail(it->first.Mark(), "duplicate joint '{}' in start", jv.joint);
      jv.value = p.Number(it->second, fmt::format("start value of '{}'", jv.joint));
      scene.start.push_back(std::move(jv));
    }
  }
  std::set<std::string> names;
  auto add_name = [&](const YAML::Node& n) {
    std::string name = p.String(n, "name");
    if (!names.insert(name).second)
      p.Fail(n.Mark(), "duplicate name '{}' (obstacle and object names must be unique)", name);
    return name;
  };
  if (const YAML::Node obstacles = root["obstacles"]) {
    if (!obstacles.IsSequence()) p.Fail(obstacles.Mark(), "obstacles must be a list");
    for (const YAML::Node& o : obstacles) {
      p.ExpectMap(o, "obstacle", {"name", "pose", "box", "cylinder", "sphere", "capsule"},
                  {"name", "pose"});
      Obstacle obstacle;
      obstacle.name = add_name(o["name"]);
      const std::string what = fmt::format("obstacle '{}'", obstacle.name);
      obstacle.shape.shape = p.Shape(o, what);
      obstacle.shape.pose = p.Pose(o["pose"], fmt::format("pose of {}", what));
      obstacle.where = Where(o.Mark());
      scene.obstacles.push_back(std::move(obstacle));
    }
  }
  const YAML::Node objects = root["objects"];
  if (!objects.IsSequence() || objects.size() == 0)
    p.Fail(objects.Mark(), "objects must be a non-empty list");
  for (const YAML::Node& o : objects) {
    p.ExpectMap(o, "object", {"name", "pose", "box", "cylinder", "sphere", "capsule", "grasps"},
                {"name", "pose"});
    Object object;
    object.name = add_name(o["name"]);
    const std::string what = fmt::format("object '{}'", object.name);
    object.shape.shape = p.Shape(o, what);
    object.shape.pose = p.Pose(o["pose"], fmt::format("pose of {}", what));
    if (o["grasps"]) object.grasps = ParseGrasps(p, o["grasps"], object.name);
    object.where = Where(o.Mark());
    scene.objects.push_back(std::move(object));
  }
  const YAML::Node target = root["target"];
  const std::string target_name = p.String(target, "target");
  bool found = false;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (scene.objects[i].name == target_name) {
      scene.target_index = i;
      found = true;
    }
  }
  if (!found) {
    std::string list;
    for (const Object& o : scene.objects)
      list += (list.empty() ? "" : ", ") + o.name;
    p.Fail(target.Mark(), "target '{}' is not one of the objects ({})", target_name, list);
  }
  return scene;
}

}  // namespace

Scene ParseScene(std::string_view text, const std::filesystem::path& file) {
  Parser parser(file);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::ParserException& e) {
    parser.Fail(e.mark, "YAML syntax error: {}", e.msg);
  }
  try {
    return ParseRoot(parser, root);
  } catch (const YAML::Exception& e) {  // should not happen: every access is checked first
    parser.Fail(e.mark, "{}", e.msg);
  }
}

Scene LoadScene(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("{}: cannot read the scene file", file.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseScene(buffer.str(), file);
}

namespace {
[[noreturn]] void FailAt(const Scene& scene, const SourceLocation& where,
                         const std::string& message) {
  throw InputError(
      fmt::format("{}:{}:{}: {}", scene.file.string(), where.line, where.column, message));
}
std::string Join(std::span<const std::string> names) {
  std::string list;
  for (const std::string& n : names)
    list += (list.empty() ? "" : ", ") + n;
  return list;
}
}  // namespace

void ValidateEndEffectors(const Scene& scene, std::span<const std::string> eef_names) {
  for (const Object& object : scene.objects) {
    for (const GraspSet& set : object.grasps) {
      bool known = false;
      for (const std::string& n : eef_names)
        known = known || n == set.end_effector;
      if (!known) {
        FailAt(
            scene, set.where,
            fmt::format("grasps of '{}' name end effector '{}', which the robot does not have ({})",
                        object.name, set.end_effector, Join(eef_names)));
      }
    }
  }
}

void ValidateJoints(const Scene& scene, std::span<const std::string> joint_names) {
  for (const JointValue& jv : scene.start) {
    bool known = false;
    for (const std::string& n : joint_names)
      known = known || n == jv.joint;
    if (!known)
      FailAt(scene, jv.where,
             fmt::format("start names joint '{}', which the robot does not have", jv.joint));
  }
}

}  // namespace ambidex::scene
