#pragma once
/// @file
/// reactive::Reactive: the DDS adapter around ComplianceController (paper section V-F). It
/// watches both wrist F/T sensors and tells the execution to yield to a push or to stop on a
/// collision.
///
/// @component
///   type: reactive::Reactive
///   inputs:
///     wrench_left / wrench_right: ambidex::msgs::Wrench on "robot/wrench_left" /
///       "robot/wrench_right" (reliable, depth 10): the wrist sensors of the end effectors named
///       "left" / "right", in the sensor frame named by header.frame_id (a link of the URDF)
///     joint_state: ambidex::msgs::JointState on "robot/joint_state" (reliable, depth 10): the
///       believed joints (by name), for the hand's load model and the Jacobian
///     status: ambidex::msgs::ExecutionStatus on "execution/status" (reliable, depth 10): its
///       names tell the executed chain (an end effector's chain, with or without its prefix
///       joints); a new request id resets the latched stop
///     hand_state: ambidex::msgs::HandState on "robot/hand_state" (reliable, depth 10): while a
///       hand holds an object, held_object_mass joins that hand's static load
///   outputs:
///     compliance: ambidex::msgs::ComplianceCommand on "reactive/compliance" (reliable, depth
///       10), one per wrench sample of the executed end effector (of every end effector while
///       nothing is executed): mode, the chain's names and velocity offset, the external force
///       and torque (low-passed, base_link, at the reference point)
///   params (all read-only):
///     scene (string, ""): scene file, docs/scene-format.md (robot, end effectors, robot pose =
///       gravity direction); required,
///     the ComplianceParams fields force_deadband, torque_deadband, filter_cutoff_hz,
///     sustain_s, force_gain, torque_gain, max_linear_speed, max_angular_speed,
///     max_joint_velocity (one value for every joint), damping, transpose_gain,
///     collision_force, collision_torque, collision_force_rate (doubles), compensate_inertia
///     (bool), reference ("sensor" | "tcp"), mapping ("pseudoinverse" | "transpose"),
///     held_object_mass (double, 0.5 kg: the simulator's object mass),
///     inertia_model ("servo" | "difference"): how the joints' accelerations for the hand's
///       inertial load are found: from the last commanded velocities in execution/status and an
///       acceleration-limited servo (servo_max_acceleration 10 rad/s^2, servo_period_s 1 ms:
///       ARMAR-III's and the simulator's), or by differencing the joint velocities (lags a
///       sample: ~20 N transients when the arm reverses),
///     joint_state_wait_s (double, 0.2 s): each wrench is paired with the joint state of its own
///       stamp (StatePairing) and waits for it when the joint states are late; after this long it
///       is paired with the newest state, without the inertial load.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/reactive/command_history.hpp"
#include "components/reactive/compliance_controller.hpp"
#include "components/reactive/state_pairing.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::reactive {

class ReactiveComponent final : public component::Component {
 public:
  static constexpr const char kType[] = "reactive::Reactive";
  static constexpr const char kDescription[] =
      "wrist force/torque compliance: wrenches and joint states in; yield / stop commands with "
      "a compliant joint velocity offset out";

  explicit ReactiveComponent(const component::ComponentOptions& options);
  ~ReactiveComponent() override;

 private:
  /// One monitored end effector: its two chains (arm, prefix + arm) and a controller each.
  struct Hand {
    std::string eef;
    std::string sensor_link;
    std::unique_ptr<model::Chain> chains[2];  ///< [0] without, [1] with the prefix joints
    std::unique_ptr<ComplianceController> controllers[2];
    int active = 0;  ///< which chain the execution runs (or would run)
    bool holding = false;
    ComplianceMode last_mode = ComplianceMode::kIdle;  ///< for logging the changes
  };

  component::CallbackReturn on_configure() override;
  component::CallbackReturn on_activate() override;
  component::CallbackReturn on_cleanup() override;
  ComplianceParams ReadParams() const;
  void BuildControllers(Hand& hand, const std::string& sensor_link);
  void OnWrench(int side, const ambidex_msgs_Wrench& msg);
  /// Runs the hand's controller on a wrench paired with its joint state and publishes the result.
  void ProcessWrench(const WrenchSample& wrench, const JointSample& state, bool stale);
  void OnJointState(const ambidex_msgs_JointState& msg);
  void OnStatus(const ambidex_msgs_ExecutionStatus& msg);
  void OnHandState(const ambidex_msgs_HandState& msg);
  Hand* FindHand(std::string_view eef);

  ComplianceParams params_;
  double held_object_mass_ = 0.5;
  std::unique_ptr<model::KinematicTree> tree_;
  std::unique_ptr<model::EndEffectorSet> eefs_;
  std::vector<Hand> hands_;  ///< index 0: "left", 1: "right" (either may be absent: eef empty)

  // Believed joints in the tree's dof order.
  Eigen::VectorXd q_, qd_;
  bool has_joint_state_ = false;
  bool velocities_valid_ = false;
  std::vector<std::string> joint_names_;  ///< names of the last joint state
  std::vector<int> dof_of_joint_;         ///< tree dof of each, -1 unknown
  // The servo model of the joints' accelerations.
  bool servo_model_ = true;
  double servo_max_acceleration_ = 10.0;
  double servo_period_s_ = 0.001;
  Eigen::VectorXd command_tree_, qd_previous_, qdd_;
  CommandHistory commands_;  ///< execution/status commands by stamp (tree dof order)
  double command_max_age_s_ = 0.005;
  double joint_time_ = 0.0;
  bool has_previous_joints_ = false;
  bool qdd_valid_ = false;
  std::vector<int> status_dofs_;  ///< tree dof of each status name
  // Each wrench waits for the joint state of its stamp (joint states may come late).
  static constexpr std::size_t kStatesKept = 32;        ///< 0.32 s at 100 Hz
  static constexpr std::size_t kWrenchesWaiting = 128;  ///< both hands, 0.64 s at 100 Hz each
  StatePairing pairing_;
  bool pairing_stale_ = false;  ///< the last wrench was paired stale (for logging the changes)

  // The execution.
  std::vector<std::string> status_names_;
  int active_hand_ = -1;  ///< index into hands_, -1: nothing executed
  std::uint64_t status_id_ = 0;
  bool warned_status_ = false;
  bool warned_no_joints_ = false;

  component::OutputPort<ambidex_msgs_ComplianceCommand> compliance_out_;
  msgs::Sample<ambidex_msgs_ComplianceCommand> command_;
};

}  // namespace ambidex::reactive
