#include "tools/bench/mbm_problems.hpp"

#include <cmath>
#include <fstream>
#include <limits>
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

/// nlohmann's DOM parser that also keeps the path of the value being parsed, so that an error
/// names the field and its line:column (a number overflow is otherwise a bare out_of_range
/// exception without either). The SAX calls are resolved statically: these hide the base's.
class PathTrackingParser : public nlohmann::detail::json_sax_dom_parser<json> {
 public:
  PathTrackingParser(json& result, std::string_view text, const std::string& source)
      : json_sax_dom_parser(result), text_(text), source_(source) {}

  bool null() { return Value() && json_sax_dom_parser::null(); }
  bool boolean(bool v) { return Value() && json_sax_dom_parser::boolean(v); }
  bool number_integer(json::number_integer_t v) {
    return Value() && json_sax_dom_parser::number_integer(v);
  }
  bool number_unsigned(json::number_unsigned_t v) {
    return Value() && json_sax_dom_parser::number_unsigned(v);
  }
  bool number_float(json::number_float_t v, const json::string_t& s) {
    return Value() && json_sax_dom_parser::number_float(v, s);
  }
  bool string(json::string_t& v) { return Value() && json_sax_dom_parser::string(v); }
  bool binary(json::binary_t& v) { return Value() && json_sax_dom_parser::binary(v); }
  bool start_object(std::size_t n) {
    return Value() && Push(false) && json_sax_dom_parser::start_object(n);
  }
  bool start_array(std::size_t n) {
    return Value() && Push(true) && json_sax_dom_parser::start_array(n);
  }
  bool end_object() { return Pop() && json_sax_dom_parser::end_object(); }
  bool end_array() { return Pop() && json_sax_dom_parser::end_array(); }
  bool key(json::string_t& k) {
    path_.back().key = k;
    return json_sax_dom_parser::key(k);
  }

  /// Throws InputError "<source>:<line>:<col>: problem N: field 'a.b[2]': <why>".
  template <class Exception>
  [[noreturn]] bool parse_error(std::size_t position, const std::string& token,
                                const Exception& error) {
    Value();  // the value that failed is the next one of its list
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < position && i < text_.size(); ++i) {
      column = text_[i] == '\n' ? 1 : column + 1;
      line += text_[i] == '\n' ? 1 : 0;
    }
    const std::string why = error.id == 406
                                ? fmt::format("the number {} is out of range of a double", token)
                                : fmt::format("not valid JSON: {}", error.what());
    throw InputError(fmt::format("{}:{}:{}:{} {}", source_, line, column, Field(), why));
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t count = 0;  ///< values begun in this list
    std::string key;        ///< the current key of this object
  };
  bool Value() {
    if (!path_.empty() && path_.back().array) ++path_.back().count;
    return true;
  }
  bool Push(bool array) {
    path_.push_back(Frame{array, 0, {}});
    return true;
  }
  bool Pop() {
    path_.pop_back();
    return true;
  }
  /// " problem N: field 'a.b[2]':" for the value being parsed ("" at the top).
  std::string Field() const {
    if (path_.empty() || !path_[0].array || path_[0].count == 0) return "";
    std::string field;
    for (std::size_t i = 1; i < path_.size(); ++i) {
      const Frame& f = path_[i];
      field += f.array ? fmt::format("[{}]", f.count - 1)
                       : fmt::format("{}{}", field.empty() ? "" : ".", f.key);
    }
    return fmt::format(" problem {}:{}", path_[0].count - 1,
                       field.empty() ? "" : fmt::format(" field '{}':", field));
  }

  std::string_view text_;
  const std::string& source_;
  std::vector<Frame> path_;
};

/// The problem's index: an integer that fits an int.
int IndexOf(const Where& w, const json& index) {
  if (!index.is_number_integer()) w.Fail("index", "expected an integer");
  const bool fits = index.is_number_unsigned()
                        ? index.get<std::uint64_t>() <= std::numeric_limits<int>::max()
                        : index.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                              index.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!fits) w.Fail("index", fmt::format("{} is out of range of an int", index.dump()));
  return index.get<int>();
}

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

std::vector<MbmProblem> ParseMbmProblems(const std::string& text, const std::string& source,
                                         std::size_t joints) {
  json doc;
  PathTrackingParser parser(doc, text, source);
  json::sax_parse(text, &parser);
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
    pr.index = IndexOf(w, w.Get(p, "index", ""));
    w.problem = fmt::format("problem {} ({} #{})", k, pr.scene, pr.index);
    const json& valid = w.Get(p, "valid", "");
    if (!valid.is_boolean()) w.Fail("valid", "expected true or false");
    pr.valid = valid.get<bool>();
    // The size of a configuration: the robot's joints, else the first problem's start.
    const std::size_t dof = joints != 0 ? joints : out.empty() ? 0 : out.front().start.size();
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

std::vector<MbmProblem> LoadMbmProblems(const std::string& path, std::size_t joints) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot open the problem file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseMbmProblems(ss.str(), path, joints);
}

std::shared_ptr<const sphere_collision::SphereWorld> WorldOf(const MbmProblem& problem) {
  auto world = std::make_shared<sphere_collision::SphereWorld>();
  for (const MbmObstacle& o : problem.obstacles)
    world->Add(o.shape);
  return world;
}

}  // namespace ambidex::bench
