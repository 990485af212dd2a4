#include "framework/robotics/model/planar_base.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "framework/common/error.hpp"
#include "framework/robotics/model/yaml_reader.hpp"

namespace ambidex::model {
namespace {

std::string ReadText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the {}", path, what));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A link or joint name the URDF text can carry as it is.
void CheckName(const internal::YamlReader& r, const YAML::Node& node, const std::string& name,
               const std::string& what) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
           c == '/';
  });
  if (!ok)
    r.Fail(node,
           fmt::format("{}: '{}' is no link or joint name (letters, digits, _ - . /)", what, name));
}

PlanarBase::Axis ParseAxis(const internal::YamlReader& r, const YAML::Node& map, const char* key) {
  const std::string where = fmt::format("'platform.{}'", key);
  const YAML::Node node = r.Required(map, key, "'platform'");
  r.ExpectMap(node, where);
  r.CheckKeys(node, {"joint", "lower", "upper", "velocity"}, where);
  PlanarBase::Axis axis;
  const YAML::Node joint = r.Required(node, "joint", where);
  axis.joint = r.Scalar(joint, where + ".joint");
  CheckName(r, joint, axis.joint, where + ".joint");
  axis.limits.lower = internal::FiniteNumber(r, r.Required(node, "lower", where), where + ".lower");
  axis.limits.upper = internal::FiniteNumber(r, r.Required(node, "upper", where), where + ".upper");
  axis.limits.velocity =
      internal::FiniteNumber(r, r.Required(node, "velocity", where), where + ".velocity");
  if (axis.limits.lower >= axis.limits.upper) {
    r.Fail(node, fmt::format("{}: lower {} must be below upper {}", where, axis.limits.lower,
                             axis.limits.upper));
  }
  if (axis.limits.velocity <= 0.0) {
    r.Fail(node["velocity"],
           fmt::format("{}: velocity must be positive, got {}", where, axis.limits.velocity));
  }
  return axis;
}

// The URDF text of one joint of the base.
std::string JointXml(const PlanarBase::Axis& a, const char* type, const char* axis,
                     const std::string& parent, const std::string& child) {
  return fmt::format(
      "  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n"
      "    <origin xyz=\"0 0 0\"/>\n    <axis xyz=\"{}\"/>\n"
      "    <limit lower=\"{}\" upper=\"{}\" velocity=\"{}\" effort=\"0\"/>\n  </joint>\n",
      a.joint, type, parent, child, axis, a.limits.lower, a.limits.upper, a.limits.velocity);
}

}  // namespace

namespace internal {

PlanarBase ParsePlanarBase(const YamlReader& r, const YAML::Node& node) {
  r.ExpectMap(node, "'platform'");
  r.CheckKeys(node, {"parent_frame", "x", "y", "yaw"}, "'platform'");
  PlanarBase base;
  if (node["parent_frame"]) {
    base.parent_frame = r.Scalar(node["parent_frame"], "'parent_frame'");
    CheckName(r, node["parent_frame"], base.parent_frame, "'platform.parent_frame'");
  }
  base.x = ParseAxis(r, node, "x");
  base.y = ParseAxis(r, node, "y");
  base.yaw = ParseAxis(r, node, "yaw");
  // The names the URDF gets: the frame, the joints and the links between them (<joint>_link).
  const std::set<std::string> names{base.parent_frame,      base.x.joint,
                                    base.y.joint,           base.yaw.joint,
                                    base.x.joint + "_link", base.y.joint + "_link"};
  if (names.size() != 6) {
    r.Fail(node,
           "'platform': parent_frame and the three joints need four different names, none "
           "of them another's name + '_link'");
  }
  return base;
}

}  // namespace internal

std::optional<PlanarBase> ReadPlanarBase(const std::string& eef_path) {
  const std::string text = ReadText(eef_path, "end-effector file");
  const YAML::Node root = internal::LoadYamlMap(text, eef_path, "the end-effector file");
  if (!root["platform"]) return std::nullopt;
  return internal::ParsePlanarBase(internal::YamlReader(eef_path), root["platform"]);
}

std::string WithPlanarBase(const std::string& xml, const std::string& source,
                           const PlanarBase& base) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(fmt::format("{}: not XML: {}", source, doc.ErrorStr()));
  tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw InputError(fmt::format("{}: no <robot> element", source));
  std::set<std::string> links, joints, children;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    if (const char* name = l->Attribute("name")) links.insert(name);
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    if (const char* name = j->Attribute("name")) joints.insert(name);
    if (auto* c = j->FirstChildElement("child"); c && c->Attribute("link"))
      children.insert(c->Attribute("link"));
  }
  std::vector<std::string> roots;
  for (const std::string& l : links)
    if (!children.count(l)) roots.push_back(l);
  if (roots.size() != 1) {
    throw InputError(fmt::format("{}: a planar base needs one root link, the URDF has {}", source,
                                 roots.size()));
  }
  const std::string x_link = base.x.joint + "_link", y_link = base.y.joint + "_link";
  for (const std::string& name : {base.parent_frame, x_link, y_link}) {
    if (links.count(name))
      throw InputError(fmt::format("{}: the planar base's link '{}' is in the URDF", source, name));
  }
  for (const std::string& name : base.joints()) {
    if (joints.count(name))
      throw InputError(
          fmt::format("{}: the planar base's joint '{}' is in the URDF", source, name));
  }
  // Appended before </robot>: the lines of `xml` keep their numbers.
  const std::size_t end = xml.rfind("</robot>");
  if (end == std::string::npos) throw InputError(fmt::format("{}: no </robot>", source));
  std::string added;
  for (const std::string& name : {base.parent_frame, x_link, y_link})
    added += fmt::format("  <link name=\"{}\"/>\n", name);
  added += JointXml(base.x, "prismatic", "1 0 0", base.parent_frame, x_link);
  added += JointXml(base.y, "prismatic", "0 1 0", x_link, y_link);
  added += JointXml(base.yaw, "revolute", "0 0 1", y_link, roots.front());
  return xml.substr(0, end) + added + xml.substr(end);
}

KinematicTree LoadWithPlanarBase(const std::string& urdf_path, const PlanarBase& base) {
  const std::string xml = ReadText(urdf_path, "URDF");
  return KinematicTree::FromUrdfString(WithPlanarBase(xml, urdf_path, base), urdf_path);
}

}  // namespace ambidex::model
