#include "framework/collision/kinematic_tree_adapter.hpp"

#include <algorithm>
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

std::vector<std::size_t> MovingLinks(const model::KinematicTree& tree, const model::Chain& chain) {
  std::vector<std::size_t> moving;
  if (chain.size() == 0) return moving;
  const int first = tree.joint(chain.joints().front()).child_link;
  for (int l = 0; l < tree.num_links(); ++l) {
    if (tree.IsAncestor(first, l)) moving.push_back(static_cast<std::size_t>(l));
  }
  return moving;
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
