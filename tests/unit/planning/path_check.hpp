#pragma once
// Independent verification of planner output for the tests: endpoints, bounds, and every
// segment re-checked at a fine resolution against the box world (not through the planner's own
// motion checker).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "components/motion_planning/path.hpp"
#include "components/motion_planning/synthetic_problems.hpp"

namespace ambidex::planning::testing {

inline ::testing::AssertionResult PathIsValid(const SyntheticProblem& problem, const Path& path,
                                              double resolution) {
  if (path.size() < 2)
    return ::testing::AssertionFailure() << "path has " << path.size() << " waypoints";
  const std::size_t dim = problem.start.size();
  for (std::size_t i = 0; i < dim; ++i) {
    if (path.front()[i] != problem.start[i])
      return ::testing::AssertionFailure() << "path does not begin at the start";
    if (path.back()[i] != problem.goal[i])
      return ::testing::AssertionFailure() << "path does not end at the goal";
  }
  std::vector<double> q(dim);
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const auto a = path[s];
    const auto b = path[s + 1];
    const double step = StateSpace::MaxJointDistance(a, b);
    const int n = std::max(1, static_cast<int>(std::ceil(step / resolution)));
    for (int k = 0; k <= n; ++k) {
      for (std::size_t i = 0; i < dim; ++i)
        q[i] = a[i] + (b[i] - a[i]) * k / n;
      if (!problem.world.IsFree(q)) {
        return ::testing::AssertionFailure()
               << "segment " << s << " is invalid at t=" << double(k) / n;
      }
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace ambidex::planning::testing
