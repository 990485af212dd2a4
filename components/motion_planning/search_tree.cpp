#include "components/motion_planning/search_tree.hpp"

#include <algorithm>
#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::planning {

SearchTree::SearchTree(const StateSpace& space, std::size_t capacity)
    : space_(&space),
      kd_(space.dimension(), capacity, space.weights()),
      parents_(std::make_unique_for_overwrite<std::int32_t[]>(capacity)),
      labels_(std::make_unique_for_overwrite<std::int32_t[]>(capacity)),
      scratch_(space.dimension()) {}

std::int32_t SearchTree::AddRoot(ConstState q) {
  const std::int32_t i = kd_.Insert(q);
  if (i >= 0) {
    parents_[static_cast<std::size_t>(i)] = -1;
    labels_[static_cast<std::size_t>(i)] = -1;
    ++num_roots_;
  }
  return i;
}

std::int32_t SearchTree::Add(ConstState q, std::int32_t parent) {
  AMBIDEX_ASSERT(parent >= 0 && static_cast<std::size_t>(parent) < kd_.size());
  const std::int32_t i = kd_.Insert(q);
  if (i >= 0) {
    parents_[static_cast<std::size_t>(i)] = parent;
    labels_[static_cast<std::size_t>(i)] = -1;
  }
  return i;
}

ExtendStatus SearchTree::Extend(ConstState target, double range, MotionChecker& motion_checker,
                                std::int32_t* added) {
  *added = -1;
  if (full()) return ExtendStatus::kFull;
  const Neighbor nearest = kd_.Nearest(target);
  AMBIDEX_ASSERT(nearest.index >= 0);
  return StepFrom(nearest, target, range, motion_checker, added);
}

ExtendStatus SearchTree::StepFrom(Neighbor nearest, ConstState target, double range,
                                  MotionChecker& motion_checker, std::int32_t* added) {
  *added = -1;
  const ConstState from = kd_.point(nearest.index);
  const double distance = std::sqrt(nearest.distance_squared);
  bool reached = true;
  ConstState to = target;
  if (distance > range) {
    space_->Interpolate(from, target, range / distance, scratch_);
    to = scratch_;
    reached = false;
  } else if (distance == 0.0) {
    // The target already is a node: nothing to add, but it is reached.
    *added = nearest.index;
    return ExtendStatus::kReached;
  }
  if (!motion_checker.IsValid(from, to)) return ExtendStatus::kTrapped;
  *added = Add(to, nearest.index);
  return reached ? ExtendStatus::kReached : ExtendStatus::kAdvanced;
}

ExtendStatus SearchTree::Connect(ConstState target, double range, MotionChecker& motion_checker,
                                 ConnectMode mode, const TerminationCondition& ptc,
                                 std::int32_t* reached) {
  *reached = -1;
  if (mode != ConnectMode::kSteps) {
    if (full()) return ExtendStatus::kFull;
    const Neighbor nearest = kd_.Nearest(target);
    AMBIDEX_ASSERT(nearest.index >= 0);
    if (nearest.distance_squared == 0.0) {
      *reached = nearest.index;
      return ExtendStatus::kReached;
    }
    if (nearest.distance_squared > range * range) {
      if (motion_checker.IsValid(kd_.point(nearest.index), target)) {
        *reached = Add(target, nearest.index);
        return ExtendStatus::kReached;
      }
      if (mode == ConnectMode::kDirectOnly) return ExtendStatus::kTrapped;
    }
  }
  // The first step from the nearest node; each later step from the node just added. Why no
  // query there: the step left the nearest node n (at distance d from the target, every node at
  // d or more) by `range` towards the target, so the new node is at about d - range, nearer than
  // every other node, which is what Nearest would return. Checked, not assumed: when the new
  // node's distance is not strictly below d (rounding at an absurdly small range), it queries.
  std::int32_t last = -1;
  double last_d2 = 0.0;
  ExtendStatus status = ExtendStatus::kAdvanced;
  while (status == ExtendStatus::kAdvanced) {
    if (last < 0) {
      status = Extend(target, range, motion_checker, reached);
    } else if (full()) {
      *reached = -1;
      status = ExtendStatus::kFull;
    } else {
      Neighbor from{last, kd_.DistanceSquaredTo(last, target)};
      if (!(from.distance_squared < last_d2)) from = kd_.Nearest(target);
      status = StepFrom(from, target, range, motion_checker, reached);
    }
    if (status != ExtendStatus::kAdvanced) break;
    if (ptc()) break;
    // The node the step started from was the nearest: its distance bounds every other node's.
    last_d2 = kd_.DistanceSquaredTo(parents_[static_cast<std::size_t>(*reached)], target);
    last = *reached;
  }
  return status;
}

void SearchTree::AppendBranch(std::int32_t node, Path& path) const {
  const std::size_t first = path.size();
  AppendBranchReversed(node, path);
  // Reverse only the appended part.
  const std::size_t dim = kd_.dimension();
  auto& data = path.mutable_data();
  std::size_t lo = first;
  std::size_t hi = path.size();
  while (hi > lo + 1) {
    --hi;
    std::swap_ranges(data.begin() + lo * dim, data.begin() + (lo + 1) * dim,
                     data.begin() + hi * dim);
    ++lo;
  }
}

void SearchTree::AppendBranchReversed(std::int32_t node, Path& path) const {
  for (std::int32_t n = node; n >= 0; n = parents_[static_cast<std::size_t>(n)]) {
    path.Append(kd_.point(n));
  }
}

std::size_t SearchTree::Depth(std::int32_t node) const {
  std::size_t depth = 0;
  while (parents_[static_cast<std::size_t>(node)] >= 0) {
    node = parents_[static_cast<std::size_t>(node)];
    ++depth;
  }
  return depth;
}

std::int32_t SearchTree::RootOf(std::int32_t node) const {
  while (parents_[static_cast<std::size_t>(node)] >= 0)
    node = parents_[static_cast<std::size_t>(node)];
  return node;
}

Path JoinBranches(const SearchTree& start_tree, std::int32_t start_node,
                  const SearchTree& goal_tree, std::int32_t goal_node) {
  Path path(start_tree.state(start_node).size());
  path.Reserve(start_tree.Depth(start_node) + goal_tree.Depth(goal_node) + 2);
  start_tree.AppendBranch(start_node, path);
  const ConstState a = start_tree.state(start_node);
  const ConstState b = goal_tree.state(goal_node);
  const bool same = std::equal(a.begin(), a.end(), b.begin());
  const std::int32_t first = same ? goal_tree.parent(goal_node) : goal_node;
  if (first >= 0) goal_tree.AppendBranchReversed(first, path);
  return path;
}

void SearchTree::Clear() {
  kd_.Clear();
  num_roots_ = 0;
}

void SearchTree::Prefault() {
  kd_.Prefault();
  std::fill_n(parents_.get(), kd_.capacity(), -1);
  std::fill_n(labels_.get(), kd_.capacity(), -1);
  num_roots_ = 0;
}

}  // namespace ambidex::planning
