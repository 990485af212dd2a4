#pragma once
/// @file
/// The StateValidator of a robot with any forward kinematics: joint limits (optional), then the
/// caller's FK into a preallocated link-pose buffer, then the CollisionChecker. The FK is a
/// callback so that this stays robot- and library-agnostic: a planning chain (7 arm joints of a
/// 40-joint tree, or the Panda's 7) maps its q to all link poses however it likes.
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/motion_bound.hpp"
#include "framework/robotics/collision/validator.hpp"

namespace ambidex::collision {

/// Computes the pose of every link (in the checker's frame) for configuration `q`.
/// Must not allocate (it runs on the planner's hot path) and must be safe to call from the thread
/// that owns the validator; a callback with mutable scratch state needs one instance per clone
/// (RobotStateValidator::CloneWith).
using ForwardKinematics =
    std::function<void(std::span<const double> q, std::span<Eigen::Isometry3d> link_poses)>;

/// Settings of a RobotStateValidator.
struct RobotStateValidatorParams {
  /// Joint limits, size dof or empty (then not checked): a configuration outside is invalid.
  std::vector<double> lower;
  std::vector<double> upper;
  /// SegmentValid: states checked one by one first (q_b, then the coarsest bisection points, so
  /// a blocked edge still fails after a handful of checks), 0..8.
  std::size_t segment_coarse = 4;
  /// The same for the clearance-based path (with a motion_bound), 0..8: each of these states
  /// also proves its neighbourhood, so fewer forced ones are cheaper on free edges
  /// (collision_bench BM_ClearanceEdge_Coarse: 2 is the fastest on free 0.5 rad kitchen edges and
  /// as fast as 4 on random, half-blocked ones).
  std::size_t clearance_coarse = 2;
  /// SegmentValid: the other states go to CollisionChecker::FirstCollidingState in runs of this
  /// many consecutive states (1..64; 1 = one by one).
  std::size_t segment_block = 12;
  /// Optional clearance-based edge checks: how far each link can move per unit of each joint
  /// (motion_bound.hpp; kinematic_tree_adapter.hpp: ChainMotionBounds), with or without the
  /// configuration-dependent part (axes). Empty: off. With it, SegmentValid proves runs of states
  /// free from one checked state's clearance (CollisionChecker::FreeTime) and checks only the
  /// states no proof covers (same answers).
  MotionBound motion_bound;
};

/// Valid = within joint limits and collision-free. Also a SegmentValidator: an edge's states are
/// checked in blocks that share the checker's broad phase (CollisionChecker::FirstCollidingState).
class RobotStateValidator final : public SegmentValidator {
 public:
  /// @param dof joints per configuration.
  /// @param fk link poses for a configuration (see ForwardKinematics).
  /// @param checker the robot's collision checker (owned; its model gives the number of links).
  /// @throws ambidex::InputError if the limits are not empty and not of size dof, or lower > upper.
  RobotStateValidator(std::size_t dof, ForwardKinematics fk, CollisionChecker checker,
                      RobotStateValidatorParams params = {});

  bool IsValid(std::span<const double> q) override;
  /// The states q_b, then the segment_coarse - 1 coarsest bisection points one by one, then the
  /// others in ascending runs of segment_block states (see SegmentValidator). With a
  /// motion_bound (and n >= 4): q_b, then the clearance of q_a, then depth-first bisection of the
  /// states no checked state's clearance covers; a gap next to a state without clearance and of
  /// at most segment_block states is checked as one run. `checked` then also counts q_a's
  /// clearance check, so it is at most n + 1.
  bool SegmentValid(std::span<const double> q_a, std::span<const double> q_b, std::size_t n,
                    std::size_t& checked) override;
  std::size_t dof() const override { return dof_; }
  std::uint64_t state_checks() const override { return state_checks_; }
  void ResetCounters() override;
  std::unique_ptr<StateValidator> Clone() const override;

  /// A copy that uses `fk` instead of this validator's FK callback (for FK with scratch state).
  std::unique_ptr<RobotStateValidator> CloneWith(ForwardKinematics fk) const;

  /// The checker, e.g. to allow the grasping hand to touch the target (AllowTouch).
  CollisionChecker& checker() { return checker_; }
  const CollisionChecker& checker() const { return checker_; }

  /// The link poses of the last configuration that passed the limit check.
  std::span<const Eigen::Isometry3d> link_poses() const { return link_poses_; }

 private:
  std::size_t dof_;
  ForwardKinematics fk_;
  CollisionChecker checker_;
  RobotStateValidatorParams params_;
  std::vector<Eigen::Isometry3d> link_poses_;
  std::uint64_t state_checks_ = 0;
  // SegmentValid scratch: segment_block link-pose arrays (only the checker's checked links are
  // rewritten per state; the rest is copied from link_poses_ when the moving links change).
  std::vector<Eigen::Isometry3d> block_poses_;
  std::uint64_t block_version_ = ~std::uint64_t{0};
  std::vector<double> q_;
  std::optional<LinkMotionBounds> motion_;  // with a motion_bound: the links' motion bounds
  std::vector<double> delta_;               // q_b - q_a of the current segment (clearance)

  /// The batched path (see SegmentValid); `end_checked`: q_b was just checked by the caller.
  bool SegmentValidBatched(std::span<const double> q_a, std::span<const double> q_b, std::size_t n,
                           std::size_t& checked, bool end_checked);
  bool SegmentValidWithClearance(std::span<const double> q_a, std::span<const double> q_b,
                                 std::size_t n, std::size_t& checked);
};

}  // namespace ambidex::collision
