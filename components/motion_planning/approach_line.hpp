#pragma once
/// @file
/// The last stretch of a grasp path: a straight Cartesian line of the TCP along its approach axis
/// (the TCP's z), from a pre-grasp pose `distance` back on that axis to the grasp. Why: a planner
/// that connects its tree straight to the grasp configuration lets the hand arrive from any
/// direction, sweeping the target or the clutter beside it; with the pre-grasp as the tree's goal
/// and this line after it, the hand comes in along the axis the grasp was designed for, and the
/// execution's deviations of a few millimetres along the path cannot turn into a side swipe.
///
/// The line is computed backwards from a grasp configuration (an IK solution): waypoints every
/// `step` metres, each a damped-least-squares descent from the one before it to the TCP pose
/// moved back along the axis, so it is a deterministic function of the grasp configuration and
/// the planner can compute it again for the path it returns. As a StateChecker it accepts a grasp
/// configuration when that configuration and its whole line are valid (every waypoint with the
/// inner checker, every segment at the edge resolution, no joint jumping by more than
/// max_joint_step between two waypoints), so an IK solver using it as its validity callback keeps
/// restarting until it finds a solution the hand can also approach.
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "components/motion_planning/ik_solver.hpp"
#include "components/motion_planning/path.hpp"
#include "components/motion_planning/validity.hpp"
#include "framework/robotics/model/chain.hpp"

namespace ambidex::planning {

/// Settings of ApproachLine.
struct ApproachParams {
  /// How far back along the TCP's approach axis the pre-grasp lies [m], > 0.
  double distance = 0.05;
  /// Largest TCP distance between two waypoints of the line [m], > 0.
  double step = 0.01;
  /// Largest joint step of the segment checks between waypoints [rad], > 0.
  double edge_resolution = 0.01;
  /// A joint moving more than this between two waypoints marks a singularity or a jump to
  /// another IK branch: the line is invalid [rad], > 0.
  double max_joint_step = 0.25;
  /// How closely the waypoints follow the line: TCP position [m] and orientation [rad], > 0.
  double position_tolerance = 2e-4;
  double orientation_tolerance = 5e-3;
  /// The waypoints keep this far inside every joint limit (IkParams::limit_margin) [rad], >= 0.
  double limit_margin = 0.0;

  /// @throws ambidex::InputError naming the field if a value is out of range.
  void Validate() const;
};

/// A grasp configuration's approach line, and the StateChecker that accepts only grasp
/// configurations with a valid one. One thread at a time (it keeps the last line as scratch).
class ApproachLine final : public StateChecker {
 public:
  /// @param inner checks every waypoint (the task's own rules: limits, collisions, the hand's
  ///        allowed touch of the target); owned.
  /// @throws ambidex::InputError if params are invalid, or chain or inner is missing or their
  ///         sizes differ.
  ApproachLine(std::shared_ptr<const model::Chain> chain, std::unique_ptr<StateChecker> inner,
               ApproachParams params = {});

  /// True when `grasp` is valid with the inner checker and its line is valid (see the file
  /// comment); the line is then available as line(). Allocation-free.
  bool IsValid(ConstState grasp) override;
  std::size_t dof() const override { return inner_->dof(); }
  std::uint64_t state_checks() const override { return inner_->state_checks(); }
  void ResetCounters() override { inner_->ResetCounters(); }
  std::unique_ptr<StateChecker> Clone() const override;

  /// The waypoints of the last line IsValid accepted, from the grasp configuration (0) to the
  /// pre-grasp (waypoints() - 1). @pre the last IsValid returned true.
  ConstState waypoint(int i) const;
  int waypoints() const { return waypoints_; }
  ConstState pre_grasp() const { return waypoint(waypoints_ - 1); }

  /// Computes the line of `grasp` again and appends it to `path` from the waypoint after the
  /// pre-grasp to the grasp configuration: a path that ends at the pre-grasp then goes on
  /// straight to the grasp. @return false (path unchanged) when the line is not valid.
  bool AppendApproach(ConstState grasp, Path& path);

  const ApproachParams& params() const { return params_; }
  const model::Chain& chain() const { return *chain_; }

 private:
  std::shared_ptr<const model::Chain> chain_;
  std::unique_ptr<StateChecker> inner_;
  ApproachParams params_;
  DiscreteMotionChecker edges_;
  IkSolver ik_;
  int steps_ = 1;  ///< segments of the line
  int waypoints_ = 0;
  std::vector<double> line_;  ///< (steps_ + 1) x dof, grasp first
};

}  // namespace ambidex::planning
