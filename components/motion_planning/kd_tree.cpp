#include "components/motion_planning/kd_tree.hpp"

#include <algorithm>
#include <limits>

#include "framework/common/check.hpp"

namespace ambidex::planning {

namespace {
constexpr int kSlots = KdTree::kBucketSize + 1;  // a leaf holds one extra point before it splits
}  // namespace

KdTree::KdTree(std::size_t dimension, std::size_t capacity, std::span<const double> weights)
    : dimension_(dimension), capacity_(capacity) {
  AMBIDEX_THROW_UNLESS(dimension > 0, InputError, "KdTree: dimension must be > 0");
  AMBIDEX_THROW_UNLESS(capacity > 0 && capacity <= (std::size_t{1} << 30), InputError,
                       "KdTree: capacity must be in [1, 2^30], got {}", capacity);
  if (weights.empty()) {
    weights_.assign(dimension, 1.0);
  } else {
    AMBIDEX_THROW_UNLESS(weights.size() == dimension, InputError,
                         "KdTree: {} weights for dimension {}", weights.size(), dimension);
    weights_.assign(weights.begin(), weights.end());
  }
  unweighted_ = std::all_of(weights_.begin(), weights_.end(), [](double w) { return w == 1.0; });
  points_ = std::make_unique_for_overwrite<double[]>(capacity * dimension);
  // Every split turns one leaf of kBucketSize + 1 points into two leaves of at least
  // kBucketSize / 2 points, so there are at most 2 * capacity / (kBucketSize / 2) + 1 leaves.
  const std::size_t max_leaves = 2 * capacity / (kBucketSize / 2) + 2;
  max_nodes_ = 2 * max_leaves;
  nodes_ = std::make_unique_for_overwrite<Node[]>(max_nodes_);
  buckets_ = std::make_unique_for_overwrite<std::int32_t[]>(max_nodes_ * kSlots);
  stack_nodes_ = std::make_unique_for_overwrite<std::int32_t[]>(max_nodes_);
  stack_bounds_ = std::make_unique_for_overwrite<double[]>(max_nodes_);
  Clear();
}

void KdTree::Clear() {
  size_ = 0;
  num_nodes_ = 1;
  nodes_[0] = Leaf();
}

void KdTree::Prefault() {
  std::fill_n(points_.get(), capacity_ * dimension_, 0.0);
  std::fill_n(nodes_.get(), max_nodes_, Leaf());
  std::fill_n(buckets_.get(), max_nodes_ * kSlots, 0);
  std::fill_n(stack_nodes_.get(), max_nodes_, 0);
  std::fill_n(stack_bounds_.get(), max_nodes_, 0.0);
  Clear();
}

double KdTree::DistanceSquared(std::span<const double> a, const double* b) const {
  double sum = 0.0;
  if (unweighted_) {
    for (std::size_t i = 0; i < dimension_; ++i) {
      const double d = a[i] - b[i];
      sum += d * d;
    }
    return sum;
  }
  for (std::size_t i = 0; i < dimension_; ++i) {
    const double d = a[i] - b[i];
    sum += weights_[i] * d * d;
  }
  return sum;
}

std::int32_t KdTree::Insert(std::span<const double> point) {
  AMBIDEX_ASSERT(point.size() == dimension_);
  if (size_ >= capacity_) return -1;
  const auto index = static_cast<std::int32_t>(size_++);
  std::copy(point.begin(), point.end(),
            points_.get() + static_cast<std::size_t>(index) * dimension_);
  std::int32_t node = 0;
  while (nodes_[node].child[0] >= 0) {
    const Node& n = nodes_[node];
    node = point[n.split_dim] <= n.split_value ? n.child[0] : n.child[1];
  }
  Node& leaf = nodes_[node];
  buckets_[static_cast<std::size_t>(node) * kSlots + leaf.count++] = index;
  if (leaf.count > kBucketSize) SplitLeaf(node);
  return index;
}

void KdTree::SplitLeaf(std::int32_t node) {
  AMBIDEX_DEMAND(static_cast<std::size_t>(num_nodes_) + 2 <= max_nodes_);
  std::int32_t* bucket = buckets_.get() + static_cast<std::size_t>(node) * kSlots;
  const int count = nodes_[node].count;
  // The widest weighted extent among the bucket's points.
  int best_dim = 0;
  double best_extent = -1.0;
  for (std::size_t d = 0; d < dimension_; ++d) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int k = 0; k < count; ++k) {
      const double v = points_[static_cast<std::size_t>(bucket[k]) * dimension_ + d];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    const double extent = (hi - lo) * weights_[d];
    if (extent > best_extent) {
      best_extent = extent;
      best_dim = static_cast<int>(d);
    }
  }
  const int mid = count / 2;
  auto coord = [&](std::int32_t p) {
    return points_[static_cast<std::size_t>(p) * dimension_ + best_dim];
  };
  std::nth_element(bucket, bucket + mid, bucket + count,
                   [&](std::int32_t a, std::int32_t b) { return coord(a) < coord(b); });
  // Left gets [0, mid), right gets [mid, count). Ties may sit on both sides; the invariant
  // left <= split_value <= right keeps both the descent and the pruning bound exact.
  const double split = coord(bucket[mid]);
  const std::int32_t left = num_nodes_++;
  const std::int32_t right = num_nodes_++;
  nodes_[left] = Leaf();
  nodes_[right] = Leaf();
  std::int32_t* left_bucket = buckets_.get() + static_cast<std::size_t>(left) * kSlots;
  std::int32_t* right_bucket = buckets_.get() + static_cast<std::size_t>(right) * kSlots;
  for (int k = 0; k < count; ++k) {
    if (k < mid) {
      left_bucket[nodes_[left].count++] = bucket[k];
    } else {
      right_bucket[nodes_[right].count++] = bucket[k];
    }
  }
  Node& n = nodes_[node];
  n.child[0] = left;
  n.child[1] = right;
  n.split_dim = best_dim;
  n.split_value = split;
  n.count = 0;
}

Neighbor KdTree::Nearest(std::span<const double> query) const {
  AMBIDEX_ASSERT(query.size() == dimension_);
  Neighbor best;
  if (size_ == 0) return best;
  best.distance_squared = std::numeric_limits<double>::infinity();
  std::size_t top = 0;
  stack_nodes_[top] = 0;
  stack_bounds_[top] = 0.0;
  ++top;
  while (top > 0) {
    --top;
    // cell: a lower bound of the squared distance to every point below `node`.
    const double cell = stack_bounds_[top];
    if (cell >= best.distance_squared) continue;
    std::int32_t node = stack_nodes_[top];
    // Descend to the leaf on the query's side, pushing the far children with their bounds: the
    // far side of a split is at least the split plane's distance away, and inside the cell
    // being descended, so at least the larger of the two (same answer, fewer leaves visited).
    while (nodes_[node].child[0] >= 0) {
      const Node& n = nodes_[node];
      const double diff = query[n.split_dim] - n.split_value;
      const double bound = std::max(cell, diff * diff * weights_[n.split_dim]);
      const int near = diff <= 0.0 ? 0 : 1;
      if (bound < best.distance_squared) {
        stack_nodes_[top] = n.child[1 - near];
        stack_bounds_[top] = bound;
        ++top;
      }
      node = n.child[near];
    }
    const Node& leaf = nodes_[node];
    const std::int32_t* bucket = buckets_.get() + static_cast<std::size_t>(node) * kSlots;
    for (int k = 0; k < leaf.count; ++k) {
      // The whole sum, no early exit: a branch per term mispredicts more than the terms cost
      // (an early exit took bench mbm's p95 from 5.45 to 6.45 ms with 6 % fewer instructions).
      const double d2 =
          DistanceSquared(query, points_.get() + static_cast<std::size_t>(bucket[k]) * dimension_);
      if (d2 < best.distance_squared) {
        best.distance_squared = d2;
        best.index = bucket[k];
      }
    }
  }
  return best;
}

int KdTree::Depth() const {
  int max_depth = 0;
  std::size_t top = 0;
  stack_nodes_[top] = 0;
  stack_bounds_[top++] = 0.0;
  while (top > 0) {
    --top;
    const std::int32_t node = stack_nodes_[top];
    const int depth = static_cast<int>(stack_bounds_[top]);
    max_depth = std::max(max_depth, depth);
    if (nodes_[node].child[0] >= 0) {
      for (int c = 0; c < 2; ++c) {
        stack_nodes_[top] = nodes_[node].child[c];
        stack_bounds_[top++] = depth + 1;
      }
    }
  }
  return max_depth;
}

}  // namespace ambidex::planning
