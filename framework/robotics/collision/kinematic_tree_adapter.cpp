#include "framework/robotics/collision/kinematic_tree_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "framework/common/check.hpp"

namespace ambidex::collision {

RobotCollisionModel MakeRobotCollisionModel(const model::KinematicTree& tree,
                                            const model::EndEffectorSet* eefs) {
  RobotCollisionModel m;
  m.num_links = static_cast<std::size_t>(tree.num_links());
  for (int l = 0; l < tree.num_links(); ++l) {
    m.link_names.push_back(tree.link(l).name);
    for (const geometry::PlacedShape& s : tree.link(l).collision)
      m.shapes.push_back({static_cast<std::size_t>(l), s});
  }
  if (eefs) {
    for (int a = 0; a < tree.num_links(); ++a) {
      for (int b = a + 1; b < tree.num_links(); ++b) {
        if (eefs->IsDisabled(a, b))
          m.ignored_pairs.push_back({static_cast<std::size_t>(a), static_cast<std::size_t>(b)});
      }
    }
  }
  return m;
}

std::vector<std::size_t> HandLinkIndices(const model::KinematicTree& tree,
                                         const model::EndEffectorSet& eefs, std::string_view eef) {
  std::vector<std::size_t> links;
  for (const std::string& name : eefs.Get(eef).hand_links)
    links.push_back(static_cast<std::size_t>(tree.LinkIndex(name)));
  return links;
}

void AllowHandTouch(CollisionChecker& checker, const model::KinematicTree& tree,
                    const model::EndEffectorSet& eefs, std::string_view eef, std::size_t body) {
  const model::EndEffector& e = eefs.Get(eef);
  if (e.contact_shapes.empty()) {
    checker.AllowTouch(HandLinkIndices(tree, eefs, eef), body);
    return;
  }
  for (const model::ShapeRef& c : e.contact_shapes) {
    checker.AllowShapeTouch(static_cast<std::size_t>(tree.LinkIndex(c.link)),
                            static_cast<std::size_t>(c.index), body);
  }
}

std::vector<std::size_t> MovingLinks(const model::KinematicTree& tree, const model::Chain& chain) {
  std::vector<std::size_t> moving;
  if (chain.size() == 0) return moving;
  const int first = tree.joint(chain.joints().front()).child_link;
  for (int l = 0; l < tree.num_links(); ++l) {
    if (tree.IsAncestor(first, l)) moving.push_back(static_cast<std::size_t>(l));
  }
  return moving;
}

MotionBound ChainMotionBounds(const model::KinematicTree& tree, const model::Chain& chain) {
  const std::size_t nl = static_cast<std::size_t>(tree.num_links());
  MotionBound motion;
  motion.per_unit.assign(static_cast<std::size_t>(chain.size()) * nl, 0.0);
  motion.depth.assign(nl, 0);
  std::vector<double>& bounds = motion.per_unit;
  std::vector<double> extent(nl, 0.0);  // farthest shape point from the link origin
  for (std::size_t l = 0; l < nl; ++l) {
    for (const geometry::PlacedShape& s : tree.link(static_cast<int>(l)).collision)
      extent[l] = std::max(extent[l], s.pose.translation().norm() + s.shape.BoundingRadius());
  }
  std::vector<int> path;  // from the axis link down to l
  for (int j = 0; j < chain.size(); ++j) {
    const model::Joint& joint = tree.joint(chain.joints()[static_cast<std::size_t>(j)]);
    const int axis_link = joint.child_link;  // the joint's axis passes through its origin
    const Eigen::Vector3d axis = joint.axis.normalized();  // in the axis link's frame
    motion.axes.push_back({static_cast<std::size_t>(axis_link), Eigen::Vector3d::Zero(), axis,
                           joint.type == model::JointType::kPrismatic});
    // Distance of a point (in the axis link's frame) from the axis.
    const auto off_axis = [&](const Eigen::Vector3d& p) { return (p - p.dot(axis) * axis).norm(); };
    for (std::size_t l = 0; l < nl; ++l) {
      if (!tree.IsAncestor(axis_link, static_cast<int>(l))) continue;
      // The chain is a path from its root: the joints that move l are a prefix of it.
      AMBIDEX_ASSERT(motion.depth[l] == static_cast<std::uint32_t>(j));
      motion.depth[l] = static_cast<std::uint32_t>(j + 1);
      double& b = bounds[static_cast<std::size_t>(j) * nl + l];
      if (joint.type == model::JointType::kPrismatic) {
        b = 1.0;
        continue;
      }
      path.clear();
      for (int x = static_cast<int>(l); x != axis_link; x = tree.link(x).parent_link)
        path.push_back(x);
      std::reverse(path.begin(), path.end());
      // The part rigid with the axis link (fixed joints only) has an exact distance from the
      // axis; below the first movable joint, the triangle inequality along the joint offsets.
      Eigen::Isometry3d rigid = Eigen::Isometry3d::Identity();  // axis link -> path link
      std::size_t k = 0;
      for (; k < path.size(); ++k) {
        const model::Joint& up = tree.joint(tree.link(path[k]).parent_joint);
        if (up.movable()) break;
        rigid = rigid * up.origin;
      }
      double r = 0.0;
      if (k == path.size()) {  // link l moves rigidly with the axis link
        for (const geometry::PlacedShape& s : tree.link(static_cast<int>(l)).collision)
          r = std::max(r, off_axis(rigid * s.pose.translation()) + s.shape.BoundingRadius());
      } else {
        const model::Joint& first = tree.joint(tree.link(path[k]).parent_joint);
        r = off_axis(rigid * first.origin.translation()) + extent[l];
        if (first.type == model::JointType::kPrismatic)
          r += std::max(std::abs(first.limits.lower), std::abs(first.limits.upper));
        for (std::size_t m = k + 1; m < path.size(); ++m) {
          const model::Joint& up = tree.joint(tree.link(path[m]).parent_joint);
          r += up.origin.translation().norm();
          if (up.type == model::JointType::kPrismatic)
            r += std::max(std::abs(up.limits.lower), std::abs(up.limits.upper));
        }
      }
      b = r;
    }
  }
  return motion;
}

namespace {

/// The callable behind MakeChainForwardKinematics (copyable: std::function copies it per clone).
struct ChainFk {
  const model::KinematicTree* tree;
  std::shared_ptr<const model::Chain> chain;  // immutable, shared between copies
  Eigen::VectorXd q_full;                     // scratch, copied per clone
  bool path_only;
  const Eigen::Isometry3d* last_buffer = nullptr;  // buffer whose static links are valid

  void operator()(std::span<const double> q, std::span<Eigen::Isometry3d> poses) {
    AMBIDEX_ASSERT(q.size() == static_cast<std::size_t>(chain->size()));
    const std::vector<int>& dofs = chain->dofs();
    for (std::size_t i = 0; i < q.size(); ++i)
      q_full[dofs[i]] = q[i];
    if (path_only && last_buffer == poses.data()) {
      tree->ForwardKinematics(*chain, q_full, poses);
    } else {
      tree->ForwardKinematics(q_full, poses);
      last_buffer = poses.data();
    }
  }
};

}  // namespace

ForwardKinematics MakeChainForwardKinematics(const model::KinematicTree& tree,
                                             const model::Chain& chain,
                                             const Eigen::VectorXd& q_full) {
  AMBIDEX_THROW_UNLESS(
      q_full.size() == tree.num_dofs(), InputError,
      "MakeChainForwardKinematics: configuration has {} entries, the tree {} joints", q_full.size(),
      tree.num_dofs());
  const std::vector<std::size_t> moving = MovingLinks(tree, chain);
  const std::vector<int>& path = chain.path_links();
  const bool path_only = std::all_of(moving.begin(), moving.end(), [&](std::size_t l) {
    return std::find(path.begin(), path.end(), static_cast<int>(l)) != path.end();
  });
  return ChainFk{&tree, std::make_shared<const model::Chain>(chain), q_full, path_only};
}

}  // namespace ambidex::collision
