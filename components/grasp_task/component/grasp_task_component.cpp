#include "components/grasp_task/component/grasp_task_component.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <utility>

#include "components/grasp_task/head_aim.hpp"
#include "components/grasp_task/lift_planner.hpp"
#include "framework/common/error.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/robotics/model/joint_map.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::grasp_task {

using component::CallbackReturn;
using component::ParamSpec;
using component::ParamType;
using component::Qos;

namespace {

ParamSpec Positive(const char* name, double value, const char* description) {
  ParamSpec p;
  p.name = name;
  p.type = ParamType::kDouble;
  p.default_value = value;
  p.min = 0.0;
  p.min_exclusive = true;
  p.description = description;
  p.read_only = true;
  return p;
}

ParamSpec IntInRange(const char* name, int value, int min, int max, const char* description) {
  ParamSpec p;
  p.name = name;
  p.type = ParamType::kInt;
  p.default_value = std::int64_t{value};
  p.min = min;
  p.max = max;
  p.description = description;
  p.read_only = true;
  return p;
}

/// The target's grasps per end effector, from a scene message.
std::vector<EefGrasps> GraspsOf(const ambidex_msgs_Scene& m) {
  std::vector<EefGrasps> out;
  for (const ambidex_msgs_EefGrasps& set : msgs::View(m.grasps)) {
    EefGrasps e;
    e.eef = msgs::View(set.eef);
    for (const ambidex_msgs_Grasp& g : msgs::View(set.grasps))
      e.grasps.push_back({std::string(msgs::View(g.name)), msgs::ToIsometry(g.pose).translation()});
    out.push_back(std::move(e));
  }
  return out;
}

std::chrono::nanoseconds Ns(double seconds) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(seconds * 1e9)));
}

ExecState FromMsg(ambidex_msgs_ExecutionState s) {
  switch (s) {
    case ambidex_msgs_EXEC_IDLE:
      return ExecState::kIdle;
    case ambidex_msgs_EXEC_RUNNING:
      return ExecState::kRunning;
    case ambidex_msgs_EXEC_PAUSED:
      return ExecState::kPaused;
    case ambidex_msgs_EXEC_SUCCEEDED:
      return ExecState::kSucceeded;
    case ambidex_msgs_EXEC_FAILED:
      return ExecState::kFailed;
    case ambidex_msgs_EXEC_STOPPED:
      return ExecState::kStopped;
  }
  return ExecState::kFailed;
}

}  // namespace

GraspTaskComponent::GraspTaskComponent(const component::ComponentOptions& options)
    : Component(options) {
  const GraspTaskParams d;
  DeclareParam(component::RequiredString("scene", "scene file: robot, end effectors, robot pose"));
  DeclareParam<std::string>("eef", d.eef, "end effector to plan for; any: MultiEEF-RRT picks",
                            true);
  DeclareParam(Positive("plan_timeout_s", d.plan_timeout_s, "planner budget [s, wall]"));
  DeclareParam<std::int64_t>("seed", 1, "seed of the plan request", true);
  DeclareParam<bool>("visual_correction", d.visual_correction,
                     "execute the approach with visual correction", true);
  DeclareParam<bool>("compliance", d.compliance, "obey reactive/compliance while executing", true);
  ParamSpec height = Positive("lift_height", LiftParams{}.height, "lift of the TCP [m]");
  height.max = 0.5;
  DeclareParam(height);
  ParamSpec steps;
  steps.name = "lift_steps";
  steps.type = ParamType::kInt;
  steps.default_value = std::int64_t{LiftParams{}.steps};
  steps.min = 1;
  steps.max = 100;
  steps.description = "IK waypoints of the lift path";
  steps.read_only = true;
  DeclareParam(steps);
  DeclareParam(Positive("scene_timeout_s", d.scene_timeout_s, "waiting_for_scene timeout [s]"));
  DeclareParam(Positive("planning_timeout_s", d.planning_timeout_s, "planning timeout [s]"));
  DeclareParam(Positive("approach_timeout_s", d.approach_timeout_s, "approaching timeout [s]"));
  DeclareParam(Positive("close_timeout_s", d.close_timeout_s, "closing timeout [s]"));
  DeclareParam(Positive("lift_timeout_s", d.lift_timeout_s, "lifting timeout [s]"));
  DeclareParam(Positive("tick_s", 0.05, "period of the timeout and peer checks [s]"));
  DeclareParam<std::int64_t>("plan_attempts", d.plan_attempts,
                             "plan requests per run: a failed plan is retried on the next "
                             "perceived scene with another seed",
                             true);
  DeclareParam<double>("look_min_error", d.look_min_error,
                       "turn the head to the found target before planning when it is further "
                       "than this from the image centre [rad]; <= 0: never",
                       true);
  DeclareParam<std::vector<std::string>>(
      "look_joints", {"neck_1_pitch", "neck_3_yaw", "head_tilt"},
      "the joints that turn the head to the target (among search_joints)", true);
  DeclareParam<double>("search_after_s", d.search_after_s,
                       "search for the target with the head when no scene came this long after "
                       "the start [s]; <= 0: never",
                       true);
  DeclareParam(Positive("search_timeout_s", d.search_timeout_s, "searching timeout [s]"));
  DeclareParam(IntInRange("recovery_attempts", d.recovery_attempts, 0, 20,
                          "approach stalls and collision stops recovered per run: back off, "
                          "re-perceive, re-plan without the failed grasp; 0: fail"));
  DeclareParam(Positive("backoff_timeout_s", d.backoff_timeout_s, "backing_off timeout [s]"));
  DeclareParam(IntInRange("recovery_scenes", d.recovery_scenes, 1, 100,
                          "scenes perceived after a back-off before the re-plan"));
  DeclareParam(IntInRange("retry_scene_frames", d.retry_scene_frames, 1, 30,
                          "fresh scenes a retried plan waits for and averages"));
  DeclareParam<std::vector<std::string>>(
      "search_joints", d.search_joints,
      "the head joints of the search (the execution's head_joints); [] for no search", true);
  DeclareParam<std::vector<double>>("search_poses", d.search_poses,
                                    "the search's head poses, search_joints values per pose", true);

  DeclareInputPort<ambidex_msgs_Scene>(
      "scene", "perception/scene", Qos::Latched(1), [this](const ambidex_msgs_Scene& m) {
        if (!task_) return;
        const Eigen::Vector3d target = msgs::ToIsometry(m.target.pose).translation();
        task_->SetGrasps(GraspsOf(m));
        task_->OnScene(std::string(msgs::View(m.target.name)), Now(),
                       target.allFinite() ? std::optional<Eigen::Vector3d>(target) : std::nullopt);
      });
  DeclareInputPort<ambidex_msgs_PlanResult>("plan_result", "planning/plan_result",
                                            Qos::Reliable(10),
                                            [this](const ambidex_msgs_PlanResult& m) {
                                              if (!task_) return;
                                              PlanReply r;
                                              r.id = m.id;
                                              r.success = m.success;
                                              r.reason = msgs::View(m.reason);
                                              r.eef = msgs::View(m.eef);
                                              r.grasp = msgs::View(m.grasp);
                                              r.joints = msgs::ToStrings(m.path.names);
                                              const auto w = msgs::View(m.path.waypoints);
                                              r.waypoints.assign(w.begin(), w.end());
                                              r.planning_ms = m.timings.planning_ms;
                                              r.smoothing_ms = m.timings.smoothing_ms;
                                              r.total_ms = m.timings.total_ms;
                                              if (m.has_target && msgs::PoseIsFinite(m.target))
                                                r.target = msgs::ToIsometry(m.target);
                                              task_->OnPlanResult(r, Now());
                                            });
  DeclareInputPort<ambidex_msgs_ExecutionStatus>("execution_status", "execution/status",
                                                 Qos::Reliable(10),
                                                 [this](const ambidex_msgs_ExecutionStatus& m) {
                                                   if (!task_) return;
                                                   ExecReply r;
                                                   r.id = m.id;
                                                   r.state = FromMsg(m.state);
                                                   r.reason = msgs::View(m.reason);
                                                   r.progress = m.progress;
                                                   r.segment = m.segment;
                                                   task_->OnExecutionStatus(r, Now());
                                                 });
  DeclareInputPort<ambidex_msgs_HandState>("hand_state", "robot/hand_state", Qos::Reliable(10),
                                           [this](const ambidex_msgs_HandState& m) {
                                             if (!task_) return;
                                             HandReply r;
                                             r.eef = msgs::View(m.eef);
                                             r.closed = m.closed;
                                             r.grasped_object = msgs::View(m.grasped_object);
                                             r.last_command_id = m.last_command_id;
                                             task_->OnHandState(r, Now());
                                           });
  DeclareInputPort<ambidex_msgs_JointState>("joint_state", "robot/joint_state", Qos::Reliable(10),
                                            [this](const ambidex_msgs_JointState& m) {
                                              const auto p = msgs::View(m.position);
                                              if (state_names_.size() != m.names._length)
                                                state_names_ = msgs::ToStrings(m.names);
                                              state_positions_.assign(p.begin(), p.end());
                                              ForwardHeadPosition(m);
                                            });

  plan_request_out_ = DeclareOutputPort<ambidex_msgs_PlanRequest>(
      "plan_request", "planning/plan_request", Qos::Reliable(10));
  plan_cancel_out_ = DeclareOutputPort<ambidex_msgs_PlanCancel>(
      "plan_cancel", "planning/plan_cancel", Qos::Reliable(10));
  execute_out_ = DeclareOutputPort<ambidex_msgs_ExecuteRequest>(
      "execute_request", "execution/request", Qos::Reliable(10));
  execute_cancel_out_ = DeclareOutputPort<ambidex_msgs_ExecuteCancel>(
      "execute_cancel", "execution/cancel", Qos::Reliable(10));
  hand_out_ = DeclareOutputPort<ambidex_msgs_HandCommand>("hand_command", "robot/hand_command",
                                                          Qos::Reliable(10));
  status_out_ =
      DeclareOutputPort<ambidex_msgs_ComponentStatus>("status", "task/status", Qos::Latched(10));

  DeclarePeriodic(Ns(GetParam<double>("tick_s")), [this] { OnTick(); });
}

GraspTaskComponent::~GraspTaskComponent() = default;

CallbackReturn GraspTaskComponent::on_configure() {
  const std::string scene_file = GetParam<std::string>("scene");
  if (scene_file.empty()) {
    logger().error("parameter 'scene' is empty: the scene file gives the robot for the lift");
    return CallbackReturn::kFailure;
  }
  // A bad file throws InputError with file:line:col: the component enters the error state.
  const scene::Scene s = scene::LoadScene(scene_file);
  LiftParams lp;
  lp.height = GetParam<double>("lift_height");
  lp.steps = GetParam<int>("lift_steps");
  lp.min_height = std::min(lp.min_height, lp.height);  // a low lift_height is tried as it is
  lp.up = s.robot_pose.linear().transpose() * Eigen::Vector3d::UnitZ();  // world z in base_link
  lift_ = std::make_unique<LiftPlanner>(s.robot.string(), s.end_effectors.string(), lp);

  GraspTaskParams p;
  p.eef = GetParam<std::string>("eef");
  p.plan_timeout_s = GetParam<double>("plan_timeout_s");
  p.seed = static_cast<std::uint64_t>(GetParam<std::int64_t>("seed"));
  p.visual_correction = GetParam<bool>("visual_correction");
  p.compliance = GetParam<bool>("compliance");
  p.scene_timeout_s = GetParam<double>("scene_timeout_s");
  p.planning_timeout_s = GetParam<double>("planning_timeout_s");
  p.approach_timeout_s = GetParam<double>("approach_timeout_s");
  p.close_timeout_s = GetParam<double>("close_timeout_s");
  p.lift_timeout_s = GetParam<double>("lift_timeout_s");
  p.plan_attempts = static_cast<int>(std::clamp<std::int64_t>(
      GetParam<std::int64_t>("plan_attempts"), 0, 1000));  // Validate() names a bad value
  p.look_min_error = GetParam<double>("look_min_error");
  p.search_after_s = GetParam<double>("search_after_s");
  p.search_timeout_s = GetParam<double>("search_timeout_s");
  p.recovery_attempts = GetParam<int>("recovery_attempts");
  p.backoff_timeout_s = GetParam<double>("backoff_timeout_s");
  p.recovery_scenes = GetParam<int>("recovery_scenes");
  p.retry_scene_frames = GetParam<int>("retry_scene_frames");
  p.search_joints = GetParam<std::vector<std::string>>("search_joints");
  p.search_poses = GetParam<std::vector<double>>("search_poses");
  tree_ = std::make_unique<const model::KinematicTree>(
      model::KinematicTree::FromUrdfFile(s.robot.string()));
  joint_map_ = std::make_unique<model::JointMap>(*tree_);
  q_ = Eigen::VectorXd::Zero(tree_->num_dofs());
  have_q_ = false;
  head_dofs_.clear();
  try {
    for (const std::string& joint : p.search_joints)
      head_dofs_.push_back(tree_->DofIndex(joint));
  } catch (const InputError& e) {
    throw InputError(fmt::format("parameter 'search_joints': {}", e.what()));
  }
  head_position_.assign(head_dofs_.size(), 0.0);
  try {
    aim_ = std::make_unique<HeadAim>(*tree_, GetParam<std::vector<std::string>>("look_joints"));
  } catch (const InputError& e) {
    throw InputError(fmt::format("parameter 'look_joints': {}", e.what()));
  }
  task_ = std::make_unique<GraspTask>(
      p, static_cast<GraspTaskOutputs&>(*this),
      [this](const LiftQuery& q, LiftPath& path, std::string& reason) {
        return lift_->Plan(q.eef, q.joints, state_names_, state_positions_, path.joints,
                           path.waypoints, reason);
      },
      [this](const Eigen::Vector3d& point, std::vector<double>& head, double& error) {
        return Aim(point, head, error);
      },
      [this](const std::vector<std::string>& joints, std::vector<double>& q) {
        return Believed(joints, q);
      });
  logger().info("grasp task for target '{}' of {} (eef {}, visual correction {})", s.target().name,
                scene_file, p.eef, p.visual_correction ? "on" : "off");
  return CallbackReturn::kSuccess;
}

bool GraspTaskComponent::Aim(const Eigen::Vector3d& point, std::vector<double>& head,
                             double& error) const {
  if (!have_q_) return false;
  const HeadAimResult r = aim_->Solve(q_, point);
  error = r.initial_error;
  if (!r.ok) return false;
  head.clear();
  for (int dof : head_dofs_)
    head.push_back(r.q[dof]);
  return true;
}

bool GraspTaskComponent::Believed(const std::vector<std::string>& joints,
                                  std::vector<double>& q) const {
  if (!have_q_) return false;
  q.clear();
  for (const std::string& joint : joints) {
    const int j = tree_->FindJoint(joint);
    if (j < 0 || !tree_->joint(j).movable()) return false;
    const int dof = tree_->DofIndex(joint);
    q.push_back(std::clamp(q_[dof], tree_->lower_limits()[dof], tree_->upper_limits()[dof]));
  }
  return true;
}

void GraspTaskComponent::ForwardHeadPosition(const ambidex_msgs_JointState& m) {
  if (!task_ || !joint_map_) return;
  // The believed configuration by name (model::JointMap; a state with a NaN joint is skipped).
  const auto names = std::span<const char* const>(m.names._buffer, m.names._length);
  if (joint_map_->Fill(names, msgs::View(m.position), q_) != model::JointFillStatus::kOk) return;
  have_q_ = true;
  if (head_dofs_.empty()) return;
  // Within the limits: a head path starts there, and the execution rejects a path whose first
  // point an encoder offset puts a milliradian beyond a limit the head stands at.
  for (std::size_t j = 0; j < head_dofs_.size(); ++j) {
    const int dof = head_dofs_[j];
    head_position_[j] = std::clamp(q_[dof], tree_->lower_limits()[dof], tree_->upper_limits()[dof]);
  }
  task_->OnHeadPosition(head_position_);
}

CallbackReturn GraspTaskComponent::on_activate() {
  started_ = false;
  return CallbackReturn::kSuccess;
}

CallbackReturn GraspTaskComponent::on_cleanup() {
  task_.reset();
  lift_.reset();
  return CallbackReturn::kSuccess;
}

bool GraspTaskComponent::PeersReady() const {
  return plan_request_out_.matched_readers() > 0 && execute_out_.matched_readers() > 0 &&
         hand_out_.matched_readers() > 0;
}

void GraspTaskComponent::OnTick() {
  if (!task_) return;
  const auto now = Now();
  if (!started_) {
    started_ = true;
    task_->Start(now);
  }
  task_->SetPeersReady(PeersReady(), now);
  task_->Tick(now);
}

void GraspTaskComponent::SendPlanRequest(const PlanCommand& c) {
  ambidex_msgs_PlanRequest& m = *plan_msg_;
  m.header.stamp = msgs::ToTime(Now());
  msgs::SetString(m.header.frame_id, "base_link");
  m.id = c.id;
  m.mode = ambidex_msgs_PLAN_GRASP;
  msgs::SetString(m.eef, c.eef);
  msgs::SetString(m.grasp, c.grasp);
  m.timeout_s = c.timeout_s;
  m.seed = c.seed;
  m.scene_frames = static_cast<std::uint32_t>(c.scene_frames);
  logger().info("plan request {} (eef {}{}, timeout {} s, seed {}, {} scene{})", c.id, c.eef,
                c.grasp.empty() ? "" : " grasp " + c.grasp, c.timeout_s, c.seed, c.scene_frames,
                c.scene_frames == 1 ? "" : "s averaged");
  plan_request_out_.Publish(m);
}

void GraspTaskComponent::SendPlanCancel(std::uint64_t id) {
  ambidex_msgs_PlanCancel m{};
  m.id = id;
  plan_cancel_out_.Publish(m);
}

void GraspTaskComponent::SendExecute(const ExecuteCommand& c) {
  ambidex_msgs_ExecuteRequest& m = *execute_msg_;
  m.header.stamp = msgs::ToTime(Now());
  msgs::SetString(m.header.frame_id, "base_link");
  m.id = c.id;
  msgs::SetString(m.eef, c.eef);
  msgs::SetString(m.grasp, c.grasp);
  m.path.header.stamp = m.header.stamp;
  msgs::SetString(m.path.header.frame_id, "base_link");
  msgs::Assign(m.path.names, c.joints);
  m.path.waypoint_count = static_cast<std::uint32_t>(c.waypoints.size() / c.joints.size());
  msgs::Assign(m.path.waypoints, std::span<const double>(c.waypoints));
  msgs::Assign(m.path.time_from_start, std::span<const double>());
  m.visual_correction = c.visual_correction;
  m.compliance = c.compliance;
  m.has_planned_target = c.planned_target.has_value();
  msgs::FromIsometry(c.planned_target.value_or(Eigen::Isometry3d::Identity()), m.planned_target);
  logger().info("execute request {} (eef {}, {} waypoints, visual correction {})", c.id, c.eef,
                m.path.waypoint_count, c.visual_correction ? "on" : "off");
  execute_out_.Publish(m);
}

void GraspTaskComponent::SendExecuteCancel(std::uint64_t id) {
  ambidex_msgs_ExecuteCancel m{};
  m.id = id;
  execute_cancel_out_.Publish(m);
}

void GraspTaskComponent::SendHandClose(const HandCloseCommand& c) {
  ambidex_msgs_HandCommand& m = *hand_msg_;
  m.header.stamp = msgs::ToTime(Now());
  m.id = c.id;
  msgs::SetString(m.eef, c.eef);
  m.action = ambidex_msgs_HAND_CLOSE;
  logger().info("hand command {}: close {}", c.id, c.eef);
  hand_out_.Publish(m);
}

void GraspTaskComponent::PublishStatus(const TaskSummary& s) {
  ambidex_msgs_ComponentStatus& m = *status_msg_;
  m.header.stamp = msgs::ToTime(Now());
  msgs::SetString(m.name, name());
  msgs::SetString(m.type_name, kType);
  msgs::SetString(m.state, ToString(s.phase));
  msgs::SetString(m.message, s.message);
  if (s.phase == TaskPhase::kFailed) {
    logger().warn("{}: {}", ToString(s.phase), s.message);
  } else {
    logger().info("{}: {}", ToString(s.phase), s.message);
  }
  status_out_.Publish(m);
}

}  // namespace ambidex::grasp_task
