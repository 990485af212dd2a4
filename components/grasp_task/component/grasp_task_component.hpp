#pragma once
/// @file
/// grasp_task::GraspTask: the thin DDS adapter around GraspTask (the state machine) and
/// LiftPlanner. It converts messages into the task's inputs, publishes its commands and its
/// status, and drives its timeouts from a periodic callback on the component clock (simulation
/// time with use_sim_time: true, as in scenes/grasp_demo.yaml).
///
/// @component
///   type: grasp_task::GraspTask
///   inputs:
///     scene: ambidex::msgs::Scene on "perception/scene" (reliable, transient-local, depth 1)
///     plan_result: ambidex::msgs::PlanResult on "planning/plan_result" (reliable, depth 10)
///     execution_status: ambidex::msgs::ExecutionStatus on "execution/status" (reliable, 10)
///     hand_state: ambidex::msgs::HandState on "robot/hand_state" (reliable, depth 10)
///     joint_state: ambidex::msgs::JointState on "robot/joint_state" (reliable, depth 10): the
///       believed configuration the lift starts from
///   outputs:
///     plan_request: ambidex::msgs::PlanRequest on "planning/plan_request" (reliable, 10)
///     plan_cancel: ambidex::msgs::PlanCancel on "planning/plan_cancel" (reliable, 10)
///     execute_request: ambidex::msgs::ExecuteRequest on "execution/request" (reliable, 10)
///     execute_cancel: ambidex::msgs::ExecuteCancel on "execution/cancel" (reliable, 10)
///     hand_command: ambidex::msgs::HandCommand on "robot/hand_command" (reliable, 10)
///     status: ambidex::msgs::ComponentStatus on "task/status" (reliable, transient-local, 10):
///       `state` = the phase (waiting_for_scene, searching, looking, planning, approaching,
///       backing_off, closing, lifting, succeeded, failed), `message` = details (progress, the
///       failure reason)
///   params (all read-only):
///     scene (string, required): the scene file (robot, end effectors, robot pose for "up"),
///     eef (string, "any"), plan_timeout_s (double, 10), seed (int, 1),
///     visual_correction (bool, true), compliance (bool, true),
///     lift_height (double, 0.05 m), lift_steps (int, 5),
///     scene_timeout_s (30), planning_timeout_s (60), approach_timeout_s (60),
///     close_timeout_s (5), lift_timeout_s (30) [s, component clock],
///     plan_attempts (3: a failed plan is retried on the next perceived scene),
///     look_min_error (0.1 rad), look_joints (the head turns to the found target before the plan),
///     search_after_s (1), search_timeout_s (40), search_joints, search_poses (the head's
///       search for a target not in view, GraspTaskParams),
///     recovery_attempts (int in [0, 20], 2), backoff_timeout_s (30 s), recovery_scenes (int in
///       [1, 100], 3): an approach that stalls or stops on a collision force backs off and is
///       re-planned without the failed grasp (GraspTaskParams),
///     tick_s (double, 0.05): period of the timeout / peer check [s, component clock].
/// The task starts at the first tick after activation and requests the plan only once the
/// scene has arrived and planning, execution and the hand have matched readers (a command
/// published earlier would be lost).
#include <memory>
#include <string>
#include <vector>

#include "components/grasp_task/grasp_task.hpp"
#include "components/grasp_task/head_aim.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/robotics/model/joint_map.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::grasp_task {

class LiftPlanner;

class GraspTaskComponent final : public component::Component, private GraspTaskOutputs {
 public:
  static constexpr const char kType[] = "grasp_task::GraspTask";
  static constexpr const char kDescription[] =
      "The grasp sequence: scene -> plan -> execute -> close hand -> lift; task/status out";

  explicit GraspTaskComponent(const component::ComponentOptions& options);
  ~GraspTaskComponent() override;

 private:
  component::CallbackReturn on_configure() override;
  component::CallbackReturn on_activate() override;
  component::CallbackReturn on_cleanup() override;
  void OnTick();
  bool PeersReady() const;

  // GraspTaskOutputs
  void SendPlanRequest(const PlanCommand& command) override;
  void SendPlanCancel(std::uint64_t id) override;
  void SendExecute(const ExecuteCommand& command) override;
  void SendExecuteCancel(std::uint64_t id) override;
  void SendHandClose(const HandCloseCommand& command) override;
  void PublishStatus(const TaskSummary& summary) override;

  std::unique_ptr<LiftPlanner> lift_;
  std::unique_ptr<GraspTask> task_;
  bool started_ = false;
  std::vector<std::string> state_names_;
  std::vector<double> state_positions_;
  /// The task's AimFunction: the search joints' values that look at `point` (HeadAim).
  bool Aim(const Eigen::Vector3d& point, std::vector<double>& head, double& error) const;
  /// The task's ConfigurationFunction: the believed positions of `joints`, within their limits.
  bool Believed(const std::vector<std::string>& joints, std::vector<double>& q) const;
  /// Updates the believed configuration from a joint state and hands the task the search
  /// joints' positions.
  void ForwardHeadPosition(const ambidex_msgs_JointState& m);
  std::unique_ptr<const model::KinematicTree> tree_;  ///< the robot, for Aim
  std::unique_ptr<model::JointMap> joint_map_;
  std::unique_ptr<HeadAim> aim_;
  Eigen::VectorXd q_;  ///< the believed configuration (robot/joint_state)
  bool have_q_ = false;
  std::vector<int> head_dofs_;  ///< the tree dof of each search joint
  std::vector<double> head_position_;

  component::OutputPort<ambidex_msgs_PlanRequest> plan_request_out_;
  component::OutputPort<ambidex_msgs_PlanCancel> plan_cancel_out_;
  component::OutputPort<ambidex_msgs_ExecuteRequest> execute_out_;
  component::OutputPort<ambidex_msgs_ExecuteCancel> execute_cancel_out_;
  component::OutputPort<ambidex_msgs_HandCommand> hand_out_;
  component::OutputPort<ambidex_msgs_ComponentStatus> status_out_;
  msgs::Sample<ambidex_msgs_PlanRequest> plan_msg_;
  msgs::Sample<ambidex_msgs_ExecuteRequest> execute_msg_;
  msgs::Sample<ambidex_msgs_HandCommand> hand_msg_;
  msgs::Sample<ambidex_msgs_ComponentStatus> status_msg_;
};

}  // namespace ambidex::grasp_task
