#pragma once
/// @file
/// A ball that contains a chain's tip in every configuration within its limits. Why: a target
/// beyond it has no IK solution, which a planner can tell at once instead of spending restarts
/// on it (a generated kitchen offers grasps from every side of the object, and the far ones of a
/// distant object are out of the arm's reach).
#include <Eigen/Core>

#include "framework/robotics/model/chain.hpp"

namespace ambidex::model {

/// Centre and radius, in the chain's root frame.
struct ReachBall {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< infinite when a prismatic joint has no finite travel

  /// True when `point` (root frame) lies within the ball grown by `slack` (>= 0).
  bool Contains(const Eigen::Vector3d& point, double slack = 0.0) const {
    return (point - centre).norm() <= radius + slack;
  }
};

/// The ball about the first joint's axis point whose radius is the sum of the distances between
/// successive joint origins and from the last to the tip, plus the travel of prismatic joints.
/// Revolute joints keep those distances whatever their angle, so the ball is conservative: every
/// reachable tip position lies inside it.
ReachBall TipReach(const Chain& chain);

}  // namespace ambidex::model
