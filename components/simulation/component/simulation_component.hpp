#pragma once
/// @file
/// simulation::Simulation: the thin DDS adapter around Simulator (the algorithms stay DDS-free).
///
/// @component
///   type: simulation::Simulation
///   inputs:
///     joint_velocity_command: ambidex::msgs::JointVelocityCommand on
///     "robot/joint_velocity_command"
///       (reliable, keep-last 10). Joints by name; joints a message does not name get 0.
///     hand_command: ambidex::msgs::HandCommand on "robot/hand_command" (reliable, keep-last
///       10): open or close a hand of the end-effector file (HandController)
///   outputs:
///     joint_state: ambidex::msgs::JointState on "robot/joint_state" (reliable, keep-last 10):
///       what the encoders see (calibration offset, noise, quantisation), at joint_state_rate_hz
///     wrench_left / wrench_right: ambidex::msgs::Wrench on "robot/wrench_left" /
///     "robot/wrench_right"
///       (reliable, keep-last 10): the wrist F/T sensors, in the sensor frame (frame_id = its link)
///     clock: ambidex::msgs::Clock on "clock" (best effort, keep-last 1): simulation time, every
///     step true_joint_state: ambidex::msgs::JointState on "sim/true_joint_state" (reliable,
///     keep-last 10):
///       the truth, for tests and simulated cameras only; never the robot's own topic
///     true_objects: ambidex::msgs::ObjectList on "sim/true_objects" (reliable, keep-last 10):
///       true world poses and shapes of the scene's obstacles and objects, with the joint state
///     hand_state: ambidex::msgs::HandState on "robot/hand_state" (reliable, transient-local,
///       keep-last 8): one sample per hand on every change (command accepted, close completed)
///       and all hands at hand_state_rate_hz of simulation time; last_command_id = the latest
///       accepted command of that hand, `closed` false while still closing
///   params (all read-only):
///     urdf (string, "robots/armar3/armar3.urdf"), scene (string, "": a scene file,
///       docs/scene-format.md; it then gives the robot, its pose, the start configuration,
///       obstacles and objects),
///     end_effectors (string, "": the scene file's; an *.eef.yaml whose end effectors are the
///       hands, TCP = grasp point; none: every hand command is rejected),
///     grasp_max_distance (double, 0.05 m), hand_close_s (double, 0.5 s),
///     hand_state_rate_hz (double, 2 Hz),
///     realtime_factor (double, 1, > 0): simulated seconds per wall second,
///     step_s (double, 0.01, > 0): simulated time per executor tick,
///     and the SimulatorParams fields servo_rate_hz, joint_state_rate_hz, wrench_rate_hz,
///     watchdog_s, max_acceleration, servo_damping, servo_stiffness, default_effort_limit,
///     encoder_offset_std, encoder_noise_std, encoder_quantum,
///     ft_force_noise_std, ft_torque_noise_std, contact_stiffness, command_lag_s,
///     command_drop_probability, seed (int).
/// The simulator is built in on_configure (a bad file puts the component into the error state
/// with the file's message) and steps while active, so deactivating pauses simulation time.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/simulation/command_gate.hpp"
#include "components/simulation/hand_controller.hpp"
#include "components/simulation/simulator.hpp"
#include "components/simulation/watchdog_stop.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::simulation {

class SimulationComponent final : public component::Component {
 public:
  static constexpr const char kType[] = "simulation::Simulation";
  static constexpr const char kDescription[] =
      "Simbody simulation of the robot: joint velocity and hand commands in; encoder joint "
      "states, wrist wrenches, hand states and the simulation clock out";

  explicit SimulationComponent(const component::ComponentOptions& options);
  ~SimulationComponent() override;

  /// The simulator while configured (nullptr otherwise), for in-process tests and tools.
  /// Use it only from this component's callbacks or while it is inactive.
  Simulator* simulator() { return simulator_.get(); }
  /// The check of velocity commands while configured (nullptr otherwise), with its counts.
  const CommandGate* command_gate() const { return gate_.get(); }

 private:
  component::CallbackReturn on_configure() override;
  component::CallbackReturn on_cleanup() override;
  void OnCommand(const ambidex_msgs_JointVelocityCommand& msg);
  void OnHandCommand(const ambidex_msgs_HandCommand& msg);
  void PublishHand(const HandStatus& hand);
  void ConfigureHands(const std::string& urdf, const std::string& eef_file);
  void Tick();
  // Logs when the watchdog has to stop a moving arm, and how long after the last command it stood
  // still.
  void WatchWatchdog();
  void PublishObjects();
  void PublishJointState(const JointState& state, msgs::Sample<ambidex_msgs_JointState>& sample,
                         const component::OutputPort<ambidex_msgs_JointState>& port);

  std::unique_ptr<Simulator> simulator_;
  std::unique_ptr<HandController> hands_;
  std::unique_ptr<CommandGate> gate_;
  WatchdogStopMonitor watchdog_stop_;
  double hand_state_period_s_ = 0.5;
  double next_hand_state_s_ = 0.0;
  double step_s_ = 0.01;
  Eigen::VectorXd command_;
  std::uint64_t last_joint_seq_ = 0;
  std::vector<std::uint64_t> last_wrench_seq_;

  component::OutputPort<ambidex_msgs_JointState> joint_state_out_;
  component::OutputPort<ambidex_msgs_JointState> truth_out_;
  component::OutputPort<ambidex_msgs_Wrench> wrench_left_out_;
  component::OutputPort<ambidex_msgs_Wrench> wrench_right_out_;
  component::OutputPort<ambidex_msgs_Clock> clock_out_;
  component::OutputPort<ambidex_msgs_ObjectList> objects_out_;
  component::OutputPort<ambidex_msgs_HandState> hand_state_out_;
  msgs::Sample<ambidex_msgs_HandState> hand_msg_;
  msgs::Sample<ambidex_msgs_JointState> joint_state_msg_;
  msgs::Sample<ambidex_msgs_JointState> truth_msg_;
  msgs::Sample<ambidex_msgs_ObjectList> objects_msg_;
  msgs::Sample<ambidex_msgs_Wrench> wrench_msg_[2];  ///< left, right
};

}  // namespace ambidex::simulation
