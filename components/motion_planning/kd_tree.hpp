#pragma once
/// @file
/// Nearest-neighbour search for the planners' trees: an incremental bucketed k-d tree over a
/// preallocated pool. Points are inserted one by one (as an RRT grows); a leaf holds up to
/// kBucketSize points and, when it overflows, splits at the median of its points along their
/// widest (weighted) dimension. Median splits at split time keep the leaves balanced whatever
/// the insertion order, and no memory is allocated after construction: Insert and Nearest are
/// safe in the planner loop. The metric is the weighted L2 of StateSpace.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace ambidex::planning {

/// The result of a nearest-neighbour query.
struct Neighbor {
  std::int32_t index = -1;      ///< Insertion index of the nearest point, -1 if the tree is empty.
  double distance_squared = 0;  ///< Weighted squared distance to it.
};

/// An incremental k-d tree of at most `capacity` points of a fixed dimension.
class KdTree final {
 public:
  static constexpr int kBucketSize = 12;

  /// @param weights per-dimension metric weights (empty: all 1).
  /// @throws ambidex::InputError if dimension is 0, capacity is 0 or above 2^30, or the weights
  ///         have the wrong size.
  KdTree(std::size_t dimension, std::size_t capacity, std::span<const double> weights = {});

  KdTree(KdTree&&) = default;
  KdTree& operator=(KdTree&&) = default;

  /// Adds a point and returns its index (0, 1, 2, ... in insertion order), or -1 when full.
  /// Allocation-free. @pre point.size() == dimension().
  std::int32_t Insert(std::span<const double> point);

  /// The nearest stored point to `query` (exact). Allocation-free.
  Neighbor Nearest(std::span<const double> query) const;

  /// The weighted squared distance from `query` to point i, the same value Nearest computes.
  double DistanceSquaredTo(std::int32_t i, std::span<const double> query) const {
    return DistanceSquared(query, points_.get() + static_cast<std::size_t>(i) * dimension_);
  }

  /// Removes every point; keeps the pools.
  void Clear();
  /// Writes every pool once (and clears), so that later inserts touch no fresh page. Why: the
  /// pools are allocated untouched, and the page faults of a first query cost more than its
  /// planning (IkRrt::Prefault).
  void Prefault();

  /// The stored point with insertion index i.
  std::span<const double> point(std::int32_t i) const {
    return {points_.get() + static_cast<std::size_t>(i) * dimension_, dimension_};
  }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t dimension() const { return dimension_; }
  /// The depth of the deepest leaf (for tests and benchmarks).
  int Depth() const;

 private:
  // Trivial, so the pool is allocated without touching it: a planner with a large max_nodes
  // costs only the pages its trees actually grow into (first-touch), unless Prefault() commits
  // the whole pool up front (a long-lived planner trades that memory for first-query time).
  struct Node {
    std::int32_t child[2];  // -1: leaf
    std::int32_t split_dim;
    std::int32_t count;  // points in the bucket (leaves only)
    double split_value;
  };
  static Node Leaf() { return Node{{-1, -1}, 0, 0, 0.0}; }

  double DistanceSquared(std::span<const double> a, const double* b) const;
  void SplitLeaf(std::int32_t node);

  std::size_t dimension_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  std::vector<double> weights_;
  bool unweighted_ = true;  // every weight 1: w * d * d == d * d, the multiply is skipped
  // Pools, allocated once without initialisation (see Node).
  std::unique_ptr<double[]> points_;  // capacity * dimension
  std::size_t max_nodes_ = 0;
  std::unique_ptr<Node[]> nodes_;            // node pool
  std::unique_ptr<std::int32_t[]> buckets_;  // kBucketSize + 1 slots per node
  std::int32_t num_nodes_ = 0;
  // Scratch for queries, sized once (written by the const queries).
  std::unique_ptr<std::int32_t[]> stack_nodes_;
  std::unique_ptr<double[]> stack_bounds_;
};

}  // namespace ambidex::planning
