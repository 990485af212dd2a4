#pragma once
/// @file
/// The lift after a grasp: the TCP of the grasping hand a few centimetres up along a straight
/// workspace line, from the configuration the robot believes it is in, as a C-space path whose
/// waypoints are evenly spaced along the line.
///
/// How: resolved-rate motion along the line in small substeps (damped least squares on the TCP
/// position, the orientation weighted softly so that the held object may tilt a little, a
/// null-space pull towards the middle of the joint ranges), with every joint kept
/// `limit_margin` inside its limits: a joint that would cross is frozen and the others take
/// over (clamping). Why the margin: the waypoints are believed configurations, and with an
/// encoder offset a waypoint at a joint stop lies beyond where the real joint can go, so the
/// executor never reaches it and the lift stalls (kitchen_right_blocked seed 7).
/// Why candidates: next to the wrist limits a straight-up lift of the arm alone may not exist
/// (kitchen_right_blocked seeds 1 and 3); the planner tries, in order, each lift direction
/// (straight up, then tilted towards the body or outwards) at the full height and at
/// `min_height`, first with the planned chain and then with the hip joints in front of the arm
/// (the execution accepts a path over the eef's chain with or without the hip). The first lift
/// that reaches every waypoint within the tolerances wins; the same state gives the same lift.
///
/// Why no collision search: the lift is short, starts where the hand holds the object and moves
/// up and away from the support; a jump between IK branches (which could sweep the arm through
/// the scene) cannot happen in resolved-rate motion and is rejected anyway (max_joint_step).
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::model {
class Chain;
}

namespace ambidex::grasp_task {

struct LiftParams {
  double height = 0.05;  ///< how far the TCP rises [m]
  /// The lowest rise tried when the full height is out of reach [m] (the demo counts an object
  /// as lifted from 2 cm); equal to height: only the full height.
  double min_height = 0.03;
  int steps = 5;  ///< waypoints after the start (>= 1)
  /// Largest joint change between consecutive waypoints [rad]; more means an IK branch jump.
  double max_joint_step = 0.25;
  /// "Up" in base_link (the world's z in the robot base frame); normalized.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  /// Tilts of the lift direction away from `up` that are tried after straight up, towards the
  /// robot's body and outwards (away from the body's midline) [rad].
  std::vector<double> tilts = {0.4, 0.8};
  /// Every waypoint keeps this far inside each joint's limits (a joint that starts closer may
  /// not move further towards its limit) [rad]; > the encoder offsets of the robot.
  double limit_margin = 0.05;
  double position_tolerance = 2e-3;  ///< of each waypoint's TCP [m]
  /// How far the TCP (and the held object) may turn during the lift [rad].
  double orientation_tolerance = 0.3;
  double orientation_weight = 0.1;  ///< m per rad of orientation error in the least squares
  double resolution = 0.002;        ///< substep along the line [m]
  bool allow_hip = true;            ///< try the hip + arm chain when the planned chain fails

  /// @throws InputError naming the first field that is out of range.
  void Validate() const;
};

/// Lift paths for one robot. Plan() is const and keeps no state between calls.
class LiftPlanner final {
 public:
  /// Loads the robot and its end effectors. @throws InputError for a bad file or params.
  LiftPlanner(const std::string& urdf, const std::string& end_effectors, LiftParams params);
  ~LiftPlanner();
  LiftPlanner(const LiftPlanner&) = delete;
  LiftPlanner& operator=(const LiftPlanner&) = delete;

  /// The lift of end effector `eef` whose planned chain has the joints `joints` (empty: the end
  /// effector's own chain), from the joint state (names, positions; joints not named stay 0).
  /// On success writes the joints of the lift's chain (`joints`, or the hip + arm chain) into
  /// `lift_joints` and chain-local waypoints row-major into `waypoints` (the first is the
  /// current configuration, clamped into the limits) and returns true; else returns false with
  /// `reason` (unknown eef or joint, a chain joint missing from the state, no lift within the
  /// tolerances and limits: the reason of the first candidate).
  bool Plan(const std::string& eef, std::span<const std::string> joints,
            std::span<const std::string> state_names, std::span<const double> state_positions,
            std::vector<std::string>& lift_joints, std::vector<double>& waypoints,
            std::string& reason) const;

  const model::KinematicTree& tree() const { return *tree_; }
  const model::EndEffectorSet& end_effectors() const { return *eefs_; }
  const LiftParams& params() const { return params_; }

 private:
  /// Follows the line `direction` (base_link) for `height` with `chain` from the full belief
  /// `q`; writes steps + 1 waypoints or returns false with `reason`.
  bool FollowLine(const model::Chain& chain, const Eigen::VectorXd& q,
                  const Eigen::Vector3d& direction, double height, std::vector<double>& waypoints,
                  std::string& reason) const;

  LiftParams params_;
  std::unique_ptr<const model::KinematicTree> tree_;
  std::unique_ptr<const model::EndEffectorSet> eefs_;
};

}  // namespace ambidex::grasp_task
