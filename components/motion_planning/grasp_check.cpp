#include "components/motion_planning/grasp_check.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/robotics/collision/primitives.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::planning {
namespace {

bool IsHandLink(const model::EndEffector& e, const std::string& link) {
  return std::find(e.hand_links.begin(), e.hand_links.end(), link) != e.hand_links.end();
}

/// Contact rule of HandShape::contact.
bool IsContact(const model::EndEffector& e, const std::string& link, std::size_t index) {
  if (e.contact_shapes.empty()) return IsHandLink(e, link);
  for (const model::ShapeRef& c : e.contact_shapes) {
    if (c.link == link && c.index == static_cast<int>(index)) return true;
  }
  return false;
}

}  // namespace

Eigen::VectorXd StartConfiguration(const scene::Scene& scene, const model::KinematicTree& tree) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(tree.num_dofs());
  for (const scene::JointValue& v : scene.start)
    q[tree.DofIndex(v.joint)] = v.value;
  return q;
}

void ValidateNames(const scene::Scene& scene, const model::KinematicTree& tree,
                   const model::EndEffectorSet& eefs) {
  std::vector<std::string> names;
  for (const model::EndEffector& e : eefs.end_effectors())
    names.push_back(e.name);
  scene::ValidateEndEffectors(scene, names);
  names.clear();
  for (const model::Joint& j : tree.joints()) {
    if (j.movable()) names.push_back(j.name);
  }
  scene::ValidateJoints(scene, names);
}

std::string HandShape::Label() const {
  return name.empty() ? fmt::format("{} shape {}", link, index) : name;
}

std::vector<HandShape> HandShapes(const model::KinematicTree& tree,
                                  const model::EndEffectorSet& eefs, std::string_view eef,
                                  const Eigen::VectorXd& q_full) {
  const model::EndEffector& e = eefs.Get(eef);
  AMBIDEX_THROW_UNLESS(q_full.size() == tree.num_dofs(), InputError,
                       "HandShapes: configuration has {} entries, the tree {} joints",
                       q_full.size(), tree.num_dofs());
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q_full, poses);
  const int wrist = tree.joint(tree.JointIndex(e.chain.back())).child_link;
  const Eigen::Isometry3d tcp_inv =
      poses[static_cast<std::size_t>(tree.LinkIndex(e.tcp_link))].inverse();
  std::vector<HandShape> out;
  for (int l = 0; l < tree.num_links(); ++l) {
    if (!tree.IsAncestor(wrist, l)) continue;
    const model::Link& link = tree.link(l);
    for (std::size_t k = 0; k < link.collision.size(); ++k) {
      HandShape s;
      s.link = link.name;
      s.name = k < link.collision_names.size() ? link.collision_names[k] : "";
      s.link_index = static_cast<std::size_t>(l);
      s.index = k;
      s.shape.shape = link.collision[k].shape;
      s.shape.pose = tcp_inv * poses[static_cast<std::size_t>(l)] * link.collision[k].pose;
      s.contact = IsContact(e, link.name, k);
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<HandOverlap> NonContactOverlaps(const std::vector<HandShape>& hand,
                                            const geometry::Shape& object,
                                            const Eigen::Isometry3d& tcp_in_object, double margin) {
  const Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  std::vector<HandOverlap> out;
  for (const HandShape& s : hand) {
    if (s.contact) continue;
    const Eigen::Isometry3d pose = tcp_in_object * s.shape.pose;
    if (!collision::ShapesIntersect(s.shape.shape, pose, object, at, margin)) continue;
    out.push_back(
        {&s, std::max(0.0, collision::PenetrationDepth(s.shape.shape, pose, object, at))});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const HandOverlap& a, const HandOverlap& b) { return a.depth > b.depth; });
  return out;
}

namespace {

/// True when `s` (pose `pose`) comes within `margin` of `body`; bounding spheres first.
bool Touches(const HandShape& s, const Eigen::Isometry3d& pose, const geometry::PlacedShape& body,
             double margin) {
  const double reach = s.shape.shape.BoundingRadius() + body.shape.BoundingRadius() + margin;
  if ((pose.translation() - body.pose.translation()).squaredNorm() > reach * reach) return false;
  return collision::ShapesIntersect(s.shape.shape, pose, body.shape, body.pose, margin);
}

}  // namespace

std::optional<HandBlock> BlockingBody(const std::vector<HandShape>& hand, const scene::Scene& scene,
                                      std::string_view target,
                                      const Eigen::Isometry3d& tcp_in_world, double margin_in,
                                      PoseTolerance tolerance) {
  for (const HandShape& s : hand) {
    const Eigen::Isometry3d pose = tcp_in_world * s.shape.pose;
    const double moves = tolerance.position + tolerance.angle * (s.shape.pose.translation().norm() +
                                                                 s.shape.shape.BoundingRadius());
    const double margin = margin_in - moves;
    if (margin < 0.0) continue;  // the tolerance may take this shape clear of everything
    for (const scene::Obstacle& o : scene.obstacles) {
      if (Touches(s, pose, o.shape, margin)) return HandBlock{&s, o.name};
    }
    for (const scene::Object& o : scene.objects) {
      if (o.name != target && Touches(s, pose, o.shape, margin)) return HandBlock{&s, o.name};
    }
  }
  return std::nullopt;
}

void GraspCheckParams::Validate() const {
  if (!(std::isfinite(max_depth) && max_depth >= 0.0))
    throw InputError(fmt::format("--depth must be a finite depth >= 0 m, got {}", max_depth));
}

const char* GraspWarning::IssueName() const {
  return issue == GraspIssue::kTcpInside ? "tcp_inside" : "palm_inside";
}

std::string GraspWarning::Message(const GraspCheckParams& params) const {
  const std::string at = fmt::format("{}:{}:{}: grasp '{}' of end effector '{}'", file, where.line,
                                     where.column, grasp, eef);
  if (issue == GraspIssue::kTcpInside)
    return fmt::format("{}: the TCP is {:.1f} mm inside '{}'", at, depth * 1e3, object);
  return fmt::format("{}: {} {:.1f} mm inside '{}' (more than {:.1f} mm)", at, shape, depth * 1e3,
                     object, params.max_depth * 1e3);
}

std::vector<GraspWarning> CheckGrasps(const scene::Scene& scene, const model::KinematicTree& tree,
                                      const model::EndEffectorSet& eefs,
                                      const GraspCheckParams& params) {
  params.Validate();
  const Eigen::VectorXd q = StartConfiguration(scene, tree);
  std::vector<GraspWarning> out;
  for (const scene::Object& object : scene.objects) {
    for (const scene::GraspSet& set : object.grasps) {
      if (eefs.Find(set.end_effector) == nullptr) {
        throw InputError(fmt::format("{}:{}:{}: unknown end effector '{}'", scene.file.string(),
                                     set.where.line, set.where.column, set.end_effector));
      }
      const std::vector<HandShape> hand = HandShapes(tree, eefs, set.end_effector, q);
      for (const scene::Grasp& g : set.grasps) {
        GraspWarning w;
        w.eef = set.end_effector;
        w.grasp = g.name;
        w.object = object.name;
        w.file = scene.file.string();
        w.where = g.where;
        const double tcp =
            collision::PointShapeDistanceLocal(g.tcp_in_object.translation(), object.shape.shape);
        if (tcp < 0.0) {
          w.issue = GraspIssue::kTcpInside;
          w.depth = -tcp;
          out.push_back(w);
        }
        const std::vector<HandOverlap> overlaps =
            NonContactOverlaps(hand, object.shape.shape, g.tcp_in_object);
        if (!overlaps.empty() && overlaps.front().depth > params.max_depth) {
          w.issue = GraspIssue::kPalmInside;
          w.shape = overlaps.front().shape->Label();
          w.depth = overlaps.front().depth;
          out.push_back(w);
        }
      }
    }
  }
  return out;
}

std::vector<GraspWarning> CheckGrasps(const scene::Scene& scene, const GraspCheckParams& params) {
  const auto tree = model::KinematicTree::FromUrdfFile(scene.robot.string());
  const auto eefs = model::EndEffectorSet::Load(scene.end_effectors.string(), tree);
  ValidateNames(scene, tree, eefs);
  return CheckGrasps(scene, tree, eefs, params);
}

}  // namespace ambidex::planning
