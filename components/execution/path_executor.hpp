#pragma once
/// @file
/// The execution loop of paper section V for one arm: a TrajectoryFollower (V-A..V-D) plus the
/// visual correction (V-E), the compliance input of the reactive layer (V-F) and the safety rules
/// (sensor watchdog, rejected paths). It is what the DDS component calls every loop; it has no
/// DDS, no clock and no threads, so the closed-loop experiments run it deterministically.
///
/// Visual correction. The hybrid hand pose is the tracked marker position with the kinematic
/// (believed) hand orientation; the TCP follows from the marker's fixed offset in the hand. The
/// relation vector TCP -> target is formed twice, in the virtual world (believed FK TCP and the
/// target pose the plan was made for) and from vision (hybrid TCP and the currently perceived
/// target), and e = virtual - vision (equations 3-5). Moving the TCP by -e makes the two agree,
/// so Algorithm 1 (CSpaceDeltaSolver) turns -e into a joint offset Delta q at the configuration
/// on the unshifted path, and the follower runs on the path shifted by Delta q (it sees
/// q - Delta q). e is measured against the path point, not against the corrected robot, so it
/// does not vanish once the correction is applied and Delta q does not oscillate. A stereo depth
/// error of several millimetres per frame is why e is low-pass filtered (time constant param).
///
/// Frames: marker and target poses are in the believed base_link frame (perception's frame);
/// the chain may be rooted elsewhere (an arm without the hip), so every update takes the pose of
/// the chain root in base_link (identity when the chain starts at base_link).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/execution/cspace_delta.hpp"
#include "components/execution/marker_calibration.hpp"
#include "components/execution/trajectory_follower.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::execution {

/// How the TCP -> target relation of equations 3-4 is expressed.
enum class RelationFrame {
  kBase,   ///< p_target - p_tcp in base_link, as in the paper
  kTarget  ///< the same vector in the target's own (perceived / planned) frame: a rotation of
           ///< the vision frame by a head encoder error cancels, since both poses carry it
};

/// Parameters of PathExecutor.
struct PathExecutorParams {
  TrajectoryFollowerParams follower;
  CSpaceDeltaParams cspace_delta;
  /// Apply the visual correction when a path comes with a planned target (a request may turn it
  /// off per path).
  bool visual_correction = true;
  RelationFrame relation_frame = RelationFrame::kBase;
  /// A marker observation older than this is not used [s] (Delta q is kept), > 0.
  double marker_max_age_s = 0.2;
  /// Time constant of the first-order filter on e [s]; 0 uses every observation unfiltered.
  double correction_time_constant_s = 0.3;
  /// A measured |e| above this is treated as a tracking outlier and ignored [m], > 0.
  double max_visual_error = 0.15;
  /// Without a joint state for longer than this the executor fails [s]; <= 0 disables.
  double sensor_timeout_s = 0.2;
  /// Final visual alignment (a corrected path only). When the follower reaches the path end the
  /// hand stands still, so the relation vector no longer changes and the per-frame stereo noise
  /// (several mm) can be averaged instead of low-passed: the executor holds the end of the
  /// shifted path and takes e as the running mean of the marker frames that arrive after the
  /// arrival, updating Delta q, until at least `settle_frames` frames were averaged and the
  /// standard error of their mean is at most `settle_standard_error`; then it moves to the final
  /// corrected end and succeeds once every joint is within the follower's goal_tolerance and the
  /// TCP within `settle_tcp_tolerance` of it. 0 frames disables (SUCCEEDED on arrival).
  /// Joints the follower found blocked (at a hard limit) are locked in Algorithm 1 and held: the
  /// other joints servo the vision relation to the planned end relation.
  int settle_frames = 30;
  /// The averaging goes on past settle_frames until the standard error of the mean of the
  /// averaged -e (sqrt of the summed per-axis sample variances / n) is at most this [m]: how much
  /// of the per-frame noise may remain in the final position, whatever that noise is for this
  /// hand pose and camera distance; bounded by settle_timeout_s. 0: exactly settle_frames frames.
  double settle_standard_error = 1e-3;
  /// The averaging ends after this long at the path end even when frames are missing (the
  /// marker out of view) or the standard error stays above its bound: the executor then moves
  /// to the end corrected by the frames so far [s], > 0.
  double settle_timeout_s = 3.0;
  /// TCP distance to the final corrected end that completes the alignment [m], > 0.
  double settle_tcp_tolerance = 5e-4;
  /// The online estimate of the hand orientation error (MarkerCalibration): every fresh marker
  /// frame of a corrected path is added with the believed configuration at its capture time
  /// (age_s back in a short history of the loop's configurations); when the estimate is usable
  /// the hybrid hand pose takes its orientation from the corrected kinematics instead of the raw
  /// believed one. Reset with every path. calibration.enabled = false: the plain hybrid pose.
  MarkerCalibrationParams calibration;

  /// @throws InputError naming the first bad field.
  void Validate(int num_joints) const;
};

/// The executor's state (the ExecutionStatus message's states).
enum class ExecutionState { kIdle, kRunning, kPaused, kSucceeded, kFailed, kStopped };
const char* ToString(ExecutionState state);

/// The reactive layer's request (ComplianceCommand).
enum class ComplianceMode {
  kIdle,   ///< follow the path
  kYield,  ///< a push: hold the path's progress and command the offset
  kStop    ///< a collision force: zero velocity, latched until the next path
};

/// The latest hand marker observation.
struct MarkerSample {
  bool visible = false;
  /// Triangulated position in the believed base_link [m].
  Eigen::Vector3d position_in_base = Eigen::Vector3d::Zero();
  /// Time since the camera frame it came from [s].
  double age_s = 0.0;
  /// The stereo rig's centre in the believed base_link when known (the orientation estimate
  /// then models the triangulation noise along and across the viewing ray).
  std::optional<Eigen::Vector3d> viewpoint_in_base;
  /// The target's perceived position in the same camera frame as the marker (believed
  /// base_link), when the target was seen in it: the orientation estimate then uses the marker
  /// relative to it (MarkerCalibrationParams::relative_to_target).
  std::optional<Eigen::Vector3d> target_in_frame;
};

/// Everything besides the joints that one loop may use.
struct ExecutorInputs {
  /// Time since the last joint state arrived [s] (the sensor watchdog).
  double joint_state_age_s = 0.0;
  /// Pose of the chain's root link in base_link from the believed joints.
  Eigen::Isometry3d root_in_base = Eigen::Isometry3d::Identity();
  std::optional<MarkerSample> marker;
  /// The currently perceived target pose in base_link.
  std::optional<Eigen::Isometry3d> target_in_base;
};

/// What the last Update() did. Vectors are chain-local (size num_joints()).
struct ExecutorStatus {
  ExecutionState state = ExecutionState::kIdle;
  /// "" unless FAILED / STOPPED, or SUCCEEDED with blocked joints (they are named).
  std::string reason;
  double progress = 0.0;           ///< arc-length fraction of the temporary goal, [0, 1]
  int segment = 0;                 ///< segment of the temporary goal
  Eigen::VectorXd temporary_goal;  ///< g_next shifted by Delta q
  Eigen::VectorXd cspace_delta;    ///< Delta q (zeros without correction)
  Eigen::VectorXd command;         ///< the commanded joint velocities
  Eigen::Vector3d visual_error = Eigen::Vector3d::Zero();  ///< filtered e in base_link [m]
  bool visual_correction_active = false;  ///< e was measured and Delta q updated this loop
  double path_deviation = 0.0;            ///< C-space distance of q - Delta q to the path
  long corrections = 0;                   ///< Delta q updates since the path started
  long correction_failures = 0;           ///< Algorithm 1 failures (Delta q kept)
  /// The final visual alignment is running (the path end is reached; RUNNING, progress 1).
  bool settling = false;
  int settle_frames = 0;  ///< marker frames averaged by the final alignment
  /// Standard error of their mean [m] (infinity below two frames).
  double settle_standard_error = 0.0;
  /// Joints the follower found blocked short of their goal (TrajectoryFollowerParams).
  int blocked_joints = 0;
  /// The hybrid hand pose used the calibrated orientation this loop (MarkerCalibration usable).
  bool calibrated_orientation = false;
  int calibration_frames = 0;          ///< marker frames the estimator accepted on this path
  int calibration_rejected = 0;        ///< and rejected as outliers
  double calibration_std_ratio = 1.0;  ///< posterior / prior std of its TCP correction
  double calibration_tcp_std = 0.0;    ///< posterior std of its TCP correction [m]
};

/// One arm's execution loop. Not thread-safe; one instance per executed end effector.
class PathExecutor final {
 public:
  /// @param tree the robot; @param chain the executed joints, ending at the TCP;
  /// @param marker the hand's marker (end effector file), nullopt disables the correction.
  /// @pre tree and chain outlive the executor.
  /// @throws InputError on invalid params, or a marker link that is not rigidly attached to the
  ///   chain's tip link.
  PathExecutor(const model::KinematicTree& tree, const model::Chain& chain,
               std::optional<model::HandMarker> marker, PathExecutorParams params);

  /// Starts a path (chain-local waypoints). `planned_target` is the target pose in base_link the
  /// plan was made for; with it (and a marker and the correction enabled) the path is visually
  /// corrected. Resets Delta q, the filter and a latched stop. Not real-time safe.
  /// @return false when the path is rejected (empty, wrong size, NaN, outside the joint limits):
  ///   the state is then FAILED with a reason naming the waypoint and the joint.
  bool StartPath(const std::vector<Eigen::VectorXd>& waypoints,
                 std::optional<Eigen::Isometry3d> planned_target, bool visual_correction = true);
  /// Stops the current path: zero command, state STOPPED with `reason`. Not real-time safe.
  void Cancel(const std::string& reason);
  /// The reactive layer's latest request; `velocity_offset` (chain-local) is used in kYield.
  /// @pre velocity_offset.size() == num_joints(). Real-time safe.
  void SetCompliance(ComplianceMode mode, const Eigen::Ref<const Eigen::VectorXd>& velocity_offset);

  /// One control loop: watchdog, compliance, visual correction, then the follower on the
  /// shifted path. Writes the command into `velocity` (zeros unless RUNNING or PAUSED).
  /// Real-time safe: no allocation.
  /// @param dt measured time since the previous loop [s], finite and > 0
  /// @param q believed chain configuration (encoder readings)
  /// @pre velocity.size() == num_joints()
  /// @throws InputError when dt is not finite and > 0
  const ExecutorStatus& Update(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const ExecutorInputs& inputs, Eigen::Ref<Eigen::VectorXd> velocity);

  const ExecutorStatus& status() const { return status_; }
  const TrajectoryFollower& follower() const { return follower_; }
  const model::Chain& chain() const { return *chain_; }
  int num_joints() const { return chain_->size(); }
  /// The marker's position in the TCP frame (meaningful when has_marker()).
  const Eigen::Vector3d& marker_in_tcp() const { return marker_in_tcp_; }
  bool has_marker() const { return has_marker_; }
  /// The correction is on for the current path (marker, planned target, enabled).
  bool correcting() const { return correcting_; }
  const PathExecutorParams& params() const { return params_; }
  /// The hand orientation estimator (nullptr without a marker).
  const MarkerCalibration* calibration() const { return calibration_ ? &*calibration_ : nullptr; }

 private:
  /// Adds a fresh marker frame to the calibration, at the configuration of its capture time.
  void Calibrate(double dt, const ExecutorInputs& inputs);
  /// The believed configuration at executor time `capture`, interpolated in the history; false
  /// when the history holds nothing that old.
  bool CaptureConfiguration(double capture, Eigen::Ref<Eigen::VectorXd> out) const;
  void Fail(ExecutionState state, const char* reason);
  /// FAILED with the follower's stall (joint, distance) as the reason, without allocating.
  void SetStallReason();
  /// On SUCCEEDED with blocked joints: the reason names them, without allocating.
  void SetBlockedNote();
  /// Measures e and updates Delta q; returns true when Delta q was updated.
  bool Correct(double dt, const Eigen::Ref<const Eigen::VectorXd>& q, const ExecutorInputs& inputs);
  /// One loop of the final visual alignment at the path end (settle_frames): holds the end of the
  /// shifted path into `velocity`; returns true when the alignment is complete.
  bool Settle(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
              Eigen::Ref<Eigen::VectorXd> velocity);

  const model::Chain* chain_;
  PathExecutorParams params_;
  TrajectoryFollower follower_;
  CSpaceDeltaSolver solver_;
  bool has_marker_ = false;
  Eigen::Vector3d marker_in_tcp_ = Eigen::Vector3d::Zero();

  // Per path.
  bool correcting_ = false;
  Eigen::Isometry3d planned_target_ = Eigen::Isometry3d::Identity();
  bool filter_empty_ = true;
  Eigen::Vector3d filtered_dx_ = Eigen::Vector3d::Zero();  ///< -e, base_link
  // Final alignment: at the path end, averaging the frames since the arrival.
  bool settling_ = false;
  double settle_time_ = 0.0;
  bool settle_averaged_ = false;                            ///< averaging ended: Delta q final
  int settle_count_ = 0;                                    ///< frames averaged
  Eigen::Vector3d settle_sum_ = Eigen::Vector3d::Zero();    ///< sum of their -e (+ the filter's)
  Eigen::Vector3d frame_sum_ = Eigen::Vector3d::Zero();     ///< sum of the frames' -e
  Eigen::Vector3d frame_sq_sum_ = Eigen::Vector3d::Zero();  ///< and of their squares
  double last_marker_age_ = 0.0;  ///< to tell a fresh frame from a repeated one

  // The orientation estimate, and the loop's recent configurations (to place a frame at its
  // capture time): a ring of (time, q).
  std::optional<MarkerCalibration> calibration_;
  static constexpr int kHistory = 64;
  double clock_ = 0.0;         ///< sum of the loop times since StartPath [s]
  double last_capture_ = 0.0;  ///< capture time of the last frame added
  Eigen::MatrixXd history_q_;  ///< n x kHistory
  Eigen::VectorXd history_t_;  ///< kHistory
  int history_count_ = 0, history_next_ = 0;
  Eigen::Matrix3d hand_rotation_ = Eigen::Matrix3d::Identity();

  ComplianceMode compliance_ = ComplianceMode::kIdle;
  Eigen::VectorXd offset_;
  ExecutorStatus status_;
  // Scratch (allocated in the constructor).
  Eigen::VectorXd shifted_, path_q_, lin_q_, delta_, capture_q_, marker_q_;
};

}  // namespace ambidex::execution
