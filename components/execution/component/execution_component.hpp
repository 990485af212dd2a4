#pragma once
/// @file
/// execution::Execution: the DDS adapter around PathExecutor (paper section V). One arm is
/// executed at a time: an ExecuteRequest names the end effector and a C-space path over its chain
/// (with or without the hip prefix); every loop the component feeds PathExecutor the robot's
/// belief (robot/joint_state), the latest hand marker and perceived target (perception), and the
/// reactive layer's request, and sends the resulting joint velocities to the robot. All decisions
/// (temporary goals, visual correction, compliance, watchdog) are PathExecutor's; this class only
/// maps messages, names and clocks.
///
/// @component
///   type: execution::Execution
///   inputs:
///     request: ambidex::msgs::ExecuteRequest on "execution/request" (reliable, depth 10)
///     cancel: ambidex::msgs::ExecuteCancel on "execution/cancel" (reliable, depth 10)
///     joint_state: ambidex::msgs::JointState on "robot/joint_state" (reliable, depth 10)
///     hand_markers: ambidex::msgs::HandMarkerObservation on "perception/hand_markers" (reliable)
///     scene: ambidex::msgs::Scene on "perception/scene" (reliable, transient-local, depth 1):
///       the perceived target pose (visual correction)
///     compliance: ambidex::msgs::ComplianceCommand on "reactive/compliance" (reliable)
///   outputs:
///     joint_velocity_command: ambidex::msgs::JointVelocityCommand on
///       "robot/joint_velocity_command" (reliable, depth 10): the executed chain's joints, then
///       with gaze: hand the gaze joints (the simulation zeroes every joint a command does not
///       name, so the head's velocities travel in the arm's message)
///     status: ambidex::msgs::ExecutionStatus on "execution/status" (reliable, depth 10): every
///       loop while a path runs, at status_idle_rate_hz otherwise
///   params (read-only): scene (robot URDF + eef file), loop_rate_hz, velocity_scale (v_c as a
///     fraction of the URDF velocity limits), tcp_velocity_limit (v_w), horizon_segments,
///     goal_tolerance, position_gain, stall_time_s, max_blocked_error, progress_timeout_s
///     (blocked joints and the stall failure, see TrajectoryFollowerParams), sensor_timeout_s,
///     marker_max_age_s,
///     correction_time_constant_s, settle_frames, settle_standard_error, settle_timeout_s,
///     settle_tcp_tolerance (the
///     final visual alignment, PathExecutorParams), visual_correction (a request can only turn
///     it off), gaze (fixed | hand: while a path runs the neck joints keep a point between the
///     believed hand marker and the perceived target at the image centre, GazeController),
///     gaze_target_weight (0: look at the hand, 1: at the target), gaze_gain,
///     gaze_velocity_scale, gaze_during_alignment (false: the head holds still during the final
///     visual alignment, so the averaged frames share one head pose).
///   The hand orientation estimate (MarkerCalibration): orientation_calibration,
///     calibration_joint_offset_std, calibration_frame_rotation_std, calibration_marker_std,
///     calibration_max_tcp_std (0.5 mm: used only when the posterior std of its TCP correction
///     is at most this), calibration_relative (frames relative to the target of the same image;
///     always with gaze: hand).
///   head_joints (default the four neck joints of ARMAR-III; empty: none): a request with eef
///     "head" and these joints moves the head alone (the grasp task's search for the target):
///     no visual correction, no compliance, no gaze; the joints must be the movable joints of a
///     path of the tree, in order.
///   A marker frame is paired with the target of the same image (equal stamps, the last 8
///   scenes): the correction and the hand orientation estimate then see both through one head
///   pose (MarkerSample::target_in_frame); without one the latest target is used and relative
///   frames skip it.
/// Use use_sim_time: true with the simulation.
///
/// Bad input: a request whose joints are not an end effector's chain, or whose path has NaN or
/// out-of-limit waypoints, is answered with FAILED and a reason and never moves the robot; a
/// joint state or compliance command with NaN is dropped and logged (the watchdog then stops the
/// arm if no valid state follows).
#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/execution/gaze_controller.hpp"
#include "components/execution/path_executor.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/joint_map.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::execution {

class ExecutionComponent final : public component::Component {
 public:
  static constexpr const char kType[] = "execution::Execution";
  static constexpr const char kDescription[] =
      "Follows a planned C-space path with temporary goals, visual correction (hand marker) and "
      "the reactive layer's compliance; joint velocity commands and status out";

  /// @throws InputError naming the parameter when a value is out of range.
  explicit ExecutionComponent(const component::ComponentOptions& options);
  ~ExecutionComponent() override;

  /// The executor of the current (or last) request, or nullptr. For tests.
  const PathExecutor* executor() const { return active_ ? active_->executor.get() : nullptr; }

 private:
  /// One executable chain: an end effector with or without its prefix joints.
  struct Arm {
    std::string eef;
    std::unique_ptr<model::Chain> chain;
    std::unique_ptr<PathExecutor> executor;
    /// The command's joint names: the chain's, then the gaze joints' (with gaze).
    std::vector<std::string> command_names;
    int marker_link = -1;  ///< the hand marker's link (-1: none)
    Eigen::Vector3d marker_offset = Eigen::Vector3d::Zero();
    bool head = false;  ///< the head chain (kHeadEef): no gaze joints in its command
  };
  /// The end-effector name of a head-only request.
  static constexpr const char kHeadEef[] = "head";

  component::CallbackReturn on_configure() override;
  /// Adds the head chain of parameter head_joints (if any) to arms_.
  void AddHeadArm(const PathExecutorParams& params, double velocity_scale);
  component::CallbackReturn on_deactivate() override;
  component::CallbackReturn on_cleanup() override;
  void OnRequest(const ambidex_msgs_ExecuteRequest& msg);
  void OnCancel(const ambidex_msgs_ExecuteCancel& msg);
  void OnJoints(const ambidex_msgs_JointState& msg);
  void OnMarker(const ambidex_msgs_HandMarkerObservation& msg);
  void OnScene(const ambidex_msgs_Scene& msg);
  void OnCompliance(const ambidex_msgs_ComplianceCommand& msg);
  void Loop();
  void Reject(std::uint64_t id, const std::string& reason);
  /// Publishes the active chain's `velocity` (its first chain-size entries) and the gaze joints'
  /// gaze_velocity_ (with gaze).
  void PublishCommand(const Eigen::VectorXd& velocity);
  /// The gaze step of one loop: fills gaze_velocity_ (zero when the path is terminal or the
  /// input is rejected, which is logged once per reason).
  void Gaze(double dt, const ExecutorStatus& status);
  void PublishStatus(const ExecutorStatus& status);
  /// Sets the status message's joint names to `chain`'s (none for nullptr) when they differ.
  void SetStatusNames(ambidex_msgs_ExecutionStatus& m, const model::Chain* chain);
  Arm* FindArm(std::string_view eef, const std::vector<std::string>& names);

  PathExecutorParams params_;
  std::chrono::nanoseconds loop_period_{0};
  std::chrono::nanoseconds idle_status_period_{0};

  // Built at configure.
  std::unique_ptr<const model::KinematicTree> tree_;
  std::unique_ptr<const model::EndEffectorSet> eefs_;
  std::vector<Arm> arms_;
  std::unique_ptr<model::JointMap> joint_map_;
  std::vector<Eigen::Isometry3d> poses_;      ///< FK scratch
  int left_camera_ = -1, right_camera_ = -1;  ///< stereo rig links (-1: not in the URDF)

  // Latest inputs.
  Eigen::VectorXd q_;  ///< believed full configuration
  bool have_joints_ = false;
  std::chrono::nanoseconds joints_time_{0};
  struct Marker {
    std::string eef;
    bool valid = false;
    MarkerSample sample;
    std::chrono::nanoseconds stamp{0};
  };
  std::vector<Marker> markers_;
  std::optional<Eigen::Isometry3d> target_;
  /// The last perceived targets with their frame stamps (a ring), to pair a marker frame with
  /// the target of the same image.
  struct StampedTarget {
    std::chrono::nanoseconds stamp{-1};
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  };
  static constexpr int kTargetHistory = 8;
  std::array<StampedTarget, kTargetHistory> targets_{};
  int next_target_ = 0;

  // The running request.
  Arm* active_ = nullptr;
  std::uint64_t active_id_ = 0;
  bool compliance_enabled_ = true;
  /// The collision stop's reason with the reactive layer's filtered force at the stop
  /// ("collision force (filtered |F| ... N)"), per request.
  std::string stop_reason_;
  bool terminal_sent_ = true;  ///< the zero command after the end of a path was sent
  std::chrono::nanoseconds last_loop_{-1};
  std::chrono::nanoseconds last_status_{0};
  Eigen::VectorXd chain_q_, velocity_, offset_;
  std::vector<int> offset_dofs_;  ///< scratch: compliance name -> chain column

  // Gaze control (gaze: hand).
  GazeMode gaze_mode_ = GazeMode::kFixed;
  double gaze_target_weight_ = 0.5;
  bool gaze_during_alignment_ = false;
  std::unique_ptr<GazeController> gaze_;
  Eigen::VectorXd gaze_velocity_;  ///< the gaze joints' command of this loop
  Eigen::VectorXd command_;        ///< scratch: chain + gaze velocities
  const char* gaze_logged_ = "";   ///< the last rejection reason logged

  component::OutputPort<ambidex_msgs_JointVelocityCommand> command_out_;
  component::OutputPort<ambidex_msgs_ExecutionStatus> status_out_;
  // The chains whose joint names the reused messages hold: names are re-assigned only when the
  // chain changes, so the control loop does not allocate strings.
  const model::Chain* command_names_of_ = nullptr;
  const model::Chain* status_names_of_ = nullptr;
  bool status_names_set_ = false;
  msgs::Sample<ambidex_msgs_JointVelocityCommand> command_msg_;
  msgs::Sample<ambidex_msgs_ExecutionStatus> status_msg_;
};

}  // namespace ambidex::execution
