#include "framework/robotics/model/kinematic_tree.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <console_bridge/console.h>

#include <fmt/format.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "framework/common/check.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/urdf_checks.hpp"

namespace ambidex::model {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  t.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return t;
}

/// Structural checks that urdfdom only logs (or gets wrong): done on the XML with line numbers,
/// so that every error names the file, the line and the element. Returns the joint names in
/// file order (the dof order follows the file).
std::vector<std::string> ValidateXml(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(fmt::format("{}:{}: not a valid XML document: {}", source, doc.ErrorLineNum(),
                                 doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) {
    throw InputError(fmt::format("{}: no <robot> element: not a URDF", source));
  }
  if (robot->Attribute("name") == nullptr) {
    throw InputError(fmt::format("{}:{}: <robot> without a name", source, robot->GetLineNum()));
  }
  std::map<std::string, int> link_lines;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (name == nullptr || *name == '\0') {
      throw InputError(fmt::format("{}:{}: <link> without a name", source, l->GetLineNum()));
    }
    if (!link_lines.emplace(name, l->GetLineNum()).second) {
      throw InputError(
          fmt::format("{}:{}: link '{}' defined twice", source, l->GetLineNum(), name));
    }
    for (auto* c = l->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const auto* g = c->FirstChildElement("geometry");
      if (g && g->FirstChildElement("mesh")) {
        throw InputError(fmt::format(
            "{}:{}: link '{}': mesh collision geometry is not supported (use box, cylinder or "
            "sphere)",
            source, g->GetLineNum(), name));
      }
    }
  }
  if (link_lines.empty()) throw InputError(fmt::format("{}: the robot has no <link>", source));
  std::vector<std::string> joint_names;
  std::map<std::string, int> child_of;
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const int line = j->GetLineNum();
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    if (name == nullptr || *name == '\0') {
      throw InputError(fmt::format("{}:{}: <joint> without a name", source, line));
    }
    const std::string t = type ? type : "";
    if (t != "revolute" && t != "continuous" && t != "prismatic" && t != "fixed") {
      throw InputError(fmt::format(
          "{}:{}: joint '{}': type '{}' is not supported (revolute, continuous, prismatic, fixed)",
          source, line, name, t));
    }
    for (const char* role : {"parent", "child"}) {
      const auto* e = j->FirstChildElement(role);
      const char* link = e ? e->Attribute("link") : nullptr;
      if (link == nullptr) {
        throw InputError(
            fmt::format("{}:{}: joint '{}' has no <{} link=...>", source, line, name, role));
      }
      if (!link_lines.count(link)) {
        throw InputError(fmt::format("{}:{}: joint '{}': unknown {} link '{}'", source,
                                     e->GetLineNum(), name, role, link));
      }
      if (std::string(role) == "child" && !child_of.emplace(link, line).second) {
        throw InputError(fmt::format("{}:{}: joint '{}': link '{}' already has a parent joint",
                                     source, line, name, link));
      }
    }
    if (t == "revolute" || t == "prismatic") {
      const auto* limit = j->FirstChildElement("limit");
      if (limit == nullptr || !limit->Attribute("lower") || !limit->Attribute("upper")) {
        throw InputError(fmt::format("{}:{}: joint '{}' ({}) has no <limit lower=... upper=...>",
                                     source, line, name, t));
      }
    }
    joint_names.emplace_back(name);
  }
  CheckUrdfTree(*robot, source);
  CheckUrdfNumbers(*robot, source);
  return joint_names;
}

/// A console_bridge handler that keeps the messages instead of printing them.
class KeepMessages final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

/// urdfdom's model of `xml`, or an InputError naming `source` with urdfdom's error messages
/// (captured: printed, they would name a line of urdfdom's own source as their place).
urdf::ModelInterfaceSharedPtr ParseWithUrdfdom(const std::string& xml, const std::string& source) {
  static std::mutex mutex;  // console_bridge's output handler is global
  const std::lock_guard lock(mutex);
  KeepMessages keep;
  console_bridge::useOutputHandler(&keep);
  struct Restore {
    ~Restore() { console_bridge::restorePreviousOutputHandler(); }
  } restore;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) {
    throw InputError(fmt::format("{}: urdfdom rejected the URDF: {}", source,
                                 keep.messages.empty() ? "no reason given" : keep.messages));
  }
  return model;
}

}  // namespace

/// Turns urdfdom's model into the tree (a friend of KinematicTree).
class TreeBuilder {
 public:
  static KinematicTree Build(const std::string& xml, const std::string& source) {
    const std::vector<std::string> file_order = ValidateXml(xml, source);
    urdf::ModelInterfaceSharedPtr model = ParseWithUrdfdom(xml, source);
    std::map<std::string, int> rank;
    for (size_t i = 0; i < file_order.size(); ++i)
      rank[file_order[i]] = static_cast<int>(i);

    KinematicTree tree;
    tree.name_ = model->getName();
    tree.source_ = source;
    // Depth-first, children in file order: parents come first and the dofs follow the file.
    std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{model->getRoot(), -1}};
    while (!stack.empty()) {
      auto [ulink, parent_joint] = stack.back();
      stack.pop_back();
      const int index = tree.num_links();
      Link link;
      link.name = ulink->name;
      if (parent_joint >= 0) {
        Joint& j = tree.joints_[parent_joint];
        j.child_link = index;
        link.parent_joint = parent_joint;
        link.parent_link = j.parent_link;
        tree.links_[j.parent_link].child_links.push_back(index);
      }
      for (const auto& c : ulink->collision_array) {
        if (!c || !c->geometry) continue;
        geometry::PlacedShape shape;
        shape.pose = ToIsometry(c->origin);
        switch (c->geometry->type) {
          case urdf::Geometry::SPHERE:
            shape.shape =
                geometry::Shape::Sphere(static_cast<const urdf::Sphere&>(*c->geometry).radius);
            break;
          case urdf::Geometry::BOX: {
            const auto& d = static_cast<const urdf::Box&>(*c->geometry).dim;
            shape.shape = geometry::Shape::Box(d.x, d.y, d.z);
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
            shape.shape = geometry::Shape::Cylinder(cy.radius, cy.length);
            break;
          }
          default:
            throw InputError(
                fmt::format("{}: link '{}': unsupported collision geometry", source, ulink->name));
        }
        link.collision.push_back(shape);
        link.collision_names.push_back(c->name);
      }
      if (ulink->inertial) {
        const auto& in = *ulink->inertial;
        const Eigen::Isometry3d o = ToIsometry(in.origin);
        Eigen::Matrix3d i;
        i << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
        link.inertial.mass = in.mass;
        link.inertial.com = o.translation();
        link.inertial.inertia = o.linear() * i * o.linear().transpose();
      }
      tree.links_.push_back(std::move(link));

      std::vector<urdf::JointSharedPtr> children(ulink->child_joints.begin(),
                                                 ulink->child_joints.end());
      std::sort(children.begin(), children.end(),
                [&](const auto& a, const auto& b) { return rank[a->name] < rank[b->name]; });
      // Push in reverse so that the first child in the file is expanded first.
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        const urdf::Joint& uj = **it;
        Joint j;
        j.name = uj.name;
        j.parent_link = index;
        j.origin = ToIsometry(uj.parent_to_joint_origin_transform);
        switch (uj.type) {
          case urdf::Joint::REVOLUTE:
            j.type = JointType::kRevolute;
            break;
          case urdf::Joint::CONTINUOUS:
            j.type = JointType::kContinuous;
            break;
          case urdf::Joint::PRISMATIC:
            j.type = JointType::kPrismatic;
            break;
          case urdf::Joint::FIXED:
            j.type = JointType::kFixed;
            break;
          default:
            throw InputError(fmt::format("{}: joint '{}': unsupported type", source, uj.name));
        }
        if (j.movable()) {
          const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
          if (axis.norm() < 1e-9) {
            throw InputError(fmt::format("{}: joint '{}': zero <axis>", source, uj.name));
          }
          j.axis = axis.normalized();
          if (uj.limits) {
            j.limits.velocity = uj.limits->velocity;
            j.limits.effort = uj.limits->effort;
            if (j.type != JointType::kContinuous) {
              j.limits.lower = uj.limits->lower;
              j.limits.upper = uj.limits->upper;
            }
          }
        }
        tree.joints_.push_back(std::move(j));
        stack.emplace_back(model->getLink(uj.child_link_name), tree.num_joints() - 1);
      }
    }
    tree.Finalize();
    return tree;
  }
};

KinematicTree KinematicTree::FromUrdfFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the URDF file", path));
  std::ostringstream text;
  text << in.rdbuf();
  return TreeBuilder::Build(text.str(), path);
}

KinematicTree KinematicTree::FromUrdfString(const std::string& xml, const std::string& source) {
  return TreeBuilder::Build(xml, source);
}

void KinematicTree::Finalize() {
  // Joints were created in discovery order; renumber them by child link so that joint i - 1 is
  // the parent joint of link i (the FK loop then walks both arrays in order).
  std::vector<Joint> ordered(joints_.size());
  for (int l = 1; l < num_links(); ++l) {
    ordered[l - 1] = std::move(joints_[links_[l].parent_joint]);
    links_[l].parent_joint = l - 1;
  }
  joints_ = std::move(ordered);
  dof_joints_.clear();
  for (int j = 0; j < num_joints(); ++j) {
    if (joints_[j].movable()) {
      joints_[j].dof = static_cast<int>(dof_joints_.size());
      dof_joints_.push_back(j);
    }
  }
  const int n = num_dofs();
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  effort_.resize(n);
  for (int d = 0; d < n; ++d) {
    const JointLimits& l = joints_[dof_joints_[d]].limits;
    lower_[d] = l.lower;
    upper_[d] = l.upper;
    velocity_[d] = l.velocity;
    effort_[d] = l.effort;
  }
  // URDF files print rotations in decimal rpy, so a 90-degree turn arrives as cos = 5e-12.
  // Snap rotations that are signed permutations within 1e-9 to the exact permutation: the
  // pose changes by less than a nanometre, and the chains can then shuffle columns instead of
  // multiplying (see chain.hpp).
  for (Joint& j : joints_) {
    Eigen::Matrix3d r = j.origin.linear();
    bool permutation = true;
    for (int i = 0; i < 9 && permutation; ++i) {
      double& v = r.data()[i];
      if (std::abs(v) < 1e-9) {
        v = 0.0;
      } else if (std::abs(std::abs(v) - 1.0) < 1e-9) {
        v = v > 0 ? 1.0 : -1.0;
      } else {
        permutation = false;
      }
    }
    if (permutation) j.origin.linear() = r;
  }
  steps_.clear();
  for (const Joint& j : joints_) {
    Step s;
    s.rotation = j.origin.linear();
    s.translation = j.origin.translation();
    s.axis = j.axis;
    s.parent = j.parent_link;
    s.child = j.child_link;
    s.dof = j.dof;
    s.type = j.type;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(j.axis[k]) - 1.0) < 1e-12) {
        s.axis_kind = k;
        s.axis_sign = j.axis[k] > 0 ? 1.0 : -1.0;
      }
    }
    s.permutation = true;
    for (int c = 0; c < 3; ++c) {
      int ones = 0;
      for (int r = 0; r < 3; ++r) {
        const double v = s.rotation(r, c);
        if (v == 1.0 || v == -1.0) {
          s.perm[c] = r;
          s.sign[c] = v;
          ++ones;
        } else if (v != 0.0) {
          ones = 2;
        }
      }
      if (ones != 1) s.permutation = false;
    }
    steps_.push_back(s);
  }
}

int KinematicTree::FindLink(std::string_view name) const {
  for (int i = 0; i < num_links(); ++i)
    if (links_[i].name == name) return i;
  return -1;
}

int KinematicTree::FindJoint(std::string_view name) const {
  for (int i = 0; i < num_joints(); ++i)
    if (joints_[i].name == name) return i;
  return -1;
}

int KinematicTree::LinkIndex(std::string_view name) const {
  const int i = FindLink(name);
  if (i < 0) throw InputError(fmt::format("unknown link '{}' in {}", name, source_));
  return i;
}

int KinematicTree::JointIndex(std::string_view name) const {
  const int i = FindJoint(name);
  if (i < 0) throw InputError(fmt::format("unknown joint '{}' in {}", name, source_));
  return i;
}

int KinematicTree::DofIndex(std::string_view joint_name) const {
  const Joint& j = joints_[JointIndex(joint_name)];
  if (!j.movable()) {
    throw InputError(fmt::format("joint '{}' in {} is fixed", joint_name, source_));
  }
  return j.dof;
}

bool KinematicTree::WithinLimits(const Eigen::Ref<const Eigen::VectorXd>& q,
                                 double tolerance) const {
  AMBIDEX_ASSERT(q.size() == num_dofs());
  for (int d = 0; d < num_dofs(); ++d) {
    if (!(q[d] >= lower_[d] - tolerance && q[d] <= upper_[d] + tolerance)) return false;
  }
  return true;
}

bool KinematicTree::IsAncestor(int ancestor, int link) const {
  for (int l = link; l >= 0; l = links_[l].parent_link)
    if (l == ancestor) return true;
  return false;
}

Eigen::VectorXd KinematicTree::NeutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(num_dofs());
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

/// One step of the FK loop: the child link pose from the parent link pose.
void KinematicTree::StepPose(const Step& s, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Isometry3d& parent, Eigen::Isometry3d& child) {
  // a = parent rotation * origin rotation: a column shuffle for signed permutations.
  Eigen::Matrix3d a;
  if (s.permutation) {
    for (int c = 0; c < 3; ++c)
      a.col(c) = s.sign[c] * parent.linear().col(s.perm[c]);
  } else {
    a.noalias() = parent.linear() * s.rotation;
  }
  Eigen::Vector3d p = parent.translation();
  p.noalias() += parent.linear() * s.translation;
  switch (s.type) {
    case JointType::kFixed:
      child.linear() = a;
      break;
    case JointType::kPrismatic:
      p.noalias() += a * (s.axis * q[s.dof]);
      child.linear() = a;
      break;
    default: {
      const double angle = s.axis_sign * q[s.dof];
      const double c = std::cos(angle), sn = std::sin(angle);
      switch (s.axis_kind) {
        case 0:
          child.linear().col(0) = a.col(0);
          child.linear().col(1) = c * a.col(1) + sn * a.col(2);
          child.linear().col(2) = c * a.col(2) - sn * a.col(1);
          break;
        case 1:
          child.linear().col(0) = c * a.col(0) - sn * a.col(2);
          child.linear().col(1) = a.col(1);
          child.linear().col(2) = sn * a.col(0) + c * a.col(2);
          break;
        case 2:
          child.linear().col(0) = c * a.col(0) + sn * a.col(1);
          child.linear().col(1) = c * a.col(1) - sn * a.col(0);
          child.linear().col(2) = a.col(2);
          break;
        default: {
          const double t = 1.0 - c;
          const double x = s.axis.x(), y = s.axis.y(), z = s.axis.z();
          Eigen::Matrix3d r;
          r << t * x * x + c, t * x * y - sn * z, t * x * z + sn * y,  //
              t * x * y + sn * z, t * y * y + c, t * y * z - sn * x,   //
              t * x * z - sn * y, t * y * z + sn * x, t * z * z + c;
          child.linear().noalias() = a * r;
        }
      }
    }
  }
  child.translation() = p;
  child.makeAffine();
}

void KinematicTree::ForwardKinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      std::span<Eigen::Isometry3d> poses) const {
  AMBIDEX_ASSERT(q.size() == num_dofs());
  AMBIDEX_ASSERT(static_cast<int>(poses.size()) >= num_links());
  poses[0].setIdentity();
  for (const Step& s : steps_)
    StepPose(s, q, poses[s.parent], poses[s.child]);
}

void KinematicTree::ForwardKinematics(const Chain& chain,
                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                      std::span<Eigen::Isometry3d> poses) const {
  AMBIDEX_ASSERT(q.size() == num_dofs());
  for (int link : chain.path_links()) {
    const Step& s = steps_[link - 1];  // joint i - 1 is the parent joint of link i
    StepPose(s, q, poses[s.parent], poses[s.child]);
  }
}

void KinematicTree::Jacobian(const Chain& chain, int link, std::span<const Eigen::Isometry3d> poses,
                             Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> jacobian,
                             const Eigen::Vector3d& point_in_link) const {
  AMBIDEX_ASSERT(jacobian.cols() == chain.size());
  jacobian.setZero();
  const Eigen::Vector3d point = poses[link] * point_in_link;
  for (int l = link; l > 0; l = links_[l].parent_link) {
    const int j = l - 1;
    const int column = chain.ColumnOfJoint(j);
    if (column < 0) continue;
    const Eigen::Vector3d axis = poses[l].linear() * joints_[j].axis;
    if (joints_[j].type == JointType::kPrismatic) {
      jacobian.col(column).head<3>() = axis;
    } else {
      jacobian.col(column).head<3>() = axis.cross(point - poses[l].translation());
      jacobian.col(column).tail<3>() = axis;
    }
  }
}

}  // namespace ambidex::model
