#pragma once
/// @file
/// One tree (or forest) of a bidirectional RRT: node states in a k-d tree pool, a parent index
/// per node, and the RRT Extend step. Shared by RRTConnect and IK-RRT so both grow trees the same
/// way. Preallocated to a fixed capacity; nothing here allocates after construction.
#include <cstdint>
#include <memory>
#include <vector>

#include "components/motion_planning/kd_tree.hpp"
#include "components/motion_planning/path.hpp"
#include "components/motion_planning/state_space.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "components/motion_planning/validity.hpp"

namespace ambidex::planning {

/// The outcome of one RRT Extend step towards a target.
enum class ExtendStatus {
  kReached,   ///< A node at the target was added.
  kAdvanced,  ///< A node one step towards the target was added.
  kTrapped,   ///< The step was invalid; nothing was added.
  kFull,      ///< The tree is at capacity; nothing was added.
};

/// How Connect approaches its target. kSteps is the default everywhere: the direct modes cost
/// more state checks (a blocked long segment adds no node); see
/// docs/decisions/007-connect-mode-steps.md.
enum class ConnectMode {
  kSteps,       ///< range-sized Extend steps, each checked (OMPL's RRTConnect)
  kDirect,      ///< the whole segment to the target first, then range-sized steps if it is blocked
  kDirectOnly,  ///< the whole segment to the target, nothing added when it is blocked
};

/// A forest of configurations with parent links; a root has parent -1.
class SearchTree final {
 public:
  /// @throws ambidex::InputError as KdTree does for bad sizes.
  SearchTree(const StateSpace& space, std::size_t capacity);

  /// Adds a root and returns its index, or -1 when full.
  std::int32_t AddRoot(ConstState q);
  /// Adds a node with a parent and returns its index, or -1 when full.
  std::int32_t Add(ConstState q, std::int32_t parent);

  /// One RRT Extend: from the nearest node, step at most `range` (metric) towards `target` and
  /// add the new node if the motion is valid. `*added` receives the new node (or -1).
  ExtendStatus Extend(ConstState target, double range, MotionChecker& motion_checker,
                      std::int32_t* added);

  /// RRT-Connect's greedy connect towards `target`. With `direct` (ConnectMode::kDirect), the
  /// whole segment from the nearest node to the target is checked first as one edge (coarse to
  /// fine, so a blocked one fails after a few states) and, when valid, the target is added in one
  /// long edge; otherwise (and always with kSteps) it repeats Extend until the target is reached
  /// or the step is blocked. `*reached` receives the last node added (or -1). `ptc` is polled
  /// between steps.
  ExtendStatus Connect(ConstState target, double range, MotionChecker& motion_checker,
                       ConnectMode mode, const TerminationCondition& ptc, std::int32_t* reached);

  /// Appends the states from the root down to `node` (root first) to `path`.
  /// Allocates only when `path` lacks capacity.
  void AppendBranch(std::int32_t node, Path& path) const;
  /// Appends the states from `node` up to its root (node first) to `path`.
  void AppendBranchReversed(std::int32_t node, Path& path) const;

  /// The number of edges from `node` up to its root.
  std::size_t Depth(std::int32_t node) const;
  /// The root index of the tree `node` belongs to.
  std::int32_t RootOf(std::int32_t node) const;

  Neighbor Nearest(ConstState q) const { return kd_.Nearest(q); }
  ConstState state(std::int32_t i) const { return kd_.point(i); }
  std::int32_t parent(std::int32_t i) const { return parents_[static_cast<std::size_t>(i)]; }
  /// A per-node integer the owner may use (IK-RRT: the grasp of a root); set by Add/AddRoot
  /// to -1.
  std::int32_t label(std::int32_t i) const { return labels_[static_cast<std::size_t>(i)]; }
  void set_label(std::int32_t i, std::int32_t label) {
    labels_[static_cast<std::size_t>(i)] = label;
  }
  std::size_t size() const { return kd_.size(); }
  std::size_t capacity() const { return kd_.capacity(); }
  std::size_t num_roots() const { return num_roots_; }
  bool full() const { return kd_.size() >= kd_.capacity(); }

  /// Removes every node; keeps the pools.
  void Clear();
  /// Writes every pool once and clears (KdTree::Prefault).
  void Prefault();

 private:
  const StateSpace* space_;
  KdTree kd_;
  std::unique_ptr<std::int32_t[]> parents_;  // allocated untouched, set by Add
  std::unique_ptr<std::int32_t[]> labels_;
  std::vector<double> scratch_;
  std::size_t num_roots_ = 0;

  /// Extend's step from `nearest` (a node and its squared distance to `target`).
  ExtendStatus StepFrom(Neighbor nearest, ConstState target, double range,
                        MotionChecker& motion_checker, std::int32_t* added);
};

/// The path root(start_tree) -> start_node, then goal_node -> root(goal_tree), for two nodes at
/// the same state or joined by a valid edge; a repeated state at the junction appears once.
Path JoinBranches(const SearchTree& start_tree, std::int32_t start_node,
                  const SearchTree& goal_tree, std::int32_t goal_node);

}  // namespace ambidex::planning
