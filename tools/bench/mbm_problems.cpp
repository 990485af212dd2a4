#include "tools/bench/mbm_problems.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"

namespace ambidex::bench {
namespace {

using nlohmann::json;

/// Error context: file, problem and field.
struct Where {
  const std::string& source;
  std::string problem;

  [[noreturn]] void Fail(const std::string& field, const std::string& why) const {
    throw InputError(fmt::format("{}: {}: field '{}': {}", source, problem, field, why));
  }
  const json& Get(const json& obj, const char* key, const std::string& field) const {
    if (!obj.is_object()) Fail(field, "expected an object");
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(field.empty() ? key : field + "." + key, "missing");
    return *it;
  }
  std::vector<double> Numbers(const json& v, const std::string& field, std::size_t min_size,
                              std::size_t max_size) const {
    if (!v.is_array()) Fail(field, "expected a list of numbers");
    if (v.size() < min_size || v.size() > max_size) {
      Fail(field,
           min_size == max_size
               ? fmt::format("expected {} numbers, got {}", min_size, v.size())
               : fmt::format("expected {}..{} numbers, got {}", min_size, max_size, v.size()));
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) Fail(fmt::format("{}[{}]", field, i), "expected a number");
      const double x = v[i].get<double>();
      if (!std::isfinite(x)) Fail(fmt::format("{}[{}]", field, i), "not finite");
      out.push_back(x);
    }
    return out;
  }
};

MbmObstacle ParseObstacle(const Where& w, const json& o, const std::string& field) {
  MbmObstacle ob;
  const json& name = w.Get(o, "name", field);
  if (!name.is_string()) w.Fail(field + ".name", "expected a string");
  ob.name = name.get<std::string>();
  const std::vector<double> c = w.Numbers(w.Get(o, "center", field), field + ".center", 3, 3);
  const std::vector<double> q = w.Numbers(w.Get(o, "quat_xyzw", field), field + ".quat_xyzw", 4, 4);
  Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (quat.norm() < 1e-9) w.Fail(field + ".quat_xyzw", "zero quaternion");
  quat.normalize();
  ob.shape.pose = Eigen::Isometry3d::Identity();
  ob.shape.pose.linear() = quat.toRotationMatrix();
  ob.shape.pose.translation() = Eigen::Vector3d(c[0], c[1], c[2]);

  const std::string mfield = field + ".vamp_model";
  const json& model = w.Get(o, "vamp_model", field);
  const json& type = w.Get(model, "type", mfield);
  if (!type.is_string()) w.Fail(mfield + ".type", "expected a string");
  const std::string t = type.get<std::string>();
  const json& size = w.Get(model, "size", mfield);
  const std::string sfield = mfield + ".size";
  std::vector<double> s;
  if (t == "box") {
    s = w.Numbers(size, sfield, 3, 3);
    ob.shape.shape = geometry::Shape::Box(s[0], s[1], s[2]);
  } else if (t == "sphere") {
    s = w.Numbers(size, sfield, 1, 1);
    ob.shape.shape = geometry::Shape::Sphere(s[0]);
  } else if (t == "capsule") {
    s = w.Numbers(size, sfield, 2, 2);
    ob.shape.shape = geometry::Shape::Capsule(s[0], s[1]);
  } else if (t == "cylinder") {
    s = w.Numbers(size, sfield, 2, 2);
    ob.shape.shape = geometry::Shape::Cylinder(s[0], s[1]);
  } else {
    w.Fail(mfield + ".type", fmt::format("unknown type '{}' (box, sphere, capsule, cylinder)", t));
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] < 0.0) w.Fail(fmt::format("{}[{}]", sfield, i), "must be >= 0");
  }
  return ob;
}

}  // namespace

std::vector<MbmProblem> ParseMbmProblems(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(fmt::format("{}: not valid JSON: {}", source, e.what()));
  }
  if (!doc.is_array()) throw InputError(fmt::format("{}: expected a list of problems", source));
  std::vector<MbmProblem> out;
  out.reserve(doc.size());
  for (std::size_t k = 0; k < doc.size(); ++k) {
    const json& p = doc[k];
    Where w{source, fmt::format("problem {}", k)};
    MbmProblem pr;
    const json& scene = w.Get(p, "scene", "");
    if (!scene.is_string()) w.Fail("scene", "expected a string");
    pr.scene = scene.get<std::string>();
    const json& index = w.Get(p, "index", "");
    if (!index.is_number_integer()) w.Fail("index", "expected an integer");
    pr.index = index.get<int>();
    w.problem = fmt::format("problem {} ({} #{})", k, pr.scene, pr.index);
    const json& valid = w.Get(p, "valid", "");
    if (!valid.is_boolean()) w.Fail("valid", "expected true or false");
    pr.valid = valid.get<bool>();
    const std::size_t dof = out.empty() ? 0 : out.front().start.size();
    pr.start = w.Numbers(w.Get(p, "start", ""), "start", dof == 0 ? 1 : dof, dof == 0 ? 64 : dof);
    const json& goals = w.Get(p, "goals", "");
    if (!goals.is_array() || goals.empty()) w.Fail("goals", "expected a non-empty list");
    pr.goal = w.Numbers(goals[0], "goals[0]", pr.start.size(), pr.start.size());
    const json& obstacles = w.Get(p, "obstacles", "");
    if (!obstacles.is_array()) w.Fail("obstacles", "expected a list");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      pr.obstacles.push_back(ParseObstacle(w, obstacles[i], fmt::format("obstacles[{}]", i)));
    }
    out.push_back(std::move(pr));
  }
  return out;
}

std::vector<MbmProblem> LoadMbmProblems(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the problem file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseMbmProblems(ss.str(), path);
}

std::shared_ptr<const sphere_collision::SphereWorld> WorldOf(const MbmProblem& problem) {
  auto world = std::make_shared<sphere_collision::SphereWorld>();
  for (const MbmObstacle& o : problem.obstacles)
    world->Add(o.shape);
  return world;
}

}  // namespace ambidex::bench
