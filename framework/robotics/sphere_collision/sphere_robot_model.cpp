#include "framework/robotics/sphere_collision/sphere_robot_model.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::sphere_collision {
namespace {

/// Movable joints on the tree path between links a and b.
int MovableJointsBetween(const model::KinematicTree& tree, int a, int b) {
  int count = 0;
  // Walk the deeper link up until both meet (parents have smaller indices).
  while (a != b) {
    int& up = a > b ? a : b;
    const model::Link& l = tree.link(up);
    if (tree.joint(l.parent_joint).movable()) ++count;
    up = l.parent_link;
  }
  return count;
}

}  // namespace

SphereRobotModel SphereRobotModel::FromTree(const model::KinematicTree& tree,
                                            const model::EndEffectorSet* eefs) {
  SphereRobotModel m;
  for (int li = 0; li < tree.num_links(); ++li) {
    const model::Link& link = tree.link(li);
    if (link.collision.empty()) continue;
    LinkSpheres g;
    g.link = li;
    g.begin = m.radii_.size();
    for (const geometry::PlacedShape& s : link.collision) {
      if (s.shape.type != geometry::ShapeType::kSphere) {
        throw InputError(fmt::format(
            "{}: link '{}' has a non-sphere collision shape; the sphere backend needs spheres",
            tree.source(), link.name));
      }
      m.local_centers_.push_back(s.pose.translation());
      m.radii_.push_back(s.shape.size.x());
    }
    g.end = m.radii_.size();
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t i = g.begin; i < g.end; ++i)
      c += m.local_centers_[i];
    c /= static_cast<double>(g.end - g.begin);
    double r = 0.0;
    for (std::size_t i = g.begin; i < g.end; ++i) {
      r = std::max(r, (m.local_centers_[i] - c).norm() + m.radii_[i]);
    }
    g.bound_center = c;
    g.bound_radius = r;
    m.links_.push_back(g);
  }
  for (std::size_t i = 0; i < m.links_.size(); ++i) {
    for (std::size_t j = i + 1; j < m.links_.size(); ++j) {
      const int a = m.links_[i].link, b = m.links_[j].link;
      if (eefs != nullptr && eefs->IsDisabled(a, b)) continue;
      if (MovableJointsBetween(tree, a, b) <= 1) continue;
      m.self_pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  return m;
}

}  // namespace ambidex::sphere_collision
