#include "framework/robotics/model/end_effector_set.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "framework/common/error.hpp"
#include "framework/robotics/model/planar_base.hpp"
#include "framework/robotics/model/yaml_reader.hpp"

namespace ambidex::model {
namespace {

using internal::YamlReader;

/// `contact_shapes: {LINK: [NAME, ...]}`: each LINK a hand link of `e`, each NAME one of its
/// `<collision name>`s (names must be unique within the link to be referred to).
std::vector<ShapeRef> ContactShapes(const YamlReader& r, const YAML::Node& node,
                                    const EndEffector& e, const KinematicTree& tree) {
  r.ExpectMap(node, "'contact_shapes'");
  std::vector<ShapeRef> out;
  for (const auto& kv : node) {
    ShapeRef ref;
    ref.link = r.Scalar(kv.first, "a 'contact_shapes' link");
    if (std::find(e.hand_links.begin(), e.hand_links.end(), ref.link) == e.hand_links.end()) {
      r.Fail(kv.first, fmt::format("contact_shapes: '{}' is not one of the hand_links of '{}'",
                                   ref.link, e.name));
    }
    const Link& link = tree.link(tree.LinkIndex(ref.link));
    const std::vector<std::string> names = r.List(kv.second, "'contact_shapes." + ref.link + "'");
    for (std::size_t i = 0; i < names.size(); ++i) {
      ref.name = names[i];
      const auto count =
          std::count(link.collision_names.begin(), link.collision_names.end(), ref.name);
      if (count != 1) {
        std::string known;
        for (const std::string& n : link.collision_names)
          known += n.empty() ? "" : (known.empty() ? "" : ", ") + n;
        r.Fail(kv.second[i],
               fmt::format("contact_shapes: link '{}' has {} <collision name=\"{}\"> in {} "
                           "(exactly one needed; named: {})",
                           ref.link, count == 0 ? "no" : "more than one", ref.name, tree.source(),
                           known.empty() ? "none" : known));
      }
      ref.index = static_cast<int>(
          std::find(link.collision_names.begin(), link.collision_names.end(), ref.name) -
          link.collision_names.begin());
      out.push_back(ref);
    }
  }
  return out;
}

}  // namespace

EndEffectorSet EndEffectorSet::Load(const std::string& path, const KinematicTree& tree) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the end-effector file", path));
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path, tree);
}

EndEffectorSet EndEffectorSet::Parse(const std::string& yaml, const std::string& source,
                                     const KinematicTree& tree) {
  YamlReader r(source);
  const YAML::Node root = internal::LoadYamlMap(yaml, source, "the end-effector file");
  r.CheckKeys(root, {"robot", "end_effectors", "disabled_collisions", "platform"}, "the file");
  if (root["robot"]) {
    const std::string robot = r.Scalar(root["robot"], "'robot'");
    if (robot != tree.name()) {
      r.Fail(root["robot"], fmt::format("robot '{}' does not match the URDF's robot '{}' ({})",
                                        robot, tree.name(), tree.source()));
    }
  }
  auto check_joint = [&](const YAML::Node& node, const std::string& name) {
    if (tree.FindJoint(name) < 0) {
      r.Fail(node, fmt::format("unknown joint '{}' (not in {})", name, tree.source()));
    }
  };
  auto check_link = [&](const YAML::Node& node, const std::string& name) {
    if (tree.FindLink(name) < 0) {
      r.Fail(node, fmt::format("unknown link '{}' (not in {})", name, tree.source()));
    }
  };

  EndEffectorSet set;
  if (const YAML::Node platform = root["platform"])
    set.platform_ = internal::ParsePlanarBase(r, platform);
  const YAML::Node eefs = r.Required(root, "end_effectors", "the file");
  r.ExpectMap(eefs, "'end_effectors'");
  if (eefs.size() == 0) r.Fail(eefs, "'end_effectors' is empty");
  for (const auto& kv : eefs) {
    EndEffector e;
    e.name = r.Scalar(kv.first, "an end-effector name");
    const YAML::Node def = kv.second;
    const std::string where = fmt::format("end effector '{}'", e.name);
    r.ExpectMap(def, where);
    r.CheckKeys(def, {"chain", "prefix_joints", "tcp", "hand_links", "contact_shapes", "marker"},
                where);
    const YAML::Node chain = r.Required(def, "chain", where);
    e.chain = r.List(chain, "'chain'");
    if (e.chain.empty()) r.Fail(chain, "'chain' is empty");
    for (size_t i = 0; i < e.chain.size(); ++i)
      check_joint(chain[i], e.chain[i]);
    if (def["prefix_joints"]) {
      e.prefix_joints = r.List(def["prefix_joints"], "'prefix_joints'");
      for (size_t i = 0; i < e.prefix_joints.size(); ++i) {
        check_joint(def["prefix_joints"][i], e.prefix_joints[i]);
      }
    }
    const YAML::Node tcp = r.Required(def, "tcp", where);
    e.tcp_link = r.Scalar(tcp, "'tcp'");
    check_link(tcp, e.tcp_link);
    const YAML::Node hand = r.Required(def, "hand_links", where);
    e.hand_links = r.List(hand, "'hand_links'");
    for (size_t i = 0; i < e.hand_links.size(); ++i)
      check_link(hand[i], e.hand_links[i]);
    // The chains must be paths of the tree, with and without the prefix.
    try {
      (void)Chain::FromJoints(tree, e.chain, e.tcp_link);
      if (!e.prefix_joints.empty()) {
        std::vector<std::string> full = e.prefix_joints;
        full.insert(full.end(), e.chain.begin(), e.chain.end());
        (void)Chain::FromJoints(tree, full, e.tcp_link);
      }
    } catch (const InputError& err) {
      r.Fail(chain, fmt::format("{}: {}", where, err.what()));
    }
    // The hand moves with the last chain joint: its links hang below that joint's child link.
    const int wrist = tree.joint(tree.JointIndex(e.chain.back())).child_link;
    for (size_t i = 0; i < e.hand_links.size(); ++i) {
      if (!tree.IsAncestor(wrist, tree.FindLink(e.hand_links[i]))) {
        r.Fail(hand[i], fmt::format("hand link '{}' is not moved by the last chain joint '{}'",
                                    e.hand_links[i], e.chain.back()));
      }
    }
    if (const YAML::Node contact = def["contact_shapes"])
      e.contact_shapes = ContactShapes(r, contact, e, tree);
    if (const YAML::Node marker = def["marker"]) {
      const std::string mwhere = where + " 'marker'";
      r.ExpectMap(marker, mwhere);
      r.CheckKeys(marker, {"link", "offset"}, mwhere);
      const YAML::Node link = r.Required(marker, "link", mwhere);
      HandMarker m;
      m.link = r.Scalar(link, "'marker.link'");
      check_link(link, m.link);
      if (!tree.IsAncestor(wrist, tree.FindLink(m.link))) {
        r.Fail(link, fmt::format("marker link '{}' is not moved by the last chain joint '{}'",
                                 m.link, e.chain.back()));
      }
      if (const YAML::Node offset = marker["offset"]) {
        if (!offset.IsSequence() || offset.size() != 3) {
          r.Fail(offset, "'marker.offset' must be a list of 3 numbers [m]");
        }
        for (std::size_t i = 0; i < 3; ++i) {
          m.offset[static_cast<Eigen::Index>(i)] =
              internal::FiniteNumber(r, offset[i], "each of the 3 numbers of 'marker.offset'");
        }
      }
      e.marker = std::move(m);
    }
    set.end_effectors_.push_back(std::move(e));
  }

  set.num_links_ = static_cast<size_t>(tree.num_links());
  set.disabled_matrix_.assign(set.num_links_ * set.num_links_, false);
  if (const YAML::Node pairs = root["disabled_collisions"]) {
    if (!pairs.IsSequence()) r.Fail(pairs, "'disabled_collisions' must be a list");
    for (const auto& p : pairs) {
      r.ExpectMap(p, "each entry of 'disabled_collisions'");
      r.CheckKeys(p, {"link1", "link2", "reason"}, "a disabled pair");
      DisabledPair d;
      const YAML::Node l1 = r.Required(p, "link1", "a disabled pair");
      const YAML::Node l2 = r.Required(p, "link2", "a disabled pair");
      d.link1 = r.Scalar(l1, "'link1'");
      d.link2 = r.Scalar(l2, "'link2'");
      check_link(l1, d.link1);
      check_link(l2, d.link2);
      if (d.link1 == d.link2) r.Fail(p, "a disabled pair names the same link twice");
      if (p["reason"]) d.reason = r.Scalar(p["reason"], "'reason'");
      const size_t a = static_cast<size_t>(tree.FindLink(d.link1));
      const size_t b = static_cast<size_t>(tree.FindLink(d.link2));
      set.disabled_matrix_[a * set.num_links_ + b] = true;
      set.disabled_matrix_[b * set.num_links_ + a] = true;
      set.disabled_.push_back(std::move(d));
    }
  }
  return set;
}

const EndEffector* EndEffectorSet::Find(std::string_view name) const {
  for (const auto& e : end_effectors_)
    if (e.name == name) return &e;
  return nullptr;
}

const EndEffector& EndEffectorSet::Get(std::string_view name) const {
  if (const EndEffector* e = Find(name)) return *e;
  std::string known;
  for (const auto& e : end_effectors_)
    known += (known.empty() ? "" : ", ") + e.name;
  throw InputError(fmt::format("unknown end effector '{}' (known: {})", name, known));
}

Chain EndEffectorSet::MakeChain(const KinematicTree& tree, std::string_view name, bool with_prefix,
                                bool with_platform) const {
  const EndEffector& e = Get(name);
  std::vector<std::string> joints;
  if (with_platform) {
    if (!platform_) throw InputError("the end-effector file declares no platform");
    for (const std::string& j : platform_->joints()) {
      if (tree.FindJoint(j) < 0) {
        throw InputError(
            fmt::format("the platform joint '{}' is not in {} (load it with the "
                        "planar base)",
                        j, tree.source()));
      }
      joints.push_back(j);
    }
  }
  if (with_prefix) joints.insert(joints.end(), e.prefix_joints.begin(), e.prefix_joints.end());
  joints.insert(joints.end(), e.chain.begin(), e.chain.end());
  return Chain::FromJoints(tree, joints, e.tcp_link);
}

}  // namespace ambidex::model
