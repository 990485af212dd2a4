#pragma once
/// @file
/// The lift after a grasp: the TCP of the grasping hand a few centimetres straight up, from the
/// configuration the robot believes it is in, as straight C-space segments between IK solutions
/// of evenly spaced TCP poses (same orientation). Each IK starts from the previous solution with
/// no random restart, so consecutive waypoints stay on one IK branch and the joint motion is
/// close to the workspace line.
///
/// Why no planner: the lift is short, starts where the hand holds the object and moves away from
/// the support, so a collision search would only cost time; a jump between IK branches (which
/// could sweep the arm through the scene) is rejected instead.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/motion_planning/ik_solver.hpp"
#include "framework/model/end_effector_set.hpp"
#include "framework/model/kinematic_tree.hpp"

namespace ambidex::grasp_task {

struct LiftParams {
  double height = 0.05;  ///< how far the TCP rises [m]
  int steps = 5;         ///< IK waypoints after the start (>= 1)
  /// Largest joint change between consecutive waypoints [rad]; more means an IK branch jump.
  double max_joint_step = 0.25;
  /// "Up" in base_link (the world's z in the robot base frame); normalized.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  /// IK per waypoint. Lifting a held object needs the TCP position, not its exact orientation:
  /// a looser orientation tolerance keeps lifts possible next to a wrist joint limit.
  planning::IkParams ik = [] {
    planning::IkParams p;
    p.position_tolerance = 2e-3;
    p.orientation_tolerance = 0.15;
    p.max_iterations = 200;
    return p;
  }();

  /// @throws InputError naming the first field that is out of range.
  void Validate() const;
};

/// Lift paths for one robot. Not thread-safe (one IK solver state per call is rebuilt).
class LiftPlanner final {
 public:
  /// Loads the robot and its end effectors. @throws InputError for a bad file or params.
  LiftPlanner(const std::string& urdf, const std::string& end_effectors, LiftParams params);
  ~LiftPlanner();
  LiftPlanner(const LiftPlanner&) = delete;
  LiftPlanner& operator=(const LiftPlanner&) = delete;

  /// The lift of end effector `eef` whose planned chain has the joints `joints` (empty: the end
  /// effector's own chain), from the joint state (names, positions; joints not named stay 0).
  /// Writes chain-local waypoints row-major into `waypoints` (the first is the current
  /// configuration) and returns true, or returns false with `reason` (unknown eef or joint, a
  /// chain joint missing from the state, no IK solution, an IK branch jump).
  bool Plan(const std::string& eef, std::span<const std::string> joints,
            std::span<const std::string> state_names, std::span<const double> state_positions,
            std::vector<double>& waypoints, std::string& reason) const;

  const model::KinematicTree& tree() const { return *tree_; }
  const model::EndEffectorSet& end_effectors() const { return *eefs_; }
  const LiftParams& params() const { return params_; }

 private:
  LiftParams params_;
  std::unique_ptr<const model::KinematicTree> tree_;
  std::unique_ptr<const model::EndEffectorSet> eefs_;
};

}  // namespace ambidex::grasp_task
