#include "framework/robotics/model/urdf_checks.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "framework/common/error.hpp"

namespace ambidex::model {
namespace {

using tinyxml2::XMLElement;

/// What a number must be beyond finite.
enum class Bound { kAny, kNonNegative, kPositive };

/// The element being checked: where errors point.
struct Place {
  const std::string& source;
  std::string owner;  ///< "link 'forearm'" or "joint 'elbow'"
};

[[noreturn]] void Fail(const Place& place, const XMLElement& e, const char* attribute,
                       std::string_view why) {
  const char* value = e.Attribute(attribute);
  throw InputError(fmt::format("{}:{}: {}: <{} {}=\"{}\">: {}", place.source, e.GetLineNum(),
                               place.owner, e.Name(), attribute, value ? value : "", why));
}

/// The numbers of `attribute` (exactly `count`; none when absent and not `required`), each
/// finite and within `bound`.
std::vector<double> Numbers(const Place& place, const XMLElement& e, const char* attribute,
                            std::size_t count, Bound bound, bool required) {
  const char* text = e.Attribute(attribute);
  if (text == nullptr) {
    if (required) {
      throw InputError(fmt::format("{}:{}: {}: <{}> has no {} attribute", place.source,
                                   e.GetLineNum(), place.owner, e.Name(), attribute));
    }
    return {};
  }
  std::vector<double> values;
  for (std::string_view rest(text);;) {
    const auto start = rest.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos) break;
    rest.remove_prefix(start);
    const std::string_view token = rest.substr(0, rest.find_first_of(" \t\r\n"));
    double value = 0.0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc() || end != token.data() + token.size()) {
      Fail(place, e, attribute, fmt::format("'{}' is not a number", token));
    }
    if (!std::isfinite(value)) Fail(place, e, attribute, fmt::format("'{}' is not finite", token));
    if (bound == Bound::kNonNegative && value < 0)
      Fail(place, e, attribute, "must not be negative");
    if (bound == Bound::kPositive && value <= 0) Fail(place, e, attribute, "must be positive");
    values.push_back(value);
    rest.remove_prefix(token.size());
  }
  if (values.size() != count) {
    Fail(place, e, attribute, fmt::format("{} numbers, not {}", values.size(), count));
  }
  return values;
}

void CheckLimit(const Place& place, const XMLElement& e) {
  const auto lower = Numbers(place, e, "lower", 1, Bound::kAny, false);
  const auto upper = Numbers(place, e, "upper", 1, Bound::kAny, false);
  if (!lower.empty() && !upper.empty() && lower[0] > upper[0]) {
    Fail(place, e, "lower", fmt::format("lower {} is above upper {}", lower[0], upper[0]));
  }
  Numbers(place, e, "velocity", 1, Bound::kNonNegative, false);
  Numbers(place, e, "effort", 1, Bound::kNonNegative, false);
}

void CheckAxis(const Place& place, const XMLElement& e) {
  const auto xyz = Numbers(place, e, "xyz", 3, Bound::kAny, false);
  // A fixed joint does not use its axis (URDFs give some "0 0 0").
  const XMLElement* joint = e.Parent() ? e.Parent()->ToElement() : nullptr;
  const char* type = joint ? joint->Attribute("type") : nullptr;
  if (type != nullptr && std::string_view(type) == "fixed") return;
  if (!xyz.empty() && std::hypot(xyz[0], xyz[1], xyz[2]) < 1e-9) {
    Fail(place, e, "xyz", "the axis is zero");
  }
}

/// The numbers of one element, by its name; elements urdfdom reads no numbers from pass.
void CheckElement(const Place& place, const XMLElement& e) {
  const std::string_view name = e.Name();
  constexpr auto kAny = Bound::kAny, kNonNegative = Bound::kNonNegative;
  constexpr auto kPositive = Bound::kPositive;
  if (name == "origin") {
    Numbers(place, e, "xyz", 3, kAny, false);
    Numbers(place, e, "rpy", 3, kAny, false);
  } else if (name == "mass") {
    Numbers(place, e, "value", 1, kNonNegative, true);
  } else if (name == "inertia") {
    for (const char* a : {"ixx", "iyy", "izz"})
      Numbers(place, e, a, 1, kNonNegative, true);
    for (const char* a : {"ixy", "ixz", "iyz"})
      Numbers(place, e, a, 1, kAny, true);
  } else if (name == "box") {
    Numbers(place, e, "size", 3, kPositive, true);
  } else if (name == "cylinder") {
    Numbers(place, e, "radius", 1, kPositive, true);
    Numbers(place, e, "length", 1, kPositive, true);
  } else if (name == "sphere") {
    Numbers(place, e, "radius", 1, kPositive, true);
  } else if (name == "mesh") {
    Numbers(place, e, "scale", 3, kAny, false);
  } else if (name == "axis") {
    CheckAxis(place, e);
  } else if (name == "limit") {
    CheckLimit(place, e);
  } else if (name == "dynamics") {
    for (const char* a : {"damping", "friction"})
      Numbers(place, e, a, 1, kNonNegative, false);
  } else if (name == "safety_controller") {
    for (const char* a : {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"}) {
      Numbers(place, e, a, 1, kAny, false);
    }
  } else if (name == "calibration") {
    for (const char* a : {"rising", "falling"})
      Numbers(place, e, a, 1, kAny, false);
  } else if (name == "color") {
    Numbers(place, e, "rgba", 4, kAny, false);
  } else if (name == "mimic") {
    for (const char* a : {"multiplier", "offset"})
      Numbers(place, e, a, 1, kAny, false);
  }
}

void CheckSubtree(const Place& place, const XMLElement& e) {
  for (auto* child = e.FirstChildElement(); child; child = child->NextSiblingElement()) {
    CheckElement(place, *child);
    CheckSubtree(place, *child);
  }
}

}  // namespace

void CheckUrdfNumbers(const XMLElement& robot, const std::string& source) {
  for (const char* kind : {"link", "joint", "material"}) {
    for (auto* e = robot.FirstChildElement(kind); e; e = e->NextSiblingElement(kind)) {
      const char* name = e->Attribute("name");
      CheckSubtree(Place{source, fmt::format("{} '{}'", kind, name ? name : "")}, *e);
    }
  }
}

void CheckUrdfTree(const XMLElement& robot, const std::string& source) {
  std::map<std::string, const XMLElement*> parent_joint;  // child link -> its joint
  for (auto* j = robot.FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    parent_joint[j->FirstChildElement("child")->Attribute("link")] = j;
  }
  std::vector<const XMLElement*> roots;
  for (auto* l = robot.FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    if (!parent_joint.count(l->Attribute("name"))) roots.push_back(l);
  }
  if (roots.size() > 1) {
    std::string names;
    for (const XMLElement* r : roots) {
      names += fmt::format("{}'{}' (line {})", names.empty() ? "" : ", ", r->Attribute("name"),
                           r->GetLineNum());
    }
    throw InputError(fmt::format(
        "{}:{}: the robot has {} root links (links no joint has as its child): {}; a URDF is one "
        "tree",
        source, roots[1]->GetLineNum(), roots.size(), names));
  }
  // With one parent each, a link whose chain of parents does not reach a root is in a loop.
  std::set<std::string> reaches_root;  // links already walked up to a root
  for (const auto& entry : parent_joint) {
    std::vector<std::string> path;
    std::set<std::string> on_path;
    for (std::string at = entry.first; parent_joint.count(at) && !reaches_root.count(at);) {
      if (!on_path.insert(at).second) {
        const XMLElement* joint = parent_joint.at(at);
        throw InputError(fmt::format(
            "{}:{}: joint '{}' is part of a loop of joints (link '{}' is its own ancestor); a "
            "URDF is a tree",
            source, joint->GetLineNum(), joint->Attribute("name"), at));
      }
      path.push_back(at);
      at = parent_joint.at(at)->FirstChildElement("parent")->Attribute("link");
    }
    reaches_root.insert(path.begin(), path.end());
  }
}

}  // namespace ambidex::model
