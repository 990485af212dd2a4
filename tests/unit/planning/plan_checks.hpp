#pragma once
/// @file
/// The check of a grasp plan the planning tests share: the plan against a fresh task of its
/// problem, not the planner's own checkers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include <Eigen/Geometry>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/ik_solver.hpp"

namespace ambidex::planning {

/// A fresh task of the result's end effector: the path starts at its start, passes its checker
/// segment by segment (0.01 rad), and ends within the IK tolerances of the named grasp's pose.
inline void EfSetupCheck(const GraspPlanningProblem& problem, const MultiEefResult& r,
                         std::uint64_t seed) {
  EefSetup setup = problem.MakeSetup(r.eef);
  const EefTask& t = setup.task;
  ASSERT_GE(r.path.size(), 2u);
  for (std::size_t i = 0; i < t.start.size(); ++i)
    EXPECT_EQ(r.path.front()[i], t.start[i]) << "seed " << seed;
  for (std::size_t i = 0; i + 1 < r.path.size(); ++i)
    EXPECT_TRUE(t.motion_checker->IsValid(r.path[i], r.path[i + 1]))
        << "seed " << seed << " segment " << i;
  const auto it = std::find(t.grasp_names.begin(), t.grasp_names.end(), r.grasp);
  ASSERT_NE(it, t.grasp_names.end()) << r.grasp;
  const Eigen::Isometry3d& goal = t.goals[static_cast<std::size_t>(it - t.grasp_names.begin())];
  const Eigen::Map<const Eigen::VectorXd> end(r.path.back().data(), t.chain->size());
  const Eigen::Isometry3d tip = t.chain->TipPose(end);
  const IkParams ik;
  EXPECT_LE((tip.translation() - goal.translation()).norm(), ik.position_tolerance + 1e-9)
      << "seed " << seed;
  EXPECT_LE(Eigen::AngleAxisd(tip.linear().transpose() * goal.linear()).angle(),
            ik.orientation_tolerance + 1e-9)
      << "seed " << seed;
}

}  // namespace ambidex::planning
