#include "components/motion_planning/synthetic_problems.hpp"

#include <algorithm>
#include <cmath>

#include "components/motion_planning/random.hpp"
#include "framework/common/check.hpp"

namespace ambidex::planning {

BoxWorld::BoxWorld(StateSpace space, std::vector<AlignedBox> obstacles)
    : space_(std::move(space)), obstacles_(std::move(obstacles)) {
  for (std::size_t b = 0; b < obstacles_.size(); ++b) {
    const AlignedBox& box = obstacles_[b];
    AMBIDEX_THROW_UNLESS(
        box.lower.size() == space_.dimension() && box.upper.size() == space_.dimension(),
        InputError, "BoxWorld: box {} does not have dimension {}", b, space_.dimension());
    for (std::size_t i = 0; i < box.lower.size(); ++i) {
      AMBIDEX_THROW_UNLESS(box.lower[i] <= box.upper[i], InputError,
                           "BoxWorld: box {} has lower {} > upper {} in dimension {}", b,
                           box.lower[i], box.upper[i], i);
    }
  }
}

bool BoxWorld::IsValid(ConstState q) {
  ++num_checks_;
  if (!space_.SatisfiesBounds(q)) return false;
  const std::size_t n = q.size();
  for (const AlignedBox& box : obstacles_) {
    bool inside = true;
    for (std::size_t i = 0; i < n && inside; ++i) {
      inside = q[i] >= box.lower[i] - margin_ && q[i] <= box.upper[i] + margin_;
    }
    if (inside) return false;
  }
  return true;
}

void BoxWorld::SetMargin(double margin) {
  AMBIDEX_THROW_UNLESS(margin >= 0.0, InputError, "BoxWorld: margin must be >= 0, got {}", margin);
  margin_ = margin;
}

std::unique_ptr<StateChecker> BoxWorld::Clone() const {
  auto copy = std::make_unique<BoxWorld>(*this);
  copy->num_checks_ = 0;
  return copy;
}

bool BoxWorld::IsFree(ConstState q) const {
  if (!space_.SatisfiesBounds(q)) return false;
  const std::size_t n = q.size();
  for (const AlignedBox& box : obstacles_) {
    bool inside = true;
    for (std::size_t i = 0; i < n && inside; ++i) {
      inside = q[i] >= box.lower[i] && q[i] <= box.upper[i];
    }
    if (inside) return false;
  }
  return true;
}

bool BoxWorld::SegmentIsFree(ConstState a, ConstState b) const {
  if (!space_.SatisfiesBounds(a) || !space_.SatisfiesBounds(b)) return false;  // bounds are convex
  for (const AlignedBox& box : obstacles_) {
    double t0 = 0.0;
    double t1 = 1.0;
    bool hit = true;
    for (std::size_t i = 0; i < a.size() && hit; ++i) {
      const double d = b[i] - a[i];
      if (d == 0.0) {
        hit = a[i] >= box.lower[i] && a[i] <= box.upper[i];
        continue;
      }
      double lo = (box.lower[i] - a[i]) / d;
      double hi = (box.upper[i] - a[i]) / d;
      if (lo > hi) std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
      hit = t0 <= t1;
    }
    if (hit) return false;
  }
  return true;
}

namespace {
AlignedBox Slab(std::size_t dimension) {
  // Reaches a little past the cube so no sliver of free space remains at the bounds.
  return AlignedBox{std::vector<double>(dimension, -0.1), std::vector<double>(dimension, 1.1)};
}
}  // namespace

SyntheticProblem MakeNarrowPassage(std::size_t dimension, double gap) {
  AMBIDEX_THROW_UNLESS(dimension >= 2, InputError, "MakeNarrowPassage: dimension must be >= 2");
  AMBIDEX_THROW_UNLESS(gap > 0.0 && gap < 1.0, InputError,
                       "MakeNarrowPassage: gap must be in (0, 1), got {}", gap);
  AlignedBox below = Slab(dimension);
  below.lower[0] = 0.45;
  below.upper[0] = 0.55;
  AlignedBox above = below;
  below.upper[1] = 0.5 - gap / 2;
  above.lower[1] = 0.5 + gap / 2;
  std::vector<double> start(dimension, 0.5);
  std::vector<double> goal(dimension, 0.5);
  start[0] = 0.1;
  start[1] = 0.9;
  goal[0] = 0.9;
  goal[1] = 0.9;
  return SyntheticProblem{"narrow_passage_" + std::to_string(dimension) + "d",
                          BoxWorld(StateSpace::Cube(dimension, 0.0, 1.0), {below, above}),
                          std::move(start), std::move(goal)};
}

SyntheticProblem MakeRandomBoxes(std::size_t dimension, int count, double half_size,
                                 std::uint64_t seed) {
  AMBIDEX_THROW_UNLESS(dimension >= 1 && count >= 0 && half_size > 0.0, InputError,
                       "MakeRandomBoxes: need dimension >= 1, count >= 0, half_size > 0");
  const std::vector<double> start(dimension, 0.05);
  const std::vector<double> goal(dimension, 0.95);
  Rng rng(seed);
  // A central blocker so that the straight start-goal line is never free.
  std::vector<AlignedBox> boxes{
      AlignedBox{std::vector<double>(dimension, 0.4), std::vector<double>(dimension, 0.6)}};
  const double clearance = half_size + 0.02;
  while (static_cast<int>(boxes.size()) < count + 1) {
    AlignedBox box{std::vector<double>(dimension), std::vector<double>(dimension)};
    bool near_start = true;
    bool near_goal = true;
    for (std::size_t i = 0; i < dimension; ++i) {
      const double c = rng.Uniform(0.0, 1.0);
      box.lower[i] = c - half_size;
      box.upper[i] = c + half_size;
      near_start = near_start && std::abs(c - start[i]) < clearance;
      near_goal = near_goal && std::abs(c - goal[i]) < clearance;
    }
    if (!near_start && !near_goal) boxes.push_back(std::move(box));
  }
  return SyntheticProblem{"random_boxes_" + std::to_string(dimension) + "d",
                          BoxWorld(StateSpace::Cube(dimension, 0.0, 1.0), std::move(boxes)), start,
                          goal};
}

SyntheticProblem MakeEnclosedGoal(std::size_t dimension) {
  AMBIDEX_THROW_UNLESS(dimension >= 1, InputError, "MakeEnclosedGoal: dimension must be >= 1");
  std::vector<double> goal(dimension, 0.5);
  goal[0] = 0.9;
  std::vector<double> start(dimension, 0.5);
  start[0] = 0.1;
  // A shell of 2 * dimension walls around [goal - 0.05, goal + 0.05], 0.01 thick.
  std::vector<AlignedBox> walls;
  for (std::size_t i = 0; i < dimension; ++i) {
    for (int side = 0; side < 2; ++side) {
      AlignedBox wall{std::vector<double>(dimension), std::vector<double>(dimension)};
      for (std::size_t j = 0; j < dimension; ++j) {
        wall.lower[j] = goal[j] - 0.06;
        wall.upper[j] = goal[j] + 0.06;
      }
      if (side == 0) {
        wall.upper[i] = goal[i] - 0.05;
      } else {
        wall.lower[i] = goal[i] + 0.05;
      }
      walls.push_back(std::move(wall));
    }
  }
  return SyntheticProblem{"enclosed_goal_" + std::to_string(dimension) + "d",
                          BoxWorld(StateSpace::Cube(dimension, 0.0, 1.0), std::move(walls)),
                          std::move(start), std::move(goal)};
}

}  // namespace ambidex::planning
