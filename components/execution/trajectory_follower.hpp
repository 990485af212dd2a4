#pragma once
/// @file
/// Follows a planned C-space path of straight segments (paper section V-A to V-D): every loop it
/// projects the measured configuration onto the path, computes the next temporary goal from the
/// velocity limits and the measured loop time, and commands joint velocities toward that goal.
///
/// Why temporary goals instead of a time-parameterised trajectory: the planner's guarantee
/// (collision-free, constraint-satisfying) only holds on the path, so the follower must stay as
/// close to it as it can whatever the loop time, the sensor noise or the execution error. Goals
/// sit on the path, move forward only, and advance no further than the robot can go in one loop,
/// so deviations (a stalled loop, a slow servo) are pulled back onto the path instead of being
/// cut across.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/model/chain.hpp"

namespace ambidex::execution {

/// Parameters of the follower. Defaults suit ARMAR-III's arms at a 10-100 Hz loop.
struct TrajectoryFollowerParams {
  /// C-space velocity limit v_c per joint [rad/s or m/s]. Empty: the joints' velocity limits.
  /// Entries must be > 0 and are capped at the joints' own velocity limits.
  Eigen::VectorXd cspace_velocity_limits;
  /// Workspace velocity limit v_w of the TCP (linear speed) [m/s]; needs a chain. <= 0 disables.
  double workspace_velocity_limit = 0.3;
  /// Horizon k: the projection searches this many segments starting at the previous goal's.
  int horizon_segments = 3;
  /// The path is done when the goal is the last waypoint and every joint is within this [rad].
  double goal_tolerance = 1e-3;
  /// Proportional gain on (g_next - c_robot) / dt; 1 is the paper's deadbeat command. Use < 1
  /// when the joint state lags the commands (sampled sensors, servo acceleration limits).
  double position_gain = 1.0;
  /// Loop times above this [s] are treated as this long (after a stall the goal must not jump
  /// far ahead, which would cut corners of the path).
  double max_dt = 0.05;
  /// Blocked joints. A joint whose temporary goal is out of its reach (further than one loop at
  /// v_c, or outside goal_tolerance at the path end) and that moves less than `stall_motion`
  /// toward it for `stall_time_s` is blocked: a joint at its hard limit while the belief (encoder
  /// offsets) or the visual correction puts the goal beyond it, a torque-limited servo, a
  /// contact. Without this rule such a joint holds the goal (it only advances when reachable) and
  /// the path end (every joint within goal_tolerance) forever. A blocked joint gets a zero
  /// command (it no longer presses into its block, nor slows the others through the uniform
  /// scaling) and is left out of the reachability and completion tests while its goal stays on
  /// the blocked side. <= 0 disables the rule. [s]
  double stall_time_s = 0.5;
  /// Motion toward the goal that proves a joint is not blocked [rad or m], > 0.
  double stall_motion = 2e-3;
  /// A blocked joint may lag its goal by at most this much [rad or m]; beyond it the follower
  /// reports kStalled (the robot is too far from the planned path to call it followed).
  double max_blocked_error = 0.05;
  /// kStalled when the temporary goal has not advanced and the path end is not reached for this
  /// long [s] (a clear failure instead of a caller's timeout); <= 0 disables.
  double progress_timeout_s = 5.0;

  /// @throws InputError naming the first bad field. @param num_joints the follower's joint count
  void Validate(int num_joints) const;
};

/// What one Update() did.
enum class FollowerStatus {
  kNoPath,       ///< no path set: zero command
  kFollowing,    ///< moving toward the temporary goal
  kDone,         ///< the last waypoint is reached within tolerance: zero command
  kStalled,      ///< a blocked joint lags beyond max_blocked_error, or no progress for
                 ///< progress_timeout_s (stalled_joint() names the worst joint): zero command
  kInvalidState  ///< the measured configuration has a NaN/inf or the wrong size: zero command
};
const char* ToString(FollowerStatus status);

/// The C-space path follower. One instance per executed arm; not thread-safe.
class TrajectoryFollower final {
 public:
  /// A follower for the joints of `chain` (its position and velocity limits; the workspace limit
  /// uses its tip as the TCP). @pre `chain` outlives the follower.
  /// @throws InputError when params are invalid for chain.size() joints.
  TrajectoryFollower(const model::Chain& chain, TrajectoryFollowerParams params);
  /// A follower without kinematics (the workspace limit must be disabled): explicit position
  /// limits and velocity limits of each joint. @throws InputError on inconsistent sizes, lower >
  /// upper, a non-positive velocity limit or invalid params.
  TrajectoryFollower(Eigen::VectorXd lower, Eigen::VectorXd upper, Eigen::VectorXd velocity_limits,
                     TrajectoryFollowerParams params);

  /// Starts following `waypoints` (at least one, each of num_joints() entries); the first temporary
  /// goal is the first waypoint. Not real-time safe (allocates the per-path buffers).
  /// @throws InputError "waypoint i, joint NAME: ..." for a wrong size, a NaN/inf entry or a value
  ///   outside the joint limits; the previous path is kept then.
  void SetPath(const std::vector<Eigen::VectorXd>& waypoints);
  /// Drops the path: later updates command zero.
  void Clear();

  /// One control step: projects `q_measured` onto the path, advances the temporary goal and
  /// writes the joint velocity command into `velocity` (zero unless kFollowing). Real-time safe:
  /// no allocation. @param dt measured time since the previous update [s] (capped at max_dt)
  /// @pre velocity.size() == num_joints()
  /// @throws InputError if dt is not finite and > 0
  FollowerStatus Update(const Eigen::Ref<const Eigen::VectorXd>& q_measured, double dt,
                        Eigen::Ref<Eigen::VectorXd> velocity);

  int num_joints() const { return static_cast<int>(lower_.size()); }
  bool has_path() const { return !waypoints_.empty(); }
  /// The current path's waypoints (empty without a path).
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  bool done() const { return done_; }
  /// Arc-length fraction [0, 1] of the projected robot configuration (c'_robot), monotone.
  double progress() const;
  /// The current temporary goal g_next and its arc length along the path.
  const Eigen::VectorXd& temporary_goal() const { return goal_; }
  double goal_arc_length() const { return goal_s_; }
  /// Index of the segment the temporary goal lies on.
  int goal_segment() const { return goal_segment_; }
  /// The latest projection c'_robot and its arc length.
  const Eigen::VectorXd& projection() const { return projection_; }
  double projection_arc_length() const { return projection_s_; }
  /// Euclidean C-space distance from the measured configuration to its projection.
  double path_deviation() const { return deviation_; }
  /// Total Euclidean length of the path.
  double path_length() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  /// Number of joints currently blocked (see TrajectoryFollowerParams::stall_time_s).
  int blocked_joints() const { return blocked_count_; }
  /// +1 / -1: joint i is blocked short of a goal in that direction; 0: not blocked.
  int blocked_direction(int i) const { return blocked_dir_[i]; }
  /// The joint farthest from its temporary goal at the last kStalled (or -1), and that distance.
  int stalled_joint() const { return stalled_joint_; }
  double stalled_error() const { return stalled_error_; }
  /// The joint names (the chain's, or "0", "1", ... without kinematics).
  const std::vector<std::string>& joint_names() const { return names_; }
  /// The effective C-space limit v_c of each joint.
  const Eigen::VectorXd& cspace_velocity_limits() const { return vmax_; }
  const TrajectoryFollowerParams& params() const { return params_; }

 private:
  void Init();
  /// Projects c onto the segments [first, first + k) (eq. 1-2); sets projection_, _s, _segment_.
  void Project(const Eigen::Ref<const Eigen::VectorXd>& c, int first_segment);
  /// Advances from arc length s on segment seg as far as the limits allow in dt; writes goal_.
  void Advance(int seg, double s, double dt, bool use_workspace);
  /// Writes the point at arc length s of segment seg into out.
  void PointAt(int seg, double s, Eigen::Ref<Eigen::VectorXd> out) const;
  int num_segments() const { return static_cast<int>(waypoints_.size()) - 1; }
  /// Updates the blocked-joint state from the residual goal_ - q (in tmp_); `passed`: the goal
  /// is behind c'_robot (nobody pushes). Returns false (and sets stalled_joint_) when a blocked
  /// joint lags beyond max_blocked_error.
  bool UpdateBlocked(const Eigen::Ref<const Eigen::VectorXd>& q, double dt, bool goal_at_end,
                     bool passed);
  /// Sets stalled_joint_ / stalled_error_ to the joint farthest from the goal.
  void RecordWorstJoint(const Eigen::Ref<const Eigen::VectorXd>& q);

  const model::Chain* chain_ = nullptr;
  TrajectoryFollowerParams params_;
  Eigen::VectorXd lower_, upper_, vmax_;
  std::vector<std::string> names_;

  // Per path (allocated in SetPath).
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<Eigen::VectorXd> directions_;  ///< unit direction per segment (0 when zero length)
  std::vector<double> cumulative_;           ///< arc length at each waypoint

  // State and scratch (allocated in Init/SetPath, reused by Update).
  Eigen::VectorXd goal_, projection_, start_, scratch_, tmp_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  int goal_segment_ = 0;
  double goal_s_ = 0.0;
  int projection_segment_ = 0;
  double projection_s_ = 0.0;
  double max_projection_s_ = 0.0;
  double deviation_ = 0.0;
  bool done_ = false;
  // Blocked joints (per path; sized in Init).
  Eigen::VectorXd anchor_;      ///< position where the joint last moved toward its goal
  Eigen::VectorXd stuck_time_;  ///< how long it has not since [s]
  std::vector<int> stuck_dir_;  ///< direction of the goal while stuck (0: not pushing)
  std::vector<int> blocked_dir_;
  int blocked_count_ = 0;
  double no_progress_time_ = 0.0;
  int stalled_joint_ = -1;
  double stalled_error_ = 0.0;
};

}  // namespace ambidex::execution
