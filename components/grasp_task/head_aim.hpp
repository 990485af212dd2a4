#pragma once
/// @file
/// Where to turn the head so that a point is at the image centre: the configuration of a few
/// neck joints that points the stereo rig's optical axis (the mean of the two cameras' z axes)
/// through the point, by damped least squares on the pointing error within the joint limits.
///
/// Why: the task looks at the target it has just found before it plans, so the clutter around
/// the target is in view (and in the perceived scene) when the plan is made; a target found at
/// the image's edge leaves half its surroundings unseen. The same pointing law as the execution's
/// GazeController, solved for a pose instead of tracked as a velocity.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::grasp_task {

/// The result of HeadAim::Solve.
struct HeadAimResult {
  bool ok = false;             ///< converged within the tolerance
  double initial_error = 0.0;  ///< pointing error of the given configuration [rad]
  double error = 0.0;          ///< pointing error of `q` [rad]
  Eigen::VectorXd q;           ///< the full configuration: the head joints aimed, the rest kept
};

class HeadAim final {
 public:
  /// @param tree must outlive the object.
  /// @throws InputError naming the link or joint when one is unknown or a joint is not movable.
  HeadAim(const model::KinematicTree& tree, std::vector<std::string> joints,
          const std::string& left_camera_link = "eye_left_camera",
          const std::string& right_camera_link = "eye_right_camera");

  /// Aims from the full configuration `q` (the other joints stay) at `point` (base frame).
  /// Joints stay `margin` inside their limits.
  HeadAimResult Solve(const Eigen::VectorXd& q, const Eigen::Vector3d& point,
                      double tolerance = 0.01, double margin = 0.02) const;

  /// Pointing error of the full configuration `q` at `point` [rad].
  double Error(const Eigen::VectorXd& q, const Eigen::Vector3d& point) const;

 private:
  const model::KinematicTree* tree_;
  std::vector<int> joints_, dofs_;
  int left_ = -1, right_ = -1;
};

}  // namespace ambidex::grasp_task
